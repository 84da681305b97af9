//! `tsd`: couples the TsdBridge FMU (the vehicle–bridge model, driven through the FMI 2.0 C
//! ABI) with firmware-core (the on-vehicle processing), reproduces the paper's study and runs
//! Monte Carlo campaigns.
//!
//! - [`fmi2`]: a small FMI 2.0 co-simulation importer (the only module with `unsafe`).
//! - [`engine`]: crossings from the FMU (the product path) or the in-process model (oracle).
//! - [`processing`]: samples → firmware-core frames → `Processor`; position axis, group
//!   delay, comparison of a damaged crossing with its healthy reference.
//! - [`campaign`]: Monte Carlo grids on worker threads (one FMU instance each), shards, merge.
//! - [`detectability`]: failed-diagnosis probabilities and the minimum detectable damage
//!   over damage, noise, speed, crack position and temperature (spread of Young's modulus).
//! - [`journal`]: campaign output that survives kills: grid identity, journal, atomic files.
//! - [`paper`]: the paper's sections 3–5, report, figures, Table 2, damage location.
//! - [`road_figures`]: the road as the paper shows it (Fig. 2 profile and PSD, Fig. 9 carpet
//!   and coherence), Table 1 and the table of modelling choices the paper leaves open.
//! - [`sensitivity`]: how firm Table 2 is: its spread over study seeds and its sensitivity to
//!   the healthy reference, the RMS window and the filter phase.
//! - [`processed`]: the processor's outputs by TsdProcessor.fmu's names (`tsd simulate
//!   --processed`).
//! - [`coupling`], [`cosim`], [`ssp`]: TsdBridge.fmu coupled with TsdProcessor.fmu: by
//!   `tsd cosim` (this importer as the master) and as an SSP package (`tsd ssp`).
//! - [`simulate`], [`cli`], [`plot`], [`stats`], [`csv`]: one-crossing CSV, command line,
//!   figures, statistics, the study's CSV writer.
#![deny(unsafe_code, unsafe_op_in_unsafe_fn)]

pub mod campaign;
pub mod cli;
pub mod cosim;
pub mod coupling;
pub mod csv;
pub mod detectability;
pub mod engine;
pub mod fmi2;
pub mod journal;
pub mod paper;
pub mod plot;
pub mod processed;
pub mod processing;
pub mod road_figures;
pub mod sensitivity;
pub mod simulate;
pub mod speed_adjustment;
pub mod ssp;
pub mod stats;
