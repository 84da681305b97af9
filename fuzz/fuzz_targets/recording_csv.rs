//! The recording reader (a CSV from the field): never panics; what it yields is a recording
//! firmware-core can take; an error is one line naming the file; its buffers stay bounded.
#![no_main]
use harness_core::recording::format::Reader;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // The first byte is the longest gap accepted; the rest is the file.
    let Some((&gap, text)) = data.split_first() else {
        return;
    };
    let max_gap = u32::from(gap % 16);
    let reader = match Reader::new("fuzz.csv", text) {
        Ok(r) => r.max_gap_frames(max_gap),
        Err(e) => return check_error(&e.to_string()),
    };
    let info = reader.info().clone();
    assert!(info.sensors == 3 || info.sensors == 5, "{info:?}");
    assert!(info.period_s.is_finite() && info.period_s > 0.0, "{info:?}");
    let mut reader = reader;
    let mut previous: Option<harness_core::recording::Sample> = None;
    for s in reader.by_ref() {
        let s = match s {
            Ok(s) => s,
            Err(e) => return check_error(&e.to_string()),
        };
        assert!(s.time_s.is_finite() && s.distance_m.is_finite() && s.pitch_rad.is_finite());
        assert!(s.h_m.iter().all(|h| h.is_finite()));
        assert!(s.h_m[info.sensors..].iter().all(|&h| h == 0.0));
        if let Some(p) = previous {
            assert!(s.seq > p.seq, "frame numbers must increase");
            assert!(s.seq - p.seq <= max_gap + 1, "a gap beyond the limit accepted");
            assert!(s.time_s > p.time_s, "time must increase");
            assert!(s.distance_m >= p.distance_m, "the odometer decreased");
        } else {
            assert_eq!(s.seq, 0);
        }
        previous = Some(s);
    }
    assert!(reader.buffer_bytes() < 1 << 20, "{}", reader.buffer_bytes());
});

fn check_error(message: &str) {
    assert!(
        message.starts_with("fuzz.csv: "),
        "error does not name the file: {message}"
    );
    assert!(!message.contains('\n'), "error on more than one line: {message}");
}
