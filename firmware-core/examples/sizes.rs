//! Prints the RAM taken by the processing state (`cargo run -p firmware-core --example sizes`).
use core::mem::size_of;
use firmware_core::butterworth::{FixedCascadeState, FloatCascadeState};
use firmware_core::config::Derived;
use firmware_core::shift::ShiftLines;
use firmware_core::{Output, Processor};

fn main() {
    println!("Processor            {:5} B", size_of::<Processor>());
    println!(
        "  shift lines        {:5} B",
        size_of::<ShiftLines<256, 128>>()
    );
    println!(
        "  fixed cascade x3   {:5} B",
        3 * size_of::<FixedCascadeState>()
    );
    println!(
        "  float cascade x3   {:5} B",
        3 * size_of::<FloatCascadeState>()
    );
    println!("  held Output        {:5} B", size_of::<Output>());
    println!("  Derived            {:5} B", size_of::<Derived>());
}
