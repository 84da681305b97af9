//! With the `import` feature: compiles the 20-line C shim that turns an FMU's variadic logger
//! calls into one formatted line (stable Rust cannot define a variadic function).
fn main() {
    println!("cargo:rerun-if-changed=csrc/fmi2_logger.c");
    #[cfg(feature = "import")]
    cc::Build::new()
        .file("csrc/fmi2_logger.c")
        .warnings(true)
        .compile("fmi2_import_logger");
}
