//! One CSV writer for the study's tables: a table is a list of columns, each a name and the
//! function that formats a row's value, so a header can only come from the definition that
//! writes its rows. Floats are written with Rust's shortest round-trip formatting.

/// One column: its header name and how a row's value is written.
pub struct Column<T> {
    pub name: &'static str,
    pub value: fn(&T) -> String,
}

/// A column of `T` (shorthand for a table definition).
pub const fn column<T>(name: &'static str, value: fn(&T) -> String) -> Column<T> {
    Column { name, value }
}

/// The CSV text (header line, then one line per row, each ending in a newline).
pub fn write<T>(columns: &[Column<T>], rows: &[T]) -> String {
    let mut s = columns.iter().map(|c| c.name).collect::<Vec<_>>().join(",");
    s.push('\n');
    for r in rows {
        let line: Vec<String> = columns.iter().map(|c| (c.value)(r)).collect();
        s.push_str(&line.join(","));
        s.push('\n');
    }
    s
}

/// A float that round-trips (`{:?}`).
pub fn float(v: f64) -> String {
    format!("{v:?}")
}

/// An optional float: empty when absent.
pub fn opt_float(v: Option<f64>) -> String {
    v.map_or(String::new(), float)
}

/// A text field, quoted when it holds a comma, quote or newline.
pub fn text(s: &str) -> String {
    field(s)
}

/// Quotes a CSV field if it contains a comma, a quote or a newline.
pub fn field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Row {
        name: &'static str,
        x: f64,
    }

    #[test]
    fn header_and_rows_come_from_one_definition() {
        let cols = [
            column("name", |r: &Row| text(r.name)),
            column("x", |r: &Row| float(r.x)),
        ];
        let out = write(
            &cols,
            &[
                Row {
                    name: "a,b",
                    x: 0.1,
                },
                Row {
                    name: "c",
                    x: 1e-300,
                },
            ],
        );
        assert_eq!(out, "name,x\n\"a,b\",0.1\nc,1e-300\n");
        assert_eq!("0.1".parse::<f64>().unwrap(), 0.1);
    }
}
