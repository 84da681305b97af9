//! One streaming pass over a recording for `tsd compare`: around each bridge of the route the
//! pass keeps the samples ([`Keep`]); nothing else is kept, so memory is bounded by the number
//! of bridges and the length kept around each (about 230 m, 11 500 samples of 72 bytes at
//! 20 m/s and 1 kHz: under 1 MB a bridge), not by the file's length. Once the recording is
//! aligned, each stretch goes through firmware-core's processors (the 5-sensor TSD's
//! kurtosis, the curvatures of its 3-sensor TSD) with the odometer corrected to the
//! reference's scale ([`Capture::processed`]): a 0.1 % scale error moves the time shift by a
//! millimetre a metre, which changes the kurtosis by more than a 30 % crack does.

use super::align::{search_m, Road, PAD_M, WINDOW_GAP_M, WINDOW_M};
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
    /// assert!(k.hi_m - k.lo_m < 250.0);
    /// ```
    pub fn around(bridge: &Bridge) -> Keep {
        let reach = WINDOW_GAP_M + WINDOW_M + search_m(bridge.end_m()) + PAD_M + 2.0;
        Keep {
            lo_m: bridge.start_m - reach,
            hi_m: bridge.end_m() + reach,
        }
    }

    fn contains(&self, d: f64) -> bool {
        (self.lo_m..=self.hi_m).contains(&d)
    }
}

/// One sample of a bridge's stretch through the processors: its frame, time and distance,
/// and each indicator's filtered output.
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

/// What the pass kept around one bridge: sensor 1's road and the samples.
#[derive(Clone, Debug, Default)]
pub struct BridgeCapture {
    pub road: Road,
    pub samples: Vec<Sample>,
}

/// One recording's pass.
#[derive(Clone, Debug)]
pub struct Capture {
    pub info: Info,
    /// The indicators it has, in [`Indicator::ALL`] order.
    pub indicators: Vec<Indicator>,
    /// Per indicator its processor's sensor spacing, m.
    pub spacing_m: [f64; INDICATORS],
    /// The firmware options and filter the stretches are processed with.
    pub options: FirmwareOptions,
    pub filter: FilterVariant,
    /// Per bridge of the route, in order.
    pub bridges: Vec<BridgeCapture>,
    /// The range of `distance_m` the file covers, m.
    pub distance_range_m: (f64, f64),
}

/// One processor per sensor set of `indicators`: (slots, its configuration, the indicators
/// it gives).
type Processors = Vec<(&'static [usize], Config, Vec<Indicator>)>;

fn processors(
    info: &Info,
    options: &FirmwareOptions,
    indicators: &[Indicator],
) -> Result<Processors, HarnessError> {
    let mut out: Processors = Vec::new();
    for &i in indicators {
        let (slots, factor) = i
            .sensor_slots(info.sensors)
            .expect("compared indicators are available");
        match out.iter_mut().find(|p| p.0 == slots) {
            Some(p) => p.2.push(i),
            None => out.push((slots, options.config(info, slots.len(), factor)?, vec![i])),
        }
    }
    Ok(out)
}

/// The pass over `samples` (the recording `info` describes) keeping what `bridges` need.
/// The firmware configuration is checked here, so a bad one is reported before any work.
pub fn capture(
    info: &Info,
    samples: impl Iterator<Item = Result<Sample, HarnessError>>,
    options: &FirmwareOptions,
    bridges: &[Bridge],
    filter: FilterVariant,
) -> Result<Capture, HarnessError> {
    let indicators = super::process::indicators_of(info);
    let mut spacing_m = [0.0; INDICATORS];
    for (_, config, given) in processors(info, options, &indicators)? {
        for i in given {
            spacing_m[i as usize] = config.sensor_spacing_m;
        }
    }
    let keeps: Vec<Keep> = bridges.iter().map(Keep::around).collect();
    let mut out = Capture {
        info: info.clone(),
        indicators,
        spacing_m,
        options: *options,
        filter,
        bridges: vec![BridgeCapture::default(); bridges.len()],
        distance_range_m: (f64::NAN, f64::NAN),
    };
    let mut first = true;
    for s in samples {
        let s = s?;
        if first {
            out.distance_range_m.0 = s.distance_m;
            first = false;
        }
        out.distance_range_m.1 = s.distance_m;
        for (keep, b) in keeps.iter().zip(out.bridges.iter_mut()) {
            if keep.contains(s.distance_m) {
                b.road.push(s.distance_m, s.h_m[0]);
                b.samples.push(s);
            }
        }
    }
    Ok(out)
}

impl Capture {
    /// The recording's own odometer scale around bridge `k` (its metres per true metre),
    /// from the lag between its first and last sensors' roads ([`super::align::self_scale`]).
    pub fn own_scale(&self, k: usize) -> Option<f64> {
        let samples = &self.bridges[k].samples;
        let last = self.info.sensors - 1;
        let mut rear = Road::default();
        for s in samples {
            rear.push(s.distance_m, s.h_m[last]);
        }
        let baseline_m = last as f64 * self.options.sensor_spacing_m;
        super::align::self_scale(&self.bridges[k].road, &rear, baseline_m)
    }

    /// The stretch of bridge `k` through fresh processors, its distance times
    /// `odometer_scale` for the firmware's counts (the alignment's correction of the
    /// odometer to the reference's; the processors start at the stretch's first sample, tens
    /// of metres before the bridge).
    pub fn processed(&self, k: usize, odometer_scale: f64) -> Result<Vec<Kept>, HarnessError> {
        let options = FirmwareOptions {
            odometer_scale: self.options.odometer_scale * odometer_scale,
            ..self.options
        };
        let mut ps: Vec<(&'static [usize], Config, Vec<Indicator>, Processor)> =
            processors(&self.info, &options, &self.indicators)?
                .into_iter()
                .map(|(slots, config, given)| {
                    let p = Processor::new(&config).map_err(|e| {
                        HarnessError::Usage(format!("the firmware configuration: {e}"))
                    })?;
                    Ok((slots, config, given, p))
                })
                .collect::<Result<_, HarnessError>>()?;
        let mut run = [0u32; INDICATORS];
        let mut out = Vec::with_capacity(self.bridges[k].samples.len());
        for s in &self.bridges[k].samples {
            let counted = Sample {
                distance_m: s.distance_m * options.odometer_scale,
                ..*s
            };
            let mut filtered_m = [0.0; INDICATORS];
            for (slots, config, given, p) in ps.iter_mut() {
                let o = p.push(&frame(&counted, config, slots));
                for &i in given.iter() {
                    let j = i as usize;
                    run[j] = if o.is_valid(i) { run[j] + 1 } else { 0 };
                    filtered_m[j] = o.filtered_m(i, self.filter);
                }
            }
            out.push(Kept {
                seq: s.seq,
                time_s: s.time_s,
                distance_m: s.distance_m,
                filtered_m,
                valid_run: run,
            });
        }
        Ok(out)
    }
}
