//! Instruction-count benchmark (`cargo xtask fw-bench`, see `bench_image!`):
//! every channel (3 indicators x Q31 + f32) on the accelerating crossing5.
#![no_std]
#![no_main]

use firmware_core_qemu_test::*;

bench_image!(CROSSING5, firmware_core::Channels::ALL);
