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
