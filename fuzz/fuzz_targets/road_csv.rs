//! The road-profile CSV parser: never panics; what it accepts is a usable table.
#![no_main]
use fmu::model::road::csv;
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match csv::parse(Path::new("fuzz.csv"), text) {
        Ok(table) => {
            assert!(table.x.len() >= 2, "fewer than 2 samples accepted");
            assert!(!table.tracks.is_empty(), "no elevation column accepted");
            assert!(table.x.windows(2).all(|w| w[0] < w[1]), "x not increasing");
            assert!(table.x.iter().all(|x| x.is_finite()));
            for t in &table.tracks {
                assert_eq!(t.len(), table.x.len(), "ragged track");
                assert!(t.iter().all(|h| h.is_finite()));
            }
        }
        Err(e) => {
            let message = e.to_string();
            assert!(
                message.contains("fuzz.csv"),
                "error does not name the file: {message}"
            );
        }
    }
});
