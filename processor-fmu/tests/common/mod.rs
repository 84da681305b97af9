//! Shared by the integration tests: synthetic frame streams and the reference outputs
//! `firmware_core::Processor::push` gives for them.
#![allow(dead_code)]

use firmware_core::frame::SENSOR_INVALID;
use firmware_core::synthetic::Scenario;
use firmware_core::FilterVariant;
use firmware_core::{Config, Frame, Indicator, Output, Processor};
use processor_fmu::parameters::Parameters;

/// The paper crossing (road, bounce, pitch, cracked bridge, noise) for a layout, as frames
/// with seq = index, with two runs of 5 rejected frames (an invalid reading, a pitch out of
/// range: every step pattern of [`steps`] lands on some).
pub fn stream(sensor_count: usize, frames: usize) -> Vec<Frame> {
    let s = Scenario {
        sensor_count,
        spacing_m: if sensor_count == 3 { 2.0 } else { 1.0 },
        frames,
        ..Scenario::paper_crossing()
    };
    let mut f = s.frames();
    if frames > 1200 {
        for k in 0..5 {
            f[1000 + k].h_counts[1] = SENSOR_INVALID;
            f[1100 + k].pitch_counts = 100_000_000; // 1 rad > pitch_max_rad
        }
    }
    f
}

/// Parameters of a layout and filter variant (the harness's config otherwise).
pub fn parameters(sensor_count: u32, filter: FilterVariant) -> Parameters {
    let mut p = Parameters::default();
    if sensor_count == 3 {
        p.config = Config {
            sensor_count: 3,
            sensor_spacing_m: 2.0,
            ..p.config
        };
    }
    p.filter = filter;
    p
}

/// The inputs (variable order) carrying `frame`.
pub fn inputs_of(frame: &Frame) -> [i32; 7] {
    let h = frame.h_counts;
    [
        h[0],
        h[1],
        h[2],
        h[3],
        h[4],
        frame.pitch_counts,
        frame.odometer_counts,
    ]
}

/// Communication steps over `stream`: (frame index the step's inputs come from, k frames).
/// 1-frame steps with 2-, 3- and 4-frame steps mixed in (at most 4: the held odometer then
/// jumps 4 frames' travel, 80 mm at 20 m/s, inside speed_max_m_s's 100 mm per frame).
pub fn steps(len: usize) -> Vec<(usize, u64)> {
    let mut out = Vec::new();
    let mut n = 0usize;
    let pattern = [1u64, 1, 1, 2, 1, 3, 1, 1, 4, 1];
    let mut j = 0;
    while n < len {
        let k = pattern[j % pattern.len()].min((len - n) as u64);
        out.push((n, k));
        n += k as usize;
        j += 1;
    }
    out
}

/// The reference: a processor (every channel) fed, per step, k frames with the step's held
/// inputs and consecutive seq; returns the output after each step.
pub fn reference(params: &Parameters, stream: &[Frame], steps: &[(usize, u64)]) -> Vec<Output> {
    let mut p = Processor::new(&params.config).unwrap();
    let mut seq = 0u32;
    let mut out = Vec::new();
    for &(n, k) in steps {
        let mut last = Output::default();
        for _ in 0..k {
            let mut f = stream[n];
            f.seq = seq;
            if params.config.sensor_count == 3 {
                f.h_counts[3] = 0;
                f.h_counts[4] = 0;
            }
            last = p.push(&f);
            seq += 1;
        }
        out.push(last);
    }
    out
}

/// What the FMU's outputs must be for a reference output (variable name, value), the
/// `*_filtered` ones in the parameters' filter variant. Integers as f64.
pub fn expected(params: &Parameters, o: &Output, frames: u32) -> Vec<(&'static str, f64)> {
    let mut v = Vec::new();
    for i in Indicator::ALL {
        v.push((i.raw_name(), o.raw_m(i)));
        v.push((
            i.filtered_name(),
            match params.filter {
                FilterVariant::Q31 => o.filtered_fixed_m(i),
                FilterVariant::F32 => o.filtered_float_m(i),
            },
        ));
    }
    v.push(("status", o.status as f64));
    v.push(("frame_count", frames as f64));
    v.push(("travelled", o.travelled_m()));
    v
}
