//! Output-stream hashes (FNV-1a 64 over little-endian bytes): the host tests, the QEMU test
//! firmware and the C example compute them the same way, so bit-exactness is one comparison.
#![forbid(unsafe_code)]

use crate::frame::{Output, INDICATORS};

/// FNV-1a 64-bit offset basis.
pub const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

/// Folds `bytes` into the FNV-1a hash `h`.
pub fn fnv1a(mut h: u64, bytes: &[u8]) -> u64 {
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(FNV_PRIME);
    }
    h
}

/// Number of hashed streams.
pub const STREAMS: usize = 1 + 3 * INDICATORS;

/// Names of the streams, in [`StreamHashes::values`] order.
pub const STREAM_NAMES: [&str; STREAMS] = [
    "status",
    "raw.curvature",
    "raw.curvature_no_pitch",
    "raw.kurtosis",
    "fixed.curvature",
    "fixed.curvature_no_pitch",
    "fixed.kurtosis",
    "float.curvature",
    "float.curvature_no_pitch",
    "float.kurtosis",
];

/// One hash per output stream: status (with seq and travelled counts), raw Q14 indicators,
/// fixed-point filtered (Q14) and f32 filtered (IEEE bits). `#[repr(C)]`: the C API's
/// `TsdStreamHashes`.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StreamHashes {
    /// Hashes in [`STREAM_NAMES`] order.
    pub values: [u64; STREAMS],
}

impl Default for StreamHashes {
    fn default() -> Self {
        Self::new()
    }
}

impl StreamHashes {
    /// Empty streams.
    pub const fn new() -> Self {
        StreamHashes {
            values: [FNV_OFFSET; STREAMS],
        }
    }

    /// Appends one output.
    pub fn update(&mut self, o: &Output) {
        let v = &mut self.values;
        v[0] = fnv1a(v[0], &o.seq.to_le_bytes());
        v[0] = fnv1a(v[0], &o.status.to_le_bytes());
        v[0] = fnv1a(v[0], &o.travelled_counts.to_le_bytes());
        for i in 0..crate::frame::INDICATORS {
            v[1 + i] = fnv1a(v[1 + i], &o.raw_q14[i].to_le_bytes());
            v[4 + i] = fnv1a(v[4 + i], &o.filtered_fixed_q14[i].to_le_bytes());
            v[7 + i] = fnv1a(v[7 + i], &o.filtered_float_m[i].to_bits().to_le_bytes());
        }
    }

    /// Writes `name=0123456789abcdef\n` for every stream into `buf`; returns the bytes used
    /// (the firmware prints this; needs `STREAMS * 42` bytes, stops early if `buf` is short).
    pub fn render(&self, buf: &mut [u8]) -> usize {
        let mut n = 0;
        for (name, &h) in STREAM_NAMES.iter().zip(self.values.iter()) {
            let need = name.len() + 1 + 16 + 1;
            let Some(line) = buf.get_mut(n..n + need) else {
                break;
            };
            let (head, rest) = line.split_at_mut(name.len());
            head.copy_from_slice(name.as_bytes());
            rest[0] = b'=';
            for (k, c) in rest[1..17].iter_mut().enumerate() {
                let nib = ((h >> (60 - 4 * k)) & 0xf) as u8;
                *c = if nib < 10 {
                    b'0' + nib
                } else {
                    b'a' + nib - 10
                };
            }
            rest[17] = b'\n';
            n += need;
        }
        n
    }
}
