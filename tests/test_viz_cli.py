"""``tcontact solve --rrd`` and ``tcontact view``: recordings from the command line, no display."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import rerun as rr

from tcontact.cli import main

RERUN_CLI = Path(sys.executable).with_name("rerun")


# Every test here runs in rerun's strict mode (tests/conftest.py).
pytestmark = pytest.mark.usefixtures("rerun_strict")


def test_solve_writes_a_recording(tmp_path, capsys):
    out = tmp_path / "sub" / "out.rrd"
    status = main(
        [
            "solve",
            "--rx",
            "460",
            "--ry",
            "300",
            "--load",
            "100kN",
            "--method",
            "grid,hertz",
            "--cells",
            "64",
            "--json",
            "--rrd",
            str(out),
        ]
    )
    assert status == 0
    rows = [line for line in capsys.readouterr().out.splitlines() if line.startswith("{")]
    assert len(rows) == 2
    reader = rr.chunk.RrdReader(str(out))
    entities = set(reader.store().schema().entity_paths())
    assert {
        "/contact/grid/pressure",
        "/contact/hertz/outline",
        "/surface/grid",
        "/summary",
        "/convergence/log10_change/grid",
    } <= entities
    assert len(reader.blueprints()) == 1
    # The summary holds the inputs with units and the grid's p_max as printed.
    stream = reader.stream().filter(content="/summary", components=["TextDocument:text"])
    text = [rb for rb in (c.to_record_batch() for c in stream.to_chunks())][0].column("TextDocument:text")
    md = text.to_pylist()[0][0]
    assert "| load Q [kN] | 100 |" in md and "| r_x [mm] | 460 |" in md
    import json

    grid = json.loads(rows[0])
    assert f"{grid['p_max_MPa']:.1f}" in md
    done = subprocess.run([str(RERUN_CLI), "rrd", "verify", str(out)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr


def test_wheel_rail_solve_writes_a_recording(tmp_path, capsys):
    """``solve --wheel ... --rrd`` records every method's patch, the profiles, the summary, a blueprint."""
    import json

    out = tmp_path / "wheel.rrd"
    assert main(["solve", "--wheel", "s1002", "--rail", "uic60", "--shift", "3", "--load", "100kN",
                 "--method", "grid,hertz", "--cells", "32", "--json", "--rrd", str(out)]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    reader = rr.chunk.RrdReader(str(out))
    entities = set(reader.store().schema().entity_paths())
    assert {
        "/contact/grid/pressure",
        "/contact/grid/legend/colorbar",
        "/contact/hertz/outline",
        "/surface/grid",
        "/profiles/wheel",
        "/profiles/rail",
        "/profiles/contact_points",
        "/summary",
    } <= entities
    assert len(reader.blueprints()) == 1
    # The image's colour range covers the printed peak, shared by both methods' images.
    stream = reader.stream().filter(content="/contact/grid/pressure", components=["DepthImage:depth_range"])
    (lo, hi), = [rb.column("DepthImage:depth_range").to_pylist()[0][0] for rb in
                 (c.to_record_batch() for c in stream.to_chunks())]
    peak = max(r["p_max_MPa"] for r in rows if r["patch"] != "total") * 1e6
    assert lo == 0.0 and peak <= hi <= 1.1 * peak


def test_solve_without_recording_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--method", "hertz"]) == 0
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "extra, message",
    [(["--rrd", "out.txt"], "must end in .rrd"), (["--rrd", "a.rrd", "--serve"], "cannot be combined")],
)
def test_recording_options_are_checked(tmp_path, capsys, extra, message):
    args = ["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--method", "hertz"]
    assert main(args + [str(tmp_path / e) if e.endswith((".txt", ".rrd")) else e for e in extra]) == 3
    assert message in capsys.readouterr().err


def test_view_without_display_does_not_block(tmp_path, monkeypatch, capsys):
    path = tmp_path / "r.rrd"
    rec = rr.RecordingStream("tcontact-test")
    rec.save(path)
    rec.log("x", rr.Points2D(np.zeros((1, 2))), static=True)
    rec.disconnect()
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(sys, "platform", "linux")
    assert main(["view", str(path)]) == 3
    assert "no display" in capsys.readouterr().err
    assert main(["view", str(path), "--print-command"]) == 0
    command = capsys.readouterr().out.split()
    assert Path(command[0]).is_file() and command[-1] == str(path)
    assert main(["view", str(tmp_path / "missing.rrd")]) == 3


def test_connect_without_a_viewer_fails_fast(capsys):
    import socket
    import time

    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    start = time.monotonic()
    args = ["solve", "--rx", "460", "--ry", "300", "--load", "100kN", "--method", "hertz"]
    assert main(args + ["--connect", f"rerun+http://127.0.0.1:{port}/proxy"]) == 3
    assert time.monotonic() - start < 10.0
    assert "no rerun viewer is listening" in capsys.readouterr().err


def test_serve_prints_reachable_urls_and_stops():
    """--serve: a gRPC server and a web viewer on localhost, for --serve-seconds, then exit 0."""
    import re
    import socket
    import urllib.request

    command = [
        sys.executable,
        "-m",
        "tcontact.cli",
        "solve",
        "--rx",
        "460",
        "--ry",
        "300",
        "--load",
        "100kN",
        "--method",
        "hertz",
        "--json",
        "--serve",
        "--serve-seconds",
        "3",
    ]
    proc = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        lines = []
        while not any("serving for" in line for line in lines):
            line = proc.stderr.readline()
            assert line, "the command ended before serving: " + "".join(lines)
            lines.append(line)
        text = "".join(lines)
        grpc_port = int(re.search(r"rerun\+http://127\.0\.0\.1:(\d+)/proxy", text).group(1))
        web_url = re.search(r"web viewer: (http://localhost:\d+/\S*)", text).group(1)
        with socket.create_connection(("127.0.0.1", grpc_port), timeout=5):
            pass
        with urllib.request.urlopen(web_url, timeout=5) as response:
            assert response.status == 200
        out, _ = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0
    assert '"method": "hertz"' in out  # results are printed, not lost while serving


def test_compare_writes_a_recording_with_every_method_per_case(tmp_path, capsys):
    out = tmp_path / "compare.rrd"
    status = main(["compare", "--cell", "0.25mm", "--methods", "hertz,kpec,grid", "--json", "--rrd", str(out)])
    assert status == 0
    reader = rr.chunk.RrdReader(str(out))
    entities = set(reader.store().schema().entity_paths())
    for method in ("hertz", "kpec", "grid"):
        assert f"/sweep/p_max_MPa/{method}" in entities
    assert "/sweep/contact/grid/pressure" in entities
    assert len(reader.blueprints()) == 1
    # One p_max point per Tab. 1 case on the case timeline, equal to the printed rows.
    import json

    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines() if line.startswith("{")]
    printed = sorted(r["p_max_MPa"] for r in rows if r["method"] == "grid")
    stream = reader.stream().filter(content="/sweep/p_max_MPa/grid", components=["Scalars:scalars"])
    logged = sorted(v for c in stream.to_chunks() for v in np.ravel(c.to_record_batch().column("Scalars:scalars").to_pylist()))
    np.testing.assert_allclose(logged, printed, rtol=1e-12)
    done = subprocess.run([str(RERUN_CLI), "rrd", "verify", str(out)], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
