//! Instruction-count benchmark (../shared/tools/qemu-insn-count): every frame of the 5-sensor
//! golden crossing goes through `bench_push`, which is never inlined, so the count of the
//! symbols `bench_push` plus the firmware_core / compiler-builtins functions it calls divided
//! by the frame count is the cost of one full frame (acquisition, three indicators, six filter
//! channels). `bench_issue` is the same for the definition of a frame.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use firmware_core::golden::Golden;
use firmware_core::{Channels, Frame, Output, Processor};
use firmware_core_qemu_test::{exit, print, print_u32, GOLDEN};

/// Every indicator in both variants.
const CHANNELS: Channels = Channels::ALL;

#[inline(never)]
#[no_mangle]
pub extern "C" fn bench_push(p: &mut Processor, f: &Frame, out: &mut Output) {
    *out = *p.push_ref(f);
}

#[entry]
fn main() -> ! {
    let Ok(golden) = Golden::parse(GOLDEN[1].1) else {
        exit(false)
    };
    let Ok(mut p) = Processor::with_channels(&golden.config(), CHANNELS) else {
        exit(false)
    };
    let mut out = Output::default();
    let mut n = 0u32;
    let mut check = 0u32;
    for frame in golden.frames() {
        bench_push(&mut p, &frame, &mut out);
        check = check.wrapping_add(out.raw_q14[0] as u32);
        n += 1;
    }
    print(b"bench frames ");
    print_u32(n);
    print(b" check ");
    print_u32(check);
    print(b"\n");
    exit(true);
}
