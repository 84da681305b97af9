//! Runs every golden vector through firmware-core and prints, per vector,
//! `golden NAME frames N` and one `stream=hash` line per output stream (the format
//! firmware_core::hash::StreamHashes::render writes; `cargo xtask qemu` compares it with the
//! host's).
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use firmware_core::golden::{run_hashes, Golden};
use firmware_core_qemu_test::{exit, print, print_golden_hashes, GOLDEN};

#[entry]
fn main() -> ! {
    let mut ok = true;
    for (name, bytes) in GOLDEN {
        let Ok(golden) = Golden::parse(bytes) else {
            print(b"bad golden file\n");
            exit(false);
        };
        let Ok((hashes, n)) = run_hashes(&golden) else {
            print(b"bad config\n");
            exit(false);
        };
        ok &= n as usize == golden.len();
        print_golden_hashes(name, n, &hashes);
    }
    exit(ok);
}
