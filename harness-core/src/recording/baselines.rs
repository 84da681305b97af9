//! The healthy expectation from the baselines and the scores the decision compares.
//!
//! Each curve is an indicator on the bridge grid, with the speed it was driven at. The healthy
//! expectation at a speed is, at each grid position, the baselines' mean ([`Model::Mean`]) or
//! their least-squares line against speed ([`Model::Linear`]). Every one of the n + 1 curves
//! (n baselines and the crossing) is scored as the RMS over the grid of itself minus the
//! expectation fitted on the other n at its own speed. The scores are one symmetric function
//! of the n + 1 (curve, speed) pairs, so for a healthy crossing whose curve and speed are
//! drawn like the baselines' each of them is the largest with the same probability: flagging
//! the crossing when its score exceeds every baseline's has a false-alarm rate of exactly
//! 1 / (n + 1) (ties have probability 0). The model is chosen from all n + 1 speeds
//! ([`Model::for_speeds`]), which keeps it symmetric.
//!
//! The line is not extrapolated: under [`Model::Linear`] the two curves of the lowest and the
//! highest speed of the n + 1 do not compete ([`competing`]): a crossing at either end is not
//! judged, and a baseline at either end sets no threshold. The competitors are the other
//! n − 1, one of them the crossing, all interpolated, so the false-alarm rate is 1 / (n − 1).

use firmware_core::Indicator;
use report::stats;

/// The speed spread (highest − lowest mean speed of the n + 1 curves) from which the
/// expectation is a line against speed, m/s. Below it the speed is one speed and the
/// expectation is the mean.
pub const LINEAR_SPREAD_M_S: f64 = 0.1;

/// Baselines the line against speed needs: of the n + 1 curves n − 1 compete, and with fewer
/// than 3 competitors the false-alarm rate would be 1/2.
pub const LINEAR_MIN_BASELINES: usize = 4;

/// The healthy expectation at each grid position.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Model {
    /// The mean of the curves (all driven at one speed).
    Mean,
    /// The least-squares line of the curves against their speeds.
    Linear,
}

impl Model {
    /// [`Model::Linear`] if the speeds of all n + 1 curves spread by [`LINEAR_SPREAD_M_S`] or
    /// more, else [`Model::Mean`].
    ///
    /// ```rust
    /// use harness_core::recording::baselines::Model;
    /// assert_eq!(Model::for_speeds(&[20.0, 20.01, 19.99]), Model::Mean);
    /// assert_eq!(Model::for_speeds(&[19.2, 20.6, 20.1]), Model::Linear);
    /// ```
    pub fn for_speeds(speeds: &[f64]) -> Model {
        let (lo, hi) = speeds
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            });
        if hi - lo >= LINEAR_SPREAD_M_S {
            Model::Linear
        } else {
            Model::Mean
        }
    }

    /// Its name in the outputs.
    pub fn name(self) -> &'static str {
        match self {
            Model::Mean => "mean",
            Model::Linear => "linear in speed",
        }
    }
}

/// Which of the n + 1 curves at `speeds` (the baselines', then the crossing's) compete for the
/// largest score: all under [`Model::Mean`]; under [`Model::Linear`] all but the first of the
/// lowest and the first of the highest speed.
///
/// ```rust
/// use harness_core::recording::baselines::{competing, Model};
/// assert_eq!(competing(&[19.0, 21.0, 20.0, 19.5], Model::Linear), [false, false, true, true]);
/// assert_eq!(competing(&[20.0, 20.0, 20.0], Model::Mean), [true; 3]);
/// ```
pub fn competing(speeds: &[f64], model: Model) -> Vec<bool> {
    let mut c = vec![true; speeds.len()];
    if model == Model::Linear {
        let first = |better: fn(f64, f64) -> bool| {
            (0..speeds.len()).fold(0, |b, j| if better(speeds[j], speeds[b]) { j } else { b })
        };
        c[first(|a, b| a < b)] = false;
        c[first(|a, b| a > b)] = false;
    }
    c
}

/// One indicator of one crossing against the baselines.
#[derive(Clone, Debug, PartialEq)]
pub struct IndicatorVerdict {
    pub indicator: Indicator,
    /// RMS over the bridge of (crossing − the expectation from the baselines at its speed), m.
    pub rms_m: f64,
    /// The largest baseline score (module docs), m; `None` when the crossing is not judged.
    pub threshold_m: Option<f64>,
    /// `rms_m > threshold_m`; `None` when the crossing is not judged or the indicator is not a
    /// damage indicator ([`Indicator::is_damage_indicator`]).
    pub damage_detected: Option<bool>,
    /// Where |crossing − expectation| peaks, m from the first support, searched where the
    /// indicator's span is on the bridge.
    pub peak_position_m: f64,
    /// Each baseline against the expectation from the other baselines: RMS, m.
    pub baseline_rms_m: Vec<f64>,
    /// crossing − expectation per grid point, m.
    pub difference_m: Vec<f64>,
    /// Per grid point the largest |baseline − expectation from the other baselines|, m (the
    /// band of the figures).
    pub band_m: Vec<f64>,
    /// The n + 1 leave-one-out scores, m: the baselines' in order, then the crossing's
    /// (`rms_m`).
    pub scores_m: Vec<f64>,
    /// Which of them compete ([`competing`]); the threshold is the largest competing
    /// baseline's.
    pub competing: Vec<bool>,
}

/// (sum − skip) / n_others per point: the mean of the curves in `sum` other than `skip`.
fn mean_excluding(sum: &[f64], skip: &[f64], n_others: f64) -> Vec<f64> {
    sum.iter()
        .zip(skip)
        .map(|(s, v)| (s - v) / n_others)
        .collect()
}

fn rms_diff(a: &[f64], b: &[f64]) -> f64 {
    stats::rms(a.iter().zip(b).map(|(x, y)| x - y))
}

/// Sums over a set of curves for the line against speed (speeds centred on `v0`).
struct LineSums {
    v0: f64,
    n: f64,
    sv: f64,
    svv: f64,
    sy: Vec<f64>,
    svy: Vec<f64>,
}

impl LineSums {
    fn of(curves: &[&[f64]], speeds: &[f64], v0: f64) -> LineSums {
        let g = curves[0].len();
        let mut s = LineSums {
            v0,
            n: 0.0,
            sv: 0.0,
            svv: 0.0,
            sy: vec![0.0; g],
            svy: vec![0.0; g],
        };
        for (c, &v) in curves.iter().zip(speeds) {
            s.add(c, v, 1.0);
        }
        s
    }

    fn add(&mut self, c: &[f64], v: f64, sign: f64) {
        let u = v - self.v0;
        self.n += sign;
        self.sv += sign * u;
        self.svv += sign * u * u;
        for ((y, vy), c) in self.sy.iter_mut().zip(self.svy.iter_mut()).zip(c) {
            *y += sign * c;
            *vy += sign * u * c;
        }
    }

    /// The line's value at speed `v` per grid point, of the set without the curve `skip` at
    /// speed `v_skip` (if any).
    fn predict(&self, v: f64, skip: Option<(&[f64], f64)>) -> Vec<f64> {
        let mut s = LineSums {
            v0: self.v0,
            n: self.n,
            sv: self.sv,
            svv: self.svv,
            sy: self.sy.clone(),
            svy: self.svy.clone(),
        };
        if let Some((c, vs)) = skip {
            s.add(c, vs, -1.0);
        }
        let mean_u = s.sv / s.n;
        let suu = s.svv - s.n * mean_u * mean_u;
        let u = v - s.v0 - mean_u;
        s.sy.iter()
            .zip(&s.svy)
            .map(|(&y, &vy)| {
                let mean_y = y / s.n;
                let slope = if suu > 0.0 {
                    (vy - s.n * mean_u * mean_y) / suu
                } else {
                    0.0
                };
                mean_y + slope * u
            })
            .collect()
    }
}

/// The verdict on one indicator: `crossing` (driven at `speed`) against `baselines` (at
/// `baseline_speeds`), each a curve on the grid positions `x` (m from the first support; the
/// last is the second support), under `model`; `margin_m`: the indicator's half span, kept
/// off the supports for the peak.
pub fn judge(
    indicator: Indicator,
    crossing: (&[f64], f64),
    baselines: &[&[f64]],
    baseline_speeds: &[f64],
    x: &[f64],
    margin_m: f64,
    model: Model,
) -> IndicatorVerdict {
    let (c, vc) = crossing;
    let length_m = x.last().copied().unwrap_or(0.0);
    let n = baselines.len();
    let g = c.len();
    // (expectation for the crossing, each baseline's expectation from the others and the
    // crossing, each baseline's from the other baselines)
    let (expected, loo, own): (Vec<f64>, Vec<Vec<f64>>, Vec<Vec<f64>>) = match model {
        Model::Mean => {
            let mut sum = vec![0.0; g];
            for b in baselines {
                for (s, v) in sum.iter_mut().zip(b.iter()) {
                    *s += v;
                }
            }
            let all: Vec<f64> = sum.iter().zip(c).map(|(s, c)| s + c).collect();
            (
                sum.iter().map(|s| s / n as f64).collect(),
                baselines
                    .iter()
                    .map(|b| mean_excluding(&all, b, n as f64))
                    .collect(),
                baselines
                    .iter()
                    .map(|b| mean_excluding(&sum, b, (n - 1) as f64))
                    .collect(),
            )
        }
        Model::Linear => {
            let v0 = baseline_speeds.iter().sum::<f64>() / n as f64;
            let base = LineSums::of(baselines, baseline_speeds, v0);
            let mut all = LineSums::of(baselines, baseline_speeds, v0);
            all.add(c, vc, 1.0);
            (
                base.predict(vc, None),
                baselines
                    .iter()
                    .zip(baseline_speeds)
                    .map(|(b, &v)| all.predict(v, Some((b, v))))
                    .collect(),
                baselines
                    .iter()
                    .zip(baseline_speeds)
                    .map(|(b, &v)| base.predict(v, Some((b, v))))
                    .collect(),
            )
        }
    };
    let difference_m: Vec<f64> = c.iter().zip(&expected).map(|(c, m)| c - m).collect();
    let rms_m = stats::rms(difference_m.iter().copied());
    let mut scores_m: Vec<f64> = baselines
        .iter()
        .zip(&loo)
        .map(|(b, e)| rms_diff(b, e))
        .collect();
    let mut speeds = baseline_speeds.to_vec();
    speeds.push(vc);
    let competing = competing(&speeds, model);
    let threshold_m = scores_m
        .iter()
        .zip(&competing)
        .filter(|(_, &c)| c)
        .map(|(s, _)| *s)
        .fold(0.0, f64::max);
    scores_m.push(rms_m);
    let mut band_m = vec![0.0f64; g];
    let baseline_rms_m = baselines
        .iter()
        .zip(&own)
        .map(|(b, others)| {
            for ((w, v), o) in band_m.iter_mut().zip(b.iter()).zip(others) {
                *w = w.max((v - o).abs());
            }
            rms_diff(b, others)
        })
        .collect();
    let (mut peak, mut peak_position_m) = (-1.0f64, f64::NAN);
    for (x, d) in x.iter().zip(&difference_m) {
        if d.abs() > peak && (margin_m..=length_m - margin_m).contains(x) {
            peak = d.abs();
            peak_position_m = *x;
        }
    }
    IndicatorVerdict {
        indicator,
        rms_m,
        threshold_m: Some(threshold_m),
        damage_detected: indicator
            .is_damage_indicator()
            .then_some(rms_m > threshold_m),
        peak_position_m,
        baseline_rms_m,
        difference_m,
        band_m,
        scores_m,
        competing,
    }
}

/// The crossing's one verdict from its damage indicators' scores (each [`IndicatorVerdict`]'s
/// `scores_m`, the crossing's last) among the curves that compete (`competing`, the same for
/// every indicator): each curve's combined score is the largest over the indicators of its
/// score over the median score of the competitors; the crossing is flagged when its combined
/// score exceeds every competing baseline's. A symmetric function of the competitors again, so
/// its false-alarm rate is that of each indicator. Returns (the crossing's combined score, the
/// largest competing baseline's), or `None` without a damage indicator.
///
/// ```rust
/// use harness_core::recording::baselines::combined;
/// // Two indicators, two baselines and the crossing, all competing: medians 2 and 10.
/// let (c, t) = combined(&[&[1.0, 2.0, 3.0][..], &[10.0, 30.0, 5.0][..]], &[true; 3]).unwrap();
/// assert_eq!((c, t), (1.5, 3.0)); // crossing max(3/2, 5/10), baselines max(1/2, 1) and max(1, 3)
/// ```
pub fn combined(scores: &[&[f64]], competing: &[bool]) -> Option<(f64, f64)> {
    let n1 = scores.first()?.len();
    let mut best = vec![0.0f64; n1];
    for s in scores {
        let mut sorted: Vec<f64> = s
            .iter()
            .zip(competing)
            .filter(|(_, &c)| c)
            .map(|(v, _)| *v)
            .collect();
        sorted.sort_by(f64::total_cmp);
        let m = sorted.len();
        let median = if m % 2 == 1 {
            sorted[m / 2]
        } else {
            0.5 * (sorted[m / 2 - 1] + sorted[m / 2])
        };
        for (b, v) in best.iter_mut().zip(s.iter()) {
            *b = b.max(if median > 0.0 { v / median } else { 0.0 });
        }
    }
    let crossing = best[n1 - 1];
    let threshold = best[..n1 - 1]
        .iter()
        .zip(competing)
        .filter(|(_, &c)| c)
        .map(|(b, _)| *b)
        .fold(0.0, f64::max);
    Some((crossing, threshold))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (SplitMix64) and standard normals (Box-Muller).
    pub(crate) struct Rng(pub u64);
    impl Rng {
        pub fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
        pub fn normal(&mut self) -> f64 {
            let (u, v) = (self.next().max(1e-300), self.next());
            (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
        }
    }

    /// A healthy curve at speed `v`: a shape that changes with speed, a smooth random
    /// component and white noise.
    fn curve(rng: &mut Rng, g: usize, v: f64) -> Vec<f64> {
        let (a, b) = (rng.normal(), rng.normal());
        (0..g)
            .map(|j| {
                let x = j as f64 / g as f64;
                (std::f64::consts::PI * x).sin() * (1.0 + 3.0 * (v - 20.0))
                    + 0.3 * (a * (5.0 * x).sin() + b * x)
                    + rng.normal()
            })
            .collect()
    }

    /// Flags per indicator and per crossing over `trials`, two indicators, speeds uniform in
    /// 20 ± `spread` m/s.
    fn false_alarms(n: usize, spread: f64, trials: usize, seed: u64) -> (usize, usize, usize) {
        let mut rng = Rng(seed);
        let x = crate::recording::compare::grid(2.0);
        let (mut one, mut either, mut judged) = (0, 0, 0);
        for _ in 0..trials {
            let mut speed = || 20.0 + spread * (2.0 * rng.next() - 1.0);
            let speeds: Vec<f64> = (0..=n).map(|_| speed()).collect();
            let model = Model::for_speeds(&speeds);
            let mut verdicts = Vec::new();
            for _ in 0..2 {
                let curves: Vec<Vec<f64>> =
                    speeds.iter().map(|&v| curve(&mut rng, 201, v)).collect();
                let refs: Vec<&[f64]> = curves[..n].iter().map(|b| &b[..]).collect();
                verdicts.push(judge(
                    Indicator::Kurtosis,
                    (&curves[n], speeds[n]),
                    &refs,
                    &speeds[..n],
                    &x,
                    0.1,
                    model,
                ));
            }
            if !verdicts[0].competing[n] {
                continue; // at an end of the speeds: not judged
            }
            judged += 1;
            one += (verdicts[0].damage_detected == Some(true)) as usize;
            let s: Vec<&[f64]> = verdicts.iter().map(|v| &v.scores_m[..]).collect();
            let (c, t) = combined(&s, &verdicts[0].competing).unwrap();
            either += (c > t) as usize;
        }
        (one, either, judged)
    }

    fn within_binomial(flagged: usize, trials: usize, competitors: usize, what: &str) {
        let (n, p) = (competitors, 1.0 / competitors as f64);
        let (mean, sd) = (trials as f64 * p, (trials as f64 * p * (1.0 - p)).sqrt());
        assert!(
            (flagged as f64 - mean).abs() < 4.0 * sd,
            "{what}, n = {n}: {flagged} of {trials}, expected {mean:.0} ± {:.0}",
            4.0 * sd
        );
    }

    #[test]
    fn false_alarm_rate_is_one_over_the_competitors_at_one_speed_and_over_a_speed_range() {
        for n in [2usize, 4, 9] {
            for spread in [0.0, 1.0] {
                if spread > 0.0 && n < LINEAR_MIN_BASELINES {
                    continue;
                }
                let (one, either, judged) = false_alarms(n, spread, 3000, n as u64);
                // At one speed all n + 1 compete; over a range n − 1 (the ends do not).
                let k = if spread > 0.0 { n - 1 } else { n + 1 };
                within_binomial(one, judged, k, &format!("one indicator, ±{spread} m/s"));
                within_binomial(either, judged, k, &format!("the verdict, ±{spread} m/s"));
            }
        }
    }

    #[test]
    fn the_line_against_speed_is_exact_on_curves_linear_in_speed() {
        // y = 1 + 2 (v − 20) at every point: every leave-one-out residual is 0.
        let speeds = [19.0, 19.5, 20.2, 21.0];
        let curves: Vec<Vec<f64>> = speeds
            .iter()
            .map(|v| vec![1.0 + 2.0 * (v - 20.0); 5])
            .collect();
        let refs: Vec<&[f64]> = curves[..3].iter().map(|c| &c[..]).collect();
        let x = [0.0, 0.5, 1.0, 1.5, 2.0];
        let v = judge(
            Indicator::Kurtosis,
            (&curves[3], 21.0),
            &refs,
            &speeds[..3],
            &x,
            0.1,
            Model::Linear,
        );
        assert!(
            v.scores_m.iter().all(|s| s.abs() < 1e-12),
            "{:?}",
            v.scores_m
        );
        // The mean would miss the crossing by 3 − mean(−1, 0, 1.4).
        let m = judge(
            Indicator::Kurtosis,
            (&curves[3], 21.0),
            &refs,
            &speeds[..3],
            &x,
            0.1,
            Model::Mean,
        );
        assert!((m.rms_m - (3.0 - 0.4 / 3.0)).abs() < 1e-12, "{}", m.rms_m);
    }

    #[test]
    fn verdict_numbers_by_hand() {
        // Baselines 0 and 2 (constant curves), crossing 4 on a 3-point grid 0, 1, 2 m.
        let (b0, b1, c) = (vec![0.0; 3], vec![2.0; 3], vec![4.0, 4.0, 7.0]);
        let v = judge(
            Indicator::Kurtosis,
            (&c, 20.0),
            &[&b0, &b1],
            &[20.0, 20.0],
            &[0.0, 1.0, 2.0],
            0.5,
            Model::Mean,
        );
        // c − mean(b) = 3, 3, 6: RMS sqrt(18); the peak is searched in [0.5, 1.5] → 1 m.
        assert!((v.rms_m - 18f64.sqrt()).abs() < 1e-12);
        assert_eq!(v.peak_position_m, 1.0);
        // Baseline scores against the mean of the other two curves (the other baseline and
        // the crossing): b0 − (3, 3, 4.5) and b1 − (2, 2, 3.5).
        let s0 = ((9.0 + 9.0 + 20.25) / 3.0f64).sqrt();
        let s1 = ((0.0 + 0.0 + 2.25) / 3.0f64).sqrt();
        assert!((v.threshold_m.unwrap() - s0.max(s1)).abs() < 1e-12);
        assert_eq!(v.damage_detected, Some(true));
        // Each baseline against the other: RMS 2.
        assert_eq!(v.baseline_rms_m, [2.0, 2.0]);
        assert_eq!(v.band_m, [2.0; 3]);
        // The curvature with the pitch left in is scored but decides nothing.
        let p = judge(
            Indicator::Curvature,
            (&c, 20.0),
            &[&b0, &b1],
            &[20.0, 20.0],
            &[0.0, 1.0, 2.0],
            0.5,
            Model::Mean,
        );
        assert_eq!((p.rms_m, p.damage_detected), (v.rms_m, None));
    }
}
