//! `tsd`: couples the TsdBridge FMU (the vehicle–bridge model, driven through the FMI 2.0 C
//! ABI) with firmware-core (the on-vehicle processing), reproduces the paper's study and runs
//! Monte Carlo campaigns.
#![deny(unsafe_op_in_unsafe_fn)]

pub mod campaign;
pub mod cli;
pub mod engine;
pub mod fmi2;
pub mod paper;
pub mod plot;
pub mod processing;
pub mod simulate;
pub mod stats;
