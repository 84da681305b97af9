//! The committed contract `modelDescription/TsdProcessor.xml` is the one generated from the
//! variable table (`cargo xtask fmu` rewrites it), and its GUID is the content hash.
use processor_fmu::fmi::description;

#[test]
fn committed_model_description_equals_the_generated_one() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/TsdProcessor.xml"
    );
    let committed = std::fs::read_to_string(path).expect("modelDescription/TsdProcessor.xml");
    assert!(
        committed == description().xml,
        "modelDescription/TsdProcessor.xml is stale: run `cargo xtask fmu` and commit it"
    );
    assert!(committed.contains(&format!("guid=\"{}\"", description().guid)));
}

/// The FMI 3.0 description: committed, and row for row the FMI 2.0 one's variables.
#[test]
fn committed_fmi3_model_description_equals_the_generated_one_and_the_rows() {
    use processor_fmu::fmi::fmi3_description;
    use processor_fmu::variables::VARIABLES;
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/fmi3/TsdProcessor.xml"
    );
    let committed = std::fs::read_to_string(path).expect("modelDescription/fmi3/TsdProcessor.xml");
    let d = fmi3_description();
    assert!(
        committed == d.xml,
        "modelDescription/fmi3/TsdProcessor.xml is stale: run `cargo xtask fmu` and commit it"
    );
    assert_ne!(d.instantiation_token, description().guid);
    let md = fmi3::import::ModelDescription::parse(&d.xml).unwrap();
    assert_eq!(md.variables.len(), VARIABLES.len() + 1);
    for (vr, row) in VARIABLES.iter().enumerate() {
        let v = md.variable(row.name).unwrap();
        let sv = row.scalar_variable(vr as u32);
        let ty = match (sv.base_type, sv.unsigned) {
            (fmi2::description::BaseType::Real, _) => "Float64",
            (fmi2::description::BaseType::Integer, true) => "UInt32",
            (fmi2::description::BaseType::Integer, false) => "Int32",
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
    let odo = md.variable("odometer_counts").unwrap();
    assert_eq!(
        (odo.type_name.as_str(), odo.causality.as_str()),
        ("UInt32", "input")
    );
}
