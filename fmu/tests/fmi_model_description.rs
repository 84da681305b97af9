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

/// The FMI 3.0 description: committed, and row for row the FMI 2.0 table's variables in FMI
/// 3.0 types (Float64, Int32, UInt32 for the odometer, String), plus `time`.
#[test]
fn committed_fmi3_model_description_equals_the_generated_one_and_the_rows() {
    use fmu::fmi::model_description::fmi3_description;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/fmi3/TsdBridge.xml"
    );
    let committed = std::fs::read_to_string(path).expect("modelDescription/fmi3/TsdBridge.xml");
    let d = fmi3_description();
    assert!(
        committed == d.xml,
        "modelDescription/fmi3/TsdBridge.xml is stale: run `cargo xtask fmu` and commit it"
    );
    assert_ne!(d.instantiation_token, guid());
    let blank = d.xml.replacen(
        &format!("instantiationToken=\"{}\"", d.instantiation_token),
        "instantiationToken=\"\"",
        1,
    );
    assert_eq!(
        d.instantiation_token,
        fmi2::description::content_guid(&blank),
        "the token is the GUID's scheme"
    );
    let md = fmi3::import::ModelDescription::parse(&d.xml).unwrap();
    assert_eq!(md.instantiation_token, d.instantiation_token);
    assert_eq!(md.variables.len(), VARIABLES.len() + 1);
    let time = md.variable("time").unwrap();
    assert_eq!(
        (time.value_reference, time.causality.as_str()),
        (VARIABLES.len() as u32, "independent")
    );
    for (vr, row) in VARIABLES.iter().enumerate() {
        let v = md.variable(row.name).unwrap();
        let sv = row.scalar_variable(vr as u32);
        let ty = match (row.var_type(), row.name) {
            (fmu::fmi::variables::BaseType::Real, _) => "Float64",
            (fmu::fmi::variables::BaseType::Integer, "odometer_counts") => "UInt32",
            (fmu::fmi::variables::BaseType::Integer, _) => "Int32",
            _ => "String",
        };
        assert_eq!(
            (
                v.value_reference,
                v.type_name.as_str(),
                v.causality.as_str()
            ),
            (vr as u32, ty, sv.causality.name()),
            "{}",
            row.name
        );
        assert_eq!(v.start, sv.start, "{}", row.name);
    }
    let outputs = VARIABLES
        .iter()
        .filter(|v| v.causality() == Causality::Output)
        .count();
    assert_eq!(d.xml.matches("<Output valueReference=").count(), outputs);
    assert_eq!(
        d.xml.matches("<InitialUnknown valueReference=").count(),
        outputs
    );
}
