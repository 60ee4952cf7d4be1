"""Every benchmark script imports and has a `main` (a helper module beside
them, without a `__main__` guard, imports): a renamed or moved package name
breaks the script here, not in the hour-long run it starts (they run LAMMPS,
so the suite runs none of them)."""

import importlib.util
import sys

import pytest

from tests.conftest import ROOT

BENCHMARKS = sorted((ROOT / "benchmarks").glob("*.py"))


@pytest.mark.parametrize("script", BENCHMARKS, ids=[p.stem for p in BENCHMARKS])
def test_a_benchmark_imports_and_has_a_main(script, monkeypatch):
    # the scripts import each other's helpers (bench_throughput's) as siblings
    monkeypatch.syspath_prepend(str(script.parent))
    spec = importlib.util.spec_from_file_location(f"benchmark_{script.stem}", script)
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except ModuleNotFoundError as err:
        if err.name.split(".")[0] in ("powderbed", *(p.stem for p in BENCHMARKS)):
            raise
        pytest.skip(f"{script.name} needs {err.name}, a benchmark-only dependency")
    finally:
        sys.modules.pop(spec.name, None)
    if '__name__ == "__main__"' in script.read_text():
        assert callable(getattr(module, "main", None)), f"{script.name} has no main()"
