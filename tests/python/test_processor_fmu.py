"""TsdProcessor.fmu in fmpy: validation, the variable contract (inputs = TsdBridge's Integer
outputs by name, parameters with firmware-core's ranges and the harness's start values), a
co-simulation with TsdBridge.fmu at 1 ms (the frame timing), k-frame steps, FMU state
serialization and the error of a bad parameter. `cargo xtask test` sets TSD_PROCESSOR_FMU."""
import os
import pathlib
import subprocess
import sys

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
INPUTS = ["h1_counts", "h2_counts", "h3_counts", "h4_counts", "h5_counts", "pitch_counts",
          "odometer_counts"]
INDICATORS = ["curvature", "curvature_no_pitch", "kurtosis"]


@pytest.fixture(scope="module")
def processor_path():
    path = pathlib.Path(os.environ.get("TSD_PROCESSOR_FMU",
                                       ROOT / "target" / "fmu" / "TsdProcessor.fmu"))
    if not path.exists():
        pytest.fail(f"{path} missing: run `cargo xtask fmu` first")
    return str(path)


def slave(path, md, name, tmp_path_factory):
    unzipped = extract(path, unzipdir=str(tmp_path_factory.mktemp(name)))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate()
    return fmu


def test_fmpy_validate_is_clean(processor_path):
    assert validate_fmu(processor_path) == []
    fmpy_cli = pathlib.Path(sys.executable).parent / "fmpy"
    out = subprocess.run([str(fmpy_cli), "validate", processor_path], capture_output=True,
                         text=True)
    assert out.returncode == 0 and "No problems found" in out.stdout, out.stdout + out.stderr


def test_variable_contract(processor_path, fmu_path):
    md = read_model_description(processor_path)
    assert md.coSimulation.modelIdentifier == "TsdProcessor"
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    assert not md.coSimulation.providesDirectionalDerivative
    by_name = {v.name: v for v in md.modelVariables}
    # The inputs are exactly the bridge's Integer outputs, so connections go name to name.
    bridge = read_model_description(fmu_path)
    bridge_ints = [v.name for v in bridge.modelVariables
                   if v.causality == "output" and v.type == "Integer"]
    assert bridge_ints == INPUTS
    for name in INPUTS:
        v = by_name[name]
        assert (v.type, v.causality, v.variability, v.start) == ("Integer", "input",
                                                                 "discrete", "0"), name
    for i in INDICATORS:
        for stage in ("raw", "filtered"):
            v = by_name[f"{i}_{stage}"]
            assert (v.type, v.causality, v.unit) == ("Real", "output", "m")
    assert (by_name["status"].type, by_name["frame_count"].type) == ("Integer", "Integer")
    delay = by_name["filter_group_delay"]
    assert (delay.variability, delay.initial) == ("constant", "exact")
    assert abs(float(delay.start) - 0.04577) < 5e-6
    # Parameters: firmware-core's Config field names, ranges and the harness's start values.
    for name, start, lo, hi in [("sensor_count", "5", "3", "5"),
                                ("sensor_spacing_m", "1", "0.1", "10"),
                                ("sample_rate_hz", "1000", "1000", "1000"),
                                ("speed_max_m_s", "100", "0.001", "100"),
                                ("max_gap_frames", "10", "0", "1000")]:
        v = by_name[name]
        assert (v.causality, v.variability, v.start, v.min, v.max) == (
            "parameter", "fixed", start, lo, hi), name
    assert by_name["shift_mode"].start == "distance"
    assert by_name["filter"].start == "q31"
    assert by_name["indicators"].start == "curvature,curvature_no_pitch,kurtosis"


def test_cosimulation_with_the_bridge_at_1ms(processor_path, fmu_path, tmp_path_factory):
    """The frame pushed by the step starting at t carries the bridge's outputs at t: after the
    step, travelled is that frame's odometer (bit for bit) and frame_count the frames so far."""
    bmd = read_model_description(fmu_path)
    pmd = read_model_description(processor_path)
    bvr = {v.name: v.valueReference for v in bmd.modelVariables}
    pvr = {v.name: v.valueReference for v in pmd.modelVariables}
    bridge = slave(fmu_path, bmd, "bridge", tmp_path_factory)
    proc = slave(processor_path, pmd, "processor", tmp_path_factory)
    for f in (bridge, proc):
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.exitInitializationMode()
    h = 1e-3
    outs = [pvr[n] for n in ("travelled", "curvature_raw", "curvature_filtered",
                             "kurtosis_raw")]
    status_seen = set()
    for k in range(1500):
        t = k * h
        counts = bridge.getInteger([bvr[n] for n in INPUTS])
        proc.setInteger([pvr[n] for n in INPUTS], counts)
        proc.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        bridge.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        travelled, curvature, filtered, kurtosis = proc.getReal(outs)
        status, frames = proc.getInteger([pvr["status"], pvr["frame_count"]])
        assert frames == k + 1
        odometer = counts[6] & 0xFFFFFFFF
        assert travelled == odometer * 1e-6, (k, travelled, odometer)
        status_seen.add(status)
        if k >= 150:
            # 20 m/s, 1 m spacing: both shift buffers reach back; indicators are computed.
            assert status & 3 == 3, (k, status)
            assert abs(curvature) < 0.01 and abs(kurtosis) < 0.01
    assert 36 in status_seen  # frame 0: restarted, warming up
    assert filtered != 0.0
    for f in (bridge, proc):
        f.terminate()
        f.freeInstance()


def test_k_frame_steps_state_serialization_and_errors(processor_path, tmp_path_factory):
    md = read_model_description(processor_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = slave(processor_path, md, "k", tmp_path_factory)
    with pytest.raises(FMICallException):
        fmu.setReal([vr["sensor_spacing_m"]], [20.0])
    fmu.reset()
    fmu.setString([vr["filter"]], ["f32"])
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    ins = [vr[n] for n in INPUTS]
    outs = [vr[f"{i}_{s}"] for i in INDICATORS for s in ("raw", "filtered")] + [vr["travelled"]]

    def run(t, steps, k):
        values = []
        for n in range(steps):
            frame = int(round(t * 1000))
            pitch = 10000 if frame >= 200 else 0
            h = [500000 + (2 - i) * pitch // 100 for i in range(5)]
            fmu.setInteger(ins, h + [pitch, frame * 20000])
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=k * 1e-3)
            t = round(t + k * 1e-3, 9)
            values.append(fmu.getReal(outs) + fmu.getInteger([vr["status"], vr["frame_count"]]))
        return values, t

    _, t = run(0.0, 60, 3)  # 3-frame steps: 180 frames
    assert fmu.getInteger([vr["frame_count"]]) == [180]
    state = fmu.getFMUstate()
    first, _ = run(t, 100, 2)
    blob = fmu.serializeFMUstate(state)
    restored = fmu.deSerializeFMUstate(blob)
    fmu.setFMUstate(restored)
    again, _ = run(t, 100, 2)
    assert again == first
    assert any(v[0] != 0.0 for v in first)  # the pitch step shows in the raw curvature
    fmu.freeFMUstate(state)
    fmu.freeFMUstate(restored)
    with pytest.raises(FMICallException):
        fmu.doStep(currentCommunicationPoint=0.38, communicationStepSize=2.5e-3)
    fmu.freeInstance()
