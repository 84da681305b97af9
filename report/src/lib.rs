//! Study reports without the study: figures (PNG and the CSV behind each), CSV tables,
//! statistics and number formatting. Knows nothing of the TSD and depends on no workspace
//! crate, so it can be read and tested alone.
//!
//! - `plot` (feature `figures`, default): a `plot::Figure` of stacked panels (line and point series, heat maps), drawn
//!   with plotters and written as `<stem>.png` + `<stem>.csv`.
//! - [`csv`]: tables as lists of named columns; round-trip float formatting.
//! - [`stats`]: mean and standard deviation, RMS, median and quartiles, the normal CDF,
//!   failed-diagnosis probabilities, Wilson intervals.
//! - [`fmt`]: numbers in a report's text (micrometres, per cent, probabilities), each
//!   function with its precision in its name or arguments.
#![forbid(unsafe_code)]

pub mod csv;
pub mod fmt;
#[cfg(feature = "figures")]
pub mod plot;
pub mod stats;
