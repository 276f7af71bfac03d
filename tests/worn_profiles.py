"""Synthetic worn S1002 / 60E1 shapes and their files (MiniProf, CSV, SIMPACK) for the tests.

Wear is subtracted from the analytic profiles as smooth (C², cos⁴-shaped) depressions, so
the worn shapes are exact functions the tests can compare against:
- wheel: hollow tread 0.8 mm deep centred on the taping line (half width 25 mm), flange
  wear 0.6 mm on the flange face/root (centred at y = −38 mm, half width 8 mm);
- rail: gauge-corner wear 0.5 mm centred at y = −27 mm (half width 9 mm).
z is positive downwards (radius increase for the wheel, depth for the rail), so wear
removes material by lowering z of the wheel tread (smaller radius) and raising z of the rail
(deeper). Points every 0.1 mm in y, optionally with Gaussian noise.
"""

from __future__ import annotations

import numpy as np

from tcontact.geometry.profiles import s1002, uic60

MM = 1e-3
WHEEL_Y = (-69.5, 60.0)  # mm; the flange back at −70 is vertical
RAIL_Y = (-36.5, 36.5)  # mm; the 1:20 flanks start at ±36.0


def _dent(y, centre, half_width, depth):
    """cos⁴ depression of ``depth`` [m] at ``centre`` ± ``half_width`` [m]; C² at its ends."""
    u = np.clip((y - centre) / half_width, -1.0, 1.0)
    return depth * np.cos(0.5 * np.pi * u) ** 4


def worn_wheel_z(y):
    """z [m] of the worn S1002 at y [m]."""
    return s1002().z(y) - _dent(y, 0.0, 25 * MM, 0.8 * MM) - _dent(y, -38 * MM, 8 * MM, 0.6 * MM)


def worn_rail_z(y):
    """z [m] of the worn 60E1 (un-inclined) at y [m]."""
    return uic60().z(y) + _dent(y, -27 * MM, 9 * MM, 0.5 * MM)


def worn_points(body: str, noise: float = 0.0, seed: int = 0, step: float = 0.1 * MM):
    """(y, z) [m] every ``step`` with Gaussian noise of std ``noise`` [m] in z."""
    lo, hi = WHEEL_Y if body == "wheel" else RAIL_Y
    y = np.arange(lo * MM, hi * MM + 0.5 * step, step)
    z = (worn_wheel_z if body == "wheel" else worn_rail_z)(y)
    if noise:
        z = z + np.random.default_rng(seed).normal(0.0, noise, y.size)
    return y, z


def write_csv(path, y, z) -> None:
    """CSV with a y_mm,z_mm header, 6 decimals (1 nm)."""
    np.savetxt(path, np.column_stack([y / MM, z / MM]), fmt="%.6f", delimiter=",", header="y_mm,z_mm", comments="")


def write_miniprof(path, y, z) -> None:
    """MiniProf text: header lines, XYPoints, ColumnDef=X,Y; X = −y (MiniProf's lateral axis), Y = z."""
    head = [f"Filename={path.name}", "ProgramName=tcontact tests", f"XYPoints={y.size}", "ColumnDef=X,Y"]
    rows = [f"{-a / MM:.6f}\t{b / MM:.6f}" for a, b in zip(y[::-1], z[::-1])]
    path.write_text("\n".join(head + rows) + "\n")


def write_simpack(path, y, z, body: str) -> None:
    """SIMPACK profile (.prw/.prr): header type, spline block in mm, points as stored."""
    kind = 1 if body == "wheel" else 0
    lines = ["header.begin", "  version = 1", f"  type = {kind}", "header.end", "spline.begin",
             "  units.len.f = 1000.0", "  point.begin"]
    lines += [f"    {a / MM:.6f} {b / MM:.6f}" for a, b in zip(y, z)]
    lines += ["  point.end", "spline.end"]
    path.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":  # write the README's measured-format example pair
    import sys
    from pathlib import Path

    out = Path(sys.argv[1] if len(sys.argv) > 1 else "docs/data")
    out.mkdir(parents=True, exist_ok=True)
    write_miniprof(out / "worn_s1002.whl", *worn_points("wheel", 3e-6, seed=1))
    write_miniprof(out / "worn_60e1.ban", *worn_points("rail", 3e-6, seed=2))
    print(f"wrote {out / 'worn_s1002.whl'} and {out / 'worn_60e1.ban'}")
