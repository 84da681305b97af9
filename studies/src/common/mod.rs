//! The ground floor of the studies: what every study builds on and none owns. It imports no
//! study; every study imports it.
//!
//! - [`studied`]: the two studied indicators, each on its layout, with their names.
//! - [`levels`]: the paper's damage levels, Table 2's pairs and the paper's values.
//! - [`noise`]: the paper's two noise statements (eq. 13 at 75 dB, 5 um) as noise blocks.
//! - [`scenario`]: the paper's road, the controls' sensor resolution, the Monte Carlo grid.
//! - [`matrix`]: a grid condition's results as runs x levels (RMS, peak position).
//! - [`position`]: the panel against position on the bridge.
//! - [`parallel`]: the one parallel map over jobs (crossings, figures), results in order.

pub mod levels;
pub mod matrix;
pub mod noise;
pub mod parallel;
pub mod position;
pub mod scenario;
pub mod studied;
