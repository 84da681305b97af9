//! Shared by the test firmware binaries: semihosting output without `core::fmt` (so the
//! image has no formatting or panic machinery) and the golden vectors compiled in.
#![no_std]

use cortex_m_semihosting::{debug, hio};

/// The golden inputs (tests/golden/*.bin), name and bytes.
pub const GOLDEN: [(&str, &[u8]); 3] = [
    (
        "engine5",
        include_bytes!("../../../tests/golden/engine5.bin"),
    ),
    (
        "crossing5",
        include_bytes!("../../../tests/golden/crossing5.bin"),
    ),
    (
        "crossing3",
        include_bytes!("../../../tests/golden/crossing3.bin"),
    ),
];

/// Writes bytes to the host's stdout.
pub fn print(bytes: &[u8]) {
    if let Ok(mut out) = hio::hstdout() {
        let _ = out.write_all(bytes);
    }
}

/// Writes `v` in decimal.
pub fn print_u32(mut v: u32) {
    let mut buf = [0u8; 10];
    let mut i = buf.len();
    loop {
        i -= 1;
        buf[i] = b'0' + (v % 10) as u8;
        v /= 10;
        if v == 0 || i == 0 {
            break;
        }
    }
    print(&buf[i..]);
}

/// Prints one golden vector's result in the format `cargo xtask qemu` compares with the host's:
/// `golden NAME frames N`, then one `stream=hash` line per output stream.
pub fn print_golden_hashes(name: &str, frames: u32, hashes: &firmware_core::hash::StreamHashes) {
    print(b"golden ");
    print(name.as_bytes());
    print(b" frames ");
    print_u32(frames);
    print(b"\n");
    let mut buf = [0u8; firmware_core::hash::STREAMS * 48];
    let used = hashes.render(&mut buf);
    print(buf.get(..used).unwrap_or(&[]));
}

/// Runs one golden-format frame log through firmware-core and prints its result
/// ([`print_golden_hashes`]); false if the log cannot be read or not every frame ran.
pub fn replay(name: &str, bytes: &[u8]) -> bool {
    use firmware_core::golden::{run_hashes, Golden};
    let Ok(golden) = Golden::parse(bytes) else {
        print(b"bad golden file\n");
        return false;
    };
    let Ok((hashes, n)) = run_hashes(&golden) else {
        print(b"bad config\n");
        return false;
    };
    print_golden_hashes(name, n, &hashes);
    n as usize == golden.len()
}

/// Ends the QEMU run with the exit code.
pub fn exit(ok: bool) -> ! {
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        cortex_m::asm::nop();
    }
}

/// Index in [`GOLDEN`] of the engine-recorded crossing (constant 20 m/s: the shift lands on
/// stored samples).
pub const ENGINE5: usize = 0;
/// Index in [`GOLDEN`] of the synthetic accelerating crossing (18 m/s + 0.8 m/s^2: the
/// lookups interpolate cubically every frame, the worst case).
pub const CROSSING5: usize = 1;

/// The channels the studies read: curvature without pitch and kurtosis, filtered in `filters`.
pub const fn study_channels(filters: &[firmware_core::FilterVariant]) -> firmware_core::Channels {
    use firmware_core::Indicator;
    firmware_core::Channels::new(filters, &[Indicator::CurvatureNoPitch, Indicator::Kurtosis])
}

/// Defines a bench image (`src/bin/bench*.rs`): its `#[inline(never)]` frame wrapper
/// `bench_push` (the symbol fw-bench's instruction counter sees) and a `main` running
/// [`run_bench`] on golden vector `$golden` with the filter channels `$channels`. Every frame goes through
/// `bench_push`, so the count of `bench_push` plus the firmware_core / compiler-builtins
/// functions it calls, divided by the frame count, is the cost of one frame. The items expand
/// in the binary itself, as hand-written ones would (same code, same counts).
#[macro_export]
macro_rules! bench_image {
    ($golden:expr, $channels:expr) => {
        #[inline(never)]
        #[no_mangle]
        pub extern "C" fn bench_push(
            p: &mut firmware_core::Processor,
            f: &firmware_core::Frame,
            out: &mut firmware_core::Output,
        ) {
            *out = *p.push_ref(f);
        }

        #[cortex_m_rt::entry]
        fn main() -> ! {
            $crate::run_bench($golden, $channels, bench_push)
        }
    };
}

/// A bench image like [`bench_image!`] on golden vector `$golden` as edited by `$edit`
/// (`fn(usize, Frame) -> Option<Frame>`: frame k replaced, or left out): the worst-case frames
/// (restarts, gaps bridged by interpolation) made every frame.
#[macro_export]
macro_rules! bench_edited_image {
    ($golden:expr, $channels:expr, $edit:expr) => {
        #[inline(never)]
        #[no_mangle]
        pub extern "C" fn bench_push(
            p: &mut firmware_core::Processor,
            f: &firmware_core::Frame,
            out: &mut firmware_core::Output,
        ) {
            *out = *p.push_ref(f);
        }

        #[cortex_m_rt::entry]
        fn main() -> ! {
            $crate::run_bench_edited($golden, $channels, bench_push, $edit)
        }
    };
}

/// [`run_bench`] on the frames `edit` makes of golden vector `golden`.
#[inline(always)]
pub fn run_bench_edited(
    golden: usize,
    channels: firmware_core::Channels,
    push: extern "C" fn(
        &mut firmware_core::Processor,
        &firmware_core::Frame,
        &mut firmware_core::Output,
    ),
    edit: fn(usize, firmware_core::Frame) -> Option<firmware_core::Frame>,
) -> ! {
    use firmware_core::golden::Golden;
    use firmware_core::{Output, Processor};
    let Ok(g) = Golden::parse(GOLDEN[golden].1) else {
        exit(false)
    };
    let Ok(mut p) = Processor::with_channels(&g.config(), channels) else {
        exit(false)
    };
    let mut out = Output::default();
    let mut n = 0u32;
    let mut check = 0u32;
    for frame in g.frames().enumerate().filter_map(|(k, f)| edit(k, f)) {
        push(&mut p, &frame, &mut out);
        check = check
            .wrapping_add(out.status)
            .wrapping_add(out.raw_q14[1] as u32);
        n += 1;
    }
    print(b"bench frames ");
    print_u32(n);
    print(b" check ");
    print_u32(check);
    print(b"\n");
    exit(true);
}

/// The instruction-count benchmark shared by the `bench*` binaries: every frame of golden
/// vector `golden` goes through `push` (the binary's `#[inline(never)]` wrapper, so
/// fw-bench's instruction counter sees its symbol), then prints `bench frames N check C`.
/// Inlined into each binary's `main` so the golden decoding is not counted (it matches no
/// counted symbol).
#[inline(always)]
pub fn run_bench(
    golden: usize,
    channels: firmware_core::Channels,
    push: extern "C" fn(
        &mut firmware_core::Processor,
        &firmware_core::Frame,
        &mut firmware_core::Output,
    ),
) -> ! {
    use firmware_core::golden::Golden;
    use firmware_core::{Output, Processor};
    let Ok(g) = Golden::parse(GOLDEN[golden].1) else {
        exit(false)
    };
    let Ok(mut p) = Processor::with_channels(&g.config(), channels) else {
        exit(false)
    };
    let mut out = Output::default();
    let mut n = 0u32;
    let mut check = 0u32;
    for frame in g.frames() {
        push(&mut p, &frame, &mut out);
        check = check
            .wrapping_add(out.raw_q14[1] as u32)
            .wrapping_add(out.filtered_fixed_q14[2] as u32);
        n += 1;
    }
    print(b"bench frames ");
    print_u32(n);
    print(b" check ");
    print_u32(check);
    print(b"\n");
    exit(true);
}
