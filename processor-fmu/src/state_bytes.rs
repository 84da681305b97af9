//! The processor model's part of a serialized FMU state (`fmi2SerializeFMUstate`), written
//! with the layer's [`StateWriter`] inside the layer's frame ([`fmi2::state`]: magic, GUID,
//! phase, experiment, time, ..., SHA-256 checksum), little-endian:
//!
//! ```text
//! parameters (the layer's table codec, fmi2::variables::Table::encode_parameters): n u32,
//!   then per parameter (table order: the 13 Config fields, filter, indicators) type tag u8
//!   (0 Real f64, 1 Integer i32, 2 String u32 length + UTF-8) and value
//! | 7 inputs i32
//! | run flag u8, then: frames u32, last Output (seq, status, travelled u32; raw, fixed i32 x 3;
//!   float f32 bits u32 x 3; indicator_lsb_m, odometer_resolution_m f64),
//!   firmware_core::state bytes (STATE_BYTES, firmware-core's fixed-size run-time state)
//! ```
//!
//! Decoding trusts nothing: every parameter goes through its fmi2Set* check, then the
//! cross-field validity ([`crate::parameters::Parameters::validate`]); the processor state is
//! checked by firmware-core against the geometry the parameters give. Every error names the
//! offset or the value.

use crate::model::{ProcessorModel, Settings};
use crate::run::Run;
use crate::variables::VARIABLES;
use firmware_core::state::STATE_BYTES;
use firmware_core::Output;
use fmi2::{StateReader, StateWriter};

/// Writes a model.
pub fn encode(m: &ProcessorModel, out: &mut StateWriter) {
    VARIABLES.encode_parameters(&m.settings, out);
    for v in m.settings.inputs.0 {
        out.i32(v);
    }
    match &m.run {
        None => out.flag(false),
        Some(run) => {
            out.flag(true);
            out.u32(run.frames);
            let o = &run.output;
            for v in [o.seq, o.status, o.travelled_counts] {
                out.u32(v);
            }
            for &v in o.raw_q14.iter().chain(&o.filtered_fixed_q14) {
                out.i32(v);
            }
            for v in o.filtered_float_m {
                out.u32(v.to_bits());
            }
            out.f64(o.indicator_lsb_m);
            out.f64(o.odometer_resolution_m);
            let mut bytes = [0u8; STATE_BYTES];
            run.processor.save_state(&mut bytes);
            out.raw(&bytes);
        }
    }
}

/// Reads what [`encode`] wrote.
pub fn decode(r: &mut StateReader) -> Result<ProcessorModel, String> {
    let mut settings = Settings::default();
    VARIABLES.decode_parameters(r, &mut settings)?;
    settings
        .params
        .validate()
        .map_err(|e| format!("byte {}: parameters: {e}", r.offset()))?;
    for v in settings.inputs.0.iter_mut() {
        *v = r.i32("input")?;
    }
    let run = if r.flag("run")? {
        let mut run = Run::new(&settings.params).map_err(|e| format!("parameters: {e}"))?;
        run.frames = r.u32("frames")?;
        let mut o = Output {
            seq: r.u32("output seq")?,
            status: r.u32("output status")?,
            travelled_counts: r.u32("output travelled")?,
            ..Output::default()
        };
        for v in o.raw_q14.iter_mut().chain(o.filtered_fixed_q14.iter_mut()) {
            *v = r.i32("output indicator")?;
        }
        for v in &mut o.filtered_float_m {
            *v = f32::from_bits(r.u32("output indicator")?);
        }
        o.indicator_lsb_m = r.f64("output indicator_lsb_m")?;
        o.odometer_resolution_m = r.f64("output odometer_resolution_m")?;
        run.output = o;
        let at = r.offset();
        let state: [u8; STATE_BYTES] = r
            .take(STATE_BYTES, "processor state")?
            .try_into()
            .expect("length");
        run.processor
            .load_state(&state)
            .map_err(|e| format!("byte {at}: {e}"))?;
        Some(run)
    } else {
        None
    };
    Ok(ProcessorModel { settings, run })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::run::Inputs;

    fn running_model() -> ProcessorModel {
        let mut m = ProcessorModel::default();
        m.settings.params.set_filter("f32").unwrap();
        m.initialize().unwrap();
        for k in 0..300i32 {
            m.settings.inputs = Inputs([
                500_000 + k % 5,
                500_000,
                500_003,
                499_999,
                500_000,
                -k,
                k * 20_000,
            ]);
            m.step(0.002).unwrap();
        }
        m
    }

    fn bytes(m: &ProcessorModel) -> Vec<u8> {
        let mut w = StateWriter::default();
        encode(m, &mut w);
        w.into_bytes()
    }

    fn read(b: &[u8]) -> Result<ProcessorModel, String> {
        let mut r = StateReader::new(b);
        let m = decode(&mut r)?;
        assert_eq!(r.remaining(), 0);
        Ok(m)
    }

    #[test]
    fn decode_inverts_encode_and_the_run_continues_identically() {
        for m in [ProcessorModel::default(), running_model()] {
            let b = bytes(&m);
            let mut back = read(&b).unwrap();
            assert_eq!(back.settings, m.settings);
            assert_eq!(bytes(&back), b);
            let mut m = m;
            if m.run.is_some() {
                assert_eq!(format!("{:?}", back.run), format!("{:?}", m.run));
                for k in 0..200i32 {
                    let inputs = Inputs([
                        500_000 + k % 3,
                        500_010,
                        500_003,
                        499_999,
                        500_000,
                        k,
                        (300 + k) * 20_000,
                    ]);
                    m.settings.inputs = inputs;
                    back.settings.inputs = inputs;
                    m.step(0.001).unwrap();
                    back.step(0.001).unwrap();
                    assert_eq!(m.last_output(), back.last_output());
                }
            }
        }
    }

    #[test]
    fn bad_or_truncated_bytes_are_errors() {
        let good = bytes(&running_model());
        for n in [0, 4, 40, good.len() / 2, good.len() - 1] {
            assert!(read(&good[..n]).is_err(), "cut at {n}");
        }
        // A bad parameter names it; a bad cross-field combination gives firmware-core's
        // message; a bad flag or processor-state header is refused.
        let mut m = ProcessorModel::default();
        m.settings.params.config.sensor_spacing_m = 0.0;
        let e = read(&bytes(&m)).unwrap_err();
        assert!(e.contains("sensor_spacing_m = 0"), "{e}");
        let mut m = ProcessorModel::default();
        m.settings.params.config.sensor_spacing_m = 10.0;
        let e = read(&bytes(&m)).unwrap_err();
        assert!(e.contains("sensor_spacing_m * pitch_max_rad"), "{e}");
        let idle = bytes(&ProcessorModel::default());
        let mut flag = idle.clone();
        *flag.last_mut().unwrap() = 2;
        assert!(read(&flag).unwrap_err().contains("flag is 2"));
        let mut header = good.clone();
        let at = good.len() - STATE_BYTES;
        header[at] ^= 1;
        assert!(read(&header).is_err());
    }

    /// The committed fuzz seeds (`fuzz/examples/state_seeds.rs`, first byte the fuzz mode)
    /// are whole FMU states of this format.
    #[test]
    #[cfg_attr(miri, ignore)]
    fn the_fuzz_seeds_are_states_of_this_format() {
        use crate::fmi::TsdProcessorFmu;
        use fmi2::{Context, Logger, Model, Phase};
        let seeds = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../fuzz/seeds/processor_state_bytes/"
        );
        for (name, frames) in [
            ("instantiated", None),
            ("30_frames", Some(30)),
            ("300_frames", Some(300)),
        ] {
            let bytes = std::fs::read(format!("{seeds}{name}.bin")).unwrap();
            let logger = Logger::silent();
            let mut ctx = Context::detached(Phase::Instantiated, &logger);
            let current = TsdProcessorFmu::instantiate(&mut ctx)
                .map_err(|e| e.message)
                .unwrap();
            let s = fmi2::state::decode::<TsdProcessorFmu>(&bytes[1..], &current, &mut ctx)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!(s.model.run.as_ref().map(|r| r.frames()), frames, "{name}");
        }
    }
}
