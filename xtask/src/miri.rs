//! `cargo xtask miri`: the unsafe-heavy tests under Miri (nightly; installs the component):
//! the FMI layer's unit tests in `fmi2` (pointer-to-slice conversions, the FMU state table and a
//! state serialized, reset and deserialized through the ABI, the panic guard), the bridge's
//! state codec (`fmu::fmi::state_bytes`) and firmware-core's library and acquisition/indicator/channel tests. Tests that take minutes
//! under Miri are `#[cfg_attr(miri, ignore)]` in place.
use crate::setup::{ensure_nightly, nightly};
use crate::util::{self, Result};

pub fn run() -> Result {
    ensure_nightly(&["miri", "rust-src"])?;
    util::run(nightly("cargo").args(["miri", "setup"]))?;
    let test =
        |args: &[&str]| -> Result { util::run(nightly("cargo").args(["miri", "test"]).args(args)) };
    test(&["-p", "fmi2", "--lib"])?;
    // The bridge's state codec (parameters part; the one with a simulation is ignored under
    // Miri: building the beam and stepping it takes minutes there).
    test(&["-p", "fmu", "--lib", "state_bytes"])?;
    test(&[
        "-p",
        "firmware-core",
        "--lib",
        "--test",
        "acquisition",
        "--test",
        "indicators",
        "--test",
        "channels",
    ])?;
    eprintln!("xtask miri: passed");
    Ok(())
}
