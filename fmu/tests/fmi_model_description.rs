//! The committed contract `modelDescription/modelDescription.xml` is the one generated from the
//! variable table: drift is a test failure (`cargo xtask fmu` regenerates it).
use fmu::fmi::model_description::{guid, xml};
use fmu::fmi::variables::{Causality, VARIABLES};
use fmu::model::Params;

#[test]
fn committed_model_description_equals_the_generated_one() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/modelDescription.xml"
    );
    let committed = std::fs::read_to_string(path).expect("modelDescription/modelDescription.xml");
    assert!(
        committed == xml(),
        "modelDescription/modelDescription.xml is stale: run `cargo xtask fmu` and commit it"
    );
}

#[test]
fn guid_is_the_sha256_of_the_description_without_it() {
    use sha2::{Digest, Sha256};
    let g = guid();
    let blank = xml().replacen(&format!("guid=\"{g}\""), "guid=\"\"", 1);
    let h: String = Sha256::digest(blank.as_bytes())[..16]
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    let expected = format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..]
    );
    assert_eq!(g, expected);
}

#[test]
fn start_values_are_the_paper_scenario_and_names_the_product_vocabulary() {
    let x = xml();
    let p = Params::default();
    for (name, start) in [
        ("damage", "0"),
        ("crack_position", "13.5"),
        ("speed", "20"),
        ("youngs_modulus", "35000000000"),
        ("axle_mass1", "700"),
        ("tyre_stiffness2", "1750000"),
        ("wilson_theta", "1.420815"),
        ("road", "iso"),
        ("road_class", "paper"),
        ("sensors", "5"),
        ("track", "-1"),
        ("snr", "0"),
        ("vehicle_speed", "20"),
    ] {
        let at = x
            .find(&format!("name=\"{name}\""))
            .unwrap_or_else(|| panic!("{name}"));
        let rest = &x[at..at + x[at..].find("</ScalarVariable>").unwrap()];
        assert!(
            rest.contains(&format!("start=\"{start}\"")),
            "{name}: {rest}"
        );
    }
    assert!(x.contains(&format!("stopTime=\"{}\"", p.end_time())));
    assert!(x.contains(&format!("guid=\"{}\"", guid())));
    // Outputs carry the tsd simulate CSV column names.
    let outputs: Vec<_> = VARIABLES
        .iter()
        .filter(|v| v.causality() == Causality::Output)
        .map(|v| v.name)
        .collect();
    let csv = "x_front,bounce,pitch,axle1,axle2,force1,force2,w_mid,h1,h2,h3,h4,h5,road1,road2,road3,road4,road5,bridge1,bridge2,bridge3,bridge4,bridge5";
    assert_eq!(outputs[..23].join(","), csv);
    assert_eq!(
        outputs[23..].join(","),
        "h1_counts,h2_counts,h3_counts,h4_counts,h5_counts,pitch_measured,pitch_counts,odometer_counts"
    );
}
