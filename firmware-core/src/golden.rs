//! Golden-vector file format (tests/golden/*.bin), readable without std.
//!
//! Little endian: magic `b"TSDG"`, `version: u32 = 1`, `sensor_count: u32`,
//! `frame_count: u32`, then `frame_count` records of 8 x i32:
//! `seq, h_counts[0..5], pitch_counts, odometer_counts` (see [`Frame`]). The processing
//! config is `Config::five_sensor()` / `Config::three_sensor()` for that sensor count.
#![forbid(unsafe_code)]

use crate::frame::{Frame, MAX_SENSORS};

/// File magic.
pub const MAGIC: [u8; 4] = *b"TSDG";
/// Format version.
pub const VERSION: u32 = 1;
/// Header bytes.
pub const HEADER_BYTES: usize = 16;
/// Bytes per frame record.
pub const RECORD_BYTES: usize = 4 * (2 + MAX_SENSORS + 1);
/// Largest frame log the `recording` test image of `cargo xtask qemu-recording` holds (its
/// 4 MiB flash less room for the code), bytes. A host tool's limit, not part of the C API.
///
/// cbindgen:ignore
pub const RECORDING_IMAGE_LOG_BYTES: usize = 3 << 20;

fn decode(r: &[u8]) -> Frame {
    let w = |k: usize| word(r, 4 * k) as i32;
    Frame {
        seq: w(0) as u32,
        h_counts: [w(1), w(2), w(3), w(4), w(5)],
        pitch_counts: w(6),
        odometer_counts: w(7),
    }
}

/// A parsed golden file borrowing its bytes.
#[derive(Clone, Copy, Debug)]
pub struct Golden<'a> {
    /// 3 or 5.
    pub sensor_count: u32,
    records: &'a [u8],
}

/// Why a golden file could not be read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GoldenError {
    /// Not starting with `TSDG` + version 1.
    BadHeader,
    /// Fewer bytes than the header's frame count needs.
    Truncated,
}

fn word(b: &[u8], at: usize) -> u32 {
    match b.get(at..at + 4) {
        Some(&[a, b, c, d]) => u32::from_le_bytes([a, b, c, d]),
        _ => 0,
    }
}

impl<'a> Golden<'a> {
    /// Parses the header and checks the length.
    pub fn parse(bytes: &'a [u8]) -> Result<Self, GoldenError> {
        if bytes.get(0..4) != Some(&MAGIC[..]) || word(bytes, 4) != VERSION {
            return Err(GoldenError::BadHeader);
        }
        let count = word(bytes, 12) as usize;
        let body = bytes.get(HEADER_BYTES..).ok_or(GoldenError::Truncated)?;
        let records = body
            .get(..count.saturating_mul(RECORD_BYTES))
            .ok_or(GoldenError::Truncated)?;
        Ok(Golden {
            sensor_count: word(bytes, 8),
            records,
        })
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.records.len() / RECORD_BYTES
    }

    /// True if there are no frames.
    pub fn is_empty(&self) -> bool {
        self.records.is_empty()
    }

    /// The frames in order.
    pub fn frames(&self) -> impl Iterator<Item = Frame> + 'a {
        self.records.chunks_exact(RECORD_BYTES).map(decode)
    }

    /// Frame `k`, if there is one.
    pub fn frame(&self, k: usize) -> Option<Frame> {
        let at = k.checked_mul(RECORD_BYTES)?;
        self.records
            .get(at..at.checked_add(RECORD_BYTES)?)
            .map(decode)
    }

    /// The processing config this file is meant for.
    pub fn config(&self) -> crate::Config {
        if self.sensor_count == 3 {
            crate::Config::three_sensor()
        } else {
            crate::Config::five_sensor()
        }
    }
}

/// Serialises frames in the golden format (host only).
#[cfg(feature = "host")]
pub fn encode(sensor_count: u32, frames: &[Frame]) -> std::vec::Vec<u8> {
    let mut v = std::vec::Vec::with_capacity(HEADER_BYTES + frames.len() * RECORD_BYTES);
    v.extend_from_slice(&MAGIC);
    for w in [VERSION, sensor_count, frames.len() as u32] {
        v.extend_from_slice(&w.to_le_bytes());
    }
    for f in frames {
        v.extend_from_slice(&f.seq.to_le_bytes());
        for h in f.h_counts {
            v.extend_from_slice(&h.to_le_bytes());
        }
        v.extend_from_slice(&f.pitch_counts.to_le_bytes());
        v.extend_from_slice(&f.odometer_counts.to_le_bytes());
    }
    v
}

/// Runs every frame of `golden` through a fresh [`crate::Processor`] with
/// [`Golden::config`] and returns the output-stream hashes and the frame count (what the host
/// tests, the QEMU firmware and the C example all compute).
pub fn run_hashes(
    golden: &Golden<'_>,
) -> Result<(crate::hash::StreamHashes, u32), crate::ConfigError> {
    let mut p = crate::Processor::new(&golden.config())?;
    let mut hashes = crate::hash::StreamHashes::new();
    let mut n = 0u32;
    for frame in golden.frames() {
        hashes.update(&p.push(&frame));
        n = n.wrapping_add(1);
    }
    Ok((hashes, n))
}

/// The expected-hash text of a golden file (`frames N` then the
/// [`crate::hash::StreamHashes::render`] lines), as committed in `tests/golden/NAME.hashes`
/// and printed by the QEMU firmware (host only).
#[cfg(feature = "host")]
pub fn hash_text(bytes: &[u8]) -> Result<std::string::String, std::string::String> {
    use std::format;
    let g = Golden::parse(bytes).map_err(|e| format!("bad golden file: {e:?}"))?;
    let (hashes, n) = run_hashes(&g).map_err(|e| format!("{e}"))?;
    let mut buf = std::vec![0u8; crate::hash::STREAMS * 48];
    let used = hashes.render(&mut buf);
    Ok(format!(
        "frames {n}\n{}",
        std::string::String::from_utf8_lossy(&buf[..used])
    ))
}
