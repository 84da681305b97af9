//! Fig. 2 (profile and PSD) and Fig. 9 (carpet and coherence).

use super::*;

pub(super) fn line(name: impl Into<String>, points: Vec<(f64, f64)>, mark: Mark) -> Series {
    Series {
        name: name.into(),
        points,
        mark,
    }
}

/// `g (n/n0)^-2` at the ends of the band (a straight line on log-log axes), plus points between
/// so the CSV is readable.
pub(super) fn psd_line(g: f64, lo: f64, hi: f64) -> Vec<(f64, f64)> {
    (0..=20)
        .map(|i| {
            let n = lo * (hi / lo).powf(i as f64 / 20.0);
            (n, iso8608::psd(g, n))
        })
        .collect()
}

/// Averages of the periodogram in bands of 1/10 decade (the readable curve of Fig. 2).
pub(super) fn band_averages(pg: &[(f64, f64)], lo: f64, hi: f64) -> Vec<(f64, f64)> {
    let per_decade = 10.0;
    let bands = ((hi / lo).log10() * per_decade).floor() as usize;
    (0..bands)
        .filter_map(|i| {
            let a = lo * 10f64.powf(i as f64 / per_decade);
            let b = lo * 10f64.powf((i + 1) as f64 / per_decade);
            let v: Vec<f64> = pg
                .iter()
                .filter(|(n, _)| (a..b).contains(n))
                .map(|p| p.1)
                .collect();
            (!v.is_empty()).then(|| ((a * b).sqrt(), v.iter().sum::<f64>() / v.len() as f64))
        })
        .collect()
}

pub(super) fn sci(v: f64) -> String {
    format!("{v:.2e}")
}

/// Fig. 2: the centre track over approach and bridge, and its PSD against ISO 8608.
pub fn fig2(p: &Params, a: &RoadAnalysis) -> Figure {
    let r = &a.record;
    let mut elevation = Panel::new(
        &format!(
            "Centre track (of {}) over the {} m approach and the {} m bridge (supports dashed)",
            p.carpet_tracks, p.approach_length, p.span
        ),
        "position from the bridge's left support (m)",
        "elevation (mm)",
        1e3,
    );
    elevation.series = vec![
        line(
            "generated (ISO 8608 random phases)",
            r.x.iter()
                .copied()
                .zip(r.tracks[r.centre].iter().copied())
                .collect(),
            Mark::Line,
        ),
        line(
            format!(
                "after the {} m tyre patch (read by wheels and sensors)",
                p.tyre_patch
            ),
            r.x.iter()
                .copied()
                .zip(r.centre_filtered.iter().copied())
                .collect(),
            Mark::Line,
        ),
    ];
    elevation.vlines = vec![
        VLine::labelled(0.0, "left support"),
        VLine::labelled(p.span, "right support"),
    ];
    let requested = p.road_class.gd_n0();
    let (class_lo, class_hi) = p.road_class.gd_band();
    let (lo, hi) = a.fit.band;
    let mut psd = Panel::new(
        &format!(
            "Displacement PSD: requested Gd(n0) = {} m³, estimated {} ± {} m³ ({} ordinates)",
            sci(requested),
            sci(a.fit.gd_n0),
            sci(a.fit.std_error),
            a.fit.ordinates
        ),
        "spatial frequency n (cycle/m)",
        "Gd(n) (m³ = m²/(cycle/m))",
        1.0,
    );
    psd.x_log = true;
    psd.y_log = true;
    let in_band = |pg: &[(f64, f64)]| -> Vec<(f64, f64)> {
        pg.iter()
            .copied()
            .filter(|(n, _)| (lo..=hi).contains(n))
            .collect()
    };
    let averages = band_averages(&a.periodogram, lo, hi);
    let averages_filtered = band_averages(&a.periodogram_filtered, lo, hi);
    psd.series = vec![
        line(
            "periodogram (Hann, approach + bridge), generated",
            in_band(&a.periodogram),
            Mark::Line,
        ),
        line(
            format!("fitted, slope -2: {}", sci(a.fit.gd_n0)),
            psd_line(a.fit.gd_n0, lo, hi),
            Mark::Line,
        ),
        line(
            format!(
                "requested {} (n/n0)^-2, n0 = {}",
                sci(requested),
                iso8608::N0
            ),
            psd_line(requested, lo, hi),
            Mark::Dashed,
        ),
        line(
            format!(
                "ISO 8608 class A: {class_lo} < Gd(n0) <= {} (upper bound)",
                sci(class_hi)
            ),
            psd_line(class_hi, lo, hi),
            Mark::Dashed,
        ),
        line(
            "generated, 1/10-decade averages",
            averages.clone(),
            Mark::Points,
        ),
        line(
            format!(
                "after the {} m tyre patch, 1/10-decade averages",
                p.tyre_patch
            ),
            averages_filtered.clone(),
            Mark::Line,
        ),
    ];
    psd.colours = vec![2, 3, 4, 6, 0, 1];
    // The range of the averages and the lines: single ordinates (χ²₂) reach far below.
    let all = || averages.iter().chain(&averages_filtered).map(|p| p.1);
    let floor = all().fold(f64::INFINITY, f64::min) / 3.0;
    let top = all()
        .chain([iso8608::psd(class_hi, lo)])
        .fold(0.0, f64::max)
        * 3.0;
    psd.y_range = Some((floor, top));
    Figure {
        stem: "fig02_road_profile".into(),
        title: format!(
            "Fig. 2 Road profile: ISO 8608 class A carpet (Gd(n0) = {} m³), road seed {}",
            sci(requested),
            p.road_seed
        ),
        panels: vec![elevation, psd],
    }
}

/// Fig. 9: the carpet over the bridge (heat map) and its transverse coherence.
pub fn fig9(p: &Params, a: &RoadAnalysis) -> Figure {
    let r = &a.record;
    let on_bridge: Vec<usize> = (0..r.x.len())
        .filter(|&k| (-1e-9..=p.span + 1e-9).contains(&r.x[k]))
        .collect();
    let y: Vec<f64> = (0..r.tracks.len())
        .map(|j| (j as f64 - r.centre as f64) * p.carpet_spacing)
        .collect();
    let values: Vec<Vec<f64>> = r
        .tracks
        .iter()
        .map(|t| on_bridge.iter().map(|&k| t[k]).collect())
        .collect();
    let mut heat = HeatMap::new(
        GridAxis::Values(on_bridge.iter().map(|&k| r.x[k]).collect()),
        GridAxis::Values(y),
        values,
        "elevation (mm)",
    );
    heat.value_scale = 1e3;
    heat.colour_map = ColourMap::Diverging;
    let contours = Panel::heat(
        &format!(
            "Contours of level: the {} tracks {} m apart over the bridge (generated, before the tyre patch)",
            p.carpet_tracks, p.carpet_spacing
        ),
        "position from the bridge's left support (m)",
        "transverse position (m)",
        heat,
    );
    let mut coherence = Panel::new(
        "Coherence of tracks B apart: measured (points) and the model ρ = κB K1(κB), κ = 2πn (lines)",
        "spatial frequency n (cycle/m)",
        "coherence",
        1.0,
    );
    coherence.x_log = true;
    for (i, (bands, d)) in a.coherence.iter().zip(SEPARATIONS).enumerate() {
        let b = d as f64 * p.carpet_spacing;
        let e = coherence_error(bands);
        coherence.series.push(line(
            format!("measured, B = {b:.1} m (max error {:.3})", e.max_abs),
            bands.iter().map(|c| (c.n, c.measured)).collect(),
            Mark::Points,
        ));
        let (lo, hi) = (bands[0].n_lo, bands[bands.len() - 1].n_hi);
        coherence.series.push(line(
            format!("model, B = {b:.1} m"),
            (0..=60)
                .map(|k| {
                    let n = lo * (hi / lo).powf(k as f64 / 60.0);
                    (n, carpet::coherence(2.0 * std::f64::consts::PI * n * b))
                })
                .collect(),
            Mark::Line,
        ));
        coherence.colours.extend([i, i]);
    }
    Figure {
        stem: "fig09_carpet".into(),
        title: format!(
            "Fig. 9 Carpet profile: {} transversely correlated ISO 8608 tracks, road seed {}",
            p.carpet_tracks, p.road_seed
        ),
        panels: vec![contours, coherence],
    }
}

/// Fig. 2 and Fig. 9 for the study seed, and a markdown paragraph with the Gd(n0) estimate and
/// the coherence errors.
pub fn figures(seed: u64) -> Result<(Vec<Figure>, String), HarnessError> {
    figures_for(&road_params(seed)?)
}

/// [`figures()`] for any ISO-road parameters.
pub fn figures_for(p: &Params) -> Result<(Vec<Figure>, String), HarnessError> {
    let a = analyse(p)?;
    Ok((vec![fig2(p, &a), fig9(p, &a)], paragraph(p, &a)))
}
