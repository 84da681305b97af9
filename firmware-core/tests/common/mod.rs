//! Shared helpers of the integration tests.
#![allow(dead_code)]
use firmware_core::synthetic::Scenario;
use firmware_core::{Config, Frame, Output, Processor};

pub fn config_for(sensor_count: usize) -> Config {
    if sensor_count == 3 {
        Config::three_sensor()
    } else {
        Config::five_sensor()
    }
}

pub fn run(config: &Config, frames: &[Frame]) -> Vec<Output> {
    let mut p = Processor::new(config).unwrap();
    frames.iter().map(|f| p.push(f)).collect()
}

/// Road + bounce (no pitch, bridge, noise), components quantised: the indicators must be
/// exactly 0 at constant speed.
pub fn exact_scenario(sensor_count: usize) -> Scenario {
    Scenario {
        sensor_count,
        spacing_m: if sensor_count == 3 { 2.0 } else { 1.0 },
        pitch_rad: 0.0,
        bridge: false,
        damage: 0.0,
        noise_m: 0.0,
        pitch_noise_rad: 0.0,
        quantise_components: true,
        ..Scenario::paper_crossing()
    }
}
