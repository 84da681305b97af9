"""Shared fixtures for the fmpy importer tests (run by `cargo xtask test`, which sets TSD_FMU
to the packaged FMU and TSD_BIN to the release `tsd` binary)."""
import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def fmu_path():
    path = pathlib.Path(os.environ.get("TSD_FMU", ROOT / "target" / "fmu" / "TsdBridge.fmu"))
    if not path.exists():
        pytest.fail(f"{path} missing: run `cargo xtask fmu` first")
    return str(path)


@pytest.fixture(scope="session")
def processor_fmu(fmu_path):
    """TsdProcessor.fmu, packaged by `cargo xtask fmu` next to TsdBridge.fmu. Skipped only in a
    tree without the processor-fmu crate."""
    path = pathlib.Path(fmu_path).parent / "TsdProcessor.fmu"
    if not path.exists():
        if not (ROOT / "processor-fmu").is_dir():
            pytest.skip("no processor-fmu crate in this tree: no TsdProcessor.fmu to couple")
        pytest.fail(f"{path} missing: run `cargo xtask fmu` first")
    return str(path)


@pytest.fixture(scope="session")
def placement(fmu_path):
    """indicator_placement.json, written by `cargo xtask fmu` next to the FMUs from the
    harness's indicator placement."""
    path = pathlib.Path(fmu_path).parent / "indicator_placement.json"
    if not path.exists():
        pytest.fail(f"{path} missing: run `cargo xtask fmu` first")
    return str(path)


@pytest.fixture(scope="session")
def tsd_bin():
    path = os.environ.get("TSD_BIN")
    if not path:
        pytest.skip("TSD_BIN not set (cargo xtask test sets it to the release tsd binary)")
    return path


@pytest.fixture(scope="session")
def unzipped(fmu_path, tmp_path_factory):
    from fmpy import extract

    return extract(fmu_path, unzipdir=str(tmp_path_factory.mktemp("fmu")))
