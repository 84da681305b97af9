//! Synthetic crossings (host only).
