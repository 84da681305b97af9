//! Replays the frame log compiled in at build time: the file named by the environment
//! variable `TSD_QEMU_RECORDING` (written by `tsd process REC.csv --frames FILE.bin`), or an
//! empty log without it. Prints `golden recording frames N` and the stream hashes;
//! `cargo xtask qemu-recording FILE.bin` builds it, runs it and compares with the host.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use firmware_core_qemu_test::{exit, replay};

static LOG: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/recording.bin"));

#[entry]
fn main() -> ! {
    exit(replay("recording", LOG));
}
