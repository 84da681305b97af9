//! The commands: each turns its options into the libraries' settings and makes one call.

use crate::cli::{
    CampaignArgs, CompareArgs, CosimArgs, DetectabilityArgs, FirmwareArgs, MergeArgs, PaperArgs,
    ProcessArgs, SimulateArgs, SspArgs,
};
use fmu::model::{Noise, Params};
use harness_core::campaign::{self, CampaignJob, Condition, Grid};
use harness_core::engine::{self, Engine};
use harness_core::recording::{self, process::FirmwareOptions, route::Bridge};
use harness_core::{cosim, crossing_csv, output, ssp, HarnessError};
use studies::detectability;
use studies::paper::{NoiseBlock, Study, PAPER_NOISE_STD_M, PAPER_SNR_DB};
use studies::recordings;

/// `tsd simulate`.
pub fn simulate(args: &SimulateArgs) -> Result<(), HarnessError> {
    let params = args.model.apply(&Params::default());
    engine::validate(&params)?;
    let engine = Engine::load(&args.engine.request().resolve()?)?;
    if let Some(path) = &args.recording {
        let odometer = recording::Odometer {
            offset_m: args.odometer_offset,
            scale: args.odometer_scale,
        };
        eprintln!(
            "{}",
            recording::write_simulated_with(&engine, &params, odometer, path)?
        );
        return Ok(());
    }
    let processed = args.processed.then_some(args.filter);
    output::to_out_or_stdout(args.out.as_deref(), |out| {
        crossing_csv::write_csv(&engine, &params, processed, out)
    })?;
    wrote("simulate", args.out.as_deref());
    Ok(())
}

/// The one line a command that wrote `--out` ends with (nothing for stdout).
fn wrote(command: &str, out: Option<&std::path::Path>) {
    if let Some(path) = out {
        eprintln!("tsd {command}: wrote {}", path.display());
    }
}

/// The firmware options of `tsd process` / `tsd compare`.
fn firmware_options(a: &FirmwareArgs) -> FirmwareOptions {
    FirmwareOptions {
        sensor_resolution_m: a.sensor_resolution,
        pitch_resolution_rad: a.pitch_resolution,
        odometer_resolution_m: a.odometer_resolution,
        speed_max_m_s: a.speed_max,
        max_gap_frames: a.max_gap_frames,
        ..FirmwareOptions::with_spacing(a.sensor_spacing)
    }
}

/// `tsd process`.
pub fn process(a: &ProcessArgs) -> Result<(), HarnessError> {
    let job = recordings::ProcessJob {
        recording: a.recording.clone(),
        options: FirmwareOptions {
            odometer_scale: a.odometer_scale,
            ..firmware_options(&a.firmware)
        },
        filter: a.filter,
        frames: a.frames.clone(),
        out: a.out.clone(),
    };
    recordings::process(&job)?;
    eprintln!("tsd process: wrote {}", a.out.display());
    Ok(())
}

/// `tsd compare`.
pub fn compare(a: &CompareArgs) -> Result<(), HarnessError> {
    let bridges = match (&a.bridges, a.bridge_start, a.bridge_length) {
        (Some(file), _, _) => recording::route::read(file)?,
        (None, Some(start_m), Some(length_m)) => {
            let b = Bridge {
                name: "bridge".into(),
                start_m,
                length_m,
            };
            b.validate("--bridge-start", "--bridge-length")?;
            vec![b]
        }
        _ => {
            return Err(HarnessError::Usage(
                "--bridge-start and --bridge-length, or --bridges FILE.csv, are needed".into(),
            ))
        }
    };
    let job = recordings::CompareJob {
        baselines: a.baseline.clone(),
        crossings: a.crossing.clone(),
        reference: a.reference.clone(),
        options: firmware_options(&a.firmware),
        filter: a.filter,
        bridges,
        out: a.out.clone(),
    };
    recordings::compare(&job)?;
    eprintln!("tsd compare: wrote {}", a.out.display());
    Ok(())
}

/// `tsd cosim`.
pub fn cosim(args: &CosimArgs) -> Result<(), HarnessError> {
    let params = args.chain.model.apply(&Params::default());
    engine::validate(&params)?;
    let (bridge, processor) = cosim::load_chain(&args.chain.bridge, &args.chain.processor)?;
    output::to_out_or_stdout(args.out.as_deref(), |out| {
        cosim::write_csv(&bridge, &processor, &params, args.chain.filter, out)
    })?;
    wrote("cosim", args.out.as_deref());
    Ok(())
}

/// `tsd ssp`.
pub fn ssp(args: &SspArgs) -> Result<(), HarnessError> {
    let params = args.chain.model.apply(&Params::default());
    engine::validate(&params)?;
    ssp::write(
        &args.chain.bridge,
        &args.chain.processor,
        &params,
        args.chain.filter,
        &args.out,
    )?;
    eprintln!("tsd ssp: wrote {}", args.out.display());
    Ok(())
}

/// `tsd paper`.
pub fn paper(a: &PaperArgs) -> Result<(), HarnessError> {
    studies::paper::run(&study(a), &a.engine.request(), &a.out)
}

/// The paper study of `tsd paper`'s options.
pub fn study(a: &PaperArgs) -> Study {
    let pick = |(full, quick): (usize, usize)| if a.quick { quick } else { full };
    let runs = a.runs.unwrap_or(pick(studies::paper::RUNS));
    let mc_runs = a.mc_runs.unwrap_or(pick(studies::paper::MC_RUNS));
    Study {
        runs,
        mc_runs,
        seed: a.seed,
        blocks: vec![
            NoiseBlock::snr(a.snr),
            NoiseBlock::std(a.noise_std.unwrap_or(PAPER_NOISE_STD_M)),
        ],
        threads: campaign::thread_count(a.threads),
        quiet: a.quiet,
        quick: a.quick,
        detectability: a.detectability.clone(),
    }
}

/// `tsd campaign`.
pub fn campaign(a: &CampaignArgs) -> Result<(), HarnessError> {
    campaign::run_campaign(&CampaignJob {
        grid: grid(a),
        engine: a.engine.request(),
        out: a.out.clone(),
        shard: a.shard,
        threads: campaign::thread_count(a.threads),
        quiet: a.quiet,
        restart: a.restart,
    })?;
    if !a.quiet {
        wrote("campaign", a.out.as_deref());
    }
    Ok(())
}

/// `tsd merge`.
pub fn merge(a: &MergeArgs) -> Result<(), HarnessError> {
    campaign::merge_files(&a.inputs, a.out.as_deref())?;
    wrote("merge", a.out.as_deref());
    Ok(())
}

/// `tsd detectability`.
pub fn detectability(a: &DetectabilityArgs) -> Result<(), HarnessError> {
    detectability::run(&detectability::Job {
        settings: detectability_settings(a)?,
        engine: a.engine.request(),
        out: a.out.clone(),
        from: a.from.clone(),
        shard: a.shard,
        threads: campaign::thread_count(a.threads),
        quiet: a.quiet,
    })
}

/// The settings of `tsd detectability`'s options (lists checked: non-empty, increasing,
/// in range).
fn detectability_settings(a: &DetectabilityArgs) -> Result<detectability::Settings, HarnessError> {
    let mut s = if a.quick {
        detectability::Settings::quick()
    } else {
        detectability::Settings::full()
    };
    if let Some(d) = &a.damage {
        s.damage = d.0.clone();
    }
    if let Some(n) = &a.noise_std {
        s.noise_std = n.0.clone();
    }
    if let Some(v) = &a.speeds {
        s.speeds = v.0.clone();
    }
    if let Some(v) = &a.crack_positions {
        s.crack_positions = v.0.clone();
    }
    if let Some(v) = &a.youngs_sigma {
        s.youngs_sigma = v.0.clone();
    }
    if let Some(r) = a.runs {
        s.runs = r;
    }
    s.side_speed = a.side_speed;
    s.seed = a.seed;
    s.check()?;
    Ok(s)
}

/// The grid of `tsd campaign`'s options.
fn grid(a: &CampaignArgs) -> Grid {
    let base = Params {
        road_seed: a.road_seed.unwrap_or(a.seed) & 0x7FFF_FFFF,
        track: None,
        ..Params::default()
    };
    let mut conditions = Vec::new();
    for &sensors in &a.sensors.0 {
        for &speed in &a.speeds.0 {
            // The SNRs, then the absolute sigmas; SNR 75 dB when neither is given.
            let mut noises: Vec<Noise> = a
                .snr
                .iter()
                .flat_map(|l| l.0.iter().map(|snr| snr.map_or(Noise::None, Noise::SnrDb)))
                .collect();
            noises.extend(
                a.noise_std
                    .iter()
                    .flat_map(|l| l.0.iter().map(|&s| Noise::Std(s))),
            );
            if noises.is_empty() {
                noises.push(Noise::SnrDb(PAPER_SNR_DB));
            }
            for noise in noises {
                conditions.push(Condition {
                    sensors,
                    speed,
                    noise,
                    ..Condition::default()
                });
            }
        }
    }
    Grid {
        base,
        conditions,
        damage: a.damage.0.clone(),
        runs: a.runs,
        seed: a.seed,
    }
}
