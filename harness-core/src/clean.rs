//! A study costs its distinct physics: each distinct noiseless crossing is simulated once by
//! the engine (the FMU stays the source of the physics, run with its noise off), kept in a
//! bounded cache, and every crossing of that physics gets its noise from the model's own noise
//! code ([`fmu::model::NoiseAdder`]: the same streams, seeds, sigmas and quantization as the
//! FMU), so its frames are bit for bit those of the crossing simulated with its noise.
//!
//! The noiseless physics of a crossing is [`Params::noiseless_physics`] of the track its seed
//! draws ([`Params::iso_track`]): everything but the noise and the seed (docs/facts.md, "What a
//! crossing's noiseless record depends on"). A Monte Carlo draws its tracks from 11, so the
//! paper's 12 000 noisy crossings per carpet are 66 distinct noiseless ones; a detection-limit
//! map's noise axis (common random numbers) has the same physics in every noise cell.
//!
//! Memory: a kept crossing is x_front, the odometer counts and the 6 noise channels per
//! sample, 60 bytes a sample (372 kB for the paper's 6 201-sample crossing); the cache holds at
//! most [`CleanCrossings::DEFAULT_CAPACITY_BYTES`] (the least recently used goes first), shared
//! by the workers of one [`crate::campaign::run_groups`] call (or of the grids one
//! [`crate::campaign::Workers`] runs) and dropped at its end. Road files are not cached (their
//! contents could change): those crossings run as before.
//!
//! A seed's standard normal draws depend on the seed and the layout only (not on the noise
//! level), so they are recorded once ([`NormalDraws`], 48 bytes a sample, at most
//! [`CleanCrossings::DRAWS_CAPACITY_BYTES`]) and every noise level of that seed scales them by
//! its own sigma ([`NoiseAdder::counts_with_draws`]); [`CleanCrossings::frames`] hands the
//! frames straight to the firmware, without building the samples.

use crate::engine::{RecordedOutputs, Runner};
use crate::error::HarnessError;
use firmware_core::Frame;
use fmu::model::noise::CHANNELS;
use fmu::model::sensors::MAX_SENSORS;
use fmu::model::{NoiseAdder, NormalDraws, Outputs, Params, RoadKind};
use std::collections::{HashMap, VecDeque};
use std::sync::{Arc, Mutex, OnceLock};

/// One noiseless crossing, per sample.
#[derive(Debug, Default)]
pub struct CleanRecord {
    pub x_front: Vec<f64>,
    pub odometer_counts: Vec<i32>,
    /// [`Outputs::noise_channels`]: h1..h5 (float, before quantization), then the pitch.
    pub channels: Vec<[f64; CHANNELS]>,
    /// The sensors of the record's layout.
    pub sensors: usize,
    /// var(D) per noise channel of the record for its layout
    /// ([`fmu::model::noise_adder::clean_variances`]): an SNR's sigma, taken when an SNR
    /// crossing first asks ([`CleanRecord::variances`]).
    variances: OnceLock<[f64; CHANNELS]>,
}

impl CleanRecord {
    /// Bytes held by the samples.
    pub fn bytes(&self) -> usize {
        self.x_front.len() * std::mem::size_of::<f64>()
            + self.odometer_counts.len() * std::mem::size_of::<i32>()
            + self.channels.len() * std::mem::size_of::<[f64; CHANNELS]>()
    }

    /// Simulates the noiseless crossing of `params` with `runner` (its noise off; the seed kept,
    /// so the same track is drawn).
    pub fn simulate(runner: &mut Runner<'_>, params: &Params) -> Result<CleanRecord, HarnessError> {
        let noiseless = Params {
            noise: fmu::model::Noise::None,
            ..params.clone()
        };
        let n = crate::engine::step_count(params) + 1;
        let mut r = CleanRecord {
            x_front: Vec::with_capacity(n),
            odometer_counts: Vec::with_capacity(n),
            channels: Vec::with_capacity(n),
            sensors: params.sensors.count(),
            variances: OnceLock::new(),
        };
        runner.run(&noiseless, RecordedOutputs::Noiseless, &mut |o| {
            r.x_front.push(o.x_front);
            r.odometer_counts.push(o.odometer_counts);
            r.channels.push(o.noise_channels());
        })?;
        Ok(r)
    }

    /// var(D) per noise channel of the record for its layout
    /// ([`fmu::model::noise_adder::clean_variances`]), taken once.
    pub fn variances(&self) -> &[f64; CHANNELS] {
        self.variances
            .get_or_init(|| fmu::model::noise_adder::clean_variances(&self.channels, self.sensors))
    }

    /// The noise of crossing `params` (of this record's noiseless physics and layout).
    fn noise(&self, params: &Params) -> Result<NoiseAdder, HarnessError> {
        let none = [0.0; CHANNELS];
        let variances = match params.noise {
            fmu::model::Noise::SnrDb(_) => self.variances(),
            _ => &none,
        };
        NoiseAdder::with_variances(params, variances)
            .map_err(|e| HarnessError::Usage(e.to_string()))
    }

    /// The firmware frames of the crossing `params` (of this record's noiseless physics and
    /// layout) with its noise, each with the front-axle position of its sample: the frames
    /// [`crate::frame::frame_of`] makes of [`CleanRecord::noisy_samples`], bit for bit
    /// (the noise and quantization by [`NoiseAdder::counts`]), without the samples.
    pub fn noisy_frames<F: FnMut(f64, &Frame) + ?Sized>(
        &self,
        params: &Params,
        on_frame: &mut F,
    ) -> Result<(), HarnessError> {
        self.noisy_frames_with(params, None, on_frame)
    }

    /// [`CleanRecord::noisy_frames`] with the noise's standard normal draws from `draws`
    /// ([`NormalDraws::record`] of `params`' seed and layout, at least as many samples as the
    /// record; [`NoiseAdder::counts_with_draws`]) instead of the streams: the same frames.
    pub fn noisy_frames_with<F: FnMut(f64, &Frame) + ?Sized>(
        &self,
        params: &Params,
        draws: Option<&NormalDraws>,
        on_frame: &mut F,
    ) -> Result<(), HarnessError> {
        let mut noise = self.noise(params)?;
        if draws.is_some_and(|d| d.samples.len() < self.x_front.len()) {
            return Err(HarnessError::Runtime(
                "the recorded noise draws are shorter than the crossing".into(),
            ));
        }
        for (k, ((&x_front, &odometer_counts), c)) in self
            .x_front
            .iter()
            .zip(&self.odometer_counts)
            .zip(&self.channels)
            .enumerate()
        {
            let h: [f64; MAX_SENSORS] = std::array::from_fn(|i| c[i]);
            let (h_counts, pitch_counts) = match draws {
                Some(d) => noise.counts_with_draws(&h, c[CHANNELS - 1], &d.samples[k]),
                None => noise.counts(&h, c[CHANNELS - 1]),
            };
            let frame = Frame {
                seq: k as u32,
                h_counts,
                pitch_counts,
                odometer_counts,
            };
            on_frame(x_front, &frame);
        }
        Ok(())
    }

    /// The samples of the crossing `params` (of this record's noiseless physics) with its
    /// noise, as the engine would have given them with [`RecordedOutputs::Firmware`]
    /// (the counts and x_front; `t` = k dt).
    pub fn noisy_samples(
        &self,
        params: &Params,
        on_sample: &mut dyn FnMut(&Outputs),
    ) -> Result<(), HarnessError> {
        let mut noise = self.noise(params)?;
        let n = params.sensors.count();
        for (k, ((&x_front, &odometer_counts), c)) in self
            .x_front
            .iter()
            .zip(&self.odometer_counts)
            .zip(&self.channels)
            .enumerate()
        {
            let mut clean = Outputs {
                t: k as f64 * params.dt,
                x_front,
                pitch: c[CHANNELS - 1],
                pitch_measured: c[CHANNELS - 1],
                odometer_counts,
                n_sensors: n,
                ..Outputs::default()
            };
            clean.h[..n].copy_from_slice(&c[..n]);
            on_sample(&noise.apply(clean));
        }
        Ok(())
    }
}

/// A seed's noise draws: (seed, sensors, samples).
type DrawsKey = (u64, usize, usize);

/// A kept noiseless crossing and when it was last served (a count of lookups).
struct Entry {
    record: Arc<CleanRecord>,
    last_used: u64,
}

struct State {
    /// By [`CleanCrossings::key`]; the least recently used goes first.
    entries: HashMap<String, Entry>,
    bytes: usize,
    draws: VecDeque<(DrawsKey, Arc<NormalDraws>)>,
    draws_bytes: usize,
    simulated: u64,
    served: u64,
    /// Hashes of every key served (the distinct physics, whatever the timing).
    distinct: std::collections::HashSet<u64>,
}

/// Noiseless crossings by their physics, bounded by bytes (LRU), shared by worker threads.
pub struct CleanCrossings {
    state: Mutex<State>,
    capacity_bytes: usize,
}

impl Default for CleanCrossings {
    fn default() -> Self {
        Self::new(Self::DEFAULT_CAPACITY_BYTES)
    }
}

impl CleanCrossings {
    /// 256 MiB: about 700 paper crossings (the detection-limit map's noise x speed cells have
    /// 440 distinct ones).
    pub const DEFAULT_CAPACITY_BYTES: usize = 256 << 20;

    /// The noise draws kept besides ([`NormalDraws`], 48 bytes a sample, 298 kB per paper
    /// crossing): 32 MiB, about 110 seeds, more than a unit batch's (the detection-limit
    /// map's 9 seeds of one run, used by its 5 noise cells; the paper's 6, used by both noise
    /// blocks).
    pub const DRAWS_CAPACITY_BYTES: usize = 32 << 20;

    pub fn new(capacity_bytes: usize) -> Self {
        CleanCrossings {
            state: Mutex::new(State {
                entries: HashMap::new(),
                bytes: 0,
                draws: VecDeque::new(),
                draws_bytes: 0,
                simulated: 0,
                served: 0,
                distinct: std::collections::HashSet::new(),
            }),
            capacity_bytes,
        }
    }

    /// The key of `params`' noiseless physics; None for a road file (not cached).
    pub fn key(params: &Params) -> Option<String> {
        match params.road {
            RoadKind::File(_) => None,
            _ => Some(format!(
                "{:?}",
                params.noiseless_physics(params.iso_track())
            )),
        }
    }

    /// (noiseless crossings simulated, crossings served) so far.
    pub fn counts(&self) -> (u64, u64) {
        let s = self.state.lock().unwrap_or_else(|p| p.into_inner());
        (s.simulated, s.served)
    }

    /// Distinct noiseless crossings served so far: a function of the crossings asked for
    /// only (the simulations, [`CleanCrossings::counts`], can be more: two workers missing
    /// the same crossing at once, or one evicted and needed again).
    pub fn distinct(&self) -> u64 {
        self.state
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .distinct
            .len() as u64
    }

    /// Bytes held now.
    pub fn bytes(&self) -> usize {
        self.state.lock().unwrap_or_else(|p| p.into_inner()).bytes
    }

    /// The cached noiseless crossing of `params`' physics, simulated with `runner` first if it
    /// is not there; None for a road file (not cached).
    fn record(
        &self,
        runner: &mut Runner<'_>,
        params: &Params,
    ) -> Result<Option<Arc<CleanRecord>>, HarnessError> {
        let Some(key) = Self::key(params) else {
            return Ok(None);
        };
        let found = {
            let mut s = self.state.lock().unwrap_or_else(|p| p.into_inner());
            s.served += 1;
            let hash = {
                use std::hash::{Hash, Hasher};
                let mut h = std::collections::hash_map::DefaultHasher::new();
                key.hash(&mut h);
                h.finish()
            };
            s.distinct.insert(hash);
            let now = s.served;
            s.entries.get_mut(&key).map(|e| {
                e.last_used = now;
                Arc::clone(&e.record)
            })
        };
        if let Some(r) = found {
            return Ok(Some(r));
        }
        let r = Arc::new(CleanRecord::simulate(runner, params)?);
        let mut s = self.state.lock().unwrap_or_else(|p| p.into_inner());
        s.simulated += 1;
        if !s.entries.contains_key(&key) {
            s.bytes += r.bytes();
            let last_used = s.served;
            s.entries.insert(
                key,
                Entry {
                    record: Arc::clone(&r),
                    last_used,
                },
            );
            while s.bytes > self.capacity_bytes {
                let Some(oldest) = s
                    .entries
                    .iter()
                    .min_by_key(|(_, e)| e.last_used)
                    .map(|(k, _)| k.clone())
                else {
                    break;
                };
                if let Some(old) = s.entries.remove(&oldest) {
                    s.bytes -= old.record.bytes();
                }
            }
        }
        Ok(Some(r))
    }

    /// The first `samples` standard normal draws of `params`' seed and layout, recorded if not
    /// kept (bounded by [`CleanCrossings::DRAWS_CAPACITY_BYTES`], least recently used first).
    fn draws(&self, params: &Params, samples: usize) -> Arc<NormalDraws> {
        let key = (params.seed, params.sensors.count(), samples);
        {
            let mut s = self.state.lock().unwrap_or_else(|p| p.into_inner());
            if let Some(i) = s.draws.iter().position(|(k, _)| *k == key) {
                if let Some(e) = s.draws.remove(i) {
                    let d = Arc::clone(&e.1);
                    s.draws.push_back(e);
                    return d;
                }
            }
        }
        let d = Arc::new(NormalDraws::record(params.seed, params.sensors, samples));
        let mut s = self.state.lock().unwrap_or_else(|p| p.into_inner());
        if !s.draws.iter().any(|(k, _)| *k == key) {
            s.draws_bytes += d.bytes();
            s.draws.push_back((key, Arc::clone(&d)));
            while s.draws_bytes > Self::DRAWS_CAPACITY_BYTES {
                let Some((_, old)) = s.draws.pop_front() else {
                    break;
                };
                s.draws_bytes -= old.bytes();
            }
        }
        d
    }

    /// The samples of crossing `params` with its noise: from the cached noiseless crossing of
    /// its physics, simulated with `runner` first if it is not there. A road file's crossing
    /// is simulated as it is.
    pub fn run(
        &self,
        runner: &mut Runner<'_>,
        params: &Params,
        on_sample: &mut dyn FnMut(&Outputs),
    ) -> Result<(), HarnessError> {
        match self.record(runner, params)? {
            Some(record) => record.noisy_samples(params, on_sample),
            None => runner.run(params, RecordedOutputs::Firmware, on_sample),
        }
    }

    /// [`CleanCrossings::run`] as firmware frames, each with its sample's front-axle position
    /// ([`CleanRecord::noisy_frames`]; a road file's crossing simulated and framed by
    /// [`crate::frame::frame_of`]): the same frames, bit for bit.
    pub fn frames<F: FnMut(f64, &Frame) + ?Sized>(
        &self,
        runner: &mut Runner<'_>,
        params: &Params,
        on_frame: &mut F,
    ) -> Result<(), HarnessError> {
        match self.record(runner, params)? {
            Some(record) if params.noise == fmu::model::Noise::None => {
                record.noisy_frames(params, on_frame)
            }
            Some(record) => {
                let draws = self.draws(params, record.x_front.len());
                record.noisy_frames_with(params, Some(&draws), on_frame)
            }
            None => {
                let mut seq = 0u32;
                runner.run(params, RecordedOutputs::Firmware, &mut |o| {
                    on_frame(o.x_front, &crate::frame::frame_of(seq, o));
                    seq = seq.wrapping_add(1);
                })
            }
        }
    }
}
