//! `report.md`: the study's text, every number in it computed by the study. The verdict
//! opens it (`verdict`); both read the outcome through `readings`.

use super::outcome::Outcome;
use super::readings::{locations, paper_noise_ratio, rows_of, span, worst};
use super::study::{offsets_text, Study, QUASI_STATIC_SPEED};
use super::verdict::verdict;
use crate::common::levels::LEVELS;
use crate::common::noise::{sigma_at, snr_for, PAPER_NOISE_STD_M, PAPER_SNR_DB};
use crate::common::scenario::FINE_RESOLUTION;
use crate::common::studied::{CURVATURE, KURTOSIS, STUDIED};
use firmware_core::Indicator;
use harness_core::processing;
use harness_core::user_commands;
use report::fmt::probability_5dp;
use std::fmt::Write as _;

fn scenario(s: &mut String, study: &Study) {
    let p = study.base_params();
    let _ = writeln!(s, "## Scenario\n");
    let _ = writeln!(
        s,
        "- Bridge: {} m simply supported beam, {} elements, E = {} GPa, rho = {} kg/m3, \
         I = {} m4, {} % Rayleigh damping; Sinha crack at {} m, damage 0, 10 … 50 %.",
        p.span,
        p.elements,
        p.youngs_modulus / 1e9,
        p.density,
        p.inertia,
        p.damping_ratio * 100.0,
        p.crack_position
    );
    let _ = writeln!(
        s,
        "- Vehicle: half-car of Table 1 at {} m/s, axles {} m apart, front axle {} m before \
         the bridge at t = 0; sensors read at 1 kHz to {} um.",
        p.speed,
        p.axle_spacing,
        p.approach_length,
        p.sensor_resolution * 1e6
    );
    let _ = writeln!(
        s,
        "- Road: ISO 8608 carpet, Gd(n0) = {:?} m3 (the paper's class A), {} tracks {} m apart, \
         tyre patch {} m, carpet seed {}. Sections 3-4 use the centre track and no noise; \
         sections 4.1 and 5 draw the track per crossing (sigma {} m) and add noise to every \
         reading and to the measured pitch, once per noise statement of the paper: {}. \
         Sections 3-4 and 4.1 use the 3-sensor TSD (A, B, C at {curv} m, as in Fig. 8); \
         section 5's kurtosis needs the 5-sensor TSD (A to E at {kurt} m). The 3-sensor TSD \
         is the 5-sensor TSD's sensors A, C, E: each Monte Carlo crossing is simulated once \
         and read by both (same track, same bridge and vehicle response, same noise on those \
         three sensors), so the two indicators see the same draws.",
        p.road_class.gd_n0(),
        p.carpet_tracks,
        p.carpet_spacing,
        p.tyre_patch,
        p.road_seed,
        p.track_sigma,
        study
            .blocks
            .iter()
            .map(|b| b.title.clone())
            .collect::<Vec<_>>()
            .join("; "),
        curv = offsets_text(STUDIED[CURVATURE].layout),
        kurt = offsets_text(STUDIED[KURTOSIS].layout),
    );
    let _ = writeln!(
        s,
        "- Study seed {}: crossing seeds are derived from it, the run and the damage level \
         (`tsd campaign` uses the same derivation; both noise blocks draw the same tracks and \
         noise streams). {} runs per level for Fig. 12 / 15 (the paper's 15){}.",
        study.seed,
        study.runs,
        if study.total_runs() > study.runs {
            format!(
                ", {} runs per level for the Monte Carlo (its first {} are those)",
                study.total_runs(),
                study.runs
            )
        } else {
            format!(
                ", no larger Monte Carlo (`{}`)",
                user_commands::NO_MONTE_CARLO
            )
        }
    );
    let _ = writeln!(s, "- Reproduce with `{}`.\n", reproduce_command(study));
}

/// The command that reproduces this study: `--quick` when it was quick (its reduced seed
/// spread, sensitivity and speed adjustment follow only from that), the runs when changed.
pub fn reproduce_command(study: &Study) -> String {
    let (runs, mc_runs) = if study.quick { (3, 8) } else { (15, 1000) };
    user_commands::reproduce_paper(
        study.seed,
        study.quick,
        match study.blocks[0].noise {
            fmu::model::Noise::SnrDb(db) if db != PAPER_SNR_DB => Some(db),
            _ => None,
        },
        match study.blocks.get(1).map(|b| b.noise) {
            Some(fmu::model::Noise::Std(v)) if v != PAPER_NOISE_STD_M => Some(v),
            _ => None,
        },
        (study.runs != runs).then_some(study.runs),
        (study.mc_runs != mc_runs).then_some(study.mc_runs),
    )
}

/// Why the indicators are lengths: what eq. 11 and eq. 14 combine.
pub const UNITS: &str = "Units: the time-shifted \"curvature\" (eq. 11, (h_A - h_B) - (h'_B - \
h'_C)) and the time-shifted kurtosis (eq. 14, (h_A - 2 h_B + h_C) - (h'_C - 2 h'_D + h'_E)) are \
sums and differences of displacement readings (sensor to road, m) at the same road points at two \
times, so they are lengths and are shown in um. They are not curvatures in 1/m: the curvature's \
value is a second difference of the deflection line over the 2 m sensor spacing, so divided by \
(2 m)^2 it would approximate w'' (1 um of indicator = 2.5e-7 1/m); the kurtosis is the \
difference of two second differences 1 m apart.";

fn reconciliation(s: &mut String, o: &Outcome) {
    let _ = writeln!(s, "## Why Table 2 differs from the paper\n");
    let needed = 5e-6 * 10f64.powf(PAPER_SNR_DB / 20.0);
    let model = o.signal_readings.first().map_or(f64::NAN, |r| r.std_m);
    let max_reading = o
        .signal_readings
        .iter()
        .map(|r| r.std_m)
        .fold(0.0, f64::max);
    let snr_block = o.blocks.iter().find(|b| b.block.key == "snr");
    let std_block = o.blocks.iter().find(|b| b.block.key == "std");
    let k = STUDIED[KURTOSIS].key;
    let paper_blocks = snr_block
        .is_some_and(|b| b.block.noise == fmu::model::Noise::SnrDb(PAPER_SNR_DB))
        && std_block.is_some_and(|b| b.block.noise == fmu::model::Noise::Std(PAPER_NOISE_STD_M));
    let tail = if paper_blocks {
        format!(
            ", and the RMS clusters of Fig. 12 / 15 lie many standard deviations apart: the \
             kurtosis's normal-assumption failure probabilities are at most {} (paper: up to \
             0.0668). With the paper's stated 5 um the same crossings give at most {} — the \
             paper's order of magnitude. The paper's Table 2 is therefore consistent with noise \
             of about 5 um, not with eq. 13 at 75 dB on a signal like this model's; both blocks \
             are reported below. How much 15 runs can scatter is in *Seed spread*.",
            snr_block.map_or("-".into(), |b| probability_5dp(worst(b, k))),
            std_block.map_or("-".into(), |b| probability_5dp(worst(b, k))),
        )
    } else {
        format!(
            ". This run's noise blocks are {} (not the paper's 75 dB and 5 um); their Table 2 \
             is below.",
            o.blocks
                .iter()
                .map(|b| b.block.title.clone())
                .collect::<Vec<_>>()
                .join("; ")
        )
    };
    let _ = writeln!(
        s,
        "The paper states its noise twice: \"an SNR level of 75\" by eq. 12-13, with var(D) \
         the variance of \"the original signal\", and \"(which corresponds to noise of 5 \
         microns)\". In this model the two cannot both hold. Eq. 13 gives sigma = std(D) / \
         10^(SNR/20), so 5 um at 75 dB needs std(D) = 5 um x 10^3.75 = **{:.1} mm**. The \
         model takes D as each channel's noiseless record of the same crossing; for sensor A \
         of the healthy single-track crossing that is std(D) = **{:.2} mm**, and no other \
         reading of \"the original signal\" comes near 28 mm (table below: the largest is \
         {:.2} mm; the road's std is set by the ISO class-A level and the generated band, \
         the bridge's by a 2.7 mm static deflection). So at 75 dB the noise is about {:.2} \
         um, {:.1}x below the paper's 5 um{tail}\n",
        needed * 1e3,
        model * 1e3,
        max_reading * 1e3,
        paper_noise_ratio(o).map_or(f64::NAN, |r| r.0) * 1e6,
        paper_noise_ratio(o).map_or(f64::NAN, |r| r.1),
    );
    let _ = writeln!(
        s,
        "| reading of D (healthy crossing, centre track, sensor A) | std(D) (mm) | sigma at 75 dB (um) | SNR giving 5 um (dB) |"
    );
    let _ = writeln!(s, "|---|---|---|---|");
    for r in &o.signal_readings {
        let _ = writeln!(
            s,
            "| {} | {:.3} | {:.3} | {:.1} |",
            r.name,
            r.std_m * 1e3,
            sigma_at(r.std_m, PAPER_SNR_DB) * 1e6,
            snr_for(r.std_m, 5e-6)
        );
    }
    let _ = writeln!(
        s,
        "| needed for 5 um at 75 dB | {:.1} | 5 | 75.0 |\n",
        needed * 1e3
    );
    for b in &o.blocks {
        if let (Some(h), Some(p)) = (b.noise_sigma.first(), b.noise_sigma.last()) {
            let _ = writeln!(
                s,
                "- {}: sigma = {:.3} um on sensor A's reading, {:.3e} rad on the measured pitch \
                 (first noisy crossing of the block).",
                b.block.title,
                h * 1e6,
                p
            );
        }
    }
    let _ = writeln!(s);
}

fn table2(s: &mut String, study: &Study, o: &Outcome) {
    let _ = writeln!(s, "## Table 2: probability of a failed diagnosis\n");
    let _ = writeln!(
        s,
        "A diagnosis between a damage level and the next fails when the lower level's RMS \
         indicator is not below the higher one's (Z = X_lower - X_higher > 0). *Normal*: the \
         paper's method, X of each level independent and normal with the sample mean and \
         standard deviation, P = Phi((mu_lo - mu_hi) / sqrt(s_lo^2 + s_hi^2)). *Empirical*: \
         the fraction of independent pairs (run r of the lower level, run r + 1 of the \
         higher, so no crossing or reference is shared) with X_lower >= X_higher, with a 95 % \
         Wilson score interval. The paper's Table 2 is the kurtosis of its Fig. 15 (15 runs); \
         the curvature rows have no paper value.\n"
    );
    for b in &o.blocks {
        let _ = writeln!(s, "### Noise: {}\n", b.block.title);
        for st in &STUDIED {
            let _ = writeln!(s, "{}:\n", st.title);
            let _ = writeln!(
                s,
                "| damage levels | paper | normal, {} runs | normal, {} runs | empirical: failures / pairs | empirical P [95 % CI] |",
                study.runs,
                study.total_runs(),
            );
            let _ = writeln!(s, "|---|---|---|---|---|---|");
            for r in rows_of(b, st.key) {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {} | {} / {} | {} [{}, {}] |",
                    r.label,
                    r.paper.map_or("-".into(), probability_5dp),
                    probability_5dp(r.p_normal_runs),
                    probability_5dp(r.p_normal_mc),
                    r.failures,
                    r.pairs,
                    probability_5dp(r.p_empirical()),
                    probability_5dp(r.ci.0),
                    probability_5dp(r.ci.1)
                );
            }
            let _ = writeln!(s);
        }
    }
    let _ = writeln!(
        s,
        "Data: [`table2.csv`](table2.csv); every crossing of the Monte Carlo: \
         [`montecarlo.csv`](montecarlo.csv) (the `tsd campaign` format, both layouts and \
         both noise blocks).\n"
    );
}

fn location(s: &mut String, study: &Study, o: &Outcome) {
    let p = study.base_params();
    let c = processing::indicator_half_span(STUDIED[CURVATURE].layout, Indicator::CurvatureNoPitch);
    let k = processing::indicator_half_span(STUDIED[KURTOSIS].layout, Indicator::Kurtosis);
    let lc = 1.5 * p.depth;
    let _ = writeln!(s, "## Damage location\n");
    let _ = writeln!(
        s,
        "Estimated as the position where |damaged - healthy| filtered indicator peaks on the \
         bridge (delay-compensated axis), searched where the points the indicator compares \
         all lie on the beam ({c} m from the supports for the curvature, {k} m for the \
         kurtosis): from the mean difference curve of the first {} runs, the median of the \
         per-run peaks of those runs, and the median and quartiles over all {} Monte Carlo \
         runs. True crack position: {} m (Sinha zone {:.1} to {:.1} m). The *quasi-static* \
         rows are the control: smooth road, {} m/s, no noise, sensors read to {} nm, one \
         crossing per level against the healthy one; there the bridge follows the load \
         statically and nothing is dynamic.\n",
        study.runs,
        study.total_runs(),
        p.crack_position,
        p.crack_position - lc,
        p.crack_position + lc,
        QUASI_STATIC_SPEED,
        FINE_RESOLUTION * 1e9,
    );
    let qs_c = locations(o, "quasi-static", STUDIED[CURVATURE].key);
    let (qlo, qhi) = span(&qs_c, |r| r.mean_curve_peak);
    // Per level: the noisy crossings' median peak minus the control's peak (first block).
    let extra = o.blocks.first().map_or((f64::NAN, f64::NAN), |b| {
        locations(o, &b.block.label, STUDIED[CURVATURE].key)
            .iter()
            .filter_map(|r| {
                qs_c.iter()
                    .find(|q| q.damage == r.damage)
                    .map(|q| r.median_peak_mc - q.mean_curve_peak)
            })
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    });
    let qs_k = locations(o, "quasi-static", STUDIED[KURTOSIS].key);
    let (klo, khi) = span(&qs_k, |r| r.mean_curve_peak);
    let _ = writeln!(
        s,
        "Why the two indicators locate so differently. The bridge is statically determinate: \
         the bending moment a load makes does not depend on EI, so the cracked beam's \
         curvature w'' = M / EI differs from the healthy one only inside the crack zone. The \
         **kurtosis** (eq. 14) is a second difference of the readings over 1 m at the same road \
         points at two times: its bridge part is a local average of w'' over +-{k} m, which \
         changes only where those points straddle the zone; the quasi-static control peaks \
         at {klo:.2} to {khi:.2} m and its difference vanishes outside the zone (to the \
         quantisation) except where its points reach past a support, whose rotation the crack \
         changes (outside the search window); the noisy crossings peak at the crack too. The **curvature without \
         pitch** (eq. 11 minus the measured pitch) is a first difference: a chord slope of \
         the deflected bridge over one sensor spacing ({} m), at the same road points \
         at two times, i.e. at two load positions. A slope w' = theta(0) + integral of M / EI \
         changes everywhere past the crack (and at the support rotation theta(0)), so the \
         difference is not local: it keeps growing past the crack and peaks where the \
         time-differenced slope change is largest, late on the span. The quasi-static \
         control shows this without any dynamics: its curvature difference peaks at {qlo:.2} \
         to {qhi:.2} m, {:.1} m past the crack. The crossings at speed peak a further {:.2} \
         to {:.2} m later (median over the Monte Carlo runs minus the control, per level, \
         growing with damage): only that remainder comes from the cracked beam's changed \
         dynamics. The late peak is built into eq. 11 without pitch; the curvature detects \
         the damage but does not locate it.\n",
        STUDIED[CURVATURE].layout.spacing(),
        qlo - p.crack_position,
        extra.0,
        extra.1,
    );
    let _ = writeln!(
        s,
        "| source | indicator | damage | true (m) | mean-curve peak (m) | median, {} runs (m) | median [q25, q75], {} runs (m) |",
        study.runs,
        study.total_runs()
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|");
    for r in &o.location {
        let na = |v: f64| {
            if v.is_nan() {
                "-".to_owned()
            } else {
                format!("{v:.2}")
            }
        };
        let _ = writeln!(
            s,
            "| {} | {} | {:.0}% | {} | {} | {} | {} |",
            r.source,
            r.indicator,
            r.damage * 100.0,
            r.true_x,
            na(r.mean_curve_peak),
            na(r.median_peak_runs),
            if r.median_peak_mc.is_nan() {
                "-".to_owned()
            } else {
                format!(
                    "{:.2} [{:.2}, {:.2}]",
                    r.median_peak_mc, r.iqr_mc.0, r.iqr_mc.1
                )
            }
        );
    }
    let _ = writeln!(s, "\nData: [`location.csv`](location.csv).\n");
}

fn speed_adjustment(s: &mut String, o: &Outcome) {
    let _ = writeln!(s, "## The speed adjustment (section 3)\n");
    let _ = writeln!(
        s,
        "The paper: \"In the event of an acceleration or deceleration of the TSD, an adjustment \
         will be made to ensure that the subtraction process continues to remove the influence \
         of the road profile.\" firmware-core's time-shift lines are indexed by travelled \
         distance (odometer), which is that adjustment; the naive alternative shifts by a \
         fixed number of frames set for a nominal speed (firmware-core's `ShiftMode::FixedFrames`, \
         the same code configured that way). The speed is driven through the FMU's \
         `vehicle_speed` input.\n"
    );
    let _ = writeln!(s, "{}\n", o.speed.paragraph);
    let _ = writeln!(s, "{}", o.speed.table);
}

fn detectability(s: &mut String, study: &Study) {
    let _ = writeln!(s, "## Beyond the paper: detection limits\n");
    let _ = writeln!(
        s,
        "How small a crack, how much noise, how fast and how warm: `{}` runs a grid of damage \
         (2 to 50 %), noise sigma (0.5 to 10 um), speed (10 to 30 m/s), crack position and the spread of Young's modulus between crossings \
         (temperature) on `tsd campaign`'s machinery and writes the minimum detectable damage \
         per noise and speed as a heat map and curves, with the CSVs behind them. `cargo \
         xtask paper` runs it before this study into [`detectability/`](detectability/\
         detectability.md) (seed {}); the verdict at the top cites its limits.\n",
        user_commands::RUN_DETECTABILITY,
        study.seed
    );
}

fn open_choices(s: &mut String, study: &Study, o: &Outcome) {
    let p = study.base_params();
    let _ = writeln!(s, "## The road and the carpet (Fig. 2, Fig. 9)\n");
    let _ = writeln!(s, "{}\n", o.road_text);
    let _ = writeln!(s, "## Table 1: the vehicle\n");
    let _ = writeln!(s, "{}", crate::road_figures::table1(&p));
    let _ = writeln!(
        s,
        "## What the paper does not give, and the values chosen\n"
    );
    // The table's noise row names the study's noise blocks, not the noiseless base.
    let noise: Vec<fmu::model::Noise> = study.blocks.iter().map(|b| b.noise).collect();
    let _ = writeln!(s, "{}", crate::road_figures::assumptions_table(&p, &noise));
    let _ = writeln!(
        s,
        "Choices of the comparison (their effect on Table 2: *sensitivity* above):\n\n\
         | choice | the study's value | alternatives in the sensitivity table |\n\
         |---|---|---|\n\
         | healthy reference | a noisy healthy crossing per run (its own track and noise) | one \
         noiseless healthy crossing; one shared noisy healthy crossing |\n\
         | RMS window | filtered samples whose delay-compensated position is on the bridge, 0 \
         to {} m | the vehicle on the bridge; the whole record |\n\
         | filter phase | causal (as on the vehicle), plotted {:.0} samples earlier (the DC group \
         delay) | zero-phase: firmware-core's cascade forward, then over the reversed signal |\n\
         | level 0 (noise floor) | healthy run r against healthy run r + 1 | - |\n\
         | failed-diagnosis pairs (empirical) | run r of the lower level against run r + 1 of \
         the higher | - |\n",
        p.span,
        o.delay_samples.round()
    );
}

fn position_axis(s: &mut String, study: &Study, o: &Outcome) {
    let p = study.base_params();
    let _ = writeln!(s, "## Position axis and filter delay\n");
    let _ = writeln!(
        s,
        "Every x-axis is position on the bridge, m from the left support. Sensor readings are \
         plotted at the sensor's own position, body motions at the CG. An indicator sample is \
         plotted at the midpoint of the road points it compares: at the current frame they \
         lie under the sensors of its second half (B and C for the curvatures, C to E for the \
         kurtosis). The Butterworth filter is causal, so its output lags its input by its \
         group delay. The delay at low frequency (the indicator's content is a few Hz, well \
         below the 20 Hz cut-off, where the group delay of this filter is nearly flat) is the \
         first moment of the impulse response, sum(n h[n]) / sum(h[n]), measured by passing \
         an impulse through firmware-core's own compiled-in cascade: **{:.2} samples** ({:.3} \
         s, {:.2} m at {} m/s). Each filtered sample is therefore plotted at the position of \
         the frame {} samples earlier (a shift by samples, so it also holds when the speed \
         changes). The on-vehicle code stays causal; the compensation is applied only when \
         results are placed on the bridge.\n",
        o.delay_samples,
        o.delay_samples * p.dt,
        o.delay_samples * p.dt * p.speed,
        p.speed,
        o.delay_samples.round()
    );
}

/// The paper's number of a figure from its stem ("fig07_…" is 7), if it has one.
fn paper_number(stem: &str) -> Option<u32> {
    stem.strip_prefix("fig")?.split('_').next()?.parse().ok()
}

/// The figures in the paper's numbering (Fig. 2, 3, …, 15, the 75 dB block before the 5 um
/// block of each), then the study's own (location, control, speed) in the order made.
pub fn figure_order(figures: &[report::plot::Figure]) -> Vec<&report::plot::Figure> {
    let mut v: Vec<&report::plot::Figure> = figures.iter().collect();
    v.sort_by_key(|f| paper_number(&f.stem).unwrap_or(u32::MAX));
    v
}

fn figures_and_rms(s: &mut String, study: &Study, o: &Outcome) {
    let _ = writeln!(s, "## Figures\n");
    if let Some(&(_, _, signal)) = o.same_track_contrast.first() {
        let _ = writeln!(
            s,
            "Fig. 7 contrast, same track without noise: the RMS over the bridge of (damaged - \
             healthy) raw curvature with pitch is {} of the healthy signal's RMS ({:.1} um), \
             so it grows with damage but is hidden by the pitch; on random tracks (bottom panel) \
             the RMS of the difference is flat in damage.\n",
            o.same_track_contrast
                .iter()
                .map(|&(d, diff, _)| format!(
                    "{:.1} % ({:.0} % damage)",
                    100.0 * diff / signal,
                    d * 100.0
                ))
                .collect::<Vec<_>>()
                .join(", "),
            signal * 1e6
        );
    }
    let _ = writeln!(
        s,
        "Fig. 4: the paper's caption says \"identical for all three sensors\"; that holds for \
         the body's bounce and pitch (top two panels, one motion), not for what each sensor \
         reads of them, bounce + e * pitch, which differs by the lever arm e (bottom panel).\n"
    );
    for f in figure_order(&o.figures) {
        let _ = writeln!(
            s,
            "### {}\n\n![{}]({}.png)\n\nData: [`{}.csv`]({}.csv) (columns panel, series, x, y in SI units)\n",
            f.title, f.stem, f.stem, f.stem, f.stem
        );
    }
    let _ = writeln!(
        s,
        "## RMS of (damaged - healthy), first {} runs\n",
        study.runs
    );
    let _ = writeln!(
        s,
        "| noise | indicator | {} |",
        LEVELS
            .iter()
            .map(|d| format!("{:.0}%", d * 100.0))
            .collect::<Vec<_>>()
            .join(" | ")
    );
    let _ = writeln!(s, "|---|---|{}", "---|".repeat(LEVELS.len()));
    for b in &o.blocks {
        for (name, ms) in &b.rms_summary {
            let cells: Vec<String> = ms
                .iter()
                .map(|(m, sd)| format!("{:.3} ± {:.3} um", m * 1e6, sd * 1e6))
                .collect();
            let _ = writeln!(s, "| {} | {name} | {} |", b.block.label, cells.join(" | "));
        }
    }
    let _ = writeln!(
        s,
        "\n(0 %: healthy run r against healthy run r + 1, the noise floor. The curvature with \
         pitch is shown for contrast: the pitch term hides the damage, as in the paper's \
         Fig. 7.)\n"
    );
}

/// report.md: the verdict first, then how it was computed and the details.
pub fn report(study: &Study, engine_desc: &str, o: &Outcome) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# Drive-by damage detection with a TSD: sections 3-5 reproduced and reconciled\n"
    );
    verdict(&mut s, study, o);
    let _ = writeln!(s, "## How it was computed\n");
    let (mc_simulated, mc_processed) = o.monte_carlo_counts;
    let (grid_simulated, grid_processed) = o.sensitivity.counts;
    let _ = writeln!(
        s,
        "Every crossing's physics was simulated by {engine_desc}, each distinct noiseless \
         crossing once: the Monte Carlo's \
         {mc_processed} crossings are {mc_simulated} distinct noiseless ones, the seed \
         spread's and sensitivity table's {grid_processed} are {grid_simulated} (the figures', \
         controls' and speed adjustment's crossings are simulated as they are); each crossing \
         then got its own noise from the model's noise code (the FMU's streams, sigma and \
         quantization: bit for bit the crossing simulated with its noise). Each sample's \
         Integer outputs (sensor counts, measured-pitch counts, odometer counts) were fed as \
         frames to firmware-core's `Processor` (the on-vehicle code), once per crossing and \
         layout, whose raw and Butterworth-filtered (fixed-point path) indicators are shown. \
         The harness computes no indicator, shift or filter itself; it compares crossings \
         (differences, RMS, peak positions) and makes the statistics. {UNITS}\n"
    );
    scenario(&mut s, study);
    reconciliation(&mut s, o);
    table2(&mut s, study, o);
    s.push_str(&crate::sensitivity::markdown(
        &o.sensitivity,
        study.runs,
        &study.blocks,
    ));
    s.push('\n');
    location(&mut s, study, o);
    speed_adjustment(&mut s, o);
    detectability(&mut s, study);
    open_choices(&mut s, study, o);
    position_axis(&mut s, study, o);
    figures_and_rms(&mut s, study, o);
    s
}
