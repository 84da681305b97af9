//! Runs every golden vector through firmware-core and prints, per vector,
//! `golden NAME frames N` and one `stream=hash` line per output stream (the format
//! firmware_core::hash::StreamHashes::render writes; `cargo xtask qemu` compares it with the
//! host's).
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use firmware_core_qemu_test::{exit, replay, GOLDEN};

#[entry]
fn main() -> ! {
    let mut ok = true;
    for (name, bytes) in GOLDEN {
        ok &= replay(name, bytes);
    }
    exit(ok);
}
