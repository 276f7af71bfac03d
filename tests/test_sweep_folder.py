"""A study folder under faults: damaged files, a second run, other settings, read-only, a
file where the folder should be, a killed driver (issue 11)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import warnings

import psutil
import pyarrow.parquet as pq
import pytest

from tcontact.cli import main
from tcontact.sweep import StudyStore, run_study, study_from_mapping
from tcontact.sweep import store as store_module
from tcontact.sweep.folder import LOCK_NAME, StudyFolderError, StudyFolderWarning


def hertz_study(rx="300:500:100", name="folder"):
    """Closed-form cases only (Hertz, three radii): fast, and every case has one row."""
    return study_from_mapping(
        {"name": name, "sweep": {"method": "hertz", "load": "100kN", "rx": rx, "ry": "300"},
         "output": {"plots": False}}
    )


def run(study, out, **kw):
    return run_study(study, out, executor="inline", progress=False, **kw)


@pytest.mark.parametrize(
    "content, reason",
    [
        (b"", "not readable JSON"),
        (b'[{"case_id": "x", "meth', "not readable JSON"),
        (b'{"a": 1}', "not a list of result rows"),
        (b"[]", "not a list of result rows"),
        (b'[{"case_id": "someone-else", "method": "hertz", "status": "ok"}]', "holds rows of another case"),
    ],
)
def test_damaged_case_file_is_recomputed_with_a_notice(tmp_path, content, reason):
    study = hertz_study()
    first = run(study, tmp_path)
    assert first.complete
    victim = sorted((tmp_path / "cases").glob("*.json"))[1]
    victim.write_bytes(content)
    with pytest.warns(StudyFolderWarning, match=f"{victim.name} is damaged \\({reason}"):
        again = run(study, tmp_path)
    assert again.computed == [victim.stem]
    assert (victim.parent / (victim.name + ".damaged")).read_bytes() == content
    table = pq.read_table(tmp_path / "results.parquet")
    assert sorted(table.column("case_id").to_pylist()) == sorted(c.case_id for c in study.cases())


def test_garbage_fields_file_is_recomputed(tmp_path):
    study = study_from_mapping(
        {"sweep": {"method": "grid", "load": "100kN", "rx": "300", "ry": "300"}, "grid": {"cells": 24},
         "output": {"plots": False}}
    )
    assert run(study, tmp_path).complete
    fields = next((tmp_path / "fields").glob("*.npz"))
    fields.write_bytes(b"not a zip")
    with pytest.warns(StudyFolderWarning, match="not a readable NPZ"):
        again = run(study, tmp_path)
    assert again.computed == [fields.stem]
    assert StudyStore(tmp_path).read_fields(fields.stem)  # readable again


def test_a_live_lock_stops_a_second_run_and_a_stale_one_is_replaced(tmp_path):
    study = hertz_study()
    sleeper = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        (tmp_path).mkdir(exist_ok=True)
        lock = tmp_path / LOCK_NAME
        lock.write_text(json.dumps({"pid": sleeper.pid, "host": os.uname().nodename}))
        with pytest.raises(StudyFolderError, match=f"in use by another run \\(process {sleeper.pid}\\)"):
            run(study, tmp_path)
        assert not (tmp_path / "cases").exists() or not list((tmp_path / "cases").iterdir())
    finally:
        sleeper.kill()
        sleeper.wait()
    # The owner is gone now: its lock is stale.
    with pytest.warns(StudyFolderWarning, match=f"stale lock .* of process {sleeper.pid}"):
        assert run(study, tmp_path).complete
    assert not lock.exists()  # released at the end of the run


def test_other_settings_are_refused_unless_overwrite(tmp_path):
    run(hertz_study(), tmp_path)
    before = pq.read_table(tmp_path / "results.parquet")
    other = hertz_study(rx="600")
    with pytest.raises(StudyFolderError, match="holds another study .*--overwrite"):
        run(other, tmp_path)
    assert pq.read_table(tmp_path / "results.parquet").equals(before)  # nothing replaced
    with pytest.warns(StudyFolderWarning, match="results.previous.parquet"):
        run(other, tmp_path, overwrite=True)
    assert pq.read_table(tmp_path / "results.previous.parquet").equals(before)
    assert pq.read_table(tmp_path / "results.parquet").num_rows == 1


def test_finished_study_reads_back_from_a_read_only_folder(tmp_path, monkeypatch):
    study = hertz_study()
    run(study, tmp_path)
    stamps = {p: p.stat().st_mtime_ns for p in tmp_path.rglob("*") if p.is_file()}
    # Root ignores permission bits, so the read-only folder is simulated where tcontact asks.
    monkeypatch.setattr(store_module, "is_writable", lambda root: False)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        report = run(study, tmp_path)
    assert report.complete and report.table.num_rows == 3
    assert {p: p.stat().st_mtime_ns for p in tmp_path.rglob("*") if p.is_file()} == stamps
    with pytest.raises(StudyFolderError, match="read-only and holds another study"):
        run(hertz_study(rx="300:600:100"), tmp_path, overwrite=True)
    next((tmp_path / "cases").glob("*.json")).unlink()  # an unfinished study
    with pytest.raises(StudyFolderError, match="read-only and 1 case"):
        run(study, tmp_path)


def test_a_file_where_the_folder_should_be_is_exit_3(tmp_path, capsys):
    target = tmp_path / "README.md"
    target.write_text("keep me")
    for out in (target, target / "study"):
        code = main(["sweep", "--rx", "300", "--ry", "300", "--load", "100kN", "--method", "hertz",
                     "--out", str(out), "--inline", "--quiet"])
        assert code == 3
        assert f"{target} is a file, not a folder" in capsys.readouterr().err
    assert target.read_text() == "keep me"


def test_pool_workers_exit_when_the_driver_is_killed(tmp_path):
    args = ["--rx", "300:540:10", "--ry", "300", "--load", "100kN", "--method", "grid", "--cells", "80",
            "--out", str(tmp_path), "--processes", "2", "--chunk", "1", "--quiet", "--no-plots"]
    driver = subprocess.Popen([sys.executable, "-m", "tcontact.cli", "sweep", *args],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        workers: list[psutil.Process] = []
        while time.monotonic() < deadline and not any((tmp_path / "cases").glob("*.json")):
            time.sleep(0.05)
        workers = psutil.Process(driver.pid).children(recursive=True)
        assert workers, "the pool has no worker processes"
        driver.send_signal(signal.SIGKILL)
        driver.wait(timeout=10)
        gone, alive = psutil.wait_procs(workers, timeout=15)
        assert not [p for p in alive if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]
    finally:
        with __import__("contextlib").suppress(ProcessLookupError):
            os.killpg(driver.pid, signal.SIGKILL)


def test_a_new_name_is_the_same_study(tmp_path):
    run(hertz_study(), tmp_path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no "another study" notice: the cases are the same
        again = run(hertz_study(name="renamed"), tmp_path)
    assert again.skipped == 3 and again.computed == []
    assert json.loads((tmp_path / "study.json").read_text())["name"] == "renamed"


@pytest.mark.parametrize(
    "section, message",
    [
        ('[sweep]\nload = "100kN"\nshift = "0:2:1"\nwheel = "nosuch.prw"\n', "sweep wheel 'nosuch.prw'.*does not exist"),
        ('[sweep]\nload = "100kN"\nshift = "0:2:1"\n[installation]\nwheel_radius = "5"\n', "wheel radius 5 mm"),
        ('[sweep]\nload = "100kN"\nshift = "0:2:1"\n[installation]\ninclination = "nan"\n', "inclination"),
        ('[sweep]\nload = "100kN"\nshift = "0:200:100"\n', "lateral shift 200 mm must be within"),
    ],
)
def test_every_study_value_is_checked_before_the_first_case(tmp_path, capsys, section, message):
    """A value that every case would fail on stops the study at once (exit 3), nothing written."""
    study = tmp_path / "s.toml"
    study.write_text(section)
    out = tmp_path / "never"
    assert main(["sweep", str(study), "--out", str(out), "--inline", "--quiet"]) == 3
    assert __import__("re").search(message, capsys.readouterr().err)
    assert not out.exists()
