//! Shared by the test firmware binaries: semihosting output without `core::fmt` (so the
//! image has no formatting or panic machinery) and the golden vectors compiled in.
#![no_std]

use cortex_m_semihosting::{debug, hio};

/// The golden inputs (tests/golden/*.bin), name and bytes.
pub const GOLDEN: [(&str, &[u8]); 3] = [
    (
        "engine5",
        include_bytes!("../../../tests/golden/engine5.bin"),
    ),
    (
        "crossing5",
        include_bytes!("../../../tests/golden/crossing5.bin"),
    ),
    (
        "crossing3",
        include_bytes!("../../../tests/golden/crossing3.bin"),
    ),
];

/// Writes bytes to the host's stdout.
pub fn print(bytes: &[u8]) {
    if let Ok(mut out) = hio::hstdout() {
        let _ = out.write_all(bytes);
    }
}

/// Writes `v` in decimal.
pub fn print_u32(mut v: u32) {
    let mut buf = [0u8; 10];
    let mut i = buf.len();
    loop {
        i -= 1;
        buf[i] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 || i == 0 {
            break;
        }
    }
    print(&buf[i..]);
}

/// Ends the QEMU run with the exit code.
pub fn exit(ok: bool) -> ! {
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::nop();
    }
}
