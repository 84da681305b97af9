//! Instruction-count benchmark (`cargo xtask fw-bench`, see `bench_edited_image!`): every
//! channel on the accelerating crossing5's readings with every frame a restart (sequence numbers
//! 12 apart: a gap longer than the default `max_gap_frames` of 10 restarts buffers and filters).
#![no_std]
#![no_main]

use firmware_core::Frame;
use firmware_core_qemu_test::*;

bench_edited_image!(CROSSING5, firmware_core::Channels::ALL, |k, f| Some(
    Frame {
        seq: (k as u32).wrapping_mul(12),
        ..f
    }
));
