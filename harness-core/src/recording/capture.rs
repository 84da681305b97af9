//! One streaming pass over a recording for `tsd compare`: every sample goes through
//! firmware-core's processors (the 5-sensor TSD's kurtosis, the curvatures of its 3-sensor
//! TSD), and around each bridge of the route the pass keeps what the comparison needs: sensor
//! 1's road for the alignment and the filtered indicators. Nothing else is kept, so memory is
//! bounded by the number of bridges and the length kept around each ([`Keep`]), not by the
//! file's length.

use super::align::{search_m, Road, BAND_M, WINDOW_GAP_M, WINDOW_M};
use super::format::{Info, Sample};
use super::process::{frame, FirmwareOptions};
use super::route::Bridge;
use crate::error::HarnessError;
use firmware_core::frame::INDICATORS;
use firmware_core::{Config, FilterVariant, Indicator, Processor};

/// The stretch of a recording's own odometer kept around one bridge: the road windows of the
/// alignment on both sides, the search for the offset, and a margin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Keep {
    pub lo_m: f64,
    pub hi_m: f64,
}

impl Keep {
    /// What is kept around `bridge` (positions of the reference's odometer, which the
    /// recording's agrees with to within the alignment's search).
    ///
    /// ```rust
    /// use harness_core::recording::capture::Keep;
    /// use harness_core::recording::route::Bridge;
    /// let k = Keep::around(&Bridge { name: "b".into(), start_m: 100.0, length_m: 20.0 });
    /// assert!(k.lo_m < 100.0 - 40.0 && k.hi_m > 120.0 + 40.0);
    /// assert!(k.hi_m - k.lo_m < 150.0);
    /// ```
    pub fn around(bridge: &Bridge) -> Keep {
        let reach = WINDOW_GAP_M + WINDOW_M + search_m(bridge.end_m()) + BAND_M.1 + 2.0;
        Keep {
            lo_m: bridge.start_m - reach,
            hi_m: bridge.end_m() + reach,
        }
    }

    fn contains(&self, d: f64) -> bool {
        (self.lo_m..=self.hi_m).contains(&d)
    }
}

/// One kept sample: its frame, time and distance, and each indicator's filtered output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kept {
    pub seq: u32,
    pub time_s: f64,
    pub distance_m: f64,
    /// Filtered indicator, m, in [`Indicator`] order (0 where the recording lacks it).
    pub filtered_m: [f64; INDICATORS],
    /// Valid frames in a row of each indicator up to this one (0: not valid).
    pub valid_run: [u32; INDICATORS],
}

/// What the pass kept around one bridge.
#[derive(Clone, Debug, Default)]
pub struct BridgeCapture {
    pub road: Road,
    pub kept: Vec<Kept>,
}

/// One recording's pass.
#[derive(Clone, Debug)]
pub struct Capture {
    pub info: Info,
    /// The indicators it has, in [`Indicator::ALL`] order.
    pub indicators: Vec<Indicator>,
    /// Per indicator its processor's sensor spacing, m.
    pub spacing_m: [f64; INDICATORS],
    /// Per bridge of the route, in order.
    pub bridges: Vec<BridgeCapture>,
    /// The range of `distance_m` the file covers, m.
    pub distance_range_m: (f64, f64),
}

/// The indicators a comparison of recordings with `sensors` sensors covers (in
/// [`Indicator::ALL`] order); `pitch`: whether they have the pitch column.
pub fn compared_indicators(sensors: usize, pitch: bool) -> Vec<Indicator> {
    Indicator::ALL
        .into_iter()
        .filter(|i| i.available(sensors, pitch))
        .collect()
}

/// The pass over `samples` (the recording `info` describes) keeping what `bridges` need.
pub fn capture(
    info: &Info,
    samples: impl Iterator<Item = Result<Sample, HarnessError>>,
    options: &FirmwareOptions,
    bridges: &[Bridge],
    filter: FilterVariant,
) -> Result<Capture, HarnessError> {
    let indicators = compared_indicators(info.sensors, info.pitch);
    // One processor per sensor set: (slots, its processor, the indicators it gives).
    let mut processors: Vec<(&'static [usize], Processor, Vec<Indicator>, Config)> = Vec::new();
    let mut spacing_m = [0.0; INDICATORS];
    for &i in &indicators {
        let (slots, factor) = i
            .sensor_slots(info.sensors)
            .expect("compared indicators are available");
        let config = options.config(info, slots.len(), factor)?;
        spacing_m[i as usize] = config.sensor_spacing_m;
        match processors.iter_mut().find(|p| p.0 == slots) {
            Some(p) => p.2.push(i),
            None => {
                let p = Processor::new(&config)
                    .map_err(|e| HarnessError::Usage(format!("the firmware configuration: {e}")))?;
                processors.push((slots, p, vec![i], config));
            }
        }
    }
    let keeps: Vec<Keep> = bridges.iter().map(Keep::around).collect();
    let mut out = Capture {
        info: info.clone(),
        indicators,
        spacing_m,
        bridges: vec![BridgeCapture::default(); bridges.len()],
        distance_range_m: (f64::NAN, f64::NAN),
    };
    let mut run = [0u32; INDICATORS];
    let mut first = true;
    for s in samples {
        let s = s?;
        if first {
            out.distance_range_m.0 = s.distance_m;
            first = false;
        }
        out.distance_range_m.1 = s.distance_m;
        let mut filtered_m = [0.0; INDICATORS];
        for (slots, p, given, config) in processors.iter_mut() {
            let o = p.push(&frame(&s, config, slots));
            for &i in given.iter() {
                let k = i as usize;
                run[k] = if o.is_valid(i) { run[k] + 1 } else { 0 };
                filtered_m[k] = o.filtered_m(i, filter);
            }
        }
        for (keep, b) in keeps.iter().zip(out.bridges.iter_mut()) {
            if keep.contains(s.distance_m) {
                b.road.push(s.distance_m, s.h_m[0]);
                b.kept.push(Kept {
                    seq: s.seq,
                    time_s: s.time_s,
                    distance_m: s.distance_m,
                    filtered_m,
                    valid_run: run,
                });
            }
        }
    }
    Ok(out)
}
