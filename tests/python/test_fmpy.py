"""TsdBridge.fmu in fmpy: validation, bit identity with `tsd simulate`, variable
communication steps, the vehicle_speed input, get/set/serialize FMU state, and the FMU's share
of fmpy's wall time (written to target/fmu/fmpy-timing.txt, not asserted)."""
import pathlib
import subprocess
import sys
import time

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parents[2]
CSV_SCALARS = ["x_front", "bounce", "pitch", "axle1", "axle2", "force1", "force2", "w_mid"]


def csv_columns(n):
    return CSV_SCALARS + [f"{p}{i}" for p in ("h", "road", "bridge") for i in range(1, n + 1)]


def test_fmpy_validate_is_clean(fmu_path):
    assert validate_fmu(fmu_path) == []
    # The command-line tool of the same venv, as a user would run it.
    fmpy_cli = pathlib.Path(sys.executable).parent / "fmpy"
    out = subprocess.run([str(fmpy_cli), "validate", fmu_path], capture_output=True, text=True)
    assert out.returncode == 0 and "No problems found" in out.stdout, out.stdout + out.stderr


def test_model_description_vocabulary(fmu_path):
    md = read_model_description(fmu_path)
    assert md.coSimulation.modelIdentifier == "TsdBridge"
    assert md.coSimulation.canHandleVariableCommunicationStepSize
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    assert not md.coSimulation.canBeInstantiatedOnlyOncePerProcess
    by_name = {v.name: v for v in md.modelVariables}
    for name in csv_columns(5) + ["pitch_measured"]:
        assert by_name[name].causality == "output" and by_name[name].type == "Real", name
    for name in ["h1_counts", "h5_counts", "pitch_counts", "odometer_counts"]:
        assert by_name[name].causality == "output" and by_name[name].type == "Integer", name
    speed = by_name["vehicle_speed"]
    assert (speed.causality, speed.variability, speed.start) == ("input", "continuous", "20")
    # Parameters are named as the CLI options without dashes.
    for name in ["damage", "crack_position", "speed", "road", "road_class", "tyre_patch", "seed",
                 "track", "sensors", "snr", "noise_std", "integrator", "elements", "dt"]:
        assert by_name[name].causality == "parameter", name
    assert md.defaultExperiment.stopTime == "6.2"


# (FMI start values, the same as `tsd simulate` options)
CASES = [
    ({"damage": 0.3, "seed": 7, "snr": 75.0}, ["--damage", "0.3", "--seed", "7", "--snr", "75"]),
    ({"damage": 0.1, "sensors": 3, "road": "smooth", "noise_std": 5e-6, "integrator": "newmark",
      "track": 4},
     ["--damage", "0.1", "--sensors", "3", "--road", "smooth", "--noise-std", "5e-6",
      "--integrator", "newmark", "--track", "4"]),
]


@pytest.mark.parametrize("start_values,options", CASES)
def test_simulate_fmu_is_bit_identical_to_tsd_simulate(fmu_path, tsd_bin, tmp_path, start_values,
                                                        options):
    csv = tmp_path / "crossing.csv"
    subprocess.run([tsd_bin, "simulate", "--in-process", *options, "--out", str(csv)],
                   check=True, cwd=ROOT)
    reference = np.genfromtxt(csv, delimiter=",", names=True)
    n = start_values.get("sensors", 5)
    columns = csv_columns(n)
    assert list(reference.dtype.names) == ["t"] + columns
    result = simulate_fmu(fmu_path, output_interval=1e-3, start_values=start_values,
                          output=columns)
    assert len(result) == len(reference) == 6201
    np.testing.assert_allclose(result["time"], reference["t"], rtol=0, atol=1e-12)
    for name in columns:
        fmu_bits = result[name].view(np.uint64)
        ref_bits = np.ascontiguousarray(reference[name]).view(np.uint64)
        mismatch = np.flatnonzero(fmu_bits != ref_bits)
        assert mismatch.size == 0, (
            f"{name}: {mismatch.size} samples differ, first at t = {reference['t'][mismatch[0]]}: "
            f"{result[name][mismatch[0]]!r} vs {reference[name][mismatch[0]]!r}")


def test_output_interval_1ms_and_0_3s_to_exactly_1s(fmu_path):
    fine = simulate_fmu(fmu_path, stop_time=1.0, output_interval=1e-3,
                        start_values={"damage": 0.2})
    coarse = simulate_fmu(fmu_path, stop_time=1.0, output_interval=0.3,
                          start_values={"damage": 0.2})
    assert len(fine) == 1001 and fine["time"][-1] == 1.0
    # fmpy shortens the last step (canHandleVariableCommunicationStepSize) to end at 1.0.
    np.testing.assert_allclose(coarse["time"], [0.0, 0.3, 0.6, 0.9, 1.0], rtol=0, atol=1e-12)
    assert coarse["time"][-1] == 1.0
    # Every coarse point lies on the 1 ms grid: same state as the fine run, up to round-off of
    # the communication points.
    for i, t in enumerate(coarse["time"]):
        k = int(round(t * 1000))
        for name in ["x_front", "bounce", "pitch", "w_mid", "h1", "force1"]:
            assert coarse[name][i] == pytest.approx(fine[name][k], rel=1e-9, abs=1e-15), (name, t)


def test_speed_input_ramp_gives_the_position_it_implies(fmu_path):
    dt = 1e-3
    # 20 m/s, ramp to 25 m/s between 1 and 2 s, then constant; fmpy applies the input at
    # every communication point and the FMU holds it over the step.
    signal = np.array([(0.0, 20.0), (1.0, 20.0), (2.0, 25.0), (3.0, 25.0)],
                      dtype=[("time", np.float64), ("vehicle_speed", np.float64)])
    result = simulate_fmu(fmu_path, stop_time=3.0, output_interval=dt, input=signal,
                          start_values={"road": "smooth"}, output=["x_front", "vehicle_speed"])
    v = result["vehicle_speed"]
    # The value recorded after step k is the one applied during step k.
    expected = [-100.0]
    for k in range(len(result) - 1):
        expected.append(expected[-1] + v[k + 1] * dt)
    assert np.array_equal(result["x_front"], np.array(expected)), "position integrates the input"
    np.testing.assert_allclose(v, np.interp(result["time"] - np.r_[0.0, np.full(len(v) - 1, dt)],
                                            signal["time"], signal["vehicle_speed"]),
                               rtol=0, atol=1e-9)
    # Against the exact integral of the ramp (a = 5 m/s^2 on [1, 2] s): holding the input over
    # each step (left Riemann sum) lags by exactly a dt (t - 1) / 2 during the ramp, 2.5 mm after.
    t = result["time"]
    ramp = np.clip(t - 1.0, 0.0, 1.0)
    exact = -100.0 + 20.0 * t + 2.5 * ramp**2 + 5.0 * np.clip(t - 2.0, 0.0, None)
    lag = 5.0 * dt * ramp / 2.0
    np.testing.assert_allclose(result["x_front"], exact - lag, rtol=0, atol=1e-9)
    assert result["x_front"][-1] == pytest.approx(-100.0 + 60.0 + 2.5 + 5.0 - 2.5e-3, abs=1e-9)


def _slave(unzipped, md, name):
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate()
    return fmu


def _outputs(md):
    reals = [v.valueReference for v in md.modelVariables
             if v.causality == "output" and v.type == "Real"]
    ints = [v.valueReference for v in md.modelVariables
            if v.causality == "output" and v.type == "Integer"]
    return reals, ints


def _run(fmu, t, n, reals, ints, h=1e-3):
    rows = []
    for k in range(n):
        fmu.doStep(currentCommunicationPoint=t + k * h, communicationStepSize=h)
        rows.append((fmu.getReal(reals), fmu.getInteger(ints)))
    return rows, t + n * h


def test_fmpy_get_set_and_serialize_state(fmu_path, unzipped):
    md = read_model_description(fmu_path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    reals, ints = _outputs(md)
    fmu = _slave(unzipped, md, "state")
    fmu.setReal([vr["damage"], vr["snr"]], [0.3, 75.0])
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    _, t = _run(fmu, 0.0, 2000, reals, ints)
    state = fmu.getFMUstate()
    first, _ = _run(fmu, t, 1000, reals, ints)
    fmu.setFMUstate(state)
    again, _ = _run(fmu, t, 1000, reals, ints)
    assert again == first
    blob = fmu.serializeFMUstate(state)
    restored = fmu.deSerializeFMUstate(blob)
    fmu.setFMUstate(restored)
    assert _run(fmu, t, 1000, reals, ints)[0] == first
    fmu.freeFMUstate(state)
    fmu.freeFMUstate(restored)
    fmu.terminate()
    fmu.freeInstance()


def test_declared_ranges_and_the_error_state_from_fmpy(fmu_path, unzipped):
    """fmpy sees the validity ranges as min/max (an exclusive bound in the description); an
    out-of-range fmi2SetReal fails and leaves the instance in the error state until reset."""
    from fmpy.fmi1 import FMICallException

    md = read_model_description(fmu_path)
    by_name = {v.name: v for v in md.modelVariables}
    for name, lo, hi, words in [("damage", "0", "1", "0 <= damage < 1"),
                                ("span", "0", "10000", "0 < span <= 10000"),
                                ("vehicle_speed", "0", "100", "0 < vehicle_speed <= 100"),
                                ("seed", "0", "2147483647", "0 <= seed <= 2147483647"),
                                ("snr", "0", "300", "snr = 0 (off) or 0 < snr <= 300")]:
        v = by_name[name]
        assert (v.min, v.max) == (lo, hi), name
        assert words in v.description, v.description
    assert by_name["x_front"].min is None and by_name["road"].min is None
    fmu = _slave(unzipped, md, "ranges")
    damage, span = by_name["damage"].valueReference, by_name["span"].valueReference
    with pytest.raises(FMICallException):
        fmu.setReal([damage, span], [0.5, 1.0e5])
    assert fmu.getReal([damage]) == [0.0], "the vector set changed nothing"
    with pytest.raises(FMICallException):
        fmu.setupExperiment(startTime=0.0)  # refused in the error state
    fmu.reset()
    fmu.setReal([damage, span], [0.5, 30.0])
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    assert fmu.getReal([damage, span]) == [0.5, 30.0]
    fmu.terminate()
    fmu.freeInstance()


def test_fmu_share_of_fmpy_wall_time(fmu_path):
    """One paper crossing (ISO road, 5 sensors, damage 0.3, seed 7, SNR 75) at 1 ms output
    interval: fmpy.simulate_fmu's wall time against the FMU's own time for the same calls
    (instantiate .. free, doStep + every output per step), measured natively by the C test
    program. Medians of 5. Reported, not asserted (no timed tests)."""
    import os
    import statistics

    crossing = os.environ.get("TSD_C_CROSSING")
    if not crossing:
        pytest.skip("TSD_C_CROSSING not set (cargo xtask test builds tests/c/fmi/crossing.c)")
    md = read_model_description(fmu_path)
    start_values = {"damage": 0.3, "seed": 7, "snr": 75.0}
    walls = []
    for _ in range(5):
        t0 = time.perf_counter()
        result = simulate_fmu(fmu_path, output_interval=1e-3, start_values=start_values)
        walls.append(time.perf_counter() - t0)
        assert len(result) == 6201
    total = statistics.median(walls)
    out = subprocess.run([crossing, md.guid, "--bench"], check=True, capture_output=True,
                         text=True).stdout
    own = float(out.split("fmu-seconds:")[1])
    text = (f"fmpy.simulate_fmu, one paper crossing at 1 ms output interval: {total * 1e3:.1f} ms "
            f"wall (median of 5); the FMU's own time for the same calls {own * 1e3:.2f} ms = "
            f"{100 * own / total:.1f} % of fmpy's time\n")
    print(text)
    path = ROOT / "target" / "fmu" / "fmpy-timing.txt"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
