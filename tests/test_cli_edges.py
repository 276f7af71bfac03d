"""Odd input at the command line and the API ends in a defined exit status, never a traceback.

Each case here was a traceback or an exit 0 with nothing meaningful before (issue 11).
Runs ``tcontact.cli.main`` in this process.
"""

from __future__ import annotations

import errno
import json
import os
from types import SimpleNamespace

import numpy as np
import pytest

from tcontact.cli import main

QUAD = ["--rx", "460", "--ry", "300", "--load", "100kN"]


@pytest.fixture
def cli(capsys):
    def _run(*args):
        try:
            code = main(list(args))
        except SystemExit as exc:
            code = exc.code
        out = capsys.readouterr()
        rows = [json.loads(line) for line in out.out.splitlines() if line.startswith("{")]
        return SimpleNamespace(returncode=code, stdout=out.out, stderr=out.err, rows=rows)

    return _run


@pytest.mark.parametrize(
    "args, needle",
    [
        # B/A = 1e15 lies beyond the eccentricity double precision resolves (≈ 4.8e14).
        (["hertz", "--rx", "1e15", "--ry", "1", "--load", "100kN"], "curvature ratio"),
        (["hertz", "--rx", "1e-250", "--ry", "1e-250", "--load", "1e-250"], "beyond double precision"),
        (["hertz", "--rx", "460", "--ry", "300", "--load", "7e307", "--json"], "beyond double precision"),
        (["hertz", "--rx", "460", "--ry", "300", "--load", "7e307", "--table"], "beyond double precision"),
        (["geometry", "--wheel", "s1002", "--rail", "uic60", "--shift=inf:1e308"], "--shift"),
        (["geometry", "--wheel", "s1002", "--rail", "uic60", "--shift", "0:1e308:1"], "more than"),
        (["geometry", "--wheel", "s1002", "--rail", "uic60", "--max-clearance", "-1"], "--max-clearance"),
        (["solve", *QUAD, "--method", ","], "names no method"),
        (["solve", *QUAD, "--method", "hertz,hertz"], "twice"),
        (["solve", *QUAD, "--tol", "10"], "cannot be called converged"),
        (["solve", *QUAD, "--tol", "nan"], "tolerance"),
        (["solve", *QUAD, "--max-iter", "0"], "--max-iter"),
        (["solve", "--rx", "460", "--ry", "300", "--load", "-5kN"], "--load -5kN must be > 0"),
        (["solve", "--rx", "460", "--ry", "300", "--load", "-5"], "--load -5 must be > 0"),
        (["solve", *QUAD, "--young", "-1"], "--young"),
        (["solve", *QUAD, "--poisson", "x"], "--poisson"),
        (["hertz", "--rx", "460", "--ry", "300", "--load", "1kn"], "case-sensitive"),
        (["--arch", "vulkan", "hertz", *QUAD], "64-bit float"),
        (["hertz", *QUAD, "--arch", "metal"], "64-bit float"),
    ],
)
def test_odd_input_exits_3_with_a_message(cli, args, needle):
    out = cli(*args)
    assert out.returncode == 3, (out.returncode, out.stderr)
    assert needle in out.stderr and "Traceback" not in out.stderr
    assert out.stdout == ""


def test_a_directory_as_profile_says_so(cli, tmp_path):
    out = cli("geometry", "--wheel", str(tmp_path), "--rail", "uic60")
    assert out.returncode == 3 and "is a directory" in out.stderr


def test_one_failed_method_keeps_the_other_rows(cli):
    # A 1e-6 mm cell on a ~18 mm window exceeds the grid's cell limit; both Hertz variants still run.
    args = ["solve", *QUAD, "--method", "hertz,hertz-table,grid", "--cell", "1e-6mm"]
    table = cli(*args)
    assert table.returncode == 3 and "grid:" in table.stderr and "the limit is" in table.stderr
    assert "hertz" in table.stdout and "hertz-table" in table.stdout
    rows = cli(*args, "--json").rows
    assert [r["method"] for r in rows] == ["hertz", "hertz-table", "grid"]
    assert rows[0]["p_max_MPa"] > 0 and "error" in rows[2]


def test_closed_pipe_is_quiet(cli, monkeypatch):
    class ClosedPipe:
        def write(self, text):
            raise BrokenPipeError(errno.EPIPE, "Broken pipe")

        def flush(self):
            raise BrokenPipeError(errno.EPIPE, "Broken pipe")

    monkeypatch.setattr("sys.stdout", ClosedPipe())
    code = main(["hertz", *QUAD, "--json"])
    assert code == 141  # 128 + SIGPIPE, as a shell reports a writer killed by a closed pipe


@pytest.mark.parametrize("command", ["solve", "geometry"])
def test_ctrl_c_exits_130_quietly(cli, monkeypatch, command):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    if command == "solve":
        monkeypatch.setattr("tcontact.cli.solve.solve", interrupted)
        out = cli("solve", *QUAD, "--method", "hertz")
    else:
        monkeypatch.setattr("tcontact.geometry.search.contact_search", interrupted)
        out = cli("geometry", "--wheel", "s1002", "--rail", "uic60")
    assert out.returncode == 130
    assert out.stderr.strip() == "tcontact: interrupted"


def test_backend_refuses_archs_without_f64_and_warns_on_cuda_fallback():
    from tcontact.backend import check_backend, requested_arch
    from tcontact.errors import InvalidInputError

    for name in ("vulkan", "metal"):
        with pytest.raises(InvalidInputError, match="f64"):
            requested_arch(name)
    # "gpu" may resolve to Vulkan (it does on a machine without CUDA but with a Vulkan driver).
    with pytest.raises(InvalidInputError, match="started on vulkan"):
        check_backend("gpu", "vulkan")
    with pytest.warns(RuntimeWarning, match="CUDA is not available"):
        check_backend("cuda", "x64")
    check_backend("cpu", "x64")  # no warning, no error


@pytest.mark.parametrize(
    "field, value",
    [("max_enlargements", -1), ("max_iterations", 1.5), ("max_iterations", True), ("default_cells_per_semi_axis", 0),
     ("enlarge_factor", 1.0), ("margin", float("inf"))],
)
def test_grid_settings_refuse_meaningless_counts(field, value):
    from tcontact.errors import InvalidInputError
    from tcontact.normal.grid import GridSettings

    with pytest.raises(InvalidInputError, match=field):
        GridSettings(**{field: value})


def test_a_plain_callable_gap_needs_a_window(taichi_cpu, e_star):
    from tcontact.errors import InvalidInputError
    from tcontact.gaps import Window
    from tcontact.normal.grid import GridSettings, solve_grid

    def gap(x, y):
        return (x * x + y * y) / (2 * 0.3)

    with pytest.raises(InvalidInputError, match="window"):
        solve_grid(gap, e_star, load=1e3)
    # With a window it solves: R = 0.3 m, Q = 1 kN gives a Hertz radius of 1.5 mm, inside ±4 mm.
    res = solve_grid(gap, e_star, load=1e3, window=Window(-4e-3, 4e-3, -4e-3, 4e-3),
                     settings=GridSettings(cells=32, tolerance=1e-6))
    assert res.summary.normal_force == pytest.approx(1e3, rel=1e-6)
    assert np.isfinite(res.summary.p_max)


def test_output_files_are_written_whole_or_not_at_all(tmp_path, monkeypatch):
    """An output option's path is checked first (check_output_file), then written through
    tcontact.files (temporary name + rename), as compare --csv, the demo and --png do."""
    from tcontact.cli.common import check_output_file
    from tcontact.errors import InvalidInputError
    from tcontact.files import atomic_write_text

    target = atomic_write_text(check_output_file(str(tmp_path / "sub" / "rows.csv"), "--csv"), "a,b\n1,2\n")
    assert target.read_text() == "a,b\n1,2\n"
    with pytest.raises(InvalidInputError, match="is a directory"):
        check_output_file(str(tmp_path), "--csv")
    with pytest.raises(InvalidInputError, match="is a file, not a folder"):
        check_output_file(str(target / "x.csv"), "--csv")

    def full_disk(src, dst):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr("tcontact.files.os.replace", full_disk)
    with pytest.raises(InvalidInputError, match="No space left") as info:
        atomic_write_text(check_output_file(str(tmp_path / "new.csv"), "--csv"), "x")
    assert str(tmp_path / "new.csv") in str(info.value)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["sub"]  # neither the file nor a temporary


def test_a_ctrl_c_inside_code_that_swallows_it_is_delivered_after_the_deferral():
    """tcontact.interrupts.sigint_deferred: a SIGINT inside a bare ``except:`` (as in Taichi's import) is not lost.

    In a child interpreter (a stray KeyboardInterrupt must not reach pytest): without the
    deferral the signal is swallowed; with it, the block runs to its end and then raises; under
    SIG_IGN nothing is raised.
    """
    import subprocess
    import sys

    code = (
        "import os, signal\n"
        "from tcontact.interrupts import sigint_deferred\n"
        "def swallowing():\n"
        "    try:\n"
        "        os.kill(os.getpid(), signal.SIGINT)\n"
        "        for _ in range(1000): pass\n"
        "    except:\n"
        "        pass\n"
        "swallowing(); print('lost without the deferral')\n"
        "ended = False\n"
        "try:\n"
        "    with sigint_deferred():\n"
        "        swallowing(); ended = True\n"
        "except KeyboardInterrupt:\n"
        "    print('raised after the block' if ended else 'raised inside the block')\n"
        "signal.signal(signal.SIGINT, signal.SIG_IGN)\n"
        "with sigint_deferred():\n"
        "    swallowing()\n"
        "print('ignored stays ignored')\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split("\n")[:3] == ["lost without the deferral", "raised after the block", "ignored stays ignored"]


def test_a_ctrl_c_swallowed_during_the_commands_imports_still_interrupts_it(tmp_path):
    """A SIGINT that arrives inside a bare ``except:`` while ``tcontact hertz`` imports its modules: exit 130, no output.

    The import hook sends the signal when ``tcontact.normal.hertz`` is imported and swallows
    whatever that raises, as Taichi's import does; without the CLI's deferral the command ran
    to its end (exit 0, the result printed).
    """
    import subprocess
    import sys

    code = (
        "import builtins, os, signal, sys\n"
        "real = builtins.__import__\n"
        "def hook(name, *args, **kwargs):\n"
        "    if name.endswith('normal.hertz') and 'tcontact.normal.hertz' not in sys.modules:\n"
        "        try:\n"
        "            os.kill(os.getpid(), signal.SIGINT)\n"
        "            for _ in range(1000): pass\n"
        "        except:\n"
        "            pass\n"
        "    return real(name, *args, **kwargs)\n"
        "builtins.__import__ = hook\n"
        "from tcontact.cli import console_main\n"
        "sys.argv = ['tcontact', 'hertz', '--rx', '300', '--ry', '300', '--load', '100kN']\n"
        "sys.exit(console_main())\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert out.returncode == 130, out.stderr
    assert out.stderr.strip() == "tcontact: interrupted" and out.stdout == ""


def test_taichi_starts_no_version_check_thread():
    """ensure_initialized turns off Taichi's daily version check (a thread posting to metadata.taichi.graphics)."""
    import subprocess
    import sys

    # Every thread started during ti.init is recorded by its target's name (Taichi starts its
    # check, try_check_version, at every init unless TI_SKIP_VERSION_CHECK is ON).
    code = (
        "import os, threading; os.environ.pop('TI_SKIP_VERSION_CHECK', None)\n"
        "started = []; start = threading.Thread.start\n"
        "def recording(self): started.append(getattr(self, '_target', None).__name__); start(self)\n"
        "threading.Thread.start = recording\n"
        "from tcontact.backend import ensure_initialized; ensure_initialized('cpu')\n"
        "print([name for name in started if 'check_version' in name])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    assert out.stdout.strip() == "[]"
