//! Additive white Gaussian noise (paper eq. 12–13): `D_poll = D + E_noise N`,
//! `SNR = 10 log10(var(D) / E_noise²)`, on every sensor reading and on the measured pitch.
//!
//! Each channel has its own ChaCha8 stream (keyed by [`crossing_rng`] from `Params::seed`;
//! stream 1 + j for the sensor at position j of the 5-sensor layout
//! ([`SensorLayout::slots_in_five`]: the 3-sensor A, B, C use the streams of the 5-sensor A, C,
//! E, so the same sensor gets the same noise in both layouts), stream 1 + MAX_SENSORS for the
//! pitch, stream 0 being the track draw), so channels are independent and the record does not
//! depend on thread count or on the other channels. The key is domain-separated from the road carpet's (`road_seed`), so noise
//! and track stay independent of the road even when `seed == road_seed`.
//! With an SNR, var(D) is the population variance of that channel's noiseless record of the
//! same crossing (0 ..= end_time at the nominal dt and the parameter `speed`).

use super::params::SensorLayout;
use super::sensors::MAX_SENSORS;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// RNG stream of the track draw.
pub const TRACK_STREAM: u64 = 0;

/// The crossing's generator on `stream`: ChaCha8 keyed by the crossing seed and a fixed tag.
/// The carpet uses `ChaCha8Rng::seed_from_u64(road_seed)`, a different key derivation, so the
/// two never share a keystream.
pub fn crossing_rng(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8..].copy_from_slice(b"tsd-bridge crossing rng!");
    let mut rng = ChaCha8Rng::from_seed(key);
    rng.set_stream(stream);
    rng
}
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
    /// The streams of `layout`'s sensors (then unused ones up to [`MAX_SENSORS`]) and the pitch.
    pub fn new(seed: u64, layout: SensorLayout, sigma: [f64; CHANNELS], enabled: bool) -> Self {
        let slots = layout.slots_in_five();
        let rngs = (0..CHANNELS)
            .map(|c| {
                let stream = match (c, slots.get(c)) {
                    (PITCH_CHANNEL, _) => PITCH_CHANNEL,
                    (_, Some(&slot)) => slot,
                    // Not a sensor of this layout (never drawn): a stream of its own.
                    (_, None) => CHANNELS + c,
                };
                crossing_rng(seed, 1 + stream as u64)
            })
            .collect();
        NoiseChannels {
            rngs,
            sigma,
            enabled,
        }
    }

    /// One noise sample `E_noise N` of `channel`.
    #[inline]
    pub fn draw(&mut self, channel: usize) -> f64 {
        self.sigma[channel] * self.standard_normal(channel)
    }

    /// The next standard normal draw `N` of `channel`'s stream.
    #[inline]
    pub fn standard_normal(&mut self, channel: usize) -> f64 {
        self.rngs[channel].sample(StandardNormal)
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngCore;

    /// The crossing's streams never replay the carpet's (keyed by `road_seed` with
    /// `seed_from_u64`), even when both seeds are equal — the defaults are seed = road_seed = 1.
    #[test]
    fn crossing_streams_are_not_the_carpet_streams() {
        for seed in [0u64, 1, 2, 2017, i32::MAX as u64] {
            for stream in 0..=CHANNELS as u64 {
                let mut carpet = ChaCha8Rng::seed_from_u64(seed);
                carpet.set_stream(stream);
                let mut crossing = crossing_rng(seed, stream);
                let a: Vec<u64> = (0..4).map(|_| carpet.next_u64()).collect();
                let b: Vec<u64> = (0..4).map(|_| crossing.next_u64()).collect();
                assert_ne!(a, b, "seed {seed} stream {stream}");
            }
        }
    }
}
