"""What the study benchmarks (bench_small.py, bench_sweep.py) end with: the load average of
the (possibly shared) machine at start and end, and their results as one JSON file."""

from __future__ import annotations

import json
import os
from pathlib import Path


def load_average() -> float:
    """The 1-minute load average (NaN where the system has none)."""
    return os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")


def write_results(results: dict, path: str | os.PathLike) -> Path:
    """Record ``results["load_average_end"]``, print the load at start (``load_average_start``,
    which the benchmark recorded) and end, and write ``results`` to ``path`` as indented JSON."""
    results["load_average_end"] = load_average()
    print(f"load average {results['load_average_start']:.2f} at start, {results['load_average_end']:.2f} at end")
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(results, indent=1) + "\n")
    print(f"wrote {out}")
    return out
