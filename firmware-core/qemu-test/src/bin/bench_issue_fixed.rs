//! Instruction-count benchmark (../shared/tools/qemu-insn-count, `cargo xtask fw-bench`): the
//! issue's frame with one filter variant (acquisition, curvature without pitch + kurtosis,
//! Q31 fixed point only: two channels) on crossing5 (accelerating): what a vehicle build that runs one
//! variant costs. Every frame goes through `bench_push`, which is never inlined,
//! so the count of `bench_push` plus the firmware_core / compiler-builtins functions it calls
//! divided by the frame count is the cost of one frame.
#![no_std]
#![no_main]

use cortex_m_rt::entry;
use firmware_core::{Channels, Frame, Indicator, Output, Processor, Variants};
use firmware_core_qemu_test::run_bench;

#[inline(never)]
#[no_mangle]
pub extern "C" fn bench_push(p: &mut Processor, f: &Frame, out: &mut Output) {
    *out = *p.push_ref(f);
}

#[entry]
fn main() -> ! {
    run_bench(
        1,
        Channels::new(
            Variants::Fixed,
            &[Indicator::CurvatureNoPitch, Indicator::Kurtosis],
        ),
        bench_push,
    )
}
