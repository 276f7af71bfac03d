"""The accuracy tables of README.md and docs/methods.md are those that scripts/readme_tables.py
renders from the stored runs (benchmarks/results/accuracy.json), and its check notices a
changed number."""

import importlib.util
import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def tables():
    spec = importlib.util.spec_from_file_location("readme_tables", ROOT / "scripts" / "readme_tables.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def data(tables):
    return json.loads(tables.STORE.read_text())


def test_tables_match_the_stored_runs(tables):
    assert tables.main(["--check"]) == 0


def test_a_changed_number_is_caught(tables, data):
    text = (ROOT / "README.md").read_text()
    names = tables.FILES["README.md"]
    assert tables.render(text, names, data) == text
    row = "| strip | 42 | 0 |"
    assert row in text
    assert tables.render(text.replace(row, "| strip | 42 | 1 |"), names, data) == text


def test_the_stored_runs_back_the_prose(data, tables):
    """Claims of the README prose, recomputed from the stored runs."""
    by = {(r["case"], r["method"]): r for r in data["tab1"]}
    for case in ("300/300", "460/300", "625/300"):
        hz, strip, kpec = by[(case, "hertz")], by[(case, "strip")], by[(case, "kpec")]
        assert abs(strip["p_max_MPa"] / hz["p_max_MPa"] - 1) < 1e-4  # "within 0.01 %"
        assert 0.0015 < strip["area_mm2"] / hz["area_mm2"] - 1 < 0.0024  # "0.16–0.23 % high"
        assert abs(kpec["p_max_MPa"] / hz["p_max_MPa"] - 1) < 1e-4
    errs, failed = tables.sweep_errors(data, "strip")
    assert failed == 0 and len(errs) == 42
    assert sorted(e[0] for e in errs)[-2] < 0.8 and max(e[0] for e in errs) < 1.6 + 0.05
    kpec = {(e[2], e[3]): e for e in tables.sweep_errors(data, "kpec")[0]}
    assert kpec[(2, 100)][0] < 1.0 and kpec[(2, 60)][0] < 1.0  # "+2 mm: KPEC within 1 % in p_max"
