//! Instruction-count benchmark (`cargo xtask fw-bench`, see `bench_image!`):
//! the issue's frame with f32 filters only (two channels) on the
//! accelerating crossing5.
#![no_std]
#![no_main]

use firmware_core_qemu_test::*;

bench_image!(CROSSING5, issue_frame(firmware_core::Variants::Float));
