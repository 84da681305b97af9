//! The SSD generator on the two FMUs' model descriptions (the committed contracts,
//! `modelDescription/`, which tests keep equal to the variable tables): connections by name,
//! both parameter sets for the crossing, and an error naming a processor input the bridge
//! lacks.
use firmware_core::FilterVariant;
use fmi2::import::ModelDescription;
use fmu::model::{Params, SensorLayout};
use harness_core::ssp::{ssd, FmuFile};

fn file(name: &str, xml: &str) -> FmuFile {
    FmuFile {
        file_name: name.into(),
        model_description: ModelDescription::parse(xml).unwrap(),
        bytes: Vec::new(),
    }
}

fn contract(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../modelDescription")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn processor_xml() -> String {
    contract("TsdProcessor.xml")
}

fn b_file() -> FmuFile {
    file("TsdBridge.fmu", &contract("modelDescription.xml"))
}

fn files(processor_xml: &str) -> (FmuFile, FmuFile) {
    (b_file(), file("TsdProcessor.fmu", processor_xml))
}

/// (component, parameter) -> (type, value) of every binding.
fn bindings(text: &str) -> Vec<(String, String, String, String)> {
    let doc = roxmltree::Document::parse(text).unwrap();
    let mut out = Vec::new();
    for c in doc.descendants().filter(|n| n.has_tag_name("Component")) {
        for p in c.descendants().filter(|n| n.has_tag_name("Parameter")) {
            let v = p.first_element_child().unwrap();
            out.push((
                c.attribute("name").unwrap().to_string(),
                p.attribute("name").unwrap().to_string(),
                v.tag_name().name().to_string(),
                v.attribute("value").unwrap().to_string(),
            ));
        }
    }
    out
}

#[test]
fn three_sensor_f32_crossing() {
    let (b, p) = files(&processor_xml());
    let params = Params {
        sensors: SensorLayout::Three,
        damage: 0.3,
        ..Params::default()
    };
    let text = ssd(&b, &p, &params, FilterVariant::F32).unwrap();
    let doc = roxmltree::Document::parse(&text).unwrap();
    let connections: Vec<(&str, &str, &str, &str)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("Connection"))
        .map(|n| {
            (
                n.attribute("startElement").unwrap(),
                n.attribute("startConnector").unwrap(),
                n.attribute("endElement").unwrap(),
                n.attribute("endConnector").unwrap(),
            )
        })
        .collect();
    let names = [
        "h1_counts",
        "h2_counts",
        "h3_counts",
        "h4_counts",
        "h5_counts",
        "pitch_counts",
        "odometer_counts",
    ];
    assert_eq!(
        connections,
        names
            .iter()
            .map(|n| ("bridge", *n, "processor", *n))
            .collect::<Vec<_>>()
    );
    let b = bindings(&text);
    let has = |c: &str, n: &str, t: &str, v: &str| {
        assert!(
            b.contains(&(c.into(), n.into(), t.into(), v.into())),
            "{c}.{n} = {t} {v} missing"
        )
    };
    has("bridge", "sensors", "Integer", "3");
    has("bridge", "damage", "Real", "0.3");
    has("bridge", "road", "String", "iso");
    has("processor", "sensor_count", "Integer", "3");
    has("processor", "sensor_spacing_m", "Real", "2");
    has("processor", "shift_mode", "String", "distance");
    has("processor", "filter", "String", "f32");
    // 0.1 + 0.2 written so it reads back exactly.
    let text = ssd(
        &b_file(),
        &p,
        &Params {
            damage: 0.1 + 0.2,
            ..Params::default()
        },
        FilterVariant::Q31,
    )
    .unwrap();
    assert!(
        text.contains(r#"<ssv:Parameter name="damage"><ssv:Real value="0.30000000000000004"/>"#)
    );
    assert!(text.contains(r#"<ssd:DefaultExperiment startTime="0" stopTime="6.2"/>"#));
}

#[test]
fn an_input_the_bridge_lacks_is_named() {
    let xml = processor_xml().replace("name=\"h3_counts\"", "name=\"h3_count\"");
    let (b, p) = files(&xml);
    let e = ssd(&b, &p, &Params::default(), FilterVariant::Q31)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("processor input h3_count (Integer) cannot be connected")
            && e.contains("no output of that name"),
        "{e}"
    );
}

#[test]
fn fmus_given_the_wrong_way_round_are_named_as_swapped() {
    use harness_core::coupling::check_roles;
    use std::path::Path;
    let (b, p) = files(&processor_xml());
    let (bp, pp) = (
        Path::new("a/TsdBridge.fmu"),
        Path::new("b/TsdProcessor.fmu"),
    );
    let (bmd, pmd) = (&b.model_description, &p.model_description);
    check_roles(bp, bmd, pp, pmd).unwrap();
    let e = check_roles(pp, pmd, bp, bmd).unwrap_err();
    // The fields as a binary spells them (tsd: `--bridge`), and as the library writes them.
    let line = e.render(&|f| format!("--{f}"));
    assert_eq!(e.exit_code(), 2);
    assert_eq!(
        line,
        "--bridge b/TsdProcessor.fmu and --processor a/TsdBridge.fmu are swapped: \
         b/TsdProcessor.fmu is the processor FMU (TsdProcessor), a/TsdBridge.fmu the bridge FMU \
         (TsdBridge); give --bridge a/TsdBridge.fmu --processor b/TsdProcessor.fmu"
    );
    assert!(e
        .to_string()
        .starts_with("`bridge` b/TsdProcessor.fmu and `processor` a/TsdBridge.fmu are swapped"));
    let both = check_roles(bp, bmd, bp, bmd).unwrap_err().to_string();
    assert!(both.contains("both the bridge FMU"), "{both}");
}

/// A bridge "FMU" that is a zip of its model description only.
fn zipped_bridge() -> FmuFile {
    use std::io::Write;
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    zip.start_file(
        "modelDescription.xml",
        zip::write::SimpleFileOptions::default(),
    )
    .unwrap();
    zip.write_all(contract("modelDescription.xml").as_bytes())
        .unwrap();
    FmuFile {
        bytes: zip.finish().unwrap().into_inner(),
        ..b_file()
    }
}

fn profile(dir: &std::path::Path, name: &str, from: f64, to: f64) -> std::path::PathBuf {
    let mut text = String::from("x,elevation\n");
    let n = ((to - from) / 0.5).round() as usize;
    for i in 0..=n {
        let x = from + (to - from) * i as f64 / n as f64;
        text.push_str(&format!("{x},{}\n", 1e-3 * (0.3 * x).sin()));
    }
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_road_file_is_packed_into_the_bridge_fmu_and_named_relative_to_its_resources() {
    use fmu::model::RoadKind;
    use harness_core::ssp::with_road;
    use std::io::Read;
    let dir = tempfile::tempdir().unwrap();
    let path = profile(dir.path(), "measured.csv", -120.0, 40.0);
    let params = Params {
        road: RoadKind::File(path.clone()),
        ..Params::default()
    };
    let (bridge, packaged) = with_road(zipped_bridge(), &params).unwrap();
    assert_eq!(packaged.road, RoadKind::File("measured.csv".into()));
    let mut zip = zip::ZipArchive::new(std::io::Cursor::new(&bridge.bytes)).unwrap();
    let mut inside = Vec::new();
    zip.by_name("resources/measured.csv")
        .unwrap()
        .read_to_end(&mut inside)
        .unwrap();
    assert_eq!(inside, std::fs::read(&path).unwrap());
    assert!(zip.by_name("modelDescription.xml").is_ok());
    // The SSD binds the relative name: no path of this machine.
    let (_, p) = files(&processor_xml());
    let text = ssd(&bridge, &p, &packaged, FilterVariant::Q31).unwrap();
    assert!(
        text.contains(r#"<ssv:Parameter name="road"><ssv:String value="file:measured.csv"/>"#),
        "{text}"
    );
    assert!(!text.contains(dir.path().to_str().unwrap()));
    // A file that does not cover the crossing is refused before anything is written.
    let short = profile(dir.path(), "short.csv", -50.0, 40.0);
    let e = with_road(
        zipped_bridge(),
        &Params {
            road: RoadKind::File(short),
            ..Params::default()
        },
    )
    .err()
    .unwrap();
    assert_eq!(e.exit_code(), 2);
    assert!(e.to_string().contains("covers x = -50 .. 40 m"), "{e}");
}
