//! The byte format of a serialized FMU state (`fmi2SerializeFMUstate`), little-endian:
//!
//! ```text
//! magic (8 bytes, Model::STATE_MAGIC) | GUID (38 bytes) | phase u32 | start_time f64
//! | stop flag u8, stop f64 | time f64 | the model's bytes (Model::encode_state)
//! | checksum: the first 8 bytes of SHA-256 of everything before it
//! ```
//!
//! The checksum rejects corrupted bytes before any value reaches the model; the GUID makes a
//! state readable only by the FMU (and version) that wrote it. Every malformed input is an
//! error naming the offset and what is wrong; nothing is trusted (lengths are checked before
//! use).

use crate::model::{Context, Experiment, Model};
use crate::state_machine::Phase;
use sha2::{Digest, Sha256};

/// What the layer stores in an FMU-state handle: the phase, experiment and time, and the
/// model's snapshot.
#[derive(Clone, Debug, PartialEq)]
pub struct Stored<S> {
    pub phase: Phase,
    pub experiment: Experiment,
    /// Communication time, s.
    pub time: f64,
    pub model: S,
}

/// Appends little-endian values (what [`Model::encode_state`] writes with).
#[derive(Default)]
pub struct StateWriter {
    bytes: Vec<u8>,
}

impl StateWriter {
    pub fn u8(&mut self, v: u8) {
        self.bytes.push(v);
    }
    pub fn u32(&mut self, v: u32) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    pub fn i32(&mut self, v: i32) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    pub fn f64(&mut self, v: f64) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    /// A flag byte (0 / 1) and the value (0.0 when absent).
    pub fn opt_f64(&mut self, v: Option<f64>) {
        self.u8(v.is_some() as u8);
        self.f64(v.unwrap_or(0.0));
    }
    /// A u32 length and the UTF-8 bytes.
    pub fn str(&mut self, s: &str) {
        self.u32(s.len() as u32);
        self.bytes.extend_from_slice(s.as_bytes());
    }
    /// A u64 length and the bytes.
    pub fn blob(&mut self, b: &[u8]) {
        self.u64(b.len() as u64);
        self.bytes.extend_from_slice(b);
    }
    /// The bytes as they are (no length).
    pub fn raw(&mut self, b: &[u8]) {
        self.bytes.extend_from_slice(b);
    }
    pub fn u128(&mut self, v: u128) {
        self.bytes.extend_from_slice(&v.to_le_bytes());
    }
    /// A flag byte (0 / 1).
    pub fn flag(&mut self, v: bool) {
        self.u8(v as u8);
    }
    /// Each value as f64, no length.
    pub fn f64s(&mut self, values: &[f64]) {
        values.iter().for_each(|&v| self.f64(v));
    }
    /// The bytes written so far.
    pub fn into_bytes(self) -> Vec<u8> {
        self.bytes
    }
}

/// Reads little-endian values; every error names the offset (from the start of the whole
/// serialized state) and `what` was being read.
pub struct StateReader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> StateReader<'a> {
    /// A reader of `bytes` from offset 0 (the layer reads a whole state with one; tests and
    /// tools read a model's part alone).
    pub fn new(bytes: &'a [u8]) -> Self {
        StateReader { bytes, at: 0 }
    }
    /// Offset of the next byte.
    pub fn offset(&self) -> usize {
        self.at
    }
    /// Bytes not read yet.
    pub fn remaining(&self) -> usize {
        self.bytes.len() - self.at
    }
    pub fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|e| *e <= self.bytes.len());
        match end {
            Some(end) => {
                let s = &self.bytes[self.at..end];
                self.at = end;
                Ok(s)
            }
            None => Err(format!(
                "truncated at byte {} reading {what} ({n} bytes, {} left)",
                self.at,
                self.bytes.len() - self.at
            )),
        }
    }
    fn array<const N: usize>(&mut self, what: &str) -> Result<[u8; N], String> {
        Ok(self.take(N, what)?.try_into().expect("N bytes"))
    }
    pub fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.take(1, what)?[0])
    }
    pub fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }
    pub fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }
    pub fn i32(&mut self, what: &str) -> Result<i32, String> {
        Ok(i32::from_le_bytes(self.array(what)?))
    }
    pub fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.array(what)?))
    }
    pub fn u128(&mut self, what: &str) -> Result<u128, String> {
        Ok(u128::from_le_bytes(self.array(what)?))
    }
    /// An f64 that must be finite.
    pub fn finite_f64(&mut self, what: &str) -> Result<f64, String> {
        let at = self.at;
        let v = self.f64(what)?;
        if v.is_finite() {
            Ok(v)
        } else {
            Err(format!("byte {at}: {what} is {v}, not finite"))
        }
    }
    /// `out.len()` values written by [`StateWriter::f64s`], each finite.
    pub fn finite_f64s(&mut self, out: &mut [f64], what: &str) -> Result<(), String> {
        out.iter_mut()
            .try_for_each(|v| self.finite_f64(what).map(|x| *v = x))
    }
    /// A flag byte that must be 0 or 1.
    pub fn flag(&mut self, what: &str) -> Result<bool, String> {
        match self.u8(what)? {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(format!(
                "byte {}: {what} flag is {b}, not 0 or 1",
                self.at - 1
            )),
        }
    }
    /// What [`StateWriter::opt_f64`] wrote.
    pub fn opt_f64(&mut self, what: &str) -> Result<Option<f64>, String> {
        let present = self.flag(what)?;
        let v = self.f64(what)?;
        Ok(present.then_some(v))
    }
    /// What [`StateWriter::str`] wrote; must be UTF-8.
    pub fn str(&mut self, what: &str) -> Result<&'a str, String> {
        let len = self.u32(what)? as usize;
        std::str::from_utf8(self.take(len, what)?).map_err(|_| format!("{what} is not UTF-8"))
    }
    /// What [`StateWriter::blob`] wrote.
    pub fn blob(&mut self, what: &str) -> Result<&'a [u8], String> {
        let len = self.u64(&format!("{what} length"))?;
        let len = usize::try_from(len).map_err(|_| format!("{what} length too large"))?;
        self.take(len, what)
    }
}

fn checksum(bytes: &[u8]) -> [u8; 8] {
    Sha256::digest(bytes)[..8].try_into().expect("8 bytes")
}

/// Serializes a stored state of model `M`.
pub fn encode<M: Model>(s: &Stored<M::Snapshot>) -> Vec<u8> {
    encode_with::<M>(s, M::guid())
}

/// [`encode`] with `guid` in the frame instead of [`Model::guid`] (the FMI 3.0 layer frames a
/// state with the instantiation token).
pub fn encode_with<M: Model>(s: &Stored<M::Snapshot>, guid: &str) -> Vec<u8> {
    let mut w = StateWriter {
        bytes: Vec::with_capacity(4096),
    };
    w.raw(&M::STATE_MAGIC);
    w.raw(guid.as_bytes());
    w.u32(s.phase as u32);
    w.f64(s.experiment.start_time);
    w.opt_f64(s.experiment.stop_time);
    w.f64(s.time);
    M::encode_state(&s.model, &mut w);
    let sum = checksum(&w.bytes);
    w.bytes.extend_from_slice(&sum);
    w.bytes
}

/// Reads a serialized state of model `M`: the header here, the model's bytes by
/// [`Model::decode_state`] on `current` with `ctx` (whose phase, experiment and time are set
/// to the ones read).
pub fn decode<M: Model>(
    bytes: &[u8],
    current: &M,
    ctx: &mut Context,
) -> Result<Stored<M::Snapshot>, String> {
    decode_with::<M>(bytes, current, ctx, M::guid())
}

/// [`decode`] of a state framed with `guid` ([`encode_with`]).
pub fn decode_with<M: Model>(
    bytes: &[u8],
    current: &M,
    ctx: &mut Context,
    guid: &str,
) -> Result<Stored<M::Snapshot>, String> {
    let magic = &M::STATE_MAGIC;
    if bytes.len() < magic.len() || &bytes[..magic.len()] != magic {
        return Err(format!(
            "not a {} FMU state (bad magic bytes)",
            M::MODEL_IDENTIFIER
        ));
    }
    if bytes.len() < magic.len() + 8 {
        return Err(format!("truncated: {} bytes", bytes.len()));
    }
    let (bytes, sum) = bytes.split_at(bytes.len() - 8);
    if checksum(bytes) != sum {
        return Err("checksum mismatch (corrupted or truncated bytes)".into());
    }
    let mut r = StateReader {
        bytes,
        at: magic.len(),
    };
    let g = r.take(guid.len(), "GUID")?;
    if g != guid.as_bytes() {
        return Err(format!(
            "the state was saved by another FMU or version (GUID {}, this FMU is {guid})",
            String::from_utf8_lossy(g),
        ));
    }
    let phase_bits = r.u32("phase")?;
    let phase = Phase::from_bits(phase_bits)
        .filter(|p| *p != Phase::Fatal)
        .ok_or_else(|| format!("phase {phase_bits:#x} is not a restorable phase"))?;
    let start_time = r.f64("start time")?;
    let stop_time = r.opt_f64("stop time")?;
    let time = r.f64("time")?;
    for (what, v) in [
        ("start time", Some(start_time)),
        ("time", Some(time)),
        ("stop time", stop_time),
    ] {
        if v.is_some_and(|v| !v.is_finite()) {
            return Err(format!("{what} is not finite"));
        }
    }
    let experiment = Experiment {
        start_time,
        stop_time,
    };
    ctx.phase = phase;
    ctx.experiment = experiment;
    ctx.time = time;
    let model = current.decode_state(ctx, &mut r)?;
    if r.remaining() != 0 {
        return Err(format!("{} trailing bytes after the state", r.remaining()));
    }
    Ok(Stored {
        phase,
        experiment,
        time,
        model,
    })
}
