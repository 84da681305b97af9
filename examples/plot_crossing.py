"""One crossing of TsdBridge.fmu in fmpy, plotted: the bridge's midspan displacement w_mid and
the TSD's sensor readings h1..h5 against the front axle's position.

    cargo xtask fmu                       # builds target/fmu/TsdBridge.fmu
    pip install fmpy matplotlib           # or use target/venv (created by `cargo xtask test`)
    python examples/plot_crossing.py --out crossing.png

Any FMU parameter can be set with --set NAME=VALUE (e.g. --set damage=0.5 --set road=smooth);
names, units and ranges are in the FMU's documentation/index.html. Positions are m from the
bridge's left support; the sign conventions are those of fmu/src/model/mod.rs (everything
up-positive; a reading is the distance from the sensor down to the surface).
"""
import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files only, no display needed
import matplotlib.pyplot as plt  # noqa: E402
from fmpy import read_model_description, simulate_fmu  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_FMU = ROOT / "target" / "fmu" / "TsdBridge.fmu"
# The README's example crossing: 30 % crack, crossing seed 7, SNR 75 dB (eq. 13).
DEFAULT_START = {"damage": 0.3, "seed": 7, "snr": 75}


def parse_value(text):
    """A --set value as the FMU variable type fmpy expects: int, float or string."""
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def start_value(md, name, start_values):
    """A parameter's value for this run: the one we set, else its start value in the FMU."""
    if name in start_values:
        return float(start_values[name])
    variable = next(v for v in md.modelVariables if v.name == name)
    return float(variable.start)


def crossing(fmu, start_values):
    """Simulates the whole crossing at the 1 ms scanning rate; returns fmpy's result array."""
    return simulate_fmu(str(fmu), output_interval=1e-3, start_values=start_values)


def plot(result, md, start_values, out, x_from):
    """Writes the two-panel figure to `out`; returns (w_mid minimum in m, x_front there)."""
    span = start_value(md, "span", start_values)
    standoff = start_value(md, "standoff", start_values)
    sensors = int(start_value(md, "sensors", start_values))
    x = result["x_front"]
    keep = x >= x_from
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(9, 6.5), layout="constrained")
    for ax in (top, bottom):
        # The front axle is on the bridge from x_front = 0 to span.
        ax.axvspan(0.0, span, color="0.93", zorder=0)
        ax.grid(True, color="0.85", linewidth=0.6)
    top.plot(x[keep], result["w_mid"][keep] * 1e3, color="tab:blue", linewidth=1.2)
    top.set_ylabel("w_mid (mm, up-positive)")
    top.set_title(
        "TsdBridge.fmu: "
        + ", ".join(f"{k} = {v}" for k, v in start_values.items())
        + f" (grey: front axle on the {span:g} m bridge)",
        fontsize=10,
    )
    for k in range(1, sensors + 1):
        h = result[f"h{k}"][keep]
        bottom.plot(x[keep], (h - standoff) * 1e3, linewidth=0.8, label=f"h{k}")
    bottom.set_ylabel(f"h - standoff (mm), standoff {standoff * 1e3:g} mm")
    bottom.set_xlabel("front-axle position x_front (m from the left support)")
    bottom.legend(ncol=sensors, fontsize=8, loc="lower left", title="sensor (h1 = front)",
                  title_fontsize=8)
    fig.savefig(out, dpi=120)
    plt.close(fig)
    i = int(result["w_mid"].argmin())
    return float(result["w_mid"][i]), float(x[i])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--fmu", default=str(DEFAULT_FMU), help="path of TsdBridge.fmu")
    parser.add_argument("--out", default="crossing.png", help="PNG to write")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="FMU parameter (repeatable), on top of damage=0.3 seed=7 snr=75")
    parser.add_argument("--from", dest="x_from", type=float, default=-10.0,
                        help="plot from this front-axle position, m (default -10)")
    args = parser.parse_args(argv)
    fmu = pathlib.Path(args.fmu)
    if not fmu.is_file():
        sys.exit(f"{fmu}: no such file (build it with `cargo xtask fmu`)")
    start_values = dict(DEFAULT_START)
    for item in args.set:
        name, sep, value = item.partition("=")
        if not sep:
            sys.exit(f"--set {item}: expected NAME=VALUE")
        start_values[name] = parse_value(value)
    md = read_model_description(str(fmu))
    result = crossing(fmu, start_values)
    w_min, x_min = plot(result, md, start_values, args.out, args.x_from)
    print(f"{len(result)} samples, t = 0 ... {result['time'][-1]:.3f} s")
    print(f"w_mid minimum {w_min * 1e3:.4f} mm at x_front = {x_min:.2f} m")
    print(f"wrote {args.out}")
    return {"result": result, "w_min": w_min, "x_min": x_min}


if __name__ == "__main__":
    main()
