//! Additive white Gaussian noise (paper eq. 12–13): `D_poll = D + E_noise N`,
//! `SNR = 10 log10(var(D) / E_noise²)`, on every sensor reading and on the measured pitch.
//!
//! Each channel has its own ChaCha8 stream (seeded with `Params::seed`; stream 1 + k for
//! sensor k, stream 1 + MAX_SENSORS for the pitch, stream 0 being the track draw), so channels
//! are independent and the record does not depend on thread count or on the other channels.
//! With an SNR, var(D) is the population variance of that channel's noiseless record of the
//! same crossing (0 ..= end_time at the nominal dt and the parameter `speed`).

use super::sensors::MAX_SENSORS;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// RNG stream of the track draw.
pub const TRACK_STREAM: u64 = 0;
/// Number of noise channels: the sensors and the pitch.
pub const CHANNELS: usize = MAX_SENSORS + 1;
/// Channel index of the measured pitch.
pub const PITCH_CHANNEL: usize = MAX_SENSORS;

/// The noise generators and their standard deviations.
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseChannels {
    pub rngs: Vec<ChaCha8Rng>,
    /// E_noise per channel (m for sensors, rad for pitch); all 0 for no noise.
    pub sigma: [f64; CHANNELS],
    /// False for `Noise::None` (no draws at all).
    pub enabled: bool,
}

impl NoiseChannels {
    pub fn new(seed: u64, sigma: [f64; CHANNELS], enabled: bool) -> Self {
        let rngs = (0..CHANNELS)
            .map(|c| {
                let mut r = ChaCha8Rng::seed_from_u64(seed);
                r.set_stream(1 + c as u64);
                r
            })
            .collect();
        NoiseChannels {
            rngs,
            sigma,
            enabled,
        }
    }

    /// One noise sample `E_noise N` of `channel`.
    pub fn draw(&mut self, channel: usize) -> f64 {
        let n: f64 = self.rngs[channel].sample(StandardNormal);
        self.sigma[channel] * n
    }
}

/// E_noise for a signal of variance `variance` at `snr_db` (eq. 13).
pub fn sigma_for_snr(variance: f64, snr_db: f64) -> f64 {
    (variance / 10f64.powf(snr_db / 10.0)).sqrt()
}

/// Population variance of `values` (two-pass).
pub fn variance(values: impl Iterator<Item = f64> + Clone) -> f64 {
    let (sum, count) = values
        .clone()
        .fold((0.0, 0usize), |(s, c), v| (s + v, c + 1));
    if count == 0 {
        return 0.0;
    }
    let mean = sum / count as f64;
    values.map(|v| (v - mean) * (v - mean)).sum::<f64>() / count as f64
}
