//! Shared pieces of the fuzz targets: the byte-stream reader and the generic FMI 2.0 and FMI
//! 3.0 Co-Simulation drivers (`fmi2`, `fmi3`), which any FMU linked in-process can be plugged
//! into.
#![feature(c_variadic)]

pub mod fmi2;
pub mod fmi3;
pub mod input;
pub mod state_bytes;
pub mod tsd_bridge;
pub mod tsd_processor;

pub use input::Input;
