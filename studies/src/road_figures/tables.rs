//! The road paragraph of the report, Table 1 and the table of values the paper does not give.

use super::*;

/// The report's text for Fig. 2 and Fig. 9.
pub fn paragraph(p: &Params, a: &RoadAnalysis) -> String {
    let requested = p.road_class.gd_n0();
    let f = &a.fit;
    let mut s = format!(
        "**Road (Fig. 2, Fig. 9).** The centre track of the carpet (road seed {seed}) over the \
         approach and the bridge ({len} m, {count} samples {dx} m apart) has, fitted with the \
         ISO slope -2 over {lo:.3}-{hi:.2} cycle/m ({m} Hann periodogram ordinates, every \
         second bin; standard error Gd/√M for χ²₂ ordinates), Gd(n0) = {est} ± {se} m³ \
         against the requested {req} m³ ({z:+.2} standard errors; class A is Gd(n0) <= {top} \
         m³). ",
        seed = p.road_seed,
        len = p.approach_length + p.span,
        count = a.record.x.len(),
        dx = a.record.dx,
        lo = f.band.0,
        hi = f.band.1,
        m = f.ordinates,
        est = sci(f.gd_n0),
        se = sci(f.std_error),
        req = sci(requested),
        z = (f.gd_n0 - requested) / f.std_error,
        top = sci(p.road_class.gd_band().1),
    );
    let _ = write!(
        s,
        "The measured coherence of tracks B apart (all pairs, {} bands per decade) follows the \
         model's κB K1(κB):",
        COHERENCE_BANDS_PER_DECADE
    );
    for (bands, d) in a.coherence.iter().zip(SEPARATIONS) {
        let e = coherence_error(bands);
        let _ = write!(
            s,
            " B = {:.1} m: max |error| {:.3}, RMS {:.3} ({} bands, at most {:.1} standard-error \
             bounds);",
            d as f64 * p.carpet_spacing,
            e.max_abs,
            e.rms,
            bands.len(),
            e.max_z
        );
    }
    s.pop();
    s.push('.');
    s
}

/// Integers with thousands grouped by thin spaces ("18 000"), other values as Rust's shortest
/// round-trip form ("0.24", "1e-6").
pub(super) fn value(v: f64) -> String {
    if v.fract() == 0.0 && v.abs() < 1e15 {
        let digits = format!("{}", v.abs() as u64);
        let mut out = String::new();
        for (i, ch) in digits.chars().enumerate() {
            if i > 0 && (digits.len() - i) % 3 == 0 {
                out.push('\u{2009}');
            }
            out.push(ch);
        }
        if v < 0.0 {
            out.insert(0, '-');
        }
        out
    } else if (1e-3..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Both elements, or one if they are equal ("700" / "700, 650").
pub(super) fn pair(v: [f64; 2]) -> String {
    if v[0] == v[1] {
        value(v[0])
    } else {
        format!("{} (front), {} (rear)", value(v[0]), value(v[1]))
    }
}

/// The paper's Table 1 (half-car properties) from `p`, with the two geometric properties the
/// model needs besides (pitch inertia, axle spacing) and where each value comes from.
pub fn table1(p: &Params) -> String {
    let rows: [(&str, &str, String, &str, &str); 7] = [
        (
            "Body mass",
            "m_s",
            value(p.body_mass),
            "kg",
            "paper, Table 1",
        ),
        (
            "Axle masses",
            "m_u,1, m_u,2",
            pair(p.axle_mass),
            "kg",
            "paper, Table 1",
        ),
        (
            "Suspension stiffnesses",
            "k_s,1, k_s,2",
            pair(p.suspension_stiffness),
            "N/m",
            "paper, Table 1",
        ),
        (
            "Suspension damping",
            "c_s,1, c_s,2",
            pair(p.suspension_damping),
            "N s/m",
            "paper, Table 1",
        ),
        (
            "Tyre stiffnesses",
            "k_t,1, k_t,2",
            pair(p.tyre_stiffness),
            "N/m",
            "paper, Table 1",
        ),
        (
            "Pitch moment of inertia",
            "I_s",
            value(p.pitch_inertia),
            "kg m²",
            "chosen (not given by the paper)",
        ),
        (
            "Axle spacing (CG midway)",
            "",
            value(p.axle_spacing),
            "m",
            "paper, section 3 (4 m half-car, CG at its centre)",
        ),
    ];
    let mut s =
        String::from("| Property | Symbol | Value | Unit | Source |\n|---|---|---|---|---|\n");
    for (name, sym, v, unit, src) in rows {
        let _ = writeln!(s, "| {name} | {sym} | {v} | {unit} | {src} |");
    }
    s
}

/// Every modelling value the paper does not give (or gives only in words), the value the model
/// uses (read from `p` and the model's constants) and its source.
pub fn assumptions_table(p: &Params, noise: &[Noise]) -> String {
    let (spec, x0) = road::iso_carpet(p);
    let dx = iso8608::ROAD_DX;
    let five = SensorLayout::Five;
    let three = SensorLayout::Three;
    let offsets = |l: SensorLayout| {
        l.offsets()
            .iter()
            .map(|&o| {
                if o > 0.0 {
                    format!("+{}", value(o))
                } else {
                    value(o)
                }
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let one = |n: &Noise| match *n {
        Noise::None => "none".to_owned(),
        Noise::SnrDb(db) => format!("SNR {} dB (eq. 13)", value(db)),
        Noise::Std(sd) => format!("sigma = {} m on every reading", value(sd)),
    };
    let noise = match noise {
        [] => "none in this parameter set".to_owned(),
        [n] => one(n),
        all => format!(
            "{} blocks, each crossing run with each: {}",
            all.len(),
            all.iter().map(one).collect::<Vec<_>>().join("; ")
        ),
    };
    let integrator = match p.integrator {
        Integrator::Wilson => format!("Wilson-θ, θ = {}", p.wilson_theta),
        Integrator::Newmark => "Newmark average acceleration (γ = 1/2, β = 1/4)".to_owned(),
    };
    let rows: Vec<(&str, String, &str)> = vec![
        (
            "Pitch moment of inertia of the body",
            format!("{} kg m²", value(p.pitch_inertia)),
            "chosen (not given by the paper)",
        ),
        (
            "Road PSD level Gd(n0) at n0, waviness",
            format!(
                "{} m³ at n0 = {} cycle/m, w = {}",
                sci(p.road_class.gd_n0()),
                iso8608::N0,
                iso8608::WAVINESS
            ),
            "paper section 2.3 (8e-6, called class A; the ISO class A geometric mean is 16e-6), ISO 8608",
        ),
        (
            "Generated band (spatial frequency / wavelength)",
            format!(
                "{} ≤ n < {} cycle/m (wavelengths {} m down to {} m)",
                iso8608::N_MIN,
                iso8608::N_MAX,
                1.0 / iso8608::N_MIN,
                1.0 / iso8608::N_MAX
            ),
            "chosen (upper end = Nyquist of the sampling)",
        ),
        (
            "Road sample spacing, FFT length",
            format!(
                "{dx} m; {} samples ({} m period, from x = {} m)",
                spec.samples,
                spec.samples as f64 * dx,
                x0
            ),
            "chosen (inverse FFT with uniform random phases: Cebon 1999)",
        ),
        (
            "Carpet: tracks, transverse spacing",
            format!("{} tracks, {} m apart", p.carpet_tracks, p.carpet_spacing),
            "paper section 4.1 gives eleven paths; spacing chosen",
        ),
        (
            "Carpet coherence",
            "ρ = κB K1(κB), κ = 2πn (isotropic surface, w = 2)".to_owned(),
            "Cebon & Newland 1983 (cited by the paper)",
        ),
        (
            "Transverse position of the vehicle",
            format!(
                "N(0, σ²), σ = {} m, rounded to the nearest track, centre = track {}",
                value(p.track_sigma),
                p.carpet_tracks / 2
            ),
            "paper: normal distribution; σ chosen",
        ),
        (
            "Tyre contact patch (moving average)",
            format!("{} m", p.tyre_patch),
            "paper section 2.3 (Harris et al. 2007)",
        ),
        (
            "3-sensor layout (offsets from the CG)",
            format!("{} m", offsets(three)),
            "paper section 3 (front, middle, rear of the 4 m half-car)",
        ),
        (
            "5-sensor layout (offsets from the CG)",
            format!("{} m (spacing {} m)", offsets(five), five.spacing()),
            "chosen (Fig. 13 gives no distances)",
        ),
        (
            "Sensor height above the road at rest",
            format!("{} m", p.standoff),
            "paper section 3",
        ),
        (
            "Sensor resolution",
            format!("{} m per count", value(p.sensor_resolution)),
            "paper section 4 (\"nearest micron\")",
        ),
        (
            "Measured pitch channel",
            format!(
                "body pitch + its own white noise (eq. 12-13 on the pitch record; an absolute noise std gives std / {} m rad), {} rad per count",
                value(p.axle_spacing),
                value(p.pitch_resolution)
            ),
            "paper: noise added to the pitch measurements; resolution chosen",
        ),
        (
            "Odometer resolution",
            format!("{} m per count", value(p.odometer_resolution)),
            "chosen",
        ),
        (
            "var(D) of eq. 13",
            format!(
                "population variance of each channel's noiseless record of the same crossing, t = 0 … {} s (front axle {} m before the bridge until the rear axle leaves it) at the speed parameter ({} m/s), every {} s",
                value(p.end_time()),
                value(p.approach_length),
                value(p.speed),
                value(p.dt)
            ),
            "chosen (the paper: \"var(D) is easily determined\")",
        ),
        (
            "Noise",
            noise,
            "paper: \"an SNR level of 75\" (which corresponds to noise of 5 microns)",
        ),
        (
            "Time integration, step",
            format!("{integrator}, dt = {} s", p.dt),
            "paper section 2.4 (1000 Hz)",
        ),
        (
            "Approach length",
            format!("{} m", p.approach_length),
            "paper sections 3, 5",
        ),
        (
            "Initial state",
            "vehicle in static equilibrium on the road under its wheels, beam at rest".to_owned(),
            "chosen",
        ),
        (
            "Bridge damping",
            format!(
                "Rayleigh, {} on modes 1 and 2 of the {}-element beam",
                p.damping_ratio, p.elements
            ),
            "paper section 2.1",
        ),
        (
            "Wheel-road contact",
            "always in contact (loss of contact not modelled)".to_owned(),
            "chosen",
        ),
    ];
    let mut s = String::from("| Quantity | Value used | Source |\n|---|---|---|\n");
    for (q, v, src) in rows {
        let _ = writeln!(s, "| {q} | {v} | {src} |");
    }
    s
}
