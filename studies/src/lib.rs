//! The studies behind `tsd paper` and `tsd detectability`, on harness-core's crossings and
//! report's figures and tables. No command line: the `tsd` binary turns options into a
//! [`paper::Study`] or a [`detectability::Job`].
//!
//! - [`common`]: the ground floor every study imports and that imports no study: the studied
//!   indicators, the paper's levels, Table 2 and noise statements, its road and Monte Carlo
//!   grid, the runs x levels matrix, the position panel and the one parallel map.
//! - [`paper`]: the paper's sections 3–5: report, figures, Table 2, damage location. It is
//!   the top: it runs the side studies below and nothing in the crate imports it.
//! - [`road_figures`]: the road as the paper shows it (Fig. 2 profile and PSD, Fig. 9 carpet
//!   and coherence), Table 1 and the table of modelling choices the paper leaves open.
//! - [`sensitivity`]: how firm Table 2 is: its spread over study seeds and its sensitivity to
//!   the healthy reference, the RMS window and the filter phase.
//! - [`speed_adjustment`]: braking and accelerating crossings, time shift by distance or by a
//!   fixed number of frames.
//! - [`recordings`]: `tsd process` and `tsd compare` on recorded crossings, with figures.
//! - [`detectability`]: failed-diagnosis probabilities and the minimum detectable damage
//!   over damage, noise, speed, crack position and temperature (spread of Young's modulus).
#![forbid(unsafe_code)]

pub mod common;
pub mod detectability;
pub mod paper;
pub mod recordings;
pub mod road_figures;
pub mod sensitivity;
pub mod speed_adjustment;
