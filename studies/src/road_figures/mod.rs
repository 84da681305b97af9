//! The road the study drives on, as the paper shows it, and the tables of what the vehicle is
//! and what the paper leaves open.
//!
//! - Fig. 2 (section 2.3): the centre track of the study's ISO 8608 carpet over the approach
//!   and the bridge, and its displacement PSD `Gd(n)` on log-log axes against the requested
//!   `Gd(n0) (n/n0)^-2` and the ISO class A bound, with `Gd(n0)` estimated from the profile.
//! - Fig. 9 (section 4.1): the carpet's tracks over the bridge as a heat map, and the measured
//!   coherence of tracks 1, 2 and 5 spacings apart against the model's `ρ = κB K1(κB)`.
//! - [`table1`] (the paper's Table 1) and [`assumptions_table`] (values the paper does not give).
//!
//! # Estimating Gd(n0)
//! The record over the approach and the bridge (N samples, spacing Δ) is mean-removed, tapered
//! with a Hann window `w` and transformed; the one-sided periodogram is
//! `P_k = 2 Δ |Σ_j w_j r_j e^(-2πi jk/N)|² / Σ_j w_j²` at `n_k = k / (N Δ)`. For a Gaussian
//! road `P_k ≈ Gd(n_k) χ²₂ / 2` (mean Gd, relative variance 1); Hann bins two apart are nearly
//! independent (correlation of their ordinates |ρ₂|² = 1/36), so every second bin from bin
//! [`FIT_FIRST_BIN`] to the top of the generated band is used. With the slope fixed at -2, the
//! least-squares fit of `Gd(n0) (n_k/n0)^-2` weighted by the ordinates' variance
//! `1 / Gd(n_k)²` (i.e. on relative residuals) is the mean of the normalised ordinates,
//! `Ĝ = (1/M) Σ P_k (n_k/n0)²`, and with M nearly independent χ²₂ ordinates its standard
//! error is `σ(Ĝ) = Ĝ / √M` (relative error `√(2/ν) / √M`, ν = 2 degrees of freedom each).
//! (A random-phase realisation over its full FFT period has deterministic amplitudes, so its
//! periodogram there would equal Gd exactly; over the 120 m the vehicle drives, a window of a
//! longer period, each bin mixes several random-phase lines and behaves as above.)
//!
//! # Measured coherence
//! In bands of [`COHERENCE_BANDS_PER_DECADE`] per decade, over all pairs of tracks `d`
//! spacings apart: `ρ̂ = Σ Re(X_i X_j*) / √(Σ |X_i|² Σ |X_j|²)` (the tracks' Hann-windowed
//! DFTs over the same record), the carpet's cross-spectrum being real (isotropic surface).
//! Its standard error for M independent complex ordinates of one pair is
//! `(1 - ρ²) / √(2M)`; more pairs only lower it, so this is the stated bound.
//!
//! Files: this module (the record and its analysis: periodogram, Gd(n0) fit, coherence),
//! `figures` (Fig. 2, Fig. 9), `tables` (the paragraph, Table 1, the assumptions table).

mod figures;
mod tables;

pub use figures::*;
pub use tables::*;

use fmu::model::noise;
use fmu::model::road::{self, carpet, iso8608};
use fmu::model::{Integrator, Noise, Params, RoadClass, RoadKind, SensorLayout};
use harness_core::engine::HarnessError;
use report::plot::{ColourMap, Figure, GridAxis, HeatMap, Mark, Panel, Series, VLine};
use std::fmt::Write as _;

/// Lowest periodogram bin used: the Hann window's main lobe is ±2 bins wide, so bins 0-3 carry
/// the removed mean and the band edge at [`iso8608::N_MIN`].
pub const FIT_FIRST_BIN: usize = 4;
/// Coherence bands per decade of spatial frequency.
pub const COHERENCE_BANDS_PER_DECADE: usize = 6;
/// Track separations (in carpet spacings) whose coherence Fig. 9 shows.
pub const SEPARATIONS: [usize; 3] = [1, 2, 5];

/// The study's road for `seed`: the default (paper) scenario on the ISO carpet of `road_seed
/// = seed`, class A with the paper's Gd(n0) = 8e-6 m^3.
pub fn road_params(seed: u64) -> Result<Params, HarnessError> {
    let p = Params {
        road: RoadKind::Iso,
        road_class: RoadClass::Paper,
        road_seed: seed,
        ..Params::default()
    };
    p.validate()
        .map_err(|e| HarnessError::Usage(format!("road figures: {e}")))?;
    Ok(p)
}

/// The carpet over the approach and the bridge (x from `-approach_length` to `span`).
#[derive(Clone, Debug, PartialEq)]
pub struct RoadRecord {
    /// Sample positions, m from the left support.
    pub x: Vec<f64>,
    /// Every track's generated height (before the tyre patch), m; `tracks[j][k]` at `x[k]`.
    pub tracks: Vec<Vec<f64>>,
    /// The centre track as the wheels and sensors read it (after the tyre patch), m.
    pub centre_filtered: Vec<f64>,
    /// Index of the centre track.
    pub centre: usize,
    /// Sample spacing, m.
    pub dx: f64,
}

/// The record of `p`'s carpet ([`road::iso_carpet`], the model's own generation; the filtered
/// centre track from [`road::build`], the profile a crossing on the centre track uses).
pub fn record(p: &Params) -> Result<RoadRecord, HarnessError> {
    if p.road != RoadKind::Iso {
        return Err(HarnessError::Usage(
            "road figures: road must be the ISO carpet".into(),
        ));
    }
    let (spec, x0) = road::iso_carpet(p);
    let dx = iso8608::ROAD_DX;
    let first = ((-p.approach_length - x0) / dx).round() as usize;
    let count = ((p.approach_length + p.span) / dx).round() as usize + 1;
    if first + count > spec.samples {
        return Err(HarnessError::Runtime(format!(
            "road figures: record of {count} samples from {first} exceeds the carpet's {}",
            spec.samples
        )));
    }
    let all: Vec<usize> = (0..spec.tracks).collect();
    let tracks: Vec<Vec<f64>> = spec
        .generate(&all)
        .into_iter()
        .map(|t| t[first..first + count].to_vec())
        .collect();
    let x: Vec<f64> = (0..count).map(|k| x0 + (first + k) as f64 * dx).collect();
    let centre = spec.tracks / 2;
    let on_centre = Params {
        track: Some(centre),
        ..p.clone()
    };
    // The track is fixed, so the track generator is not drawn from.
    let (profile, _) = road::build(&on_centre, &mut noise::crossing_rng(p.seed, 0))
        .map_err(|e| HarnessError::Runtime(format!("road figures: {e}")))?;
    let centre_filtered = x.iter().map(|&xi| profile.height(xi)).collect();
    Ok(RoadRecord {
        x,
        tracks,
        centre_filtered,
        centre,
        dx,
    })
}

/// Hann-windowed DFT coefficients `X_k`, k = 1 .. N/2 - 1, of the mean-removed record `h`,
/// scaled so that `2 dx |X_k|²` is the one-sided periodogram (m^3): `X_k = Σ w r e / √Σw²`.
pub fn windowed_dft(h: &[f64]) -> Vec<(f64, f64)> {
    let n = h.len();
    let mean = h.iter().sum::<f64>() / n as f64;
    let w: Vec<f64> = (0..n)
        .map(|j| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * j as f64 / n as f64).cos())
        .collect();
    let norm = w.iter().map(|v| v * v).sum::<f64>().sqrt();
    let y: Vec<f64> = h.iter().zip(&w).map(|(r, w)| (r - mean) * w).collect();
    let (cos, sin): (Vec<f64>, Vec<f64>) = (0..n)
        .map(|j| {
            let a = 2.0 * std::f64::consts::PI * j as f64 / n as f64;
            (a.cos(), a.sin())
        })
        .unzip();
    (1..n / 2)
        .map(|k| {
            let (mut re, mut im, mut idx) = (0.0, 0.0, 0usize);
            for &v in &y {
                re += v * cos[idx];
                im -= v * sin[idx];
                idx += k;
                if idx >= n {
                    idx -= n;
                }
            }
            (re / norm, im / norm)
        })
        .collect()
}

/// One-sided Hann periodogram `(n_k, P_k)` (cycle/m, m^3) of `h` sampled every `dx`, k = 1 ..
/// N/2 - 1.
pub fn periodogram(h: &[f64], dx: f64) -> Vec<(f64, f64)> {
    let dn = 1.0 / (h.len() as f64 * dx);
    windowed_dft(h)
        .into_iter()
        .enumerate()
        .map(|(i, (re, im))| ((i + 1) as f64 * dn, 2.0 * dx * (re * re + im * im)))
        .collect()
}

/// `Gd(n0)` fitted to a periodogram with the slope fixed at -waviness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GdFit {
    /// Estimated Gd(n0), m^3.
    pub gd_n0: f64,
    /// Its standard error `gd_n0 / √ordinates`, m^3.
    pub std_error: f64,
    /// Number of periodogram ordinates used (every second bin).
    pub ordinates: usize,
    /// Spatial-frequency band of the fit, cycle/m.
    pub band: (f64, f64),
}

/// Fits `Gd(n0) (n/n0)^-2` to the periodogram `pg` (from [`periodogram`]): every second bin
/// from [`FIT_FIRST_BIN`] inside the generated band `[N_MIN, N_MAX)`, below the last bin
/// (module docs).
pub fn fit_gd_n0(pg: &[(f64, f64)]) -> GdFit {
    let used: Vec<(f64, f64)> = pg
        .iter()
        .enumerate()
        .filter(|(i, (n, _))| {
            let k = i + 1;
            k >= FIT_FIRST_BIN
                && (k - FIT_FIRST_BIN).is_multiple_of(2)
                && k + 1 < pg.len()
                && (iso8608::N_MIN..iso8608::N_MAX).contains(n)
        })
        .map(|(_, &p)| p)
        .collect();
    let m = used.len();
    let gd = used
        .iter()
        .map(|&(n, g)| g / iso8608::psd(1.0, n))
        .sum::<f64>()
        / m as f64;
    GdFit {
        gd_n0: gd,
        std_error: gd / (m as f64).sqrt(),
        ordinates: m,
        band: (used[0].0, used[m - 1].0),
    }
}

/// Measured against modelled coherence in one frequency band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoherenceBand {
    /// Geometric centre and edges of the band, cycle/m.
    pub n: f64,
    pub n_lo: f64,
    pub n_hi: f64,
    /// Measured coherence (module docs).
    pub measured: f64,
    /// The model's `ρ(κ B)` at the band centre ([`carpet::coherence`]).
    pub model: f64,
    /// Standard-error bound `(1 - ρ²) / √(2M)` (M = independent ordinates of one pair).
    pub std_error: f64,
}

/// Coherence of the tracks `separation` spacings apart in the record, in log bands from the
/// fit's lowest bin to the top of the generated band.
pub fn measured_coherence(
    spectra: &[Vec<(f64, f64)>],
    dx: f64,
    samples: usize,
    spacing: f64,
    separation: usize,
) -> Vec<CoherenceBand> {
    let dn = 1.0 / (samples as f64 * dx);
    let n_lo = (FIT_FIRST_BIN as f64 * dn).max(iso8608::N_MIN);
    let n_hi = iso8608::N_MAX.min((spectra[0].len() as f64) * dn);
    let decades = (n_hi / n_lo).log10();
    let bands = (decades * COHERENCE_BANDS_PER_DECADE as f64).floor() as usize;
    let b = spacing * separation as f64;
    (0..bands)
        .filter_map(|i| {
            let lo = n_lo * 10f64.powf(i as f64 / COHERENCE_BANDS_PER_DECADE as f64);
            let hi = n_lo * 10f64.powf((i + 1) as f64 / COHERENCE_BANDS_PER_DECADE as f64);
            let bins: Vec<usize> = (0..spectra[0].len())
                .filter(|&i| (lo..hi).contains(&((i + 1) as f64 * dn)))
                .collect();
            if bins.is_empty() {
                return None;
            }
            let (mut cross, mut a, mut c) = (0.0, 0.0, 0.0);
            for j in 0..spectra.len().saturating_sub(separation) {
                let (x, y) = (&spectra[j], &spectra[j + separation]);
                for &k in &bins {
                    cross += x[k].0 * y[k].0 + x[k].1 * y[k].1;
                    a += x[k].0 * x[k].0 + x[k].1 * x[k].1;
                    c += y[k].0 * y[k].0 + y[k].1 * y[k].1;
                }
            }
            let n = (lo * hi).sqrt();
            let model = carpet::coherence(2.0 * std::f64::consts::PI * n * b);
            let independent = bins.len().div_ceil(2) as f64;
            Some(CoherenceBand {
                n,
                n_lo: lo,
                n_hi: hi,
                measured: cross / (a * c).sqrt(),
                model,
                std_error: (1.0 - model * model) / (2.0 * independent).sqrt(),
            })
        })
        .collect()
}

/// Errors of the measured coherence against the model over all bands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoherenceError {
    /// Largest and RMS |measured - model|.
    pub max_abs: f64,
    pub rms: f64,
    /// Largest |measured - model| / standard-error bound.
    pub max_z: f64,
}

pub fn coherence_error(bands: &[CoherenceBand]) -> CoherenceError {
    let d = || bands.iter().map(|b| (b.measured - b.model).abs());
    CoherenceError {
        max_abs: d().fold(0.0, f64::max),
        rms: (d().map(|v| v * v).sum::<f64>() / bands.len() as f64).sqrt(),
        max_z: bands
            .iter()
            .map(|b| (b.measured - b.model).abs() / b.std_error.max(1e-12))
            .fold(0.0, f64::max),
    }
}

/// Everything Fig. 2 and Fig. 9 show, computed once.
#[derive(Clone, Debug)]
pub struct RoadAnalysis {
    pub record: RoadRecord,
    /// Periodograms of the generated and the tyre-patch-filtered centre track.
    pub periodogram: Vec<(f64, f64)>,
    pub periodogram_filtered: Vec<(f64, f64)>,
    pub fit: GdFit,
    /// Per entry of [`SEPARATIONS`]: the bands.
    pub coherence: Vec<Vec<CoherenceBand>>,
}

pub fn analyse(p: &Params) -> Result<RoadAnalysis, HarnessError> {
    let record = record(p)?;
    let dx = record.dx;
    let periodogram = periodogram(&record.tracks[record.centre], dx);
    let periodogram_filtered = self::periodogram(&record.centre_filtered, dx);
    let fit = fit_gd_n0(&periodogram);
    let spectra: Vec<Vec<(f64, f64)>> = record.tracks.iter().map(|t| windowed_dft(t)).collect();
    let coherence = SEPARATIONS
        .iter()
        .filter(|&&d| d < record.tracks.len())
        .map(|&d| measured_coherence(&spectra, dx, record.x.len(), p.carpet_spacing, d))
        .collect();
    Ok(RoadAnalysis {
        record,
        periodogram,
        periodogram_filtered,
        fit,
        coherence,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The study seed of `tsd paper`.
    const SEED: u64 = 2017;

    #[test]
    fn periodogram_of_a_cosine_has_its_variance() {
        // A cosine on a bin: the Hann periodogram's ordinates around it sum (× dn, with the
        // window's equivalent noise bandwidth 1.5 bins) to the variance a²/2.
        let (n, dx, a) = (2400, 0.05, 2e-3);
        let k0 = 300;
        let h: Vec<f64> = (0..n)
            .map(|j| a * (2.0 * std::f64::consts::PI * (k0 * j) as f64 / n as f64).cos())
            .collect();
        let pg = periodogram(&h, dx);
        let dn = 1.0 / (n as f64 * dx);
        let total: f64 = pg.iter().map(|p| p.1).sum::<f64>() * dn;
        assert!((total - a * a / 2.0).abs() < 1e-9 * a * a, "{total}");
        assert!((pg[k0 - 1].0 - k0 as f64 * dn).abs() < 1e-12);
    }

    #[test]
    fn fig2_gd_estimate_within_three_sigma_of_requested() {
        let p = road_params(SEED).unwrap();
        let a = analyse(&p).unwrap();
        let f = a.fit;
        let requested = p.road_class.gd_n0();
        let z = (f.gd_n0 - requested) / f.std_error;
        eprintln!(
            "Gd(n0) = {:e} +- {:e} ({} ordinates, {:.3}-{:.2} cycle/m), z = {z:.2}",
            f.gd_n0, f.std_error, f.ordinates, f.band.0, f.band.1
        );
        assert!(z.abs() < 3.0, "z = {z}");
        assert!(f.ordinates > 500);
        // The tyre patch only removes short waves: same level below 0.5 cycle/m.
        let low = |pg: &[(f64, f64)]| -> f64 {
            pg.iter()
                .filter(|(n, _)| (0.05..0.5).contains(n))
                .map(|p| p.1)
                .sum()
        };
        let ratio = low(&a.periodogram_filtered) / low(&a.periodogram);
        assert!((0.97..1.0).contains(&ratio), "{ratio}");
    }

    /// The standard-error formula Gd/√M against the scatter of the estimate over 120 road seeds.
    #[test]
    fn gd_standard_error_formula_matches_scatter_over_seeds() {
        let mut est = Vec::new();
        let mut formula = 0.0;
        for seed in 0..120 {
            let p = road_params(seed).unwrap();
            let (spec, x0) = road::iso_carpet(&p);
            let first = ((-p.approach_length - x0) / iso8608::ROAD_DX).round() as usize;
            let count = ((p.approach_length + p.span) / iso8608::ROAD_DX).round() as usize + 1;
            let h = spec.generate(&[spec.tracks / 2]).pop().unwrap();
            let f = fit_gd_n0(&periodogram(&h[first..first + count], iso8608::ROAD_DX));
            formula = 1.0 / (f.ordinates as f64).sqrt();
            est.push(f.gd_n0);
        }
        let m = est.len() as f64;
        let mean = est.iter().sum::<f64>() / m;
        let sd = (est.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / (m - 1.0)).sqrt();
        let requested = RoadClass::Paper.gd_n0();
        eprintln!(
            "mean {mean:e}, relative sd {:.4} vs formula {formula:.4}",
            sd / mean
        );
        // Unbiased within 3 standard errors of the mean of 120 estimates.
        assert!((mean - requested).abs() < 3.0 * sd / m.sqrt(), "{mean}");
        // The sample sd of 120 values is within ±20 % of the true one at ~3 sigma; the
        // random-phase bins are a little less variable than Gaussian ones (formula is an upper
        // bound): 0.6 .. 1.2 of the formula.
        let r = sd / mean / formula;
        assert!((0.6..1.2).contains(&r), "{r}");
    }

    #[test]
    fn fig9_coherence_matches_the_model_function() {
        let p = road_params(SEED).unwrap();
        let a = analyse(&p).unwrap();
        assert_eq!(a.coherence.len(), SEPARATIONS.len());
        for (bands, d) in a.coherence.iter().zip(SEPARATIONS) {
            let e = coherence_error(bands);
            eprintln!(
                "B = {} spacings: max {:.4}, rms {:.4}, max z {:.2}, {} bands",
                d,
                e.max_abs,
                e.rms,
                e.max_z,
                bands.len()
            );
            // Stated tolerance: every band within 3 standard-error bounds + 0.01; neighbours
            // (0.1 m) also RMS < 0.02.
            for b in bands {
                assert!(
                    (b.measured - b.model).abs() < 3.0 * b.std_error + 0.01,
                    "B = {d}: {b:?}"
                );
            }
            if d == 1 {
                assert!(e.rms < 0.02, "{e:?}");
            }
        }
        // The model function is the carpet's own: ρ(0) = 1, falling with κB.
        let first = &a.coherence[0];
        assert!(first[0].model > 0.99 && first[first.len() - 1].model < 0.1);
    }

    /// No bias in the carpet's coherence: the mean over 20 carpets is within 3 standard-error
    /// bounds of that mean (+ 0.01 for the band-centre evaluation of ρ) in every band.
    #[test]
    fn coherence_mean_over_seeds_matches_the_model() {
        let seeds = 20;
        let mut mean: Vec<Vec<CoherenceBand>> = Vec::new();
        for seed in 0..seeds {
            let a = analyse(&road_params(seed).unwrap()).unwrap();
            if mean.is_empty() {
                mean = a.coherence.clone();
                mean.iter_mut().flatten().for_each(|b| b.measured = 0.0);
            }
            for (m, bands) in mean.iter_mut().zip(&a.coherence) {
                for (mb, b) in m.iter_mut().zip(bands) {
                    mb.measured += b.measured / seeds as f64;
                }
            }
        }
        for (bands, d) in mean.iter().zip(SEPARATIONS) {
            for b in bands {
                let se = b.std_error / (seeds as f64).sqrt();
                assert!(
                    (b.measured - b.model).abs() < 3.0 * se + 0.01,
                    "B = {d}: {b:?}"
                );
            }
        }
    }

    #[test]
    fn record_is_the_crossing_profile() {
        let p = road_params(SEED).unwrap();
        let r = record(&p).unwrap();
        assert_eq!(r.x.len(), 2401);
        assert!((r.x[0] + p.approach_length).abs() < 1e-9);
        assert!((r.x[r.x.len() - 1] - p.span).abs() < 1e-9);
        // Track j of the carpet as `road::build` makes it for a crossing on track j (patch off).
        let unpatched = Params {
            tyre_patch: 0.0,
            track: Some(3),
            ..p.clone()
        };
        let (profile, _) = road::build(&unpatched, &mut noise::crossing_rng(0, 0)).unwrap();
        for k in [0, 777, 2400] {
            assert_eq!(profile.height(r.x[k]), r.tracks[3][k]);
        }
    }

    #[test]
    fn figures_write_png_and_csv() {
        let dir = tempfile::tempdir().unwrap();
        let (figs, text) = figures(SEED).unwrap();
        assert_eq!(figs.len(), 2);
        for f in &figs {
            let png = report::plot::write_figure(f, dir.path()).unwrap();
            assert_eq!(&std::fs::read(png).unwrap()[1..4], b"PNG");
            assert!(dir.path().join(format!("{}.csv", f.stem)).exists());
        }
        let csv = std::fs::read_to_string(dir.path().join("fig09_carpet.csv")).unwrap();
        assert!(csv.starts_with("panel,series,x,y,value\n"));
        // 11 tracks x 401 samples over the bridge.
        assert_eq!(
            csv.lines()
                .filter(|l| l.contains(",elevation (mm),"))
                .count(),
            11 * 401
        );
        assert!(text.contains("Gd(n0) = "), "{text}");
        if let Ok(out) = std::env::var("TSD_ROAD_FIGURES_OUT") {
            for f in &figs {
                report::plot::write_figure(f, std::path::Path::new(&out)).unwrap();
            }
            std::fs::write(
                std::path::Path::new(&out).join("road.md"),
                format!(
                    "{text}\n\n{}\n{}",
                    table1(&road_params(SEED).unwrap()),
                    assumptions_table(&road_params(SEED).unwrap(), &[])
                ),
            )
            .unwrap();
        }
    }

    #[test]
    fn tables_read_the_parameters() {
        let mut p = Params::default();
        let t = table1(&p);
        assert!(
            t.contains("| Body mass | m_s | 18\u{2009}000 | kg |"),
            "{t}"
        );
        assert!(t.contains("| 1\u{2009}750\u{2009}000 | N/m |"), "{t}");
        assert!(t.contains("24\u{2009}000"), "{t}");
        p.pitch_inertia = 31_000.0;
        p.axle_mass = [700.0, 650.0];
        let t = table1(&p);
        assert!(
            t.contains("31\u{2009}000") && t.contains("700 (front), 650 (rear)"),
            "{t}"
        );
        let a = assumptions_table(&Params::default(), &[Noise::SnrDb(75.0), Noise::Std(5e-6)]);
        assert!(
            a.contains("| Noise | 2 blocks, each crossing run with each: SNR 75 dB (eq. 13); sigma = 5e-6 m on every reading |"),
            "{a}"
        );
        for want in [
            "24\u{2009}000 kg m²",
            "0.1 m apart",
            "0.01 ≤ n < 10 cycle/m (wavelengths 100 m down to 0.1 m)",
            "+2, +1, 0, -1, -2 m (spacing 1 m)",
            "t = 0 … 6.2 s",
            "σ = 0.2 m",
            "1e-6 m per count",
            "Wilson-θ, θ = 1.420815, dt = 0.001 s",
        ] {
            assert!(a.contains(want), "{want}\n{a}");
        }
        assert_eq!(value(0.24), "0.24");
        assert_eq!(value(1e-6), "1e-6");
    }
}
