//! Odometers aligned by the road: each recording's `distance_m` mapped onto the reference's by
//! cross-correlating the road its sensor 1 saw with the road the reference's sensor 1 saw, as
//! repeat profiler runs are aligned (Karamihas & Gillespie, UMTRI 2002; ProVAL, AASHTO R 56).
//!
//! The model of a recording's odometer is `d = a + s · x`: `x` the reference's odometer,
//! `s` the recording's [`Alignment::odometer_scale`] relative to the reference's, `a` its
//! offset. The signal is sensor 1's reading against distance, resampled onto a
//! [`GRID_STEP_M`] grid and band-passed to wavelengths [`BAND_M`] (a box mean over the shorter
//! minus one over the longer), where the road dominates the body's motion (its bounce and
//! pitch, 1–2 Hz, are wavelengths of 7 m and more at 14 m/s and above). A window of the
//! reference's road before the bridge (and one after it where both files have it) is
//! searched for in the recording within ±[`search_m`]; the normalised correlation's peak is
//! interpolated by a parabola to a fraction of the grid step. Two windows (or the two halves of
//! the one window) give the offset at two places and so the scale; a second pass at that
//! scale refines both. `docs/recordings.md` gives the measured accuracy.

use rustfft::{num_complex::Complex64, FftPlanner};

/// Step of the distance grid the road is resampled onto, m.
pub const GRID_STEP_M: f64 = 0.01;
/// Wavelengths the road is band-passed to for the offset, m (shortest, longest): short
/// wavelengths give a sharp peak.
pub const BAND_M: (f64, f64) = (0.1, 2.0);
/// Wavelengths the road is band-passed to for finding it and for the correlation the floor
/// is applied to, m: long wavelengths are the same across the lane's width (a run a few
/// decimetres off the reference's wheel path correlates well), short ones are not.
pub const COARSE_BAND_M: (f64, f64) = (0.5, 5.0);
/// How far from the first pass's offset the passes that measure the scale search, m.
pub const REFINE_SEARCH_M: f64 = 0.15;
/// How far from the coarse band's peak the short wavelengths' peak is searched, m.
pub const FINE_SEARCH_M: f64 = 0.3;
/// Road a band-passed stretch needs on each side for its box means, m.
pub const PAD_M: f64 = COARSE_BAND_M.1;
/// Length of a road window, m.
pub const WINDOW_M: f64 = 80.0;
/// Shortest window used, m (a shorter stretch of road before the bridge is not aligned).
pub const MIN_WINDOW_M: f64 = 8.0;
/// Shortest single window whose halves measure the scale, m (shorter: the offset alone, at
/// scale 1; the halves of a shorter window measure it to worse than the 0.1 % it corrects).
pub const MIN_SCALE_WINDOW_M: f64 = 40.0;
/// Distance between a window and the nearer support, m.
pub const WINDOW_GAP_M: f64 = 1.0;
/// Smallest correlation at which a recording counts as aligned. Measured on the model's
/// ISO 8608 carpet with 80 m windows: runs on the reference's wheel path correlate at 0.99 and
/// more; runs wandering with a 0.2 m standard deviation at 0.29 to 1.0 (21 of 24 above
/// 0.5); another road at 0.15 to 0.24 (`docs/recordings.md`).
pub const CORRELATION_FLOOR: f64 = 0.5;
/// Smallest correlation of the short wavelengths at which the offset counts as placed (below
/// it the peak may be a neighbouring one, centimetres off).
pub const FINE_FLOOR: f64 = 0.5;
/// The offset searched for at the reference's odometer 0, m; [`search_m`].
pub const SEARCH_OFFSET_M: f64 = 10.0;
/// The scale error searched for, relative ([`search_m`]).
pub const SEARCH_SCALE: f64 = 0.002;

/// How far from the reference's position `x_m` the road is searched for, m:
/// [`SEARCH_OFFSET_M`] plus [`SEARCH_SCALE`] of the odometer reading.
pub fn search_m(x_m: f64) -> f64 {
    SEARCH_OFFSET_M + SEARCH_SCALE * x_m.abs()
}

/// A recording's odometer against the reference's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Alignment {
    /// The recording's `distance_m` at the reference's odometer 0, m (`a`).
    pub offset_m: f64,
    /// The recording's metres per reference metre (`s`).
    pub odometer_scale: f64,
    /// The smallest normalised correlation of the windows at their peaks.
    pub correlation: f64,
}

impl Alignment {
    /// The reference against itself.
    pub const IDENTITY: Alignment = Alignment {
        offset_m: 0.0,
        odometer_scale: 1.0,
        correlation: 1.0,
    };

    /// The recording's `distance_m` at the reference's `x_m`.
    ///
    /// ```rust
    /// use harness_core::recording::align::Alignment;
    /// let a = Alignment { offset_m: 2.0, odometer_scale: 1.001, correlation: 0.9 };
    /// assert!((a.recording_m(1000.0) - 1003.0).abs() < 1e-9);
    /// assert!((a.reference_m(1003.0) - 1000.0).abs() < 1e-9);
    /// ```
    pub fn recording_m(&self, x_m: f64) -> f64 {
        self.offset_m + self.odometer_scale * x_m
    }

    /// The reference's odometer at the recording's `d_m`.
    pub fn reference_m(&self, d_m: f64) -> f64 {
        (d_m - self.offset_m) / self.odometer_scale
    }
}

/// Sensor 1's reading against the recording's own distance, as recorded (distance
/// non-decreasing).
#[derive(Clone, Debug, Default)]
pub struct Road {
    pub distance_m: Vec<f64>,
    pub h1_m: Vec<f64>,
}

impl Road {
    /// Appends one sample.
    pub fn push(&mut self, distance_m: f64, h1_m: f64) {
        self.distance_m.push(distance_m);
        self.h1_m.push(h1_m);
    }

    /// The distance range it covers, m.
    pub fn range(&self) -> Option<(f64, f64)> {
        Some((*self.distance_m.first()?, *self.distance_m.last()?))
    }

    /// The band-passed road at `n` grid points `d(x_0 + j · step)` for the map `d` from
    /// reference to recording metres; `None` if the recording does not cover them.
    fn band_passed(
        &self,
        map: impl Fn(f64) -> f64,
        x0: f64,
        n: usize,
        band: (f64, f64),
    ) -> Option<Vec<f64>> {
        // Resample with a margin for the longer box mean, then take the difference of the
        // centred box means.
        let long = (band.1 / GRID_STEP_M).round() as usize | 1;
        let short = (band.0 / GRID_STEP_M).round() as usize | 1;
        let pad = long / 2;
        let total = n + 2 * pad;
        let (lo, hi) = self.range()?;
        let first = map(x0 - pad as f64 * GRID_STEP_M);
        let last = map(x0 + (total - 1 - pad) as f64 * GRID_STEP_M);
        if first < lo || last > hi {
            return None;
        }
        let mut raw = Vec::with_capacity(total);
        let mut k = self
            .distance_m
            .partition_point(|&d| d < first)
            .saturating_sub(1);
        for j in 0..total {
            let d = map(x0 + (j as f64 - pad as f64) * GRID_STEP_M);
            while k + 2 < self.distance_m.len() && self.distance_m[k + 1] <= d {
                k += 1;
            }
            let (d0, d1) = (self.distance_m[k], self.distance_m[k + 1]);
            let (h0, h1) = (self.h1_m[k], self.h1_m[k + 1]);
            raw.push(if d1 > d0 {
                h0 + (h1 - h0) * ((d - d0) / (d1 - d0)).clamp(0.0, 1.0)
            } else {
                h1
            });
        }
        let mut prefix = Vec::with_capacity(total + 1);
        prefix.push(0.0);
        for v in &raw {
            prefix.push(prefix.last().unwrap() + v);
        }
        let mean = |c: usize, w: usize| (prefix[c + w / 2 + 1] - prefix[c - w / 2]) / w as f64;
        Some(
            (pad..pad + n)
                .map(|c| mean(c, short) - mean(c, long))
                .collect(),
        )
    }
}

/// The normalised cross-correlation of `window` slid along `trace` (`trace.len() >=
/// window.len()`): for each lag `l` the Pearson correlation of `window` with
/// `trace[l..l + window.len()]`.
fn correlation(window: &[f64], trace: &[f64]) -> Vec<f64> {
    let (m, n) = (window.len(), trace.len());
    let mean_w = window.iter().sum::<f64>() / m as f64;
    let w: Vec<f64> = window.iter().map(|v| v - mean_w).collect();
    let energy_w: f64 = w.iter().map(|v| v * v).sum();
    let size = (n + m).next_power_of_two();
    let lags = n - m + 1;
    // Few lags (a search near a guess): the sums directly; many: by FFT.
    let sums: Vec<f64> = if (lags * m) < 8 * size * (size.trailing_zeros() as usize) {
        (0..lags)
            .map(|l| w.iter().zip(&trace[l..l + m]).map(|(a, b)| a * b).sum())
            .collect()
    } else {
        fft_sums(&w, trace, size)
    };
    let (mut s1, mut s2) = (vec![0.0; n + 1], vec![0.0; n + 1]);
    for (k, v) in trace.iter().enumerate() {
        s1[k + 1] = s1[k] + v;
        s2[k + 1] = s2[k] + v * v;
    }
    (0..lags)
        .map(|l| {
            let sum = s1[l + m] - s1[l];
            let var = (s2[l + m] - s2[l]) - sum * sum / m as f64;
            let den = (energy_w * var).sqrt();
            if den > 0.0 {
                sums[l] / den
            } else {
                0.0
            }
        })
        .collect()
}

/// Σ_j w_j trace_{j+l} for every lag l, by FFTs of `size` points.
fn fft_sums(w: &[f64], trace: &[f64], size: usize) -> Vec<f64> {
    let (m, n) = (w.len(), trace.len());
    // One planner a thread: a plan's twiddle factors are computed once per size.
    thread_local! {
        static PLANNER: std::cell::RefCell<FftPlanner<f64>> =
            std::cell::RefCell::new(FftPlanner::new());
    }
    let (fwd, inv) = PLANNER.with(|p| {
        let mut p = p.borrow_mut();
        (p.plan_fft_forward(size), p.plan_fft_inverse(size))
    });
    let mut a: Vec<Complex64> = trace.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    a.resize(size, Complex64::default());
    let mut b: Vec<Complex64> = w.iter().map(|&v| Complex64::new(v, 0.0)).collect();
    b.resize(size, Complex64::default());
    fwd.process(&mut a);
    fwd.process(&mut b);
    for (x, y) in a.iter_mut().zip(&b) {
        *x *= y.conj();
    }
    inv.process(&mut a);
    (0..=n - m).map(|l| a[l].re / size as f64).collect()
}

/// The lag of the largest correlation, interpolated by a parabola through it and its
/// neighbours (in grid steps), and that correlation.
fn peak(c: &[f64]) -> (f64, f64) {
    let (k, &best) = c
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .expect("a correlation of at least one lag");
    if k == 0 || k + 1 == c.len() {
        return (k as f64, best);
    }
    let (l, r) = (c[k - 1], c[k + 1]);
    let den = l - 2.0 * best + r;
    let frac = if den < 0.0 { 0.5 * (l - r) / den } else { 0.0 };
    (k as f64 + frac.clamp(-0.5, 0.5), best)
}

/// A window of the reference's road: its start on the reference's odometer and its
/// band-passed road.
#[derive(Clone, Debug)]
pub struct Window {
    pub start_m: f64,
    /// In [`BAND_M`] and in [`COARSE_BAND_M`].
    pub road: Vec<f64>,
    pub coarse: Vec<f64>,
}

impl Window {
    /// The window of `reference` over `[lo_m, hi_m]` (the reference's odometer), if it covers
    /// at least [`MIN_WINDOW_M`] of it (the part it has).
    pub fn of(reference: &Road, lo_m: f64, hi_m: f64) -> Option<Window> {
        let (first, last) = reference.range()?;
        let (lo, hi) = (lo_m.max(first + PAD_M), hi_m.min(last - PAD_M));
        if hi - lo < MIN_WINDOW_M {
            return None;
        }
        let n = ((hi - lo) / GRID_STEP_M) as usize;
        Some(Window {
            start_m: lo,
            road: reference.band_passed(|x| x, lo, n, BAND_M)?,
            coarse: reference.band_passed(|x| x, lo, n, COARSE_BAND_M)?,
        })
    }

    fn centre_m(&self) -> f64 {
        self.start_m + 0.5 * (self.road.len() - 1) as f64 * GRID_STEP_M
    }

    /// The halves of the window.
    fn halves(&self) -> [Window; 2] {
        let h = self.road.len() / 2;
        [
            Window {
                start_m: self.start_m,
                road: self.road[..h].to_vec(),
                coarse: self.coarse[..h].to_vec(),
            },
            Window {
                start_m: self.start_m + h as f64 * GRID_STEP_M,
                road: self.road[h..].to_vec(),
                coarse: self.coarse[h..].to_vec(),
            },
        ]
    }

    /// Where the window lies in `rec` under the guess `guess`, searched within ±`search`
    /// reference metres (less where the recording ends sooner), over the part of the window
    /// the recording holds; `None` if the recording holds less than [`MIN_WINDOW_M`] of the
    /// window's road.
    fn find(&self, rec: &Road, guess: &Alignment, search: f64) -> Option<Found> {
        let (first, last) = rec.range()?;
        let room_before = guess.reference_m(first) + PAD_M;
        let room_after = guess.reference_m(last) - PAD_M;
        // The part of the window the recording holds.
        let i0 = ((room_before - self.start_m) / GRID_STEP_M).ceil().max(0.0) as usize;
        let i1 = (((room_after - self.start_m) / GRID_STEP_M).floor() as isize)
            .min(self.road.len() as isize - 1);
        if i1 < 0 || (i1 as f64 - i0 as f64) * GRID_STEP_M < MIN_WINDOW_M {
            return None;
        }
        let (road, coarse) = (&self.road[i0..=i1 as usize], &self.coarse[i0..=i1 as usize]);
        let start_m = self.start_m + i0 as f64 * GRID_STEP_M;
        let end_m = start_m + (road.len() - 1) as f64 * GRID_STEP_M;
        let steps = |m: f64| (m.min(search) / GRID_STEP_M).floor().max(0.0) as usize;
        let lags_before = steps(start_m - room_before);
        let lags_after = steps(room_after - end_m);
        let x0 = start_m - lags_before as f64 * GRID_STEP_M;
        let n = road.len() + lags_before + lags_after;
        let map = |x| guess.recording_m(x);
        // Found by the long wavelengths, placed by the short ones near there.
        let (coarse_lag, c) = peak(&correlation(
            coarse,
            &rec.band_passed(map, x0, n, COARSE_BAND_M)?,
        ));
        let fine = correlation(road, &rec.band_passed(map, x0, n, BAND_M)?);
        let near = (FINE_SEARCH_M / GRID_STEP_M) as usize;
        let lo = (coarse_lag.round() as usize).saturating_sub(near);
        let hi = (coarse_lag.round() as usize + near).min(fine.len() - 1);
        let (lag, f) = peak(&fine[lo..=hi]);
        let shift = (lo as f64 + lag - lags_before as f64) * GRID_STEP_M;
        let centre = start_m + 0.5 * (road.len() - 1) as f64 * GRID_STEP_M;
        Some(Found {
            centre_m: centre,
            recording_m: guess.recording_m(centre + shift),
            correlation: c,
            fine_correlation: f,
        })
    }
}

/// How far from its nominal value the self-calibrated scale is searched for (relative).
pub const SELF_SCALE_SEARCH: f64 = 0.01;
/// The smallest scale error the firmware's counts are corrected for: twice the
/// self-calibration's error measured on simulated runs (5e-5 to 1e-4, relative). A smaller
/// correction would move the indicators by less than it could be wrong.
pub const SELF_SCALE_SIGNIFICANT: f64 = 2e-4;
/// The longest stretch the self-calibrated scale is measured over, m.
pub const SELF_SCALE_WINDOW_M: f64 = 120.0;

/// The recording's own odometer scale (its metres per true metre), from its sensors: the
/// rearmost sensor reads the road the foremost read `baseline_m` (the sensors' span, true
/// metres) earlier, so the lag between sensor 1's road and the last sensor's on the
/// recording's odometer is `scale · baseline_m`. Both are on the same wheel path of the same
/// run, so the short wavelengths correlate closely whatever the lane position. `first` and
/// `last`: the two sensors' readings against the recording's distance. `None` if the
/// stretch is too short or the peak too weak (below [`FINE_FLOOR`]).
///
/// ```rust
/// use harness_core::recording::align::{self_scale, Road};
/// let road = |x: f64| 1e-3 * ((7.3 * x).sin() + (19.1 * x).sin() + (41.0 * x).cos());
/// let (mut a, mut b) = (Road::default(), Road::default());
/// for k in 0..10_000 {
///     let x = 0.02 * k as f64; // true position of sensor 1
///     a.push(1.0007 * x, road(x));
///     b.push(1.0007 * x, road(x - 4.0)); // sensor 5, 4 m behind
/// }
/// let s = self_scale(&a, &b, 4.0).unwrap();
/// assert!((s - 1.0007).abs() < 2e-5, "{s}");
/// ```
pub fn self_scale(first: &Road, last: &Road, baseline_m: f64) -> Option<f64> {
    // Resampled every GRID_STEP_M / FINER (2 mm): the peak of a 4 m lag is wanted to a
    // tenth of a millimetre, and a parabola through a sharp peak is biased by a few per cent
    // of its grid step. The grid is run at FINER times the density by mapping each grid metre
    // onto 1 / FINER of a recorded one (the band scaled to match).
    const FINER: f64 = 5.0;
    let (lo, hi) = first.range()?;
    let reach = baseline_m * (1.0 + SELF_SCALE_SEARCH);
    let x0 = lo + PAD_M;
    let window_m = (hi - PAD_M - reach - x0).min(SELF_SCALE_WINDOW_M);
    if window_m < 2.0 * MIN_WINDOW_M {
        return None;
    }
    let band = (BAND_M.0 * FINER, BAND_M.1 * FINER);
    let at = |origin: f64| move |x: f64| origin + (x - origin) / FINER;
    let n = (window_m * FINER / GRID_STEP_M) as usize;
    let a = first.band_passed(at(x0), x0, n, band)?;
    let lag0 = baseline_m * (1.0 - SELF_SCALE_SEARCH);
    let lags = ((reach - lag0) * FINER / GRID_STEP_M).ceil() as usize;
    let b = last.band_passed(at(x0 + lag0), x0 + lag0, n + lags, band)?;
    let (lag, c) = peak(&correlation(&a, &b));
    (c >= FINE_FLOOR).then(|| (lag0 + lag * GRID_STEP_M / FINER) / baseline_m)
}

/// A window found in a recording.
#[derive(Clone, Copy, Debug)]
struct Found {
    /// The centre of the part of the window the recording holds, reference m.
    centre_m: f64,
    /// The recording's distance there, m.
    recording_m: f64,
    /// The correlation of the long wavelengths ([`COARSE_BAND_M`]) and of the short ones
    /// ([`BAND_M`]) at their peaks.
    correlation: f64,
    fine_correlation: f64,
}

/// Why a recording could not be aligned.
#[derive(Clone, Debug, PartialEq)]
pub enum AlignError {
    /// The recording does not hold the road of a window (with the search margin).
    NotCovered,
    /// The long wavelengths' correlation is below [`CORRELATION_FLOOR`]: another road.
    Uncorrelated(f64),
    /// The same road, but the short wavelengths' correlation is below [`FINE_FLOOR`]: a wheel
    /// path too far from the reference's to place the offset to a centimetre.
    OffPath(f64),
}

/// The alignment of `rec` to the reference whose road windows are `windows` (one or two,
/// along the road), starting from the guess that the odometers agree.
pub fn align(windows: &[Window], rec: &Road) -> Result<Alignment, AlignError> {
    let mut guess = Alignment::IDENTITY;
    // First pass: each window the recording holds, over the full search, at scale 1.
    let mut found = Vec::new();
    for w in windows {
        if let Some(f) = w.find(rec, &guess, search_m(w.centre_m())) {
            found.push((w, f));
        }
    }
    if found.is_empty() {
        return Err(AlignError::NotCovered);
    }
    let worst = found
        .iter()
        .map(|f| f.1.correlation)
        .fold(f64::INFINITY, f64::min);
    if worst < CORRELATION_FLOOR {
        return Err(AlignError::Uncorrelated(worst));
    }
    let fine = found
        .iter()
        .map(|f| f.1.fine_correlation)
        .fold(f64::INFINITY, f64::min);
    if fine < FINE_FLOOR {
        return Err(AlignError::OffPath(fine));
    }
    guess.offset_m = found[0].1.recording_m - found[0].1.centre_m;
    // Then twice: the offset at two places (the first and last window, or the halves of the
    // one), so the scale, searched near the previous guess.
    let parts: Vec<Window> = if found.len() >= 2 {
        vec![found[0].0.clone(), found[found.len() - 1].0.clone()]
    } else if found[0].0.road.len() as f64 * GRID_STEP_M >= MIN_SCALE_WINDOW_M {
        found[0].0.halves().to_vec()
    } else {
        // Too short a window to measure the scale: the offset alone.
        guess.correlation = worst;
        return Ok(guess);
    };
    for _ in 0..2 {
        let mut at = Vec::new();
        for w in &parts {
            at.push(
                w.find(rec, &guess, REFINE_SEARCH_M)
                    .ok_or(AlignError::NotCovered)?,
            );
        }
        let (x1, d1, x2, d2) = (
            at[0].centre_m,
            at[0].recording_m,
            at[1].centre_m,
            at[1].recording_m,
        );
        let scale = ((d2 - d1) / (x2 - x1)).clamp(1.0 - SEARCH_SCALE, 1.0 + SEARCH_SCALE);
        guess.offset_m = d1 - scale * x1;
        guess.odometer_scale = scale;
    }
    guess.correlation = worst;
    Ok(guess)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A rough road: a sum of sines of wavelengths 0.15–3 m with fixed pseudo-random phases.
    fn road(x: f64) -> f64 {
        (1..60)
            .map(|k| {
                let wl = 0.1 + 0.05 * k as f64;
                let phase = (k as f64 * 2.399).sin() * 3.0;
                1e-3 * wl * (std::f64::consts::TAU * x / wl + phase).sin()
            })
            .sum()
    }

    /// Sensor 1 over `road` at true positions 0.02 m apart from -20 to 200 m, with a slow
    /// body motion, recorded by an odometer `offset + scale · x`.
    fn recording(offset: f64, scale: f64) -> Road {
        let mut r = Road::default();
        for k in 0..11_000 {
            let x = -20.0 + 0.02 * k as f64;
            r.push(offset + scale * x, 0.5 - road(x) + 2e-3 * (0.3 * x).sin());
        }
        r
    }

    #[test]
    fn offsets_and_scales_are_recovered_to_a_millimetre() {
        let reference = recording(0.0, 1.0);
        let windows = [
            Window::of(&reference, 50.0, 90.0).unwrap(),
            Window::of(&reference, 120.0, 160.0).unwrap(),
        ];
        for (offset, scale) in [(0.0, 1.0), (4.87, 1.001), (-5.0, 0.999), (0.037, 1.0004)] {
            let rec = recording(offset, scale);
            for w in [&windows[..], &windows[..1]] {
                let a = align(w, &rec).unwrap();
                // The bridge start at reference 100 m.
                let err = a.recording_m(100.0) - (offset + scale * 100.0);
                assert!(
                    err.abs() < 1e-3,
                    "{offset} {scale} ({} windows): {err}",
                    w.len()
                );
                assert!((a.odometer_scale - scale).abs() < 1e-4, "{a:?}");
                assert!(a.correlation > 0.99, "{a:?}");
            }
        }
    }

    #[test]
    fn another_road_is_not_aligned() {
        let reference = recording(0.0, 1.0);
        let windows = [Window::of(&reference, 50.0, 90.0).unwrap()];
        let mut other = Road::default();
        for k in 0..11_000 {
            let x = -20.0 + 0.02 * k as f64;
            other.push(x, 0.5 - road(1.37 * x + 500.0));
        }
        match align(&windows, &other) {
            Err(AlignError::Uncorrelated(c)) => assert!(c < CORRELATION_FLOOR, "{c}"),
            e => panic!("{e:?}"),
        }
    }
}
