//! `fmuResourceLocation` → directory path.
//!
//! Importers disagree on the URI form: fmpy passes `file:///abs/path/resources`, others
//! `file:/abs/path`, `file://localhost/abs/path`, sometimes with a trailing slash, and spaces or
//! non-ASCII bytes percent-escaped (`%20`). All of these are accepted. On Windows the path of
//! `file:///C:/dir` is `C:/dir` (RFC 8089: the slash before a drive letter is not part of it).

use std::path::PathBuf;

/// Converts a `file:` URI of a local directory to a path. Errors name what is wrong.
pub fn resource_dir_from_uri(uri: &str) -> Result<PathBuf, String> {
    dir_from_uri(uri, cfg!(windows))
}

/// [`resource_dir_from_uri`] for the platform given by `windows` (both are tested on any host).
fn dir_from_uri(uri: &str, windows: bool) -> Result<PathBuf, String> {
    let rest = uri
        .strip_prefix("file:")
        .ok_or_else(|| format!("\"{uri}\" is not a file: URI"))?;
    // file:///p, file://localhost/p, file:/p (authority absent or empty or localhost).
    let path = if let Some(after) = rest.strip_prefix("//") {
        let slash = after
            .find('/')
            .ok_or_else(|| format!("\"{uri}\" has no path after the authority"))?;
        let authority = &after[..slash];
        if !(authority.is_empty() || authority.eq_ignore_ascii_case("localhost")) {
            return Err(format!(
                "\"{uri}\" names the remote host \"{authority}\"; only local files are supported"
            ));
        }
        &after[slash..]
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("\"{uri}\" is not an absolute file: URI"));
    }
    let decoded = percent_decode(path).map_err(|e| format!("\"{uri}\": {e}"))?;
    // `/C:/dir` or `/c|/dir` (an old form) names drive C: on Windows.
    let b = decoded.as_bytes();
    let decoded = if windows
        && b.len() >= 3
        && b[1].is_ascii_alphabetic()
        && (b[2] == b':' || b[2] == b'|')
        && b.get(3).is_none_or(|&c| c == b'/')
    {
        format!("{}:{}", &decoded[1..2], &decoded[3..])
    } else {
        decoded
    };
    let root_len = if windows && decoded.as_bytes().get(1) == Some(&b':') {
        3
    } else {
        1
    };
    let trimmed = if decoded.len() > root_len {
        decoded.trim_end_matches('/').to_string()
    } else {
        decoded
    };
    Ok(PathBuf::from(trimmed))
}

/// Decodes `%XX` escapes (RFC 3986) to bytes and requires the result to be UTF-8.
fn percent_decode(s: &str) -> Result<String, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent-escape at byte {i}"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "percent-escapes do not decode to UTF-8".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_the_three_forms_and_escapes() {
        for uri in [
            "file:///tmp/a%20b/resources",
            "file:/tmp/a%20b/resources/",
            "file://localhost/tmp/a%20b/resources",
            "file:///tmp/a b/resources",
        ] {
            assert_eq!(
                resource_dir_from_uri(uri).unwrap(),
                PathBuf::from("/tmp/a b/resources"),
                "{uri}"
            );
        }
        assert_eq!(
            resource_dir_from_uri("file:///caf%C3%A9").unwrap(),
            PathBuf::from("/café")
        );
    }

    #[test]
    fn windows_drive_letters() {
        for (uri, path) in [
            ("file:///C:/Users/a%20b/resources", "C:/Users/a b/resources"),
            ("file:/C:/Users/x/resources/", "C:/Users/x/resources"),
            ("file://localhost/d|/fmu/resources", "d:/fmu/resources"),
            ("file:///C:/", "C:/"),
        ] {
            assert_eq!(
                dir_from_uri(uri, true).unwrap(),
                PathBuf::from(path),
                "{uri}"
            );
        }
        // Not a drive on Linux, and not a drive letter on Windows either.
        assert_eq!(
            dir_from_uri("file:///C:/x", false).unwrap(),
            PathBuf::from("/C:/x")
        );
        assert_eq!(
            dir_from_uri("file:///CD:/x", true).unwrap(),
            PathBuf::from("/CD:/x")
        );
    }

    #[test]
    fn rejects_what_is_not_a_local_file_uri() {
        for uri in [
            "http://x/y",
            "file://server/share",
            "file:relative",
            "file:///bad%2",
            "file:///bad%zz",
            "file:///%ff",
            "/plain/path",
        ] {
            assert!(resource_dir_from_uri(uri).is_err(), "{uri}");
        }
    }
}
