//! The importer's modelDescription.xml reader: never panics; what it accepts can be queried.
#![no_main]
use fmi2::import::{BaseType, ModelDescription};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(xml) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(md) = ModelDescription::parse(xml) {
        for name in ["w_mid", "road", "elements", "", "\u{0}"] {
            let _ = md.variable(name);
            for ty in [BaseType::Real, BaseType::Integer, BaseType::String] {
                let _ = md.require(name, ty);
            }
        }
        let _ = format!("{md:?}");
    }
});
