"""TsdSystem.ssp (TsdBridge.fmu -> TsdProcessor.fmu) in real SSP importers, and `tsd cosim`.

For a damaged (0.3), noisy (SNR 75 dB) paper crossing in both sensor layouts and both filter
variants, the processor FMU's outputs at 1 ms steps through the SSP in ecospy and in libcosimpy
and through `tsd cosim` equal `tsd simulate --processed` bit for bit, every row. fmpy's
`simulate_ssp` cannot reproduce them (it hands the processor 0 instead of the bridge's initial
outputs in the first step, ignores the SSD's parameter bindings and cannot set String
parameters: see tests/python/README.md); its test pins exactly that. Broken packages (a
connection to an unknown variable, a missing FMU) give the errors the README lists.

Row alignment: `tsd simulate --processed` row k is frame k (the bridge sample at t = k dt); the
processor pushes frame k in the step from k dt to (k + 1) dt, so an importer's values read after
that step (time (k + 1) dt) are row k; `tsd cosim` writes row k with t = k dt.
"""
import os
import pathlib
import shutil
import subprocess
import time
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description

ROOT = pathlib.Path(__file__).resolve().parents[2]
# The crossing: the paper scenario (100 m approach, 6.2 s, 6200 steps) cracked and noisy; both
# layouts, both filters. The whole file takes about a minute.
SCENARIO = ["--damage", "0.3", "--snr", "75", "--seed", "3"]
CASES = [(sensors, f) for sensors in (3, 5) for f in ("q31", "f32")]
DT = 1e-3
# Status bit of a processor frame whose kurtosis was computed (firmware-core status).
KURTOSIS_VALID = 1 << 1


def read_csv(path):
    """Header and columns of a CSV of numbers, parsed with float() (correctly rounded)."""
    lines = pathlib.Path(path).read_text().splitlines()
    header = lines[0].split(",")
    rows = [[float(v) for v in line.split(",")] for line in lines[1:]]
    data = np.array(rows, dtype=np.float64)
    return {name: data[:, i] for i, name in enumerate(header)}


def processor_outputs(processor_fmu):
    md = read_model_description(processor_fmu)
    return [(v.name, v.type) for v in md.modelVariables if v.causality == "output"]


def constant_outputs(processor_fmu):
    md = read_model_description(processor_fmu)
    return {v.name for v in md.modelVariables
            if v.causality == "output" and v.variability == "constant"}


def assert_bit_identical(name, got, expected, what):
    got, expected = np.asarray(got, dtype=np.float64), np.asarray(expected, dtype=np.float64)
    assert got.shape == expected.shape, f"{what} {name}: {got.shape} vs {expected.shape}"
    bad = np.flatnonzero(got.view(np.uint64) != expected.view(np.uint64))
    assert bad.size == 0, (f"{what} {name}: {bad.size} of {got.size} rows differ, first row "
                           f"{bad[0]}: {got[bad[0]]!r} vs {expected[bad[0]]!r}")


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("ssp")


@pytest.fixture(scope="module")
def reference(tsd_bin, fmu_path, workdir):
    """`tsd simulate --processed` per case (through the bridge FMU), as columns."""
    cache = {}

    def get(sensors, filt):
        if (sensors, filt) not in cache:
            out = workdir / f"reference-{sensors}-{filt}.csv"
            subprocess.run([tsd_bin, "simulate", "--fmu", fmu_path, "--processed", "--filter", filt,
                            "--sensors", str(sensors), *SCENARIO, "--out", str(out)],
                           check=True, cwd=ROOT)
            cache[(sensors, filt)] = read_csv(out)
        return cache[(sensors, filt)]

    return get


@pytest.fixture(scope="module")
def ssp_of(tsd_bin, fmu_path, processor_fmu, workdir):
    """`tsd ssp` of a case: TsdSystem.ssp with that crossing's parameters bound."""

    def make(sensors, filt):
        out = workdir / f"TsdSystem-{sensors}-{filt}.ssp"
        if not out.exists():
            subprocess.run([tsd_bin, "ssp", "--bridge", fmu_path, "--processor", processor_fmu,
                            "--filter", filt, "--sensors", str(sensors), *SCENARIO,
                            "--out", str(out)], check=True, cwd=ROOT)
        return str(out)

    return make


# ---- the importers, each returning {output name: values after steps 1..steps} -------------

def run_ecos(ssp, names, steps, constants=()):
    """ecospy: the SSD's parameter set by name, then one step and a read per output (a
    constant output once)."""
    from ecospy import EcosSimulation

    values = {n: np.empty(steps) for n, _ in names}
    with EcosSimulation(ssp_path=ssp, step_size=DT) as sim:
        sim.init(parameter_set="crossing")
        getters = [(n, sim.get_integer if t == "Integer" else sim.get_real, f"processor::{n}")
                   for n, t in names]
        for n, get, ident in getters:
            if n in constants:
                values[n][:] = get(ident)
        getters = [g for g in getters if g[0] not in constants]
        for k in range(steps):
            sim.step(1)
            for n, get, ident in getters:
                values[n][k] = get(ident)
        sim.terminate()
    return values


def run_libcosim(ssp, names, steps, constants=()):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_ssp_file(ssp, step_size=int(round(DT * 1e9)))
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    idx = ex.slave_index_from_instance_name("processor")
    refs = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}
    reals = [n for n, t in names if t == "Real"]
    ints = [n for n, t in names if t == "Integer"]
    values = {n: np.empty(steps) for n, _ in names}
    for k in range(steps):
        ex.step(1)
        for n, v in zip(reals, observer.last_real_values(idx, [refs[n] for n in reals])):
            values[n][k] = v
        for n, v in zip(ints, observer.last_integer_values(idx, [refs[n] for n in ints])):
            values[n][k] = v
    return values


IMPORTERS = {"ecospy": run_ecos, "libcosimpy": run_libcosim}


@pytest.mark.parametrize("importer", sorted(IMPORTERS))
@pytest.mark.parametrize("sensors,filt", CASES)
def test_ssp_in_importer_equals_tsd_simulate_processed(importer, sensors, filt, reference, ssp_of,
                                                         processor_fmu):
    ref = reference(sensors, filt)
    names = processor_outputs(processor_fmu)
    assert {n for n, _ in names} <= set(ref), "tsd simulate --processed lacks a processor output"
    steps = len(ref["t"]) - 1
    got = IMPORTERS[importer](ssp_of(sensors, filt), names, steps, constant_outputs(processor_fmu))
    for n, _ in names:
        assert_bit_identical(n, got[n], ref[n][:steps], importer)
    # Not vacuous: the crossing was processed and the filter variant matters.
    assert np.count_nonzero(ref["status"].astype(int) & KURTOSIS_VALID) > (steps // 2 if sensors == 5 else -1)
    assert np.ptp(ref["curvature_filtered"]) > 0


@pytest.mark.parametrize("importer", sorted(IMPORTERS))
def test_ssp_carries_its_road_file(importer, tsd_bin, fmu_path, processor_fmu, tmp_path):
    """`tsd ssp --road file:` packs the profile into the bridge FMU: with the file gone from
    the disk, the importer's bridge reads it from its own resources and the processor's outputs
    equal `tsd simulate --processed` on the file, bit for bit."""
    x = np.arange(-120.0, 40.0001, 0.1)
    np.savetxt(tmp_path / "measured.csv", np.column_stack([x, 2e-3 * np.sin(0.7 * x)]),
               delimiter=",", header="x,elevation", comments="", fmt="%.17g")
    ref_csv, ssp = tmp_path / "reference.csv", tmp_path / "road.ssp"
    road = ["--road", "file:measured.csv", *SCENARIO]
    subprocess.run([tsd_bin, "simulate", "--fmu", fmu_path, "--processed", *road,
                    "--out", str(ref_csv)], check=True, cwd=tmp_path)
    subprocess.run([tsd_bin, "ssp", "--bridge", fmu_path, "--processor", processor_fmu, *road,
                    "--out", str(ssp)], check=True, cwd=tmp_path)
    (tmp_path / "measured.csv").unlink()
    with zipfile.ZipFile(ssp) as z:
        assert str(tmp_path) not in z.read("SystemStructure.ssd").decode()
    ref = read_csv(ref_csv)
    names = processor_outputs(processor_fmu)
    steps = len(ref["t"]) - 1
    got = IMPORTERS[importer](str(ssp), names, steps, constant_outputs(processor_fmu))
    for n, _ in names:
        assert_bit_identical(n, got[n], ref[n][:steps], importer)


@pytest.mark.parametrize("sensors,filt", CASES)
def test_tsd_cosim_equals_tsd_simulate_processed(sensors, filt, tsd_bin, fmu_path, processor_fmu,
                                                 reference, workdir):
    out = workdir / f"cosim-{sensors}-{filt}.csv"
    subprocess.run([tsd_bin, "cosim", "--bridge", fmu_path, "--processor", processor_fmu,
                    "--filter", filt, "--sensors", str(sensors), *SCENARIO, "--out", str(out)],
                   check=True, cwd=ROOT)
    got, ref = read_csv(out), reference(sensors, filt)
    assert list(got) == ["t"] + [n for n, _ in processor_outputs(processor_fmu)]
    for n in got:
        assert_bit_identical(n, got[n], ref[n], "tsd cosim")


def test_filter_variants_differ(reference):
    q31, f32 = reference(5, "q31"), reference(5, "f32")
    assert np.array_equal(q31["kurtosis_raw"], f32["kurtosis_raw"])
    assert not np.array_equal(q31["kurtosis_filtered"], f32["kurtosis_filtered"])


def bridge_only_ssp(fmu_path, out, parameters):
    """An SSP of the bridge alone (connectors: its Integer outputs and x_front)."""
    md = read_model_description(fmu_path)
    outputs = [v for v in md.modelVariables if v.causality == "output"
               and (v.type == "Integer" or v.name == "x_front")]
    connectors = "".join(f'<ssd:Connector name="{v.name}" kind="output"><ssc:{v.type}/>'
                         f'</ssd:Connector>' for v in outputs)
    params = "".join(f'<ssv:Parameter name="{n}"><ssv:{t} value="{v}"/></ssv:Parameter>'
                     for n, (t, v) in parameters.items())
    ssd = f"""<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
 xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
 xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0"
 name="Bridge"><ssd:System name="Bridge"><ssd:Elements>
<ssd:Component name="bridge" type="application/x-fmu-sharedlibrary"
 source="resources/TsdBridge.fmu"><ssd:Connectors>{connectors}</ssd:Connectors>
<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
<ssv:ParameterSet version="1.0" name="crossing"><ssv:Parameters>{params}</ssv:Parameters>
</ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
</ssd:Component></ssd:Elements></ssd:System></ssd:SystemStructureDescription>
"""
    with zipfile.ZipFile(out, "w") as z:
        z.writestr("SystemStructure.ssd", ssd)
        z.write(fmu_path, "resources/TsdBridge.fmu")
    return str(out)


def test_importers_run_the_bridge_alone(fmu_path, tsd_bin, tmp_path):
    """The importers are installed and load this project's FMU from an SSP with its parameter
    binding (Real, Integer, String): x_front equals `tsd simulate` bit for bit."""
    from ecospy import EcosSimulation
    from fmpy.ssp.simulation import simulate_ssp
    from fmpy.ssp.ssd import Parameter, ParameterSet

    bound = {"approach_length": ("Real", "10"), "sensors": ("Integer", "3"),
             "road": ("String", "smooth"), "damage": ("Real", "0.3")}
    ssp = bridge_only_ssp(fmu_path, tmp_path / "bridge.ssp", bound)
    csv = tmp_path / "bridge.csv"
    subprocess.run([tsd_bin, "simulate", "--fmu", fmu_path, "--approach-length", "10",
                    "--sensors", "3", "--road", "smooth", "--damage", "0.3", "--out", str(csv)],
                   check=True, cwd=ROOT)
    ref = read_csv(csv)
    steps = len(ref["t"]) - 1
    with EcosSimulation(ssp_path=ssp, step_size=DT) as sim:
        sim.init(parameter_set="crossing")
        x = []
        for _ in range(steps):
            sim.step(1)
            x.append(sim.get_real("bridge::x_front"))
        sim.terminate()
    assert_bit_identical("x_front", x, ref["x_front"][1:], "ecospy")
    x = run_libcosim_bridge(ssp, steps)
    assert_bit_identical("x_front", x, ref["x_front"][1:], "libcosimpy")
    # fmpy: the binding only through its parameter_set argument, without the String.
    ps = ParameterSet(parameters=[Parameter(name=f"bridge.{n}", type=t, value=v)
                                  for n, (t, v) in bound.items() if t != "String"])
    r = simulate_ssp(ssp, stop_time=steps * DT, step_size=DT, parameter_set=ps)
    # fmpy steps while its summed time is below the stop time: one step more here.
    assert len(r) in (steps, steps + 1)
    # Same motion (the road only changes the readings).
    assert_bit_identical("x_front", r["bridge.x_front"][:steps], ref["x_front"][1:], "fmpy")


def run_libcosim_bridge(ssp, steps):
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    ex = CosimExecution.from_ssp_file(ssp, step_size=int(round(DT * 1e9)))
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    idx = ex.slave_index_from_instance_name("bridge")
    ref = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}["x_front"]
    x = []
    for _ in range(steps):
        ex.step(1)
        x.append(observer.last_real_values(idx, [ref])[0])
    return x


# ---- fmpy ---------------------------------------------------------------------------------

def fmpy_parameter_set(ssp):
    """The SSD's parameter bindings as the ParameterSet fmpy's simulate_ssp takes (it does not
    read them itself), names prefixed with the component; String values are left out (fmpy's
    set_value cannot set Strings); returns the set and the left-out String values."""
    from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd

    ssd = read_ssd(ssp)
    out, strings = ParameterSet(), {}
    for component in ssd.system.elements:
        for binding in component.parameterBindings:
            for values in binding.parameterValues:
                for p in values.parameters:
                    name = f"{component.name}.{p.name}"
                    if p.type == "String":
                        strings[name] = p.value
                    else:
                        out.parameters.append(Parameter(name=name, type=p.type, value=p.value))
    return out, strings


def test_fmpy_simulate_ssp_feeds_zero_in_the_first_step(ssp_of, reference, processor_fmu):
    from fmpy.ssp.simulation import simulate_ssp

    ssp = ssp_of(5, "q31")
    ref = reference(5, "q31")
    steps = len(ref["t"]) - 1
    parameters, strings = fmpy_parameter_set(ssp)
    # Every String binding of the q31 case is the FMUs' start value, so leaving them out loses
    # nothing here (the f32 case cannot be run: filter is a String).
    assert strings["processor.filter"] == "q31" and strings["bridge.road"] == "iso"
    result = simulate_ssp(ssp, stop_time=steps * DT, step_size=DT, parameter_set=parameters)
    assert len(result) in (steps, steps + 1)  # steps while its summed time < stop time
    result = result[:steps]
    # fmpy's row k carries time k dt and the values after the step from k dt.
    np.testing.assert_allclose(result["time"], np.arange(steps) * DT, rtol=0, atol=1e-9)
    x = result["bridge.x_front"]
    assert x[0] == ref["x_front"][1]
    # Frame counting and the odometer path are the same ...
    assert_bit_identical("frame_count", result["processor.frame_count"], ref["frame_count"][:steps],
                         "fmpy")
    assert_bit_identical("travelled", result["processor.travelled"], ref["travelled"][:steps],
                         "fmpy")
    # ... but the first frame was all zeros (connectors start at 0.0 and are copied only after a
    # step), not the bridge at rest: the first indicators that reach back to it differ.
    first = int(np.flatnonzero(ref["status"][:steps].astype(int) & KURTOSIS_VALID)[0])
    assert result["processor.kurtosis_raw"][first] != ref["kurtosis_raw"][first]
    assert not np.array_equal(result["processor.kurtosis_filtered"], ref["kurtosis_filtered"][:steps])


def test_fmpy_simulate_ssp_ignores_the_bindings(ssp_of):
    from fmpy.ssp.simulation import simulate_ssp

    # Bound: approach_length of the paper scenario (100 m) and 3 sensors; unbound, the bridge
    # runs its start values, so only the parameter_set argument makes a scenario.
    result = simulate_ssp(ssp_of(3, "q31"), stop_time=5 * DT, step_size=DT)
    assert result["bridge.x_front"][0] == -100.0 + 20.0 * DT


# ---- broken packages ----------------------------------------------------------------------

def rewrite(ssp, out, ssd_edit=None, drop=None):
    with zipfile.ZipFile(ssp) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        for item in src.infolist():
            if item.filename == drop:
                continue
            data = src.read(item)
            if item.filename == "SystemStructure.ssd" and ssd_edit:
                data = ssd_edit(data.decode()).encode()
            dst.writestr(item, data)
    return str(out)


def misspelt(text):
    # A connection (and its connector) naming a variable the processor FMU does not have.
    return (text.replace('endConnector="h3_counts"', 'endConnector="h3_count"')
            .replace('<ssd:Connector name="h3_counts" kind="input">',
                     '<ssd:Connector name="h3_count" kind="input">'))


def test_broken_connection_errors(ssp_of, tmp_path):
    from ecospy import EcosSimulation
    from fmpy.ssp.simulation import simulate_ssp

    ssp = rewrite(ssp_of(5, "q31"), tmp_path / "broken.ssp", ssd_edit=misspelt)
    with pytest.raises(Exception) as ecos:
        EcosSimulation(ssp_path=ssp, step_size=DT)
    assert str(ecos.value) == "No such int property: processor::h3_count"
    with pytest.raises(KeyError) as fmpy:
        simulate_ssp(ssp, stop_time=2 * DT, step_size=DT)
    assert fmpy.value.args == ("h3_count",)
    assert_libcosim_refuses(ssp)


def assert_libcosim_refuses(ssp):
    # libcosimpy says only that the execution could not be created (no name, no reason).
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    log_output_level(CosimLogLevel.ERROR)
    with pytest.raises(AssertionError, match="Unable to create execution from path"):
        CosimExecution.from_ssp_file(ssp, step_size=int(round(DT * 1e9)))


def test_missing_fmu_errors(ssp_of, tmp_path):
    from ecospy import EcosSimulation
    from fmpy.ssp.simulation import simulate_ssp

    ssp = rewrite(ssp_of(5, "q31"), tmp_path / "missing.ssp", drop="resources/TsdProcessor.fmu")
    with pytest.raises(Exception) as ecos:
        EcosSimulation(ssp_path=ssp, step_size=DT)
    assert str(ecos.value) == "Could not resolve model: resources/TsdProcessor.fmu"
    with pytest.raises(FileNotFoundError) as fmpy:
        simulate_ssp(ssp, stop_time=2 * DT, step_size=DT)
    assert str(fmpy.value).endswith("/resources/TsdProcessor.fmu'")
    assert_libcosim_refuses(ssp)


def test_packaged_ssp_is_the_paper_scenario(processor_fmu, fmu_path):
    """target/fmu/TsdSystem.ssp (cargo xtask fmu): both FMUs, the seven frame connections, the
    processor configured for the bridge's 5 sensors; fmpy's schema validation accepts it."""
    from fmpy.ssp.ssd import read_ssd

    ssp = pathlib.Path(fmu_path).parent / "TsdSystem.ssp"
    with zipfile.ZipFile(ssp) as z:
        assert sorted(z.namelist()) == ["SystemStructure.ssd", "resources/TsdBridge.fmu",
                                        "resources/TsdProcessor.fmu"]
        assert z.read("resources/TsdProcessor.fmu") == pathlib.Path(processor_fmu).read_bytes()
    ssd = read_ssd(str(ssp))  # validates against the SSP 1.0 schema
    connections = [(c.startElement, c.startConnector, c.endElement, c.endConnector)
                   for c in ssd.system.connections]
    inputs = [v.name for v in read_model_description(processor_fmu).modelVariables
              if v.causality == "input"]
    assert connections == [("bridge", n, "processor", n) for n in inputs]
    assert inputs == [f"h{i}_counts" for i in range(1, 6)] + ["pitch_counts", "odometer_counts"]
    bound = {}
    for component in ssd.system.elements:
        for b in component.parameterBindings:
            for s in b.parameterValues:
                bound.update({f"{component.name}.{p.name}": p.value for p in s.parameters})
    assert bound["bridge.sensors"] == "5" and bound["processor.sensor_count"] == "5"
    assert bound["processor.sensor_spacing_m"] == "1" and bound["processor.filter"] == "q31"
