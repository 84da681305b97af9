"""Couple TsdBridge.fmu and TsdProcessor.fmu by hand with fmpy's low-level API: a master in a
few lines. Both FMUs are instantiated, given the same crossing (the processor configured for
the bridge's sensor layout), and stepped together at 1 ms; after each step the bridge's frame
outputs (its Integer outputs that the processor has as inputs, name for name) are copied into
the processor, which pushes them as one frame in its next step. The crossing ends when the
rear axle leaves the bridge (x_front >= span + axle_spacing), not at the default experiment's
stop time. It runs the cracked crossing and the healthy one (same seed: same road, track and
noise), places the filtered kurtosis on the bridge as `tsd paper` and `tsd compare` do (its
reference point's offset from the centre of gravity read from indicator_placement.json, the
sample the filter's group delay earlier), prints the RMS of their difference over the bridge
and where it peaks (where the sample's whole span is on the bridge), and plots healthy, cracked and the difference against position with the
crack marked.

    cargo xtask fmu     # target/fmu/: TsdBridge.fmu, TsdProcessor.fmu, indicator_placement.json
    python examples/couple_fmus.py --damage 0.3 --out kurtosis.png
"""
import argparse
import json
import pathlib
import shutil
import sys

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

DT = 1e-3  # s, one frame per step
ROOT = pathlib.Path(__file__).resolve().parents[1]
FMU_DIR = ROOT / "target" / "fmu"
SENSORS = 5  # the paper's 5-sensor TSD (1 m spacing)


def kurtosis_placement(path, sensors=SENSORS):
    """Where the harness places a kurtosis sample (`cargo xtask fmu` writes the file from
    harness_core::processing): the offset of its reference point from the centre of gravity
    (m, forward positive), and half the road length it spans (m; the peak is searched where
    all of it is on the bridge)."""
    kurtosis = json.loads(pathlib.Path(path).read_text())["layouts"][str(sensors)]["kurtosis"]
    return float(kurtosis["offset_from_cg_m"]), float(kurtosis["half_span_m"])


class Slave:
    """One FMU instance with its variables by name."""

    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu.instantiate()

    def vr(self, name):
        return self.vars[name].valueReference

    def set(self, values):
        for name, value in values.items():
            kind = self.vars[name].type
            if kind == "Real":
                self.fmu.setReal([self.vr(name)], [float(value)])
            elif kind == "Integer":
                self.fmu.setInteger([self.vr(name)], [int(value)])
            else:
                self.fmu.setString([self.vr(name)], [str(value)])

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def crossing(args, damage):
    """One crossing of both FMUs: x_front, the filtered kurtosis and its validity per frame,
    the filter's group delay (s) and the bridge's start values used."""
    bridge, processor = Slave(args.bridge, "bridge"), Slave(args.processor, "processor")
    # The paper's 5-sensor TSD (1 m spacing): the processor's start values already match it.
    bridge.set({"damage": damage, "snr": args.snr, "sensors": SENSORS,
                "approach_length": args.approach_length})
    processor.set({"sensor_count": SENSORS, "sensor_spacing_m": 1.0, "filter": args.filter})
    for s in (bridge, processor):
        s.fmu.setupExperiment(startTime=0.0)
        s.fmu.enterInitializationMode()
        s.fmu.exitInitializationMode()

    frame = [n for n, v in processor.vars.items() if v.causality == "input"]
    frame_out = [bridge.vr(n) for n in frame]
    frame_in = [processor.vr(n) for n in frame]
    x_front, kurtosis, status = bridge.vr("x_front"), processor.vr("kurtosis_filtered"), \
        processor.vr("status")
    # The crossing ends when the rear axle has left the bridge.
    start = {n: float(bridge.vars[n].start)
             for n in ("span", "axle_spacing", "speed", "crack_position")}
    x, k, valid = [], [], []
    t = 0.0
    while not x or x[-1] < start["span"] + start["axle_spacing"]:
        # The frame the bridge shows now goes into the processor's step from t.
        processor.fmu.setInteger(frame_in, bridge.fmu.getInteger(frame_out))
        x.append(bridge.fmu.getReal([x_front])[0])
        processor.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=DT)
        bridge.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=DT)
        k.append(processor.fmu.getReal([kurtosis])[0])
        valid.append(processor.fmu.getInteger([status])[0] & 2 != 0)  # KURTOSIS_VALID
        t += DT
    delay = processor.fmu.getReal([processor.vr("filter_group_delay")])[0]
    bridge.close()
    processor.close()
    return np.array(x), np.array(k), np.array(valid), delay, start


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bridge", default=str(FMU_DIR / "TsdBridge.fmu"),
                        help="path of TsdBridge.fmu")
    parser.add_argument("--processor", default=str(FMU_DIR / "TsdProcessor.fmu"),
                        help="path of TsdProcessor.fmu")
    parser.add_argument("--placement", default=str(FMU_DIR / "indicator_placement.json"),
                        help="the harness's indicator placement (written by `cargo xtask fmu`)")
    parser.add_argument("--damage", type=float, default=0.3)
    parser.add_argument("--snr", type=float, default=75.0)
    parser.add_argument("--approach-length", type=float, default=100.0)
    parser.add_argument("--filter", choices=["q31", "f32"], default="q31")
    parser.add_argument("--out", help="PNG of the filtered kurtosis against position")
    args = parser.parse_args(argv)
    for path in (args.bridge, args.processor, args.placement):
        if not pathlib.Path(path).is_file():
            sys.exit(f"{path}: no such file (build it with `cargo xtask fmu`)")
    offset, half_span = kurtosis_placement(args.placement)

    x, k, valid, delay, start = crossing(args, args.damage)
    _, healthy, healthy_valid, _, _ = crossing(args, 0.0)
    # Same seed, same speed: the same positions frame for frame, so the difference is taken
    # frame by frame.
    difference = k - healthy
    # The harness's position axis: a filtered value belongs to the frame round(group delay)
    # frames earlier, placed `offset` from the centre of gravity (mid-axles).
    d = int(round(delay / DT))
    position = np.full(len(x), np.nan)
    position[d:] = x[: len(x) - d] - start["axle_spacing"] / 2.0 + offset
    on = valid & healthy_valid & (position >= 0.0) & (position <= start["span"])
    rms = np.sqrt(np.mean(difference[on] ** 2))
    # As tsd compare: a sample spanning past a support measures the support, not the beam.
    inside = on & (position >= half_span) & (position <= start["span"] - half_span)
    peak = position[inside][np.argmax(np.abs(difference[inside]))]
    print(f"{len(x)} steps; kurtosis valid at {valid.sum()} frames (group delay "
          f"{delay * 1e3:.2f} ms); on the bridge the cracked - healthy filtered kurtosis has "
          f"RMS {rms * 1e6:.3f} um, peak at {peak:.2f} m (crack at "
          f"{start['crack_position']:g} m)")
    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
        top.plot(position[on], healthy[on] * 1e6, label="healthy")
        top.plot(position[on], k[on] * 1e6, label=f"damage {args.damage:g}")
        top.set_ylabel(f"filtered kurtosis ({args.filter}), um")
        top.legend(loc="lower left", fontsize="small")
        bottom.plot(position[on], difference[on] * 1e6, color="C3")
        bottom.set_ylabel("cracked - healthy, um")
        bottom.set_xlabel("position on the bridge, m from the left support")
        for ax in (top, bottom):
            ax.axvline(start["crack_position"], color="0.4", linestyle="--", linewidth=1)
            ax.set_xlim(0.0, start["span"])
        bottom.annotate("crack", (start["crack_position"], 0), xytext=(4, 4),
                        textcoords="offset points", color="0.3", fontsize="small",
                        xycoords=("data", "axes fraction"))
        top.set_title(f"TsdBridge.fmu -> TsdProcessor.fmu: RMS difference {rms * 1e6:.2f} um, "
                      f"peak at {peak:.2f} m")
        fig.tight_layout()
        fig.savefig(args.out, dpi=100)
        print(f"wrote {args.out}")
    return {"x_front": x, "offset": offset, "half_span": half_span, "position": position, "kurtosis": k, "valid": valid,
            "healthy_kurtosis": healthy, "difference": difference, "rms": rms, "peak": peak}


if __name__ == "__main__":
    main()
