//! `cargo xtask coeffs [ORDER CUTOFF_HZ RATE_HZ]`: designs the Butterworth table (default
//! 9th order, 20 Hz at 1 kHz) and writes firmware-core/src/butterworth/coefficients.rs.
use crate::util::{root, Result};
use firmware_core::butterworth::design;

/// Path of the generated table, relative to the workspace root.
pub const TABLE: &str = "firmware-core/src/butterworth/coefficients.rs";

/// Parses the optional arguments and writes the table.
pub fn run(args: &[String]) -> Result {
    let (order, cutoff, rate) = match args {
        [] => (9usize, 20.0f64, 1000.0f64),
        [o, c, r] => (
            o.parse()
                .map_err(|_| format!("ORDER = {o}: must be an integer in [1, 20]"))?,
            c.parse()
                .map_err(|_| format!("CUTOFF_HZ = {c}: must be a number"))?,
            r.parse()
                .map_err(|_| format!("RATE_HZ = {r}: must be a number"))?,
        ),
        _ => return Err("usage: cargo xtask coeffs [ORDER CUTOFF_HZ RATE_HZ]".into()),
    };
    let text = design::emit_table(order, cutoff, rate).map_err(|e| e.to_string())?;
    let path = root().join(TABLE);
    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    eprintln!("wrote {}", path.display());
    Ok(())
}
