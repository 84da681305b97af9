//! Instruction-count benchmark (../shared/tools/qemu-insn-count, `cargo xtask fw-bench`): every
//! channel (3 indicators x fixed + f32) on the accelerating synthetic crossing (crossing5: 18
//! m/s + 0.8 m/s^2, cubic interpolation every frame). Every frame goes through `bench_push`,
//! which is never inlined, so the count of `bench_push` plus the firmware_core / compiler-
//! builtins functions it calls divided by the frame count is the cost of one frame.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use firmware_core::{Channels, Frame, Output, Processor};
use firmware_core_qemu_test::run_bench;

#[inline(never)]
#[no_mangle]
pub extern "C" fn bench_push(p: &mut Processor, f: &Frame, out: &mut Output) {
    *out = *p.push_ref(f);
}

#[entry]
fn main() -> ! {
    run_bench(1, Channels::ALL, bench_push)
}
