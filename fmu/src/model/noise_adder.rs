//! The noise of a crossing added to its clean samples (paper eq. 12–13), the one place it is
//! added and the readings quantised: the sigmas of an absolute level or an SNR, [`NoiseAdder`]
//! (what [`Simulation`] runs, and what a campaign adds to a noiseless crossing simulated once)
//! and [`NormalDraws`] (a seed's standard normal draws, shared by its noise levels). The
//! streams themselves are [`super::noise`]'s.

use super::noise::{self, NoiseChannels, CHANNELS, PITCH_CHANNEL};
use super::params::{Noise, Params, SensorLayout};
use super::ranges::{readable, ParamError};
use super::sensors::{Outputs, Quantizers, MAX_SENSORS};
use super::simulation::ModelError;
#[cfg(doc)]
use super::simulation::Simulation;

/// Adds the noise (if enabled) to a clean sample and quantises the counts with `q`
/// ([`Quantizers::of`] the crossing's parameters).
pub(crate) fn finish(q: &Quantizers, clean: Outputs, noise: &mut NoiseChannels) -> Outputs {
    let mut o = clean;
    let enabled = noise.enabled;
    o.pitch_counts = noisy_readings(
        q,
        o.n_sensors,
        &mut o.h,
        &mut o.h_counts,
        o.pitch,
        &mut o.pitch_measured,
        enabled,
        |c| noise.draw(c),
    );
    o
}

/// The one place noise is added and readings are quantised: the first `n` readings `h` and
/// the measured pitch get their noise `draw(channel)` (if enabled: sensors in order, then the
/// pitch; [`NoiseChannels::draw`], or the same sigma times a recorded draw,
/// [`NormalDraws`]), the first `n` counts are written and the pitch counts returned.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn noisy_readings(
    q: &Quantizers,
    n: usize,
    h: &mut [f64; MAX_SENSORS],
    h_counts: &mut [i32; MAX_SENSORS],
    pitch: f64,
    pitch_measured: &mut f64,
    enabled: bool,
    mut draw: impl FnMut(usize) -> f64,
) -> i32 {
    if enabled {
        for (k, hk) in h.iter_mut().enumerate().take(n) {
            *hk += draw(k);
        }
        *pitch_measured = pitch + draw(PITCH_CHANNEL);
    }
    let pitch_counts;
    (*h_counts, pitch_counts) = q.readings(n, h, *pitch_measured);
    pitch_counts
}

/// [`noisy_readings`] of a sample's clean readings `h` and `pitch`: `(h_counts, pitch_counts)`.
#[inline(always)]
fn counts_of(
    q: &Quantizers,
    n: usize,
    h: &[f64; MAX_SENSORS],
    pitch: f64,
    enabled: bool,
    draw: impl FnMut(usize) -> f64,
) -> ([i32; MAX_SENSORS], i32) {
    let mut h = *h;
    let mut h_counts = [0; MAX_SENSORS];
    let mut pitch_measured = pitch;
    let pitch_counts = noisy_readings(
        q,
        n,
        &mut h,
        &mut h_counts,
        pitch,
        &mut pitch_measured,
        enabled,
        draw,
    );
    (h_counts, pitch_counts)
}

/// Sigmas for an absolute noise level: `std` m on the sensors, `std / axle_spacing` rad on pitch.
pub(crate) fn std_sigma(p: &Params, std: f64) -> [f64; CHANNELS] {
    let mut s = [std; CHANNELS];
    s[PITCH_CHANNEL] = std / p.axle_spacing;
    s
}

/// var(D) per noise channel of a clean record (the first `n_sensors` sensors and the pitch; 0
/// for the sensors the layout lacks), each as [`noise::variance`] over the record in order.
pub fn clean_variances(record: &[[f64; CHANNELS]], n_sensors: usize) -> [f64; CHANNELS] {
    let mut v = [0.0; CHANNELS];
    for (k, vk) in v.iter_mut().enumerate() {
        if k < n_sensors || k == PITCH_CHANNEL {
            *vk = noise::variance(record.iter().map(|c| c[k]));
        }
    }
    v
}

/// Sigmas for an SNR (dB) from the clean record's variances (eq. 13). A sigma that is not 0
/// and not a normal number (a denormal from a vanishing signal) is refused, naming `snr`.
pub(crate) fn snr_sigma(
    variances: &[f64; CHANNELS],
    n_sensors: usize,
    db: f64,
) -> Result<[f64; CHANNELS], ModelError> {
    let mut s = [0.0; CHANNELS];
    for (k, sk) in s.iter_mut().enumerate() {
        if k < n_sensors || k == PITCH_CHANNEL {
            *sk = noise::sigma_for_snr(variances[k], db);
            if *sk != 0.0 && !sk.is_normal() {
                let channel = if k == PITCH_CHANNEL {
                    "the pitch".to_owned()
                } else {
                    format!("sensor {}", k + 1)
                };
                return Err(ModelError::Param(ParamError {
                    name: "snr",
                    value: readable(db),
                    allowed: format!(
                        "gives {channel} (noiseless variance {:e}) the noise sigma {sk:e}, not \
                         a normal number; the SNR needs a signal (use noise_std)",
                        variances[k]
                    ),
                }));
            }
        }
    }
    Ok(s)
}

/// The noise of one crossing, added to its clean samples by the model's own code: the same
/// streams, seeds, sigmas and quantization as [`Simulation::new`] and [`Simulation::run`]
/// (which use it), so a clean record simulated once gives any number of noisy crossings of
/// the same noiseless physics, bit for bit.
#[derive(Clone, Debug)]
pub struct NoiseAdder {
    params: Params,
    channels: NoiseChannels,
    quantizers: Quantizers,
}

impl NoiseAdder {
    /// The noise of a crossing with `params` whose noiseless record has the noise channels
    /// `clean` per sample ([`Outputs::noise_channels`]; read only for an SNR).
    pub fn new(params: &Params, clean: &[[f64; CHANNELS]]) -> Result<NoiseAdder, ModelError> {
        let variances = match params.noise {
            Noise::SnrDb(_) => clean_variances(clean, params.sensors.count()),
            _ => [0.0; CHANNELS],
        };
        NoiseAdder::with_variances(params, &variances)
    }

    /// [`NoiseAdder::new`] with the noiseless record's variances already taken
    /// ([`clean_variances`] of the record for `params`' layout; read only for an SNR): a
    /// caller adding many noises to one record takes them once.
    pub fn with_variances(
        params: &Params,
        variances: &[f64; CHANNELS],
    ) -> Result<NoiseAdder, ModelError> {
        let n = params.sensors.count();
        let (sigma, enabled) = match params.noise {
            Noise::None => ([0.0; CHANNELS], false),
            Noise::Std(s) => (std_sigma(params, s), true),
            Noise::SnrDb(db) => (snr_sigma(variances, n, db)?, true),
        };
        Ok(NoiseAdder {
            params: params.clone(),
            channels: NoiseChannels::new(params.seed, params.sensors, sigma, enabled),
            quantizers: Quantizers::of(params),
        })
    }

    /// The noise sigma per channel ([`Simulation::noise_sigma`]).
    pub fn sigma(&self) -> [f64; CHANNELS] {
        self.channels.sigma
    }

    /// The next sample's counts only: the clean readings `h` (the layout's first sensors;
    /// the rest are not read) and the clean `pitch`, with the noise added and quantised as
    /// [`NoiseAdder::apply`] does (the same draws, the same arithmetic): `(h_counts,
    /// pitch_counts)`, the counts of the sensors the layout lacks 0.
    #[inline]
    pub fn counts(&mut self, h: &[f64; MAX_SENSORS], pitch: f64) -> ([i32; MAX_SENSORS], i32) {
        let (q, n, channels) = (
            self.quantizers,
            self.params.sensors.count(),
            &mut self.channels,
        );
        let enabled = channels.enabled;
        counts_of(&q, n, h, pitch, enabled, |c| channels.draw(c))
    }

    /// [`NoiseAdder::counts`] with the standard normal draws of this sample taken from
    /// `normal` (sample k of [`NormalDraws::record`] of this crossing's seed and layout, not
    /// from the streams): the same noise `sigma * draw`, bit for bit, and the streams are not
    /// advanced.
    #[inline]
    pub fn counts_with_draws(
        &self,
        h: &[f64; MAX_SENSORS],
        pitch: f64,
        normal: &[f64; CHANNELS],
    ) -> ([i32; MAX_SENSORS], i32) {
        let sigma = &self.channels.sigma;
        let n = self.params.sensors.count();
        counts_of(&self.quantizers, n, h, pitch, self.channels.enabled, |c| {
            sigma[c] * normal[c]
        })
    }

    /// The next sample: `clean` (its `h`, `pitch` and `n_sensors` are read) with the noise
    /// added to the readings and the measured pitch, and the counts quantised.
    pub fn apply(&mut self, clean: Outputs) -> Outputs {
        finish(&self.quantizers, clean, &mut self.channels)
    }
}

/// The standard normal draws of a crossing's noise channels, per sample: what
/// [`NoiseChannels::draw`] multiplies by sigma, from the streams of the crossing's seed and
/// layout ([`NoiseChannels::new`]) in their order. They depend on the seed and the layout
/// only, not on the noise level: the crossings of one seed at several noise levels (common
/// random numbers) draw them once ([`NoiseAdder::counts_with_draws`]).
#[derive(Clone, Debug, PartialEq)]
pub struct NormalDraws {
    /// Per sample, the draw of each channel (0 for the sensors the layout lacks).
    pub samples: Vec<[f64; CHANNELS]>,
}

impl NormalDraws {
    /// The first `samples` draws of each channel of `seed`'s streams for `layout`.
    pub fn record(seed: u64, layout: SensorLayout, samples: usize) -> NormalDraws {
        let mut channels = NoiseChannels::new(seed, layout, [1.0; CHANNELS], true);
        let n = layout.count();
        let samples = (0..samples)
            .map(|_| {
                let mut d = [0.0; CHANNELS];
                for (c, v) in d.iter_mut().enumerate() {
                    if c < n || c == PITCH_CHANNEL {
                        *v = channels.standard_normal(c);
                    }
                }
                d
            })
            .collect();
        NormalDraws { samples }
    }

    /// Bytes held.
    pub fn bytes(&self) -> usize {
        self.samples.len() * std::mem::size_of::<[f64; CHANNELS]>()
    }
}
