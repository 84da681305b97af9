//! Reads fuzzer bytes as a stream of choices. Past the end every read is 0 (so a short input is
//! still a complete program: it just stops choosing).

/// A cursor over the fuzzer's bytes.
pub struct Input<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Input<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Input { bytes, at: 0 }
    }
    pub fn is_empty(&self) -> bool {
        self.at >= self.bytes.len()
    }
    pub fn u8(&mut self) -> u8 {
        let b = self.bytes.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    pub fn u64(&mut self) -> u64 {
        (self.u32() as u64) | (self.u32() as u64) << 32
    }
    pub fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }
    /// An index in `0..n` (`n` > 0).
    pub fn below(&mut self, n: usize) -> usize {
        if n <= 256 {
            self.u8() as usize % n
        } else {
            self.u32() as usize % n
        }
    }
    /// One of `items`.
    pub fn pick<'b, T>(&mut self, items: &'b [T]) -> &'b T {
        &items[self.below(items.len())]
    }
    /// Up to `max` raw bytes (length first).
    pub fn bytes(&mut self, max: usize) -> &'a [u8] {
        let n = self.below(max + 1);
        let start = self.at.min(self.bytes.len());
        let end = (start + n).min(self.bytes.len());
        self.at = start + n;
        &self.bytes[start..end]
    }
    /// The bytes not read yet.
    pub fn rest(&mut self) -> &'a [u8] {
        let start = self.at.min(self.bytes.len());
        self.at = self.bytes.len();
        &self.bytes[start..]
    }
    /// A real from the edge cases every numeric argument should survive, or `around` scaled,
    /// or raw bits.
    pub fn real(&mut self, around: f64) -> f64 {
        const EDGES: [f64; 16] = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
            1e-9,
            1e300,
            -1e300,
            0.5,
            1e5,
        ];
        match self.u8() % 8 {
            0 | 1 => *self.pick(&EDGES),
            2 => f64::from_bits(self.u64()),
            3 => around * (1.0 + (self.u8() as f64 - 128.0) / 64.0),
            4 => around * 10f64.powi(self.u8() as i32 % 13 - 6),
            _ => around,
        }
    }
    /// An integer from the edge cases, near `around`, or raw.
    pub fn integer(&mut self, around: i32) -> i32 {
        const EDGES: [i32; 8] = [0, 1, -1, 2, 3, 5, i32::MAX, i32::MIN];
        match self.u8() % 6 {
            0 | 1 => *self.pick(&EDGES),
            2 => self.u32() as i32,
            3 => around.wrapping_add(self.u8() as i32 - 128),
            _ => around,
        }
    }
}
