//! Byte format of a serialized [`Model`] (the model part of `fmi2SerializeFMUstate`),
//! little-endian:
//!
//! ```text
//! magic "TSDPROC1" | 13 Config fields as f64 (ConfigField order) | filter u8 | indicators u8
//! | 7 inputs i32 | run flag u8, then: frames u32, last Output (seq, status, travelled u32;
//!   raw, fixed i32 x 3; float f32 x 3; indicator_lsb_m, odometer_resolution_m f64),
//!   firmware_core::state bytes (STATE_BYTES)
//! | checksum u64: FNV-1a of everything before it
//! ```
//!
//! Decoding trusts nothing: the checksum, the parameters (single-value ranges and
//! cross-field validity) and the processor state's own header are checked, every error
//! names the offset or the value.

use crate::model::Model;
use crate::parameters::{Parameters, ALL_INDICATORS};
use crate::run::{Inputs, Run, INPUTS};
use crate::variables::{variables, Access};
use firmware_core::hash::{fnv1a, FNV_OFFSET};
use firmware_core::state::STATE_BYTES;
use firmware_core::FilterVariant;
use firmware_core::{ConfigField, Output};

const MAGIC: &[u8; 8] = b"TSDPROC1";

/// Serializes a model.
pub fn encode(m: &Model) -> Vec<u8> {
    let mut out = Vec::with_capacity(STATE_BYTES + 256);
    out.extend_from_slice(MAGIC);
    for f in ConfigField::ALL {
        out.extend_from_slice(&m.params.config.field_value(f).to_le_bytes());
    }
    out.push(m.params.filter as u8);
    out.push(m.params.indicators);
    for v in m.inputs.0 {
        out.extend_from_slice(&v.to_le_bytes());
    }
    match &m.run {
        None => out.push(0),
        Some(run) => {
            out.push(1);
            out.extend_from_slice(&run.frames.to_le_bytes());
            let o = &run.output;
            for v in [o.seq, o.status, o.travelled_counts] {
                out.extend_from_slice(&v.to_le_bytes());
            }
            for v in o.raw_q14.iter().chain(&o.filtered_fixed_q14) {
                out.extend_from_slice(&v.to_le_bytes());
            }
            for v in o.filtered_float_m {
                out.extend_from_slice(&v.to_bits().to_le_bytes());
            }
            out.extend_from_slice(&o.indicator_lsb_m.to_le_bytes());
            out.extend_from_slice(&o.odometer_resolution_m.to_le_bytes());
            let mut bytes = [0u8; STATE_BYTES];
            run.processor.save_state(&mut bytes);
            out.extend_from_slice(&bytes);
        }
    }
    let sum = fnv1a(FNV_OFFSET, &out);
    out.extend_from_slice(&sum.to_le_bytes());
    out
}

/// Reads what [`encode`] wrote.
pub fn decode(bytes: &[u8]) -> Result<Model, String> {
    if bytes.len() < MAGIC.len() + 8 {
        return Err(format!(
            "serialized state of {} bytes is too short for a TsdProcessor state",
            bytes.len()
        ));
    }
    let (body, sum) = bytes.split_at(bytes.len() - 8);
    if fnv1a(FNV_OFFSET, body).to_le_bytes() != sum {
        return Err("serialized state is corrupted (checksum mismatch)".into());
    }
    let mut r = Reader {
        bytes: body,
        pos: 0,
    };
    if r.take(8)? != MAGIC {
        return Err("not a TsdProcessor state (bad magic at offset 0)".into());
    }
    let mut params = Parameters::default();
    for f in ConfigField::ALL {
        let at = r.pos;
        let v = r.f64()?;
        // The setters' single-value checks (shift_mode is a String variable: 0 or 1 here).
        let var = variables()
            .iter()
            .find(|v| v.name == f.name())
            .expect("every field is a variable");
        match var.access {
            Access::RealField(_) | Access::IntField(_) => var.check(v),
            _ => Ok(()),
        }
        .map_err(|e| format!("serialized state, offset {at}: {e}"))?;
        params.config.set_field_value(f, v);
    }
    let at = r.pos;
    params.filter = match r.u8()? {
        0 => FilterVariant::Q31,
        1 => FilterVariant::F32,
        v => {
            return Err(format!(
                "serialized state, offset {at}: filter tag {v} (0 or 1)"
            ))
        }
    };
    let at = r.pos;
    params.indicators = r.u8()?;
    if params.indicators == 0 || params.indicators & !ALL_INDICATORS != 0 {
        return Err(format!(
            "serialized state, offset {at}: indicator mask {} (1..={ALL_INDICATORS})",
            params.indicators
        ));
    }
    params
        .validate()
        .map_err(|e| format!("serialized state: {e}"))?;
    let mut inputs = Inputs::default();
    for v in inputs.0.iter_mut().take(INPUTS) {
        *v = r.i32()?;
    }
    let at = r.pos;
    let run = match r.u8()? {
        0 => None,
        1 => {
            let mut run = Run::new(&params).map_err(|e| format!("serialized state: {e}"))?;
            run.frames = r.u32()?;
            let mut o = Output {
                seq: r.u32()?,
                status: r.u32()?,
                travelled_counts: r.u32()?,
                ..Output::default()
            };
            for v in o.raw_q14.iter_mut().chain(o.filtered_fixed_q14.iter_mut()) {
                *v = r.i32()?;
            }
            for v in &mut o.filtered_float_m {
                *v = f32::from_bits(r.u32()?);
            }
            o.indicator_lsb_m = r.f64()?;
            o.odometer_resolution_m = r.f64()?;
            run.output = o;
            let at = r.pos;
            let state: [u8; STATE_BYTES] = r.take(STATE_BYTES)?.try_into().expect("length");
            run.processor
                .load_state(&state)
                .map_err(|e| format!("serialized state, offset {at}: {e}"))?;
            Some(run)
        }
        v => {
            return Err(format!(
                "serialized state, offset {at}: run flag {v} (0 or 1)"
            ))
        }
    };
    if r.pos != body.len() {
        return Err(format!(
            "serialized state has {} unexpected bytes after offset {}",
            body.len() - r.pos,
            r.pos
        ));
    }
    Ok(Model {
        params,
        inputs,
        run,
    })
}

struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.pos.checked_add(n).filter(|&e| e <= self.bytes.len());
        match end {
            Some(end) => {
                let s = &self.bytes[self.pos..end];
                self.pos = end;
                Ok(s)
            }
            None => Err(format!(
                "serialized state ends at offset {} ({} more bytes expected)",
                self.bytes.len(),
                self.pos + n - self.bytes.len()
            )),
        }
    }
    fn u8(&mut self) -> Result<u8, String> {
        Ok(self.take(1)?[0])
    }
    fn u32(&mut self) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().expect("4")))
    }
    fn i32(&mut self) -> Result<i32, String> {
        Ok(self.u32()? as i32)
    }
    fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().expect("8")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn running_model() -> Model {
        let mut m = Model::default();
        m.params.set_filter("f32").unwrap();
        m.initialize().unwrap();
        for k in 0..300i32 {
            m.inputs = Inputs([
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

    #[test]
    fn decode_inverts_encode_and_the_run_continues_identically() {
        for m in [Model::default(), running_model()] {
            let bytes = encode(&m);
            let mut back = decode(&bytes).unwrap();
            assert_eq!(back.params, m.params);
            assert_eq!(back.inputs, m.inputs);
            assert_eq!(encode(&back), bytes);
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
                    m.inputs = inputs;
                    back.inputs = inputs;
                    m.step(0.001).unwrap();
                    back.step(0.001).unwrap();
                    assert_eq!(
                        m.run.as_ref().unwrap().output(),
                        back.run.as_ref().unwrap().output()
                    );
                }
            }
        }
    }

    #[test]
    fn corrupt_or_truncated_bytes_are_errors() {
        let bytes = encode(&running_model());
        let mut bad = bytes.clone();
        bad[100] ^= 1;
        assert!(decode(&bad).unwrap_err().contains("checksum"));
        assert!(decode(&bytes[..4]).unwrap_err().contains("too short"));
        // A well-formed state (valid checksum) with a bad parameter names it.
        let mut m = Model::default();
        m.params.config.sensor_spacing_m = 0.0;
        assert!(decode(&encode(&m))
            .unwrap_err()
            .contains("sensor_spacing_m = 0"));
    }
}
