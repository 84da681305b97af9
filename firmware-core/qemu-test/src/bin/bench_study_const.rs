//! Instruction-count benchmark (`cargo xtask fw-bench`, see `bench_image!`):
//! the studies' channels (four channels) on the constant-speed engine5.
#![no_std]
#![no_main]

use firmware_core_qemu_test::*;

bench_image!(ENGINE5, study_channels(&firmware_core::FilterVariant::ALL));
