//! Instruction-count benchmark (`cargo xtask fw-bench`, see `bench_edited_image!`): every
//! channel on the accelerating crossing5 with only every 11th frame kept, so every frame pushed
//! follows a gap of 10 missing frames (the default `max_gap_frames`), bridged by distance
//! interpolation and flagged DROPPED.
#![no_std]
#![no_main]

use firmware_core_qemu_test::*;

bench_edited_image!(CROSSING5, firmware_core::Channels::ALL, |k, f| (k % 11
    == 0)
    .then_some(f));
