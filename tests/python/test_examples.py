"""The examples run against the packaged FMUs: plot_crossing.py writes a real figure, and
couple_fmus.py gives tsd's kurtosis and places it where the harness does."""
import importlib.util
import pathlib

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def load_example():
    spec = importlib.util.spec_from_file_location("plot_crossing", ROOT / "examples" / "plot_crossing.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_plot_crossing_writes_the_figure_of_a_whole_crossing(fmu_path, tmp_path, capsys):
    out = tmp_path / "crossing.png"
    run = load_example().main(["--fmu", fmu_path, "--out", str(out), "--set", "road=smooth",
                               "--set", "damage=0", "--set", "snr=0"])
    r = run["result"]
    # 100 m approach + 4 m axles + 20 m span at 20 m/s: 6.2 s at 1 ms, t = 0 included.
    assert len(r) == 6201 and abs(r["time"][-1] - 6.2) < 1e-9
    np.testing.assert_allclose(r["x_front"], -100.0 + 20.0 * r["time"], atol=1e-9)
    # Smooth road, healthy bridge: the minimum of docs/facts.md (Crossings), CG near midspan.
    assert -2.80e-3 < run["w_min"] < -2.76e-3
    assert 11.0 < run["x_min"] < 14.0
    # Smooth road and the bridge at rest off it: every reading is the 0.5 m standoff there.
    assert np.all(r["h1"][r["x_front"] < -10.0] == 0.5)
    png = out.read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000
    printed = capsys.readouterr().out
    assert "w_mid minimum -2.7" in printed and f"wrote {out}" in printed


def load_couple_fmus():
    spec = importlib.util.spec_from_file_location("couple_fmus", ROOT / "examples" / "couple_fmus.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_couple_fmus_is_the_paper_path(fmu_path, processor_fmu, placement, tsd_bin, tmp_path,
                                       capsys):
    """examples/couple_fmus.py, a master written by hand with FMU2Slave, gives the kurtosis
    `tsd simulate --processed` gives, bit for bit, for the cracked and the healthy crossing,
    places it on the bridge where the harness does (1 m behind the centre of gravity, under
    sensor D), finds the crack there, and plots both and their difference."""
    import subprocess

    out = tmp_path / "kurtosis.png"
    run = load_couple_fmus().main(["--bridge", fmu_path, "--processor", processor_fmu,
                                   "--placement", placement, "--damage", "0.3",
                                   "--approach-length", "20", "--filter", "f32",
                                   "--out", str(out)])
    csv = tmp_path / "ref.csv"
    subprocess.run([tsd_bin, "simulate", "--fmu", fmu_path, "--processed", "--filter", "f32",
                    "--damage", "0.3", "--snr", "75", "--approach-length", "20",
                    "--out", str(csv)], check=True, cwd=ROOT)
    ref = np.genfromtxt(csv, delimiter=",", names=True)
    n = len(ref)
    # The example stops once x_front has passed span + axle spacing (a summed float): at the
    # crossing's last sample or one after it.
    assert len(run["kurtosis"]) in (n, n + 1)
    assert np.array_equal(run["x_front"][:n], ref["x_front"])
    assert np.array_equal(run["kurtosis"][:n], ref["kurtosis_filtered"])
    assert run["valid"].sum() > n // 2
    # The healthy crossing it subtracts is tsd's healthy crossing of the same seed, and the
    # crack shows: micrometres of difference on the bridge.
    healthy_csv = tmp_path / "healthy.csv"
    subprocess.run([tsd_bin, "simulate", "--fmu", fmu_path, "--processed", "--filter", "f32",
                    "--damage", "0", "--snr", "75", "--approach-length", "20",
                    "--out", str(healthy_csv)], check=True, cwd=ROOT)
    healthy = np.genfromtxt(healthy_csv, delimiter=",", names=True)
    assert np.array_equal(run["healthy_kurtosis"][:n], healthy["kurtosis_filtered"])
    assert np.array_equal(run["difference"], run["kurtosis"] - run["healthy_kurtosis"])
    assert 1e-6 < run["rms"] < 1e-4
    # harness_core::processing::indicator_offset(Five, Kurtosis): 3 spacings behind sensor 1
    # at +2 m; the peak searched 1 m (indicator_half_span) from the supports, as tsd compare
    # does. Placed there, the difference peaks within 1 m of the crack at 13.5 m.
    assert run["offset"] == -1.0 and run["half_span"] == 1.0
    # The frame round(45.77 ms group delay) = 46 frames earlier, 2 m + 1 m behind the front axle.
    np.testing.assert_allclose(run["position"][46:n], ref["x_front"][: n - 46] - 3.0, rtol=0,
                               atol=1e-12)
    assert abs(run["peak"] - 13.5) < 1.0, run["peak"]
    png = out.read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000
    assert f"wrote {out}" in capsys.readouterr().out


def test_couple_fmus_without_the_processor_fmu_says_how_to_get_it(fmu_path, tmp_path):
    missing = tmp_path / "TsdProcessor.fmu"
    with pytest.raises(SystemExit) as exit:
        load_couple_fmus().main(["--bridge", fmu_path, "--processor", str(missing)])
    assert str(exit.value) == f"{missing}: no such file (build it with `cargo xtask fmu`)"
