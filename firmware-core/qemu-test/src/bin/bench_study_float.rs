//! Instruction-count benchmark (`cargo xtask fw-bench`, see `bench_image!`):
//! the studies' channels with f32 filters only (two channels) on the
//! accelerating crossing5.
#![no_std]
#![no_main]

use firmware_core_qemu_test::*;

bench_image!(CROSSING5, study_channels(&[firmware_core::FilterVariant::F32]));
