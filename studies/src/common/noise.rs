//! The paper's two statements of its noise level (section 4.1): eq. 13 at an SNR, and an
//! absolute sigma; a noise block of a study is one of them.

use fmu::model::Noise;

/// The paper's SNR, dB (section 4.1, eq. 12-13).
pub const PAPER_SNR_DB: f64 = 75.0;

/// The paper's "noise of 5 microns" (section 4.1), m.
pub const PAPER_NOISE_STD_M: f64 = 5e-6;

/// One of the paper's two statements of its noise level.
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseBlock {
    /// File-name key: `snr` or `std`.
    pub key: &'static str,
    /// Heading of the block in the report.
    pub title: String,
    /// Short label, e.g. "75 dB" or "5 um".
    pub label: String,
    pub noise: Noise,
}

impl NoiseBlock {
    /// Eq. 13 as written: sigma from the variance of each channel's noiseless record.
    pub fn snr(db: f64) -> NoiseBlock {
        NoiseBlock {
            key: "snr",
            title: format!("eq. 13 as written, SNR {db} dB"),
            label: format!("{db} dB"),
            noise: Noise::SnrDb(db),
        }
    }

    /// An absolute sigma on every reading (the pitch channel gets sigma / axle spacing);
    /// titled as the paper's stated noise only at the paper's 5 um.
    pub fn std(sigma_m: f64) -> NoiseBlock {
        NoiseBlock {
            key: "std",
            title: if sigma_m == PAPER_NOISE_STD_M {
                format!("the paper's stated noise, sigma = {} um", sigma_m * 1e6)
            } else {
                format!("absolute noise, sigma = {} um", sigma_m * 1e6)
            },
            label: format!("{} um", sigma_m * 1e6),
            noise: Noise::Std(sigma_m),
        }
    }
}

/// Sigma (m) that eq. 13 gives at `snr_db` for a signal of standard deviation `std_d` (m).
pub fn sigma_at(std_d: f64, snr_db: f64) -> f64 {
    std_d / 10f64.powf(snr_db / 20.0)
}

/// The SNR (dB) at which a signal of standard deviation `std_d` (m) gets noise `sigma` (m).
pub fn snr_for(std_d: f64, sigma: f64) -> f64 {
    20.0 * (std_d / sigma).log10()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_papers_sigma_is_called_the_papers_stated_noise() {
        assert_eq!(
            NoiseBlock::std(PAPER_NOISE_STD_M).title,
            "the paper's stated noise, sigma = 5 um"
        );
        let custom = NoiseBlock::std(2e-6);
        assert_eq!(custom.title, "absolute noise, sigma = 2 um");
        assert_eq!(custom.label, "2 um");
    }

    #[test]
    fn eq_13_both_ways() {
        let sigma = sigma_at(3.83e-3, PAPER_SNR_DB);
        assert!((snr_for(3.83e-3, sigma) - PAPER_SNR_DB).abs() < 1e-9);
        // 5 um at 75 dB needs std(D) = 28.1 mm.
        assert!((sigma_at(28.1e-3, PAPER_SNR_DB) - PAPER_NOISE_STD_M).abs() < 0.01e-6);
    }
}
