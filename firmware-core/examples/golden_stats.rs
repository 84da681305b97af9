//! Summary of a golden vector through the processor (`cargo run -p firmware-core --example
//! golden_stats --features host -- tests/golden/engine5.bin`): flags and indicator ranges.
use firmware_core::golden::Golden;
use firmware_core::{status, Indicator, Processor};

fn main() {
    let path = std::env::args()
        .nth(1)
        .expect("usage: golden_stats FILE.bin");
    let bytes = std::fs::read(&path).expect("read");
    let g = Golden::parse(&bytes).expect("golden");
    let mut p = Processor::new(&g.config()).expect("config");
    let outs: Vec<_> = g.frames().map(|f| p.push(&f)).collect();
    let count = |flag| outs.iter().filter(|o| o.status & flag != 0).count();
    println!("{path}: {} frames, {} sensors", outs.len(), g.sensor_count);
    for (name, flag) in [
        ("curvature valid", status::CURVATURE_VALID),
        ("kurtosis valid", status::KURTOSIS_VALID),
        ("warming up", status::WARMING_UP),
        ("dropped", status::DROPPED),
        ("invalid", status::INVALID_INPUT),
        ("restarted", status::RESTARTED),
        ("saturated", status::SATURATED),
    ] {
        println!("  {name:16} {}", count(flag));
    }
    for i in Indicator::ALL {
        let v: Vec<_> = outs.iter().filter(|o| o.is_valid(i)).collect();
        let peak = |f: &dyn Fn(&firmware_core::Output) -> f64| {
            v.iter().map(|o| f(o).abs()).fold(0.0, f64::max)
        };
        println!(
            "  {:20} raw peak {:9.2} um, fixed peak {:9.2} um, float peak {:9.2} um",
            i.name(),
            peak(&|o| o.raw_m(i)) * 1e6,
            peak(&|o| o.filtered_fixed_m(i)) * 1e6,
            peak(&|o| o.filtered_float_m(i)) * 1e6
        );
    }
}
