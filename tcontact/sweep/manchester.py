"""The Manchester contact benchmark's case A-2.2 as a wheelset study (the demo's part 4).

Shackleton & Iwnicki, *Vehicle System Dynamics* 46 (2008): S1002 wheels on UIC60 (60E1)
rails, standard track (gauge 1435 mm, 1:40, flange back 1360 mm, wheel radius 460 mm),
wheelset lateral displacement y = 0…10 mm in 0.5 mm steps with yaw ψ = 2.4 mrad per mm of y,
10 kN vertical force on each wheel, G = 82 GPa and ν = 0.28 (E = 2 G (1 + ν) = 209 920 MPa),
0.2 mm grid cells. The roll comes from the rigid wheelset (both wheels touch); the benchmark's
input table lists it (:data:`BENCHMARK_ROLL_MRAD`), and the report sets the two side by side.
The built-in S1002/60E1 profiles are used here (the benchmark's v3 files, in tests/data, run
through ``benchmarks/manchester_a22.toml``).
"""

from __future__ import annotations

from .study import Study, study_from_mapping

#: Roll angles [mrad] of the benchmark's input table for y = 0, 0.5, …, 10 mm.
BENCHMARK_ROLL_MRAD = (0.0, -0.02304, -0.05049, -0.08103, -0.1128, -0.1457, -0.1803, -0.2168, -0.2557, -0.2977,
                       -0.3554, -0.4777, -0.6272, -4.376, -6.393, -7.642, -8.606, -9.408, -10.10, -10.71, -11.26)
#: The benchmark's lateral displacements: y = 0.5 mm × index [mm].
BENCHMARK_Y_STEP_MM = 0.5


def manchester_study(y: str = "0:10:0.5") -> Study:
    """The A-2.2 study at the wheelset displacements ``y`` (mm, range or list)."""
    return study_from_mapping({
        "name": "Manchester A-2.2",
        "sweep": {"y": y, "yaw_per_y": "2.4mrad/mm", "roll": "auto", "load": "10kN", "method": "grid"},
        "material": {"young": "209920MPa", "poisson": 0.28},
        "grid": {"cell": "0.2mm"},
    })


def benchmark_roll(y_mm: float) -> float | None:
    """The benchmark's roll [mrad] at ``y_mm``, or None where its table has no row."""
    k = round(y_mm / BENCHMARK_Y_STEP_MM)
    if abs(k * BENCHMARK_Y_STEP_MM - y_mm) > 1e-9 or not 0 <= k < len(BENCHMARK_ROLL_MRAD):
        return None
    return BENCHMARK_ROLL_MRAD[k]


def manchester_table(rows: list[dict]) -> str:
    """Markdown table: per y, the roll against the benchmark's, and each wheel's main patch."""
    lines = ["| y [mm] | ψ [mrad] | φ [mrad] | φ benchmark [mrad] | right: N [N], p_max [MPa], x [mm] "
             "| left: N [N], p_max [MPa], x [mm] |", "|---|---|---|---|---|---|"]
    by_y: dict[float, dict[str, dict]] = {}
    for r in rows:
        if r.get("status") != "ok":
            continue
        side = by_y.setdefault(r["y_mm"], {})
        if r["side"] not in side or r["normal_force_N"] > side[r["side"]]["normal_force_N"]:
            side[r["side"]] = r
    for y in sorted(by_y):
        sides = by_y[y]
        any_row = next(iter(sides.values()))
        ref = benchmark_roll(y)
        cells = [f"{sides[s]['normal_force_N']:.0f}, {sides[s]['p_max_MPa']:.0f}, {sides[s]['x_contact_mm']:+.2f}"
                 if s in sides else "–" for s in ("right", "left")]
        lines.append(f"| {y:.1f} | {any_row['yaw_rad'] * 1e3:.2f} | {any_row['roll_rad'] * 1e3:+.4f} | "
                     f"{'–' if ref is None else f'{ref:+.4f}'} | {cells[0]} | {cells[1]} |")
    return "\n".join(lines)
