//! Byte codec of a [`Processor`]'s run-time state, for suspending and resuming a run (the
//! processor FMU's `fmi2SerializeFMUstate`, or a firmware that persists its state). Fixed
//! size ([`STATE_BYTES`]), little-endian, no heap, no panic path.
//!
//! Only what changes per frame is stored: the acquisition state, the time-shift rings and
//! cursors, both filter cascades of every indicator and the held [`crate::Output`]. Everything
//! derived from the [`crate::Config`] and [`crate::Channels`] comes from the processor the
//! state is loaded into, which must be built from the same ones; a header with the derived
//! shifts and ring step rejects a state saved under another geometry.
//!
//! ```rust
//! use firmware_core::state::STATE_BYTES;
//! use firmware_core::{Config, Frame, Processor};
//!
//! let config = Config::five_sensor();
//! let mut p = Processor::new(&config).unwrap();
//! let frame = |k: u32| Frame {
//!     seq: k,
//!     h_counts: [500_000 + (k % 7) as i32; 5],
//!     pitch_counts: 0,
//!     odometer_counts: (k * 20_000) as i32,
//! };
//! for k in 0..120 {
//!     p.push(&frame(k));
//! }
//! let mut bytes = [0u8; STATE_BYTES];
//! p.save_state(&mut bytes);
//! let mut q = Processor::new(&config).unwrap();
//! q.load_state(&bytes).unwrap();
//! for k in 120..200 {
//!     assert_eq!(p.push(&frame(k)), q.push(&frame(k)));
//! }
//! ```
#![forbid(unsafe_code)]

use crate::butterworth::SECTIONS;
use crate::frame::INDICATORS;
use crate::processor::{CURVATURE_LINE_ENTRIES, KURTOSIS_LINE_ENTRIES};
use crate::Processor;
use core::fmt;

/// Format tag, the first 4 bytes ("TSP" and the format version).
pub const MAGIC: [u8; 4] = *b"TSP1";

const WORD: usize = 4;
/// One filter cascade: input history (2), section outputs (2 per section), residues.
const CASCADE_WORDS: usize = 2 + 3 * SECTIONS;
const HEADER_WORDS: usize = 1 + 3;
const ACQUISITION_WORDS: usize = 5;
const LINE_WORDS: usize = 2 * KURTOSIS_LINE_ENTRIES + 2 * CURVATURE_LINE_ENTRIES + 3;
const FILTER_WORDS: usize = 2 * INDICATORS * CASCADE_WORDS;
const OUTPUT_WORDS: usize = 3 + 3 * INDICATORS;

/// Size of a saved state, bytes (3576 with the compiled-in ring and filter sizes).
pub const STATE_BYTES: usize =
    WORD * (HEADER_WORDS + ACQUISITION_WORDS + LINE_WORDS + FILTER_WORDS + OUTPUT_WORDS);

/// Why [`Processor::load_state`] refused a state (the processor is left unchanged).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateError {
    /// The first 4 bytes are not [`MAGIC`].
    Magic,
    /// The state was saved by a processor with other shift distances or ring step (another
    /// configuration).
    Configuration,
    /// A flag byte holds something other than 0 or 1.
    Flag,
}

impl fmt::Display for StateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            StateError::Magic => "not a processor state (bad magic or format version)",
            StateError::Configuration => {
                "the state was saved by a processor with another configuration (shift \
                 distances or ring step differ)"
            }
            StateError::Flag => "a flag word is neither 0 nor 1",
        })
    }
}

impl core::error::Error for StateError {}

/// Sequential little-endian writer over a fixed buffer. Panic-free: a write past the end
/// is dropped (cannot happen with [`STATE_BYTES`], tested).
pub(crate) struct Writer<'a> {
    buf: &'a mut [u8],
    pos: usize,
}

impl<'a> Writer<'a> {
    fn new(buf: &'a mut [u8]) -> Self {
        Writer { buf, pos: 0 }
    }
    fn bytes(&mut self, b: [u8; WORD]) {
        for (d, s) in self.buf.iter_mut().skip(self.pos).zip(b) {
            *d = s;
        }
        self.pos = self.pos.wrapping_add(WORD);
    }
    pub(crate) fn u32(&mut self, v: u32) {
        self.bytes(v.to_le_bytes());
    }
    pub(crate) fn i32(&mut self, v: i32) {
        self.bytes(v.to_le_bytes());
    }
    pub(crate) fn f32(&mut self, v: f32) {
        self.bytes(v.to_bits().to_le_bytes());
    }
    pub(crate) fn i32s(&mut self, v: &[i32]) {
        for &x in v {
            self.i32(x);
        }
    }
    pub(crate) fn f32s(&mut self, v: &[f32]) {
        for &x in v {
            self.f32(x);
        }
    }
}

/// Sequential little-endian reader, the [`Writer`]'s counterpart (reads past the end give 0).
pub(crate) struct Reader<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> Reader<'a> {
    fn new(buf: &'a [u8]) -> Self {
        Reader { buf, pos: 0 }
    }
    fn bytes(&mut self) -> [u8; WORD] {
        let mut b = [0u8; WORD];
        for (d, s) in b.iter_mut().zip(self.buf.iter().skip(self.pos)) {
            *d = *s;
        }
        self.pos = self.pos.wrapping_add(WORD);
        b
    }
    pub(crate) fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.bytes())
    }
    pub(crate) fn i32(&mut self) -> i32 {
        i32::from_le_bytes(self.bytes())
    }
    pub(crate) fn f32(&mut self) -> f32 {
        f32::from_bits(self.u32())
    }
    pub(crate) fn flag(&mut self) -> Result<bool, StateError> {
        match self.u32() {
            0 => Ok(false),
            1 => Ok(true),
            _ => Err(StateError::Flag),
        }
    }
    pub(crate) fn i32s(&mut self, v: &mut [i32]) {
        for x in v {
            *x = self.i32();
        }
    }
    pub(crate) fn f32s(&mut self, v: &mut [f32]) {
        for x in v {
            *x = self.f32();
        }
    }
}

impl Processor {
    /// Writes the run-time state into `out` (see the [module docs](self)).
    pub fn save_state(&self, out: &mut [u8; STATE_BYTES]) {
        let mut w = Writer::new(out);
        w.bytes(MAGIC);
        self.save_fields(&mut w);
    }

    /// Replaces the run-time state with one written by [`Processor::save_state`] of a
    /// processor with the same [`crate::Config`] and [`crate::Channels`]; afterwards this
    /// processor outputs bit for bit what that one would have. On error nothing changes.
    pub fn load_state(&mut self, bytes: &[u8; STATE_BYTES]) -> Result<(), StateError> {
        let mut r = Reader::new(bytes);
        if r.bytes() != MAGIC {
            return Err(StateError::Magic);
        }
        let mut next = self.clone();
        next.load_fields(&mut r)?;
        *self = next;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Config;

    #[test]
    fn the_codec_fills_exactly_state_bytes() {
        let p = Processor::new(&Config::five_sensor()).unwrap();
        let mut buf = [0u8; STATE_BYTES + 8];
        let mut w = Writer::new(&mut buf);
        w.bytes(MAGIC);
        p.save_fields(&mut w);
        assert_eq!(w.pos, STATE_BYTES);
        assert_eq!(STATE_BYTES, 3576);
    }
}
