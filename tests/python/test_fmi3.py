"""The FMI 3.0 FMUs (target/fmu/fmi3/TsdBridge.fmu, TsdProcessor.fmu) in fmpy: validation, the
same variable contract as the FMI 2.0 FMUs, TsdBridge over the paper crossing equal to the FMI
2.0 FMU value for value, the FMI 3.0 chain TsdBridge -> TsdProcessor stepped by hand with
FMU3Slave equal to the FMI 2.0 chain and to `tsd simulate --processed` bit for bit, and a
state saved half-way and restored ending bit-identical. `cargo xtask test` sets TSD_FMU3 and
TSD_PROCESSOR_FMU3."""
import os
import pathlib
import subprocess

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
INPUTS = ["h1_counts", "h2_counts", "h3_counts", "h4_counts", "h5_counts", "pitch_counts",
          "odometer_counts"]
FMI3_TYPE = {"Real": "Float64", "String": "String"}
SCENARIO = {"damage": 0.3, "snr": 75.0, "seed": 3}
STEPS = 6200
DT = 1e-3


def fmi3_path(env, name):
    path = pathlib.Path(os.environ.get(env, ROOT / "target" / "fmu" / "fmi3" / name))
    if not path.exists():
        pytest.fail(f"{path} missing: run `cargo xtask fmu` first")
    return str(path)


@pytest.fixture(scope="module")
def bridge3():
    return fmi3_path("TSD_FMU3", "TsdBridge.fmu")


@pytest.fixture(scope="module")
def processor3():
    return fmi3_path("TSD_PROCESSOR_FMU3", "TsdProcessor.fmu")


def bits(values):
    return np.asarray(values, dtype=np.float64).view(np.uint64)


def test_fmpy_validate_is_clean(bridge3, processor3):
    assert validate_fmu(bridge3) == []
    assert validate_fmu(processor3) == []


@pytest.mark.parametrize("pair", ["bridge", "processor"])
def test_same_contract_as_the_fmi2_fmu(pair, bridge3, processor3, fmu_path, processor_fmu):
    fmi2, fmi3 = (fmu_path, bridge3) if pair == "bridge" else (processor_fmu, processor3)
    md2, md3 = read_model_description(fmi2), read_model_description(fmi3)
    assert md3.fmiVersion == "3.0" and md3.coSimulation is not None
    assert md3.modelExchange is None
    assert md3.coSimulation.modelIdentifier == md2.coSimulation.modelIdentifier
    assert md3.guid != md2.guid and len(md3.guid) == 38
    v3 = {v.name: v for v in md3.modelVariables}
    assert v3.pop("time").causality == "independent"
    assert list(v3) == [v.name for v in md2.modelVariables]
    for v in md2.modelVariables:
        w = v3[v.name]
        if v.type == "Integer":
            want = "UInt32" if v.name == "odometer_counts" else "Int32"
        else:
            want = FMI3_TYPE[v.type]
        assert w.type == want, v.name
        for attr in ("valueReference", "causality", "variability", "initial", "unit",
                     "min", "max", "start", "description"):
            assert getattr(w, attr) == getattr(v, attr), (v.name, attr)
    assert md3.defaultExperiment.stopTime == md2.defaultExperiment.stopTime
    assert md3.defaultExperiment.stepSize == md2.defaultExperiment.stepSize


def test_paper_crossing_equals_the_fmi2_fmu_value_for_value(bridge3, fmu_path):
    md = read_model_description(fmu_path)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    r2 = simulate_fmu(fmu_path, output_interval=DT, start_values=SCENARIO, output=outputs)
    r3 = simulate_fmu(bridge3, output_interval=DT, start_values=SCENARIO, output=outputs)
    assert len(r2) == len(r3) == STEPS + 1
    assert np.array_equal(bits(r2["time"]), bits(r3["time"]))
    for name in outputs:
        a, b = r2[name], r3[name]
        if name == "odometer_counts":
            a = a.astype(np.int64) & 0xFFFFFFFF  # FMI 2.0 Integer: the same bits, signed
        assert np.array_equal(np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)), name
    assert r3["odometer_counts"][-1] == 124_000_000
    assert r3["w_mid"].min() < -1e-4


def slave(cls, path, name, tmp_path_factory):
    md = read_model_description(path)
    unzipped = extract(path, unzipdir=str(tmp_path_factory.mktemp(name)))
    fmu = cls(guid=md.guid, unzipDirectory=unzipped,
              modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate()
    return fmu, {v.name: v.valueReference for v in md.modelVariables}, md


def processor_outputs(md):
    return [(v.name, v.type) for v in md.modelVariables
            if v.causality == "output" and v.variability != "constant"]


def run_chain3(bridge3, processor3, tmp_path_factory):
    """The FMI 3.0 chain at 1 ms: the bridge's outputs at t set on the processor, both stepped
    from t; the processor's outputs after the step (row k of `tsd simulate --processed`)."""
    bridge, bvr, _ = slave(FMU3Slave, bridge3, "bridge3", tmp_path_factory)
    proc, pvr, pmd = slave(FMU3Slave, processor3, "proc3", tmp_path_factory)
    bridge.setFloat64([bvr["damage"], bvr["snr"]], [SCENARIO["damage"], SCENARIO["snr"]])
    bridge.setInt32([bvr["seed"]], [SCENARIO["seed"]])
    for f in (bridge, proc):
        f.enterInitializationMode(startTime=0.0)
        f.exitInitializationMode()
    outs = processor_outputs(pmd)
    ints = [pvr[n] for n, t in outs if t == "Int32"]
    reals = [pvr[n] for n, t in outs if t == "Float64"]
    rows = []
    for k in range(STEPS):
        t = k * DT
        proc.setInt32([pvr[n] for n in INPUTS[:6]], bridge.getInt32([bvr[n] for n in INPUTS[:6]]))
        proc.setUInt32([pvr["odometer_counts"]], bridge.getUInt32([bvr["odometer_counts"]]))
        proc.doStep(currentCommunicationPoint=t, communicationStepSize=DT)
        bridge.doStep(currentCommunicationPoint=t, communicationStepSize=DT)
        rows.append(list(proc.getFloat64(reals)) + [float(v) for v in proc.getInt32(ints)])
    for f in (bridge, proc):
        f.terminate()
        f.freeInstance()
    names = [n for n, t in outs if t == "Float64"] + [n for n, t in outs if t == "Int32"]
    return names, np.array(rows)


def run_chain2(fmu_path, processor_fmu, tmp_path_factory):
    bridge, bvr, _ = slave(FMU2Slave, fmu_path, "bridge2", tmp_path_factory)
    proc, pvr, pmd = slave(FMU2Slave, processor_fmu, "proc2", tmp_path_factory)
    bridge.setReal([bvr["damage"], bvr["snr"]], [SCENARIO["damage"], SCENARIO["snr"]])
    bridge.setInteger([bvr["seed"]], [SCENARIO["seed"]])
    for f in (bridge, proc):
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.exitInitializationMode()
    outs = processor_outputs(pmd)
    ints = [pvr[n] for n, t in outs if t == "Integer"]
    reals = [pvr[n] for n, t in outs if t == "Real"]
    rows = []
    for k in range(STEPS):
        t = k * DT
        proc.setInteger([pvr[n] for n in INPUTS], bridge.getInteger([bvr[n] for n in INPUTS]))
        proc.doStep(currentCommunicationPoint=t, communicationStepSize=DT)
        bridge.doStep(currentCommunicationPoint=t, communicationStepSize=DT)
        rows.append(list(proc.getReal(reals)) + [float(v) for v in proc.getInteger(ints)])
    for f in (bridge, proc):
        f.terminate()
        f.freeInstance()
    return np.array(rows)


@pytest.fixture(scope="module")
def chain3(bridge3, processor3, tmp_path_factory):
    return run_chain3(bridge3, processor3, tmp_path_factory)


def test_fmu3slave_chain_equals_the_fmi2_chain_bit_for_bit(chain3, fmu_path, processor_fmu,
                                                           tmp_path_factory):
    names, rows3 = chain3
    rows2 = run_chain2(fmu_path, processor_fmu, tmp_path_factory)
    assert rows3.shape == rows2.shape == (STEPS, len(names))
    for i, name in enumerate(names):
        bad = np.flatnonzero(bits(rows3[:, i]) != bits(rows2[:, i]))
        assert bad.size == 0, f"{name}: {bad.size} rows differ, first {bad[0]}"
    kurtosis = rows3[:, names.index("kurtosis_filtered")]
    assert np.count_nonzero(kurtosis) > 5000, "the crossing was processed"


def test_fmu3slave_chain_equals_tsd_simulate_processed(chain3, tsd_bin, fmu_path, tmp_path):
    names, rows3 = chain3
    out = tmp_path / "processed.csv"
    subprocess.run([tsd_bin, "simulate", "--fmu", fmu_path, "--processed", "--filter", "q31",
                    "--damage", "0.3", "--snr", "75", "--seed", "3", "--out", str(out)],
                   check=True, cwd=ROOT)
    lines = out.read_text().splitlines()
    header = lines[0].split(",")
    data = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    for i, name in enumerate(names):
        ref = data[:STEPS, header.index(name)]
        bad = np.flatnonzero(bits(rows3[:, i]) != bits(ref))
        assert bad.size == 0, f"{name}: {bad.size} rows differ, first {bad[0]}"


def test_a_state_saved_half_way_and_restored_ends_bit_identical(bridge3, tmp_path_factory):
    fmu, vr, md = slave(FMU3Slave, bridge3, "state3", tmp_path_factory)
    reals = [v.valueReference for v in md.modelVariables
             if v.causality == "output" and v.type == "Float64"]
    fmu.setFloat64([vr["damage"], vr["snr"]], [0.3, 75.0])
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()

    def run(k0, k1):
        for k in range(k0, k1):
            fmu.doStep(currentCommunicationPoint=k * DT, communicationStepSize=DT)
        return bits(fmu.getFloat64(reals)), fmu.getUInt32([vr["odometer_counts"]])

    run(0, STEPS // 2)
    state = fmu.getFMUState()
    blob = fmu.serializeFMUState(state)
    end = run(STEPS // 2, STEPS)
    fmu.freeFMUState(state)
    fmu.reset()
    restored = fmu.deserializeFMUState(blob)
    fmu.setFMUState(restored)
    again = run(STEPS // 2, STEPS)
    assert np.array_equal(again[0], end[0]) and again[1] == end[1] == [124_000_000]
    fmu.freeFMUState(restored)
    fmu.terminate()
    fmu.freeInstance()
