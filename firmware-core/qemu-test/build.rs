//! Puts memory.x where cortex-m-rt's link.x finds it, and the frame log of the `recording`
//! image (`TSD_QEMU_RECORDING`, else an empty log) into OUT_DIR.
use std::path::PathBuf;

/// A golden-format log without frames: magic `TSDG`, version 1, 5 sensors, 0 frames
/// (little endian; firmware_core::golden).
const EMPTY_LOG: [u8; 16] = [b'T', b'S', b'D', b'G', 1, 0, 0, 0, 5, 0, 0, 0, 0, 0, 0, 0];

fn main() {
    let out = PathBuf::from(std::env::var_os("OUT_DIR").unwrap());
    std::fs::copy("memory.x", out.join("memory.x")).unwrap();
    println!("cargo:rustc-link-search={}", out.display());
    println!("cargo:rerun-if-changed=memory.x");
    println!("cargo:rerun-if-env-changed=TSD_QEMU_RECORDING");
    let log = out.join("recording.bin");
    match std::env::var_os("TSD_QEMU_RECORDING") {
        Some(path) => {
            let path = PathBuf::from(path);
            println!("cargo:rerun-if-changed={}", path.display());
            std::fs::copy(&path, &log)
                .unwrap_or_else(|e| panic!("TSD_QEMU_RECORDING {}: {e}", path.display()));
        }
        None => std::fs::write(&log, EMPTY_LOG).unwrap(),
    }
}
