//! The `tsd` command line: [`cli`] (options, value parsers, one-line errors) and
//! [`commands`] (options → the libraries' settings, one call each). Crossings, campaigns and
//! co-simulation are `harness_core`'s; the studies and their reports `studies`'.
#![forbid(unsafe_code)]

pub mod cli;
pub mod commands;
