"""Couple TsdBridge.fmu and TsdProcessor.fmu by hand with fmpy's low-level API: a master in a
few lines. Both FMUs are instantiated, given the same crossing (the processor configured for
the bridge's sensor layout), and stepped together at 1 ms; after each step the bridge's frame
outputs (its Integer outputs that the processor has as inputs, name for name) are copied into
the processor, which pushes them as one frame in its next step. Prints and plots the filtered
kurtosis against the front axle's position on the bridge.

    python examples/couple_fmus.py --bridge target/fmu/TsdBridge.fmu \
        --processor target/fmu/TsdProcessor.fmu --damage 0.3 --out kurtosis.png
"""
import argparse
import shutil

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

DT = 1e-3  # s, one frame per step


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


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bridge", default="target/fmu/TsdBridge.fmu")
    parser.add_argument("--processor", default="target/fmu/TsdProcessor.fmu")
    parser.add_argument("--damage", type=float, default=0.3)
    parser.add_argument("--snr", type=float, default=75.0)
    parser.add_argument("--approach-length", type=float, default=100.0)
    parser.add_argument("--filter", choices=["q31", "f32"], default="q31")
    parser.add_argument("--out", help="PNG of the filtered kurtosis against position")
    args = parser.parse_args(argv)

    bridge, processor = Slave(args.bridge, "bridge"), Slave(args.processor, "processor")
    # The paper's 5-sensor TSD (1 m spacing): the processor's start values already match it.
    bridge.set({"damage": args.damage, "snr": args.snr, "sensors": 5,
                "approach_length": args.approach_length})
    processor.set({"sensor_count": 5, "sensor_spacing_m": 1.0, "filter": args.filter})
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
    start = {n: float(bridge.vars[n].start) for n in ("span", "axle_spacing", "speed")}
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

    x, k, valid = np.array(x), np.array(k), np.array(valid)
    # A filtered value belongs to the frame the filter's group delay earlier: plot it at the
    # front-axle position of that frame.
    position = x - start["speed"] * delay
    on = valid & (position >= 0.0) & (position <= start["span"] + start["axle_spacing"])
    print(f"{len(x)} steps; kurtosis valid at {valid.sum()} frames; filtered kurtosis from "
          f"{k[on].min():.3e} to {k[on].max():.3e} m with the front axle on the bridge "
          f"(group delay {delay * 1e3:.2f} ms)")
    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(8, 3.5))
        ax.plot(position[on], k[on] * 1e6)
        ax.set_xlabel("front-axle position (group-delay compensated), m from the left support")
        ax.set_ylabel(f"filtered kurtosis ({args.filter}), um")
        ax.set_title(f"TsdBridge.fmu -> TsdProcessor.fmu, damage {args.damage}")
        fig.tight_layout()
        fig.savefig(args.out, dpi=100)
        print(f"wrote {args.out}")
    return {"x_front": x, "position": position, "kurtosis": k, "valid": valid}


if __name__ == "__main__":
    main()
