//! Recorded crossings (from a real TSD or any simulator): the CSV format ([`format`]),
//! processing by firmware-core exactly as on the vehicle ([`process`], `tsd process`), and a
//! crossing judged against healthy baseline crossings ([`compare`], `tsd compare`). The
//! format, the rounding to counts and the decision rule: `docs/recordings.md`.

pub mod compare;
pub mod format;
pub mod process;

pub use format::Recording;
