//! What one crossing of a study grid costs once its noiseless physics is cached: a 5-sensor
//! crossing (paper defaults, 20 m/s, noise 1 um) gets its noise, runs through both layouts'
//! campaign processors and is compared with its reference, as `harness_core::campaign` does;
//! also the two processors alone. Minimum over repetitions (µs), in-process engine.
//!
//! `cargo run --release -p harness-core --example grid_crossing_cost`

use firmware_core::{Frame, Indicator, Processor};
use fmu::model::{Noise, Params, SensorLayout};
use harness_core::clean::CleanCrossings;
use harness_core::engine::Engine;
use harness_core::processing::{self, firmware_config, Comparer, Stage, CAMPAIGN_CHANNELS};
use std::time::Instant;

fn min_us(reps: usize, mut f: impl FnMut(usize)) -> f64 {
    (0..reps)
        .map(|r| {
            let t = Instant::now();
            f(r);
            t.elapsed().as_secs_f64() * 1e6
        })
        .skip(3)
        .fold(f64::INFINITY, f64::min)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut runner = Engine::InProcess.runner("cost")?;
    let clean = CleanCrossings::default();
    let base = Params {
        noise: Noise::Std(1e-6),
        seed: 7,
        ..Params::default()
    };
    let three = Params {
        sensors: SensorLayout::Three,
        ..base.clone()
    };
    let delay = processing::filter_group_delay_samples().round() as usize;
    let (r5, r3) = processing::process_crossing_both_layouts_clean(&mut runner, &clean, &base)?;
    let series = |t: &processing::Trace| -> Vec<processing::PositionSeries> {
        Indicator::ALL
            .iter()
            .map(|&i| {
                t.series(i, Stage::Filtered, delay)
                    .within(0.0, t.params.span)
            })
            .collect()
    };
    let (s5, s3) = (series(&r5), series(&r3));
    let frames = r5.x_front.len();
    let mut rms = 0.0;
    let crossing = min_us(60, |r| {
        let p = Params {
            seed: 100 + (r % 3) as u64,
            damage: 0.1,
            ..base.clone()
        };
        let q = Params {
            sensors: SensorLayout::Three,
            ..p.clone()
        };
        let mut c5: Vec<Comparer> = (0..3)
            .map(|i| Comparer::new(&p, &s5[i], Indicator::ALL[i]))
            .collect();
        let mut c3: Vec<Comparer> = (0..2)
            .map(|i| Comparer::new(&q, &s3[i], Indicator::ALL[i]))
            .collect();
        processing::stream_both_layouts_clean(
            &mut runner,
            &clean,
            &p,
            &mut |k, o, _| c5.iter_mut().for_each(|c| c.push(k, o)),
            &mut |k, o, _| c3.iter_mut().for_each(|c| c.push(k, o)),
        )
        .expect("the crossing runs");
        rms += c5
            .into_iter()
            .chain(c3)
            .map(|c| c.finish().map_or(0.0, |c| c.rms))
            .sum::<f64>();
    });
    let reference = min_us(30, |r| {
        let p = Params {
            seed: 100 + (r % 3) as u64,
            ..base.clone()
        };
        let (a, b) = processing::process_crossing_both_layouts_clean(&mut runner, &clean, &p)
            .expect("the crossing runs");
        rms += series(&a).len() as f64 + series(&b).len() as f64;
    });
    let record: Vec<Frame> = fmu::model::Simulation::run(base.clone())?
        .iter()
        .enumerate()
        .map(|(k, o)| processing::frame_of(k as u32, o))
        .collect();
    let (c5, c3) = (firmware_config(&base), firmware_config(&three));
    let mut acc = 0i64;
    let firmware = min_us(60, |_| {
        let mut p5 = Processor::with_channels(&c5, CAMPAIGN_CHANNELS).expect("config");
        let mut p3 = Processor::with_channels(&c3, CAMPAIGN_CHANNELS).expect("config");
        for f in &record {
            acc += p5.push_ref(f).filtered_fixed_q14[2] as i64;
            acc += p3
                .push_ref(&processing::three_sensor_frame(f))
                .filtered_fixed_q14[1] as i64;
        }
    });
    println!("{frames} frames, both layouts, warm cache (min over repetitions):");
    println!("  a compared crossing (noise, 2 processors, 5 comparisons): {crossing:.0} us");
    println!("  a reference crossing (noise, 2 processors, 6 series kept):  {reference:.0} us");
    println!("  the 2 Q31 processors alone:                                {firmware:.0} us");
    println!("  (checksums {rms:e} {acc})");
    Ok(())
}
