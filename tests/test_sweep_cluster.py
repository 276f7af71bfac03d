"""A real Dask cluster on loopback: ``dask scheduler`` and two ``dask worker`` processes.

The study through ``--scheduler`` gives the numbers of the local run; a worker killed in
the middle of a study loses no case; a study interrupted on the cluster resumes with only
the missing cases. Every process is bounded in time and torn down, whatever happens.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest

from tcontact.sweep import StudyStore, run_study, study_from_mapping

pytest.importorskip("distributed")

RUN_DEPENDENT = {"worker", "case_wall_s", "solver_wall_s"}
START_TIMEOUT_S = 60


def _dask_cli() -> list[str]:
    return [str(Path(sys.executable).with_name("dask"))]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class LoopbackCluster:
    """Scheduler + workers as separate processes on 127.0.0.1; :meth:`close` ends them all."""

    def __init__(self, tmp: Path):
        self.tmp = tmp
        self.port = _free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.env = {**os.environ, "TI_CPU_MAX_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
                    "ENABLE_TAICHI_HEADER_PRINT": "False"}
        self.procs: list[subprocess.Popen] = []
        self.scheduler = self._spawn("scheduler", [*_dask_cli(), "scheduler", "--host", "127.0.0.1",
                                                   "--port", str(self.port), "--no-dashboard",
                                                   "--dashboard-address", "127.0.0.1:0"])
        self.workers: list[subprocess.Popen] = []

    def _spawn(self, name: str, cmd: list[str]) -> subprocess.Popen:
        log = open(self.tmp / f"{name}-{len(self.procs)}.log", "w")
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=self.env, start_new_session=True)
        log.close()
        self.procs.append(proc)
        return proc

    def add_worker(self) -> subprocess.Popen:
        # --no-nanny: the worker is the process itself, so killing it really loses a worker.
        worker = self._spawn("worker", [*_dask_cli(), "worker", self.address, "--host", "127.0.0.1",
                                        "--nthreads", "1", "--no-nanny", "--no-dashboard",
                                        "--dashboard-address", "127.0.0.1:0",
                                        "--memory-limit", "0", "--death-timeout", "30"])
        self.workers.append(worker)
        return worker

    def wait_for_workers(self, n: int) -> None:
        from distributed import Client

        with Client(self.address, timeout=f"{START_TIMEOUT_S}s") as client:
            client.wait_for_workers(n, timeout=START_TIMEOUT_S)
            # Warm every worker (imports, ti.init, kernel compilation) outside the timed tests.
            from tcontact.casework.cases import prepare_worker

            client.run(prepare_worker)

    def close(self) -> None:
        for proc in reversed(self.procs):
            if proc.poll() is None:
                proc.terminate()
        deadline = time.monotonic() + 3  # then kill: a worker whose scheduler is gone lingers
        for proc in self.procs:
            try:
                proc.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(timeout=5)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    if not Path(_dask_cli()[0]).exists():
        pytest.skip("the dask command is not installed next to this Python")
    c = LoopbackCluster(tmp_path_factory.mktemp("dask"))
    try:
        c.add_worker()
        c.add_worker()
        c.wait_for_workers(2)
        yield c
    finally:
        c.close()


def stored_ids(out: Path) -> set[str]:
    """Completely stored cases (temporary ``.tmp-*`` files of a write in progress excluded)."""
    return StudyStore(out).done_ids() if (out / "cases").is_dir() else set()


def numbers(table) -> list[dict]:
    rows = [{k: v for k, v in r.items() if k not in RUN_DEPENDENT} for r in table.to_pylist()]
    return sorted(rows, key=lambda r: (r["case_id"], r["patch"]))


def grid_study(rx: str, cells: int = 64):
    return study_from_mapping({
        "name": "cluster",
        "sweep": {"method": "grid", "load": "100kN", "rx": rx, "ry": "300"},
        "grid": {"cells": cells},
    })


def test_cli_on_the_cluster_gives_the_local_numbers(cluster, tmp_path):
    args = ["--rx", "300:500:100", "--ry", "300", "--load", "60kN,100kN", "--method", "hertz,grid",
            "--cells", "48", "--quiet", "--no-plots"]
    on_cluster = subprocess.run(
        [sys.executable, "-m", "tcontact.cli", "sweep", *args, "--out", str(tmp_path / "dask"),
         "--scheduler", cluster.address],
        capture_output=True, text=True, timeout=120,
    )
    assert on_cluster.returncode == 0, on_cluster.stderr
    assert "on Dask cluster at " + cluster.address in on_cluster.stderr
    from tcontact.cli import main

    assert main(["sweep", *args, "--out", str(tmp_path / "local"), "--inline"]) == 0
    a = pq.read_table(tmp_path / "dask" / "results.parquet")
    b = pq.read_table(tmp_path / "local" / "results.parquet")
    assert a.num_rows == b.num_rows == 12
    assert numbers(a) == numbers(b)
    grid_ids = {r["case_id"] for r in a.to_pylist() if r["method"] == "grid"}
    assert len(grid_ids) == 6
    for cid in grid_ids:
        fa, fb = StudyStore(tmp_path / "dask").read_fields(cid), StudyStore(tmp_path / "local").read_fields(cid)
        assert fa.keys() == fb.keys() and all(np.array_equal(fa[k], fb[k]) for k in fa)
    workers = {r["worker"] for r in a.to_pylist()}
    assert all(int(w.split(":")[1]) in {p.pid for p in cluster.workers} for w in workers)


def test_interrupted_cluster_study_resumes_with_only_missing_cases(cluster, tmp_path):
    out = tmp_path / "study"
    args = [sys.executable, "-m", "tcontact.cli", "sweep", "--rx", "300:620:10", "--ry", "300", "--load",
            "100kN", "--method", "grid", "--cells", "80", "--out", str(out), "--scheduler", cluster.address,
            "--chunk", "1", "--quiet", "--no-plots"]
    proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and len(stored_ids(out)) < 4:
            time.sleep(0.02)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    first = {cid: (out / "cases" / f"{cid}.json").stat().st_mtime_ns for cid in stored_ids(out)}
    assert 4 <= len(first) < 33
    computed = []
    report = run_study(grid_study("300:620:10", cells=80), out, executor="dask", scheduler=cluster.address,
                       chunk=1, progress=False, on_case=lambda r: computed.append(r.case_id))
    assert report.complete and report.skipped == len(first) and report.lost == 0
    assert len(computed) == 33 - len(first) and set(computed).isdisjoint(first)
    assert {cid: (out / "cases" / f"{cid}.json").stat().st_mtime_ns for cid in first} == first
    assert pq.read_table(out / "results.parquet").num_rows == 33


def test_killing_a_worker_mid_study_loses_no_case(cluster, tmp_path):
    study = grid_study("300:700:10", cells=80)
    victim, survivor = cluster.workers[0], cluster.workers[1]
    stored: list[str] = []
    killed: list[int] = []

    def kill_after_three(result):
        stored.append(result.case_id)
        if len(stored) == 3:
            victim.send_signal(signal.SIGKILL)
            killed.append(victim.pid)

    try:
        report = run_study(study, tmp_path / "s", executor="dask", scheduler=cluster.address, chunk=1,
                           progress=False, on_case=kill_after_three)
    finally:
        if killed:
            victim.wait(timeout=10)
    assert killed, "the study ended before a worker could be killed"
    assert report.complete and report.lost == 0 and not report.failed
    table = pq.read_table(tmp_path / "s" / "results.parquet")
    assert table.num_rows == 41 and set(table.column("status").to_pylist()) == {"ok"}
    assert sorted(table.column("case_id").to_pylist()) == sorted(c.case_id for c in study.cases())
    pids = {int(w.split(":")[1]) for w in table.column("worker").to_pylist()}
    assert survivor.pid in pids and survivor.poll() is None  # the remaining worker took over the killed one's share


def test_workers_option_starts_a_local_dask_cluster(tmp_path, capsys):
    from tcontact.cli import main

    args = ["sweep", "--rx", "300,400", "--ry", "300", "--load", "100kN", "--method", "hertz,grid", "--cells",
            "40", "--quiet", "--no-plots"]
    assert main([*args, "--out", str(tmp_path / "dask"), "--workers", "2"]) == 0
    assert "on local Dask cluster, 2 workers" in capsys.readouterr().err
    assert main([*args, "--out", str(tmp_path / "inline"), "--inline"]) == 0
    a = pq.read_table(tmp_path / "dask" / "results.parquet")
    b = pq.read_table(tmp_path / "inline" / "results.parquet")
    assert a.num_rows == 4 and numbers(a) == numbers(b)
    assert os.getpid() not in {int(w.split(":")[1]) for w in a.column("worker").to_pylist()}
