//! include/firmware_core.h is what cbindgen generates from the current sources, with the Rust
//! doc comments turned into C ones ([`c_comments`]: no Rust code blocks, intra-doc links
//! replaced by the C names). Regenerate with `BLESS=1 cargo test -p firmware-core --test header`.
//! `cargo xtask fw-checks` compiles a C file using every name of the header
//! (tests/c/firmware/header_check.c) for the host and for the Cortex-M4F.
use std::path::Path;

/// The C text of each Rust intra-doc link target that cbindgen copies into the header. A link
/// missing here fails [`c_header_is_current`] (add its C wording).
const LINKS: &[(&str, &str)] = &[
    ("Config", "`TsdConfig`"),
    ("Config::five_sensor", "`tsd_config_default(5, ...)`"),
    ("Config::three_sensor", "`tsd_config_default(3, ...)`"),
    ("Config::validate", "`tsd_processor_init`"),
    ("FixedCascadeState::step", "the fixed-point filter"),
    ("Indicator", "`TsdIndicator`"),
    ("Output", "`TsdOutput`"),
    ("SENSOR_INVALID", "`TSD_SENSOR_INVALID`"),
    ("STREAM_NAMES", "`tsd_hashes_render` line"),
    ("ShiftMode", "`TsdShiftMode`"),
    ("ShiftMode::Distance", "`TSD_SHIFT_MODE_DISTANCE`"),
    ("ShiftMode::FixedFrames", "`TSD_SHIFT_MODE_FIXED_FRAMES`"),
    ("TsdProcessor", "`TsdProcessor`"),
    ("coefficients::SAMPLE_RATE_HZ", "the filter table's rate"),
    ("crate::Frame::h_counts", "`TsdFrame.h_counts`"),
    ("crate::Processor::push", "`tsd_processor_push`"),
    ("crate::shift", "time-shift buffers"),
    ("status", "`TSD_*` status"),
    ("status::SATURATED", "`TSD_SATURATED`"),
];

/// Rust wording in the copied comments and its C wording.
const PHRASES: &[(&str, &str)] = &[
    ("`#[repr(C)]`: the ", "The "),
    ("`#[repr(C)]`: ", ""),
    ("TsdConfig::", "TsdConfig."),
    ("`Config::", "`TsdConfig."),
    (" (called by `Processor::new`)", ""),
    ("`u64` words", "`uint64_t` words"),
    ("computed with `wrapping_sub`", "unsigned differences"),
    ("# Safety", "Pointers:"),
];

/// The C link text of `target` (`Config::<field>` is `TsdConfig.<field>`).
fn link_text(target: &str) -> String {
    if let Some((_, c)) = LINKS.iter().find(|(r, _)| *r == target) {
        return (*c).to_string();
    }
    if let Some(field) = target.strip_prefix("Config::") {
        if field.chars().all(|c| c.is_ascii_lowercase() || c == '_') {
            return format!("`TsdConfig.{field}`");
        }
    }
    panic!("header comment links [`{target}`]: add its C wording to LINKS in tests/header.rs");
}

/// Turns the Rust doc comments cbindgen copied (`// ...` lines) into C comments: fenced code
/// blocks are dropped (with the empty comment line before them), intra-doc links become C
/// names, Rust phrases C ones.
fn c_comments(header: &str) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut in_code = false;
    for line in header.lines() {
        let trimmed = line.trim_start();
        let comment = trimmed.strip_prefix("//").map(str::trim);
        if comment.is_some_and(|c| c.starts_with("```")) {
            if !in_code && out.last().is_some_and(|l| l.trim() == "//") {
                out.pop();
            }
            in_code = !in_code;
            continue;
        }
        if in_code {
            continue;
        }
        if comment.is_none() {
            out.push(line.to_string());
            continue;
        }
        let mut text = line.to_string();
        while let Some(start) = text.find("[`") {
            let Some(len) = text[start..].find("`]") else {
                break;
            };
            let target = text[start + 2..start + len].to_string();
            text.replace_range(start..start + len + 2, &link_text(&target));
        }
        for (rust, c) in PHRASES {
            text = text.replace(rust, c);
        }
        out.push(text);
    }
    let mut s = out.join("\n");
    s.push('\n');
    s
}

#[test]
fn c_header_is_current() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(crate_dir.join("cbindgen.toml")).unwrap();
    let mut generated = Vec::new();
    cbindgen::Builder::new()
        .with_crate(crate_dir)
        .with_config(config)
        .generate()
        .expect("cbindgen")
        .write(&mut generated);
    let generated = c_comments(&String::from_utf8(generated).unwrap());
    for rust in ["```", "[`", "#[", "::", "Self", "&mut", "Option<"] {
        if let Some(line) = generated.lines().find(|l| l.contains(rust)) {
            panic!("generated header still has Rust text `{rust}`: {line}");
        }
    }
    let path = crate_dir.join("include/firmware_core.h");
    if std::env::var_os("BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "{} is stale: run BLESS=1 cargo test -p firmware-core --test header",
        path.display()
    );
}

#[test]
fn code_blocks_and_links_become_c() {
    let rust = "#define A 1\n\n// Frame [`Config::sensor_count`] of [`Output`].\n//\n// ```rust\n// let x = 1;\n// ```\n// `#[repr(C)]`: the C API.\nint f(void);\n";
    assert_eq!(
        c_comments(rust),
        "#define A 1\n\n// Frame `TsdConfig.sensor_count` of `TsdOutput`.\n// The C API.\nint f(void);\n"
    );
}
