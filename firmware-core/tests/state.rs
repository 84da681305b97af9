//! `Processor::save_state` / `load_state`: a processor resumed from a saved state is the
//! same processor (every field, by its `Debug` text, which prints f32 exactly) and outputs
//! bit for bit what the original does, at any point of a run (warming up, steady, across
//! dropouts and invalid frames), in both layouts, both shift modes, with channel selections.
use firmware_core::frame::SENSOR_INVALID;
use firmware_core::state::{StateError, STATE_BYTES};
use firmware_core::synthetic::Scenario;
use firmware_core::{Channels, Config, FilterVariant, Frame, Indicator, Processor, ShiftMode};

/// A crossing with some frames dropped and one invalid, so the state holds every kind of
/// history.
fn frames(sensor_count: usize) -> Vec<Frame> {
    let s = Scenario {
        sensor_count,
        spacing_m: if sensor_count == 3 { 2.0 } else { 1.0 },
        frames: 1500,
        ..Scenario::paper_crossing()
    };
    let mut f = s.frames();
    f.retain(|f| !(700..703).contains(&f.seq));
    f[900].h_counts[1] = SENSOR_INVALID;
    f
}

fn configs() -> Vec<(Config, Channels)> {
    let fixed = |c: Config| Config {
        shift_mode: ShiftMode::FixedFrames as u32,
        ..c
    };
    vec![
        (Config::five_sensor(), Channels::ALL),
        (Config::three_sensor(), Channels::ALL),
        (fixed(Config::five_sensor()), Channels::ALL),
        (
            Config::five_sensor(),
            Channels::new(&[FilterVariant::F32], &[Indicator::CurvatureNoPitch]),
        ),
    ]
}

#[test]
fn a_resumed_processor_continues_bit_for_bit() {
    for (config, channels) in configs() {
        let frames = frames(config.sensor_count as usize);
        for cut in [0, 1, 30, 400, 702, 901, 1400] {
            let mut p = Processor::with_channels(&config, channels).unwrap();
            for f in &frames[..cut] {
                p.push(f);
            }
            let mut bytes = [0u8; STATE_BYTES];
            p.save_state(&mut bytes);
            // Loaded into a processor that has run a different history.
            let mut q = Processor::with_channels(&config, channels).unwrap();
            for f in &frames[..cut / 2] {
                q.push(f);
            }
            q.load_state(&bytes).unwrap();
            assert_eq!(format!("{q:?}"), format!("{p:?}"), "{config:?} cut {cut}");
            for f in &frames[cut..] {
                assert_eq!(p.push(f), q.push(f), "{config:?} cut {cut}, seq {}", f.seq);
            }
        }
    }
}

#[test]
fn a_state_of_another_geometry_or_garbage_is_refused_and_changes_nothing() {
    let five = Processor::new(&Config::five_sensor()).unwrap();
    let mut bytes = [0u8; STATE_BYTES];
    five.save_state(&mut bytes);
    let mut three = Processor::new(&Config::three_sensor()).unwrap();
    let before = format!("{three:?}");
    assert_eq!(three.load_state(&bytes), Err(StateError::Configuration));
    assert_eq!(format!("{three:?}"), before);

    let mut p = Processor::new(&Config::five_sensor()).unwrap();
    let mut bad = bytes;
    bad[0] = b'X';
    assert_eq!(p.load_state(&bad), Err(StateError::Magic));
    let mut bad = bytes;
    bad[4] = 2; // the `started` flag
    assert_eq!(p.load_state(&bad), Err(StateError::Flag));
    assert!(p.load_state(&bytes).is_ok());
}
