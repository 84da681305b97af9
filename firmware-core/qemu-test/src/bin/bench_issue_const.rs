//! Instruction-count benchmark (`cargo xtask fw-bench`, see `bench_image!`):
//! the issue's frame (four channels) on the constant-speed engine5.
#![no_std]
#![no_main]

use firmware_core_qemu_test::*;

bench_image!(ENGINE5, issue_frame(firmware_core::Variants::Both));
