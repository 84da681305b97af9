//! Compiles the 20-line C shim that turns the FMU's variadic logger calls into one formatted
//! line (stable Rust cannot define a variadic function).
fn main() {
    println!("cargo:rerun-if-changed=csrc/fmi2_logger.c");
    cc::Build::new()
        .file("csrc/fmi2_logger.c")
        .warnings(true)
        .compile("tsd_fmi2_logger");
}
