"""Readers for profile files: CSV, SIMPACK ``.prw``/``.prr``, MiniProf ``.whl``/``.ban``.

Every reader returns a :class:`~tcontact.geometry.profiles.PointProfile` in the package
convention (SI m; y lateral, +y towards the field side, flange of a wheel at −y; z
positive downwards; rail profiles un-inclined, see :mod:`tcontact.geometry.profiles`).

File conventions and what the readers do with them:

- **CSV** (``read_csv``): two columns y, z (more columns are ignored), optional ``#``
  comment lines, an optional header row. A header ``y_mm,z_mm`` (or ``y_cm``, ``y_m``,
  ``y_um``, ``y_inch``) fixes the unit; without one the ``unit`` argument does (default
  mm), and a ``unit`` that contradicts the header is refused. z is positive downwards
  unless ``z_up=True``; ``mirror_y=True`` flips y. This is the format of
  ``tests/data/s1002.csv`` and ``uic60.csv``.
- **SIMPACK** (``read_simpack``): the ``header`` block gives the type (0 rail, 1 wheel),
  the ``spline`` block the processing SIMPACK applies to the stored points, in its order:
  units factor ``units.len.f`` (file length per m), ``shift.y/z``, ``rotate`` (about x,
  ``units.ang.f`` per rad), the y/z bounds (used only where min < max), ``mirror.y/z`` and
  ``inversion`` (point order). The reader applies the same steps, so CONTACT's
  ``MBench_S1002_v3.prw`` (stored with y → −y, ``mirror.y = 1``) comes out in the package
  convention directly. z in SIMPACK files is positive downwards, as here.
- **MiniProf** (``read_miniprof``, ``.whl`` wheel and ``.ban`` rail files): ``key=value``
  header lines (``XYPoints`` is checked against the rows), ``ColumnDef=X,Y``, then
  data rows (a leading ``"`` is MiniProf's continuation mark and is skipped). X is lateral
  with the opposite sign to our y (the MiniProf benchmark file shipped with CONTACT has
  X = −y of its SIMPACK twin), Y is positive downwards; ``mirror_y`` overrides the default.

Rails stored inclined (CONTACT's ``MBench_UIC60_v3.prr`` is "already canted" 1:40): pass
``inclination=1/40`` (CLI ``--rail-file-inclination 1/40``) and the reader rotates the points
back (the inverse of :func:`tcontact.geometry.installation.incline`) and re-references them:
z = 0 at the top of the head and y = 0 halfway between the two head sides 14 mm below the
top (the gauge measuring depth), which is the axis of a symmetric rail. A rail whose top
lies more than 2 mm from that centre without an inclination is refused
(:func:`rail_cant_check`); ``inclination=0`` declares it not inclined.

Before the checks, :func:`make_profile` cleans the points (:mod:`.cleanup`: duplicates,
local disorder, non-monotone ends, isolated spikes; each repair reported as a
:class:`ProfileCleanupWarning`). Checks (:class:`InvalidInputError` with the reason and the
option that fixes it): non-finite, too few or non-monotone points; a lateral span that fits
cm, m or inch better than mm (:func:`check_unit`); a wheel whose flange (its largest z) is
on the +y side (mirrored y) or that hangs upwards (z up); a rail whose crown is a maximum of
z (z up); a truncated SIMPACK point block or MiniProf file (file and line).
"""

from __future__ import annotations

import math
import re
import warnings
from pathlib import Path

import numpy as np

from ..errors import InvalidInputError
from .cleanup import clean_points
from .curvature import point_noise
from .profiles import BODIES, BUILTIN_NAMES, MM, PointProfile, Profile, builtin, validate_points

GAUGE_DEPTH = 14.0 * MM


class ProfileConventionWarning(UserWarning):
    """A profile file may use another convention than the one it was read with."""


class ProfileCleanupWarning(UserWarning):
    """Points of a profile file were repaired (one line per repair, see :mod:`.cleanup`)."""


# ---------------------------------------------------------------------------- helpers


def _read_text(path) -> str:
    p = Path(path)
    if not p.is_file():
        raise InvalidInputError(f"profile file {str(p)!r} does not exist")
    return p.read_text(encoding="utf-8", errors="replace")


def _number_row(line: str) -> list[float] | None:
    parts = re.split(r"[\s,;]+", line.strip())
    try:
        return [float(v) for v in parts if v != ""]
    except ValueError:
        return None


def _check_body(body: str) -> None:
    if body not in BODIES:
        raise InvalidInputError(f"body {body!r} must be one of {BODIES}")


#: Plausible lateral spans [mm] of a measured profile (a tread-only wheel trace spans ~40 mm,
#: a full S1002 130 mm; a rail head ~70 mm, down to ~25 mm for a crown-only trace).
PLAUSIBLE_SPAN_MM = {"wheel": (40.0, 200.0), "rail": (25.0, 200.0)}
#: Length units a file could have been written in, with their size in mm.
OTHER_UNITS_MM = {"cm": 10.0, "inch": 25.4, "m": 1000.0, "µm": 1e-3}


def likely_units(span_mm: float, body: str) -> list[str]:
    """Units other than mm in which a span of ``span_mm`` (read as mm) is plausible for ``body``."""
    lo, hi = PLAUSIBLE_SPAN_MM[body]
    return [u for u, f in OTHER_UNITS_MM.items() if lo <= span_mm * f <= hi]


def check_unit(y: np.ndarray, body: str, name: str, how: str) -> None:
    """Refuse points [m] whose lateral span fits another length unit better than the one read.

    ``how`` says how to set the unit (e.g. "--wheel-unit (Python: unit=)").
    """
    span_mm = float(y[-1] - y[0]) / MM
    lo, hi = PLAUSIBLE_SPAN_MM[body]
    if lo <= span_mm <= hi:
        return
    units = likely_units(span_mm, body)
    guess = (
        f"it fits {' or '.join(units)} (span {' / '.join(f'{span_mm * OTHER_UNITS_MM[u]:.4g} mm' for u in units)})"
        if units else "no common length unit makes it plausible"
    )
    raise InvalidInputError(
        f"{name}: the {body} profile spans {span_mm:.4g} mm laterally, outside the plausible "
        f"{lo:g}..{hi:g} mm; {guess}: give the file's unit with {how}"
    )


def check_convention(y: np.ndarray, z: np.ndarray, body: str, name: str, unit_how: str | None = None) -> None:
    """Raise :class:`InvalidInputError` where points (m, sorted by y) break the convention."""
    check_unit(y, body, name, unit_how or f"--{body}-unit (Python: unit=)")
    z_span = float(z.max() - z.min())
    if z_span <= 0.0:
        raise InvalidInputError(f"{name}: all z values are equal; this is not a {body} profile")
    if body == "wheel":
        k_max = int(np.argmax(z))
        up, down = float(z.max() - np.median(z)), float(np.median(z) - z.min())
        if down > up:
            raise InvalidInputError(
                f"{name}: the wheel's largest z is {up / MM:.3g} mm above the median but its smallest "
                f"{down / MM:.3g} mm below: z seems to point upwards (this package: z positive "
                "downwards, the flange tip is the largest z); give (or drop) --wheel-z-up (Python: z_up=)"
            )
        if y[k_max] > 0.5 * (y[0] + y[-1]):
            raise InvalidInputError(
                f"{name}: the flange (largest z, at y = {y[k_max] / MM:.4g} mm) is on the +y side; "
                "this package puts the flange at −y (field side +y): give (or drop) --wheel-mirror (Python: mirror_y=)"
            )
    else:
        k_min = int(np.argmin(z))
        k_max = int(np.argmax(z))
        if 0 < k_max < y.size - 1 and (k_min in (0, y.size - 1)):
            raise InvalidInputError(
                f"{name}: the rail's crown is a maximum of z: z seems to point upwards (this "
                "package: z = depth below the crown, positive downwards); give (or drop) --rail-z-up (Python: z_up=)"
            )


def _head_sides(y: np.ndarray, z: np.ndarray, depth: float) -> tuple[float, float] | None:
    """Lateral positions [m] where the rail surface reaches ``depth`` below its top, or None."""
    k_top = int(np.argmin(z))
    level = z[k_top] + depth
    left = np.flatnonzero(z[: k_top + 1] >= level)
    right = np.flatnonzero(z[k_top:] >= level)
    if left.size == 0 or right.size == 0:
        return None
    i = left[-1]
    j = k_top + right[0]
    yl = np.interp(level, [z[i + 1], z[i]], [y[i + 1], y[i]])
    yr = np.interp(level, [z[j - 1], z[j]], [y[j - 1], y[j]])
    return float(yl), float(yr)


def reference_rail(y: np.ndarray, z: np.ndarray, name: str) -> tuple[np.ndarray, np.ndarray]:
    """Shift rail points [m] so that the top is at z = 0 and y = 0 is the head centre at 14 mm depth."""
    sides = _head_sides(y, z, GAUGE_DEPTH)
    if sides is None:
        raise InvalidInputError(
            f"{name}: the rail profile does not reach 14 mm below its top on both sides; "
            "cannot find its head centre"
        )
    return y - 0.5 * (sides[0] + sides[1]), z - z.min()


def unincline(y: np.ndarray, z: np.ndarray, inclination: float) -> tuple[np.ndarray, np.ndarray]:
    """Undo a rail inclination ``inclination`` (e.g. 1/40, head towards −y) on points [m]."""
    phi = math.atan(inclination)
    c, s = math.cos(phi), math.sin(phi)
    return y * c - z * s, y * s + z * c


def rail_cant_check(y: np.ndarray, z: np.ndarray, name: str) -> None:
    """Refuse rail points [m] whose top lies more than 2 mm from the head centre (inclined file).

    A 1:40 inclined 60E1 has its top 300 mm/40 = 7.5 mm off the head centre; an un-inclined
    one 0 mm. Solving an inclined file as un-inclined gives a wrong geometry (contact on the
    wrong part of the head), so this is an error, not a warning.
    """
    sides = _head_sides(y, z, GAUGE_DEPTH)
    if sides is None:
        return
    offset = float(y[np.argmin(z)] - 0.5 * (sides[0] + sides[1]))
    if abs(offset) > 2.0 * MM:
        raise InvalidInputError(
            f"{name}: the rail's top lies {offset / MM:+.2f} mm from its head centre (14 mm below the "
            "top): the file looks inclined; give its inclination with --rail-file-inclination 1/40 (or "
            "its value; Python: inclination=), or --rail-file-inclination 0 if the rail is not inclined "
            "(an asymmetric worn head)"
        )


def make_profile(
    y,
    z,
    body: str,
    name: str,
    *,
    smoothing: float | str = 0.0,
    curvature_length: float | None = None,
    y_range: tuple[float, float] | None = None,
    inclination: float | None = None,
    check: bool = True,
    warn: bool = True,
    unit_how: str | None = None,
) -> PointProfile:
    """Points [m] in the package convention → cleaned, validated :class:`PointProfile`.

    Args:
        y, z: points [m], shape (n,).
        body: "wheel" or "rail".
        smoothing: gap smoothing length [m], or "auto": where the estimated point noise
            exceeds :data:`NOISE_FOR_SMOOTHING`, the adaptive smoothing (0.5 … 3 mm along
            the profile, :func:`tcontact.geometry.smoothing.adaptive_lengths`; nominal
            :data:`DEFAULT_SMOOTHING`), else none;
            curvature_length: curvature fit length [m] or None (automatic); see
            :class:`PointProfile`.
        y_range: keep only points with y_range[0] <= y <= y_range[1] [m] (after
            un-inclining and re-referencing).
        inclination: rail stored inclined by this ratio (1/40): un-incline and re-reference;
            0: not inclined (skips the inclination check); None: not inclined, checked.
        check: apply :func:`check_convention` (unit, orientation) and the inclination check.
        warn: report the clean-up (:mod:`tcontact.geometry.cleanup`) as
            :class:`ProfileCleanupWarning`, one line per repair.
        unit_how: how the caller sets the unit, for the unit-check message.
    """
    _check_body(body)
    y = np.asarray(y, dtype=np.float64).ravel()
    z = np.asarray(z, dtype=np.float64).ravel()
    if y_range is not None:
        lo, hi = y_range
        if not lo < hi:
            raise InvalidInputError(f"{name}: crop range {lo / MM:g}:{hi / MM:g} mm must have start < end")
        if not inclination and y.shape == z.shape:
            # In the package frame already: crop first, so that the range can remove parts
            # the clean-up would otherwise refuse.
            keep = (y >= lo) & (y <= hi)
            y, z = y[keep], z[keep]
    y, z, reports = clean_points(y, z, body, name)
    if warn:
        for report in reports:
            warnings.warn(f"{name}: {report}", ProfileCleanupWarning, stacklevel=3)
    y, z = validate_points(y, z, name)
    if inclination:
        if body != "rail":
            raise InvalidInputError(f"{name}: an inclination applies to rail profiles only")
        if not (math.isfinite(inclination) and abs(inclination) < 0.2):
            raise InvalidInputError(f"{name}: inclination {inclination} must be a small ratio such as 1/40")
        y, z = validate_points(*unincline(y, z, inclination), name)
        y, z = reference_rail(y, z, name)
    elif body == "rail" and check and inclination is None:
        rail_cant_check(y, z, name)
    if y_range is not None and inclination:
        keep = (y >= y_range[0]) & (y <= y_range[1])
        y, z = validate_points(y[keep], z[keep], f"{name} cropped to {y_range[0] / MM:g}:{y_range[1] / MM:g} mm")
    if check:
        check_convention(y, z, body, name, unit_how)
    adaptive = smoothing == "auto"
    if adaptive:
        smoothing = DEFAULT_SMOOTHING if point_noise(y, z) > NOISE_FOR_SMOOTHING else 0.0
    return PointProfile(y, z, name=name, body=body, smoothing=smoothing, curvature_length=curvature_length,
                        warn=warn, adaptive_smoothing=adaptive)


# ---------------------------------------------------------------------------- CSV

_UNIT_IN_HEADER = re.compile(r"^\s*y[_\[\(\s]*(mm|cm|m|um|µm|inch|in)?[\]\)]?\s*$", re.IGNORECASE)
#: Length units of CSV values [m per unit].
LENGTH_UNITS = {"m": 1.0, "cm": 0.01, "mm": MM, "um": 1e-6, "µm": 1e-6, "inch": 0.0254, "in": 0.0254}
_UNITS = LENGTH_UNITS
#: Nominal gap smoothing length [m] of ``smoothing="auto"`` (the CLI's and studies' default
#: for profile files): points that scatter by more than :data:`NOISE_FOR_SMOOTHING` get the
#: adaptive length (0.5–3 mm along the profile, tcontact.geometry.smoothing; this value is
#: only the weights' reference there), cleaner points (a tabulated exact shape) none. The
#: smoothing keeps detected arc-joint curvature jumps. With 3 µm noise on 0.1 mm points of a
#: worn S1002/60E1 pair the grid's p_max came within −2.54 … +3.52 % and the area within
#: −3.28 … +2.01 % of the noise-free shapes over 24 seeds at −4 … +4 mm, 23 of 24 seeds within
#: 3 % in each (benchmarks/worn_smoothing.py, docs/geometry.md); built-in profiles are never
#: smoothed.
DEFAULT_SMOOTHING = 1.0 * MM
NOISE_FOR_SMOOTHING = 0.1e-6


def read_csv(
    path,
    body: str,
    *,
    unit: str | None = None,
    z_up: bool = False,
    mirror_y: bool = False,
    **kwargs,
) -> PointProfile:
    """Read a CSV profile: columns y, z (extra columns ignored), ``#`` comments, optional header.

    Args:
        path: file path.
        body: "wheel" or "rail".
        unit: length unit of the values (a key of :data:`LENGTH_UNITS`); default: the
            header's (``y_mm``, ``y_cm``, ``y_m``, ...), else mm. A ``unit`` that contradicts
            the header is an error.
        z_up: the file's z points upwards (it is negated).
        mirror_y: the file's y points towards the gauge side (it is negated).
        **kwargs: smoothing, y_range, inclination, check, warn (see :func:`make_profile`).
    """
    _check_body(body)
    text = _read_text(path)
    factor = _UNITS.get(unit or "mm")
    if factor is None:
        raise InvalidInputError(
            f"unit {unit!r} must be one of {', '.join(_UNITS)} (--{body}-unit; Python: unit=)"
        )
    rows = []
    header_seen = False
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        # Only the first two columns must be numbers (s1002.csv carries a section label).
        values = _number_row(",".join(re.split(r"[\s,;]+", line)[:2]))
        if values is None:
            if rows or header_seen:
                raise InvalidInputError(f"{path}: line {number} is not numeric: {raw!r}")
            header_seen = True
            first = re.split(r"[\s,;]+", line)[0]
            match = _UNIT_IN_HEADER.match(first)
            if match and match.group(1):
                header_unit = match.group(1).lower()
                if unit is not None and _UNITS[header_unit] != factor:
                    raise InvalidInputError(
                        f"{path}: the header {first!r} says {header_unit}, but the unit was given as "
                        f"{unit} (--{body}-unit); drop the option or fix the header"
                    )
                factor = _UNITS[header_unit]
            continue
        if len(values) < 2:
            raise InvalidInputError(f"{path}: line {number} has {len(values)} value(s); y and z are needed")
        rows.append(values[:2])
    if not rows:
        raise InvalidInputError(f"{path}: no data rows")
    data = np.asarray(rows) * factor
    y, z = data[:, 0], data[:, 1]
    if z_up:
        z = -z
    if mirror_y:
        y = -y
    return make_profile(y, z, body, Path(path).name, **kwargs)


# ---------------------------------------------------------------------------- SIMPACK


def _simpack_blocks(text: str, name: str = "SIMPACK file") -> tuple[dict[str, str], list[list[float]]]:
    params: dict[str, str] = {}
    points: list[list[float]] = []
    in_points = False
    block = ""
    begin_line = 0
    lines = text.splitlines()
    for number, raw in enumerate(lines, start=1):
        line = raw.split("!", 1)[0].strip() if not in_points else raw.strip()
        if in_points:
            if line.startswith("!") or not line:
                continue
            if line.lower().startswith("point.end"):
                in_points = False
                continue
            values = _number_row(line.split("!", 1)[0])
            if values is None or len(values) < 2:
                raise InvalidInputError(f"{name}: line {number}: SIMPACK point line is not numeric: {raw!r}")
            points.append(values[:2])
            continue
        if not line:
            continue
        if line.lower().startswith("point.begin"):
            in_points = True
            begin_line = number
            continue
        lower = line.lower()
        if lower.endswith(".begin"):
            block = lower[: -len(".begin")] + "."
            continue
        if lower.endswith(".end"):
            block = ""
            continue
        if "=" in line:
            # Keys are stored with their block prefix ("header.type" vs "spline.type").
            key, value = line.split("=", 1)
            params[block + key.strip().lower()] = value.strip().strip("'\"")
    if in_points:
        raise InvalidInputError(
            f"{name}: line {len(lines)}: the file ends inside the point block opened at line {begin_line} "
            "(no point.end): it is truncated; use the complete file"
        )
    return params, points


def read_simpack(path, body: str | None = None, *, z_up: bool = False, mirror_y: bool = False,
                 **kwargs) -> PointProfile:
    """Read a SIMPACK ``.prw`` (wheel) or ``.prr`` (rail) profile, applying its processing steps.

    Args:
        path: file path.
        body: "wheel"/"rail"; default from ``header.type`` (1 wheel, 0 rail) or the extension.
        z_up, mirror_y: negate z / y after the file's own processing steps.
        **kwargs: smoothing, y_range, inclination (e.g. 1/40 for a rail stored inclined),
            check, warn (see :func:`make_profile`).
    """
    text = _read_text(path)
    name = Path(path).name
    params, points = _simpack_blocks(text, name)
    file_type = params.get("header.type")
    file_body = {"0": "rail", "1": "wheel"}.get(file_type or "")
    if file_body is None:
        file_body = {".prw": "wheel", ".prr": "rail"}.get(Path(path).suffix.lower())
    body = body or file_body
    if body is None:
        raise InvalidInputError(f"{name}: cannot tell wheel from rail; pass body='wheel' or 'rail'")
    if file_body is not None and body != file_body:
        raise InvalidInputError(f"{name}: the file is a {file_body} profile, asked to read it as a {body}")
    if not points:
        raise InvalidInputError(f"{name}: no points between point.begin and point.end")

    def number(key: str, default: float) -> float:
        try:
            return float(params.get("spline." + key, default))
        except ValueError as exc:
            raise InvalidInputError(f"{name}: {key} = {params['spline.' + key]!r} is not a number") from exc

    data = np.asarray(points, dtype=np.float64)
    length_factor = number("units.len.f", 1000.0)  # file length units per m
    angle_factor = number("units.ang.f", 1.0)
    if not length_factor > 0:
        raise InvalidInputError(f"{name}: units.len.f = {length_factor} must be > 0")
    y = data[:, 0] / length_factor
    z = data[:, 1] / length_factor
    y = y + number("shift.y", 0.0) / length_factor
    z = z + number("shift.z", 0.0) / length_factor
    angle = number("rotate", 0.0) / angle_factor
    if angle != 0.0:
        warnings.warn(
            f"{name}: rotate = {angle:g} rad applied as y' = y cos − z sin, z' = y sin + z cos "
            "(SIMPACK's sign not verified here)",
            ProfileConventionWarning,
            stacklevel=2,
        )
        c, s = math.cos(angle), math.sin(angle)
        y, z = y * c - z * s, y * s + z * c
    ylo, yhi = number("bound.y.min", 1.0) / length_factor, number("bound.y.max", 0.0) / length_factor
    zlo, zhi = number("bound.z.min", 1.0) / length_factor, number("bound.z.max", 0.0) / length_factor
    keep = np.ones(y.size, dtype=bool)
    if ylo < yhi:
        keep &= (y >= ylo) & (y <= yhi)
    if zlo < zhi:
        keep &= (z >= zlo) & (z <= zhi)
    y, z = y[keep], z[keep]
    if int(number("mirror.y", 0)):
        y = -y
    if int(number("mirror.z", 0)):
        z = -z
    if int(number("inversion", 0)):
        y, z = y[::-1], z[::-1]
    if mirror_y:
        y = -y
    if z_up:
        z = -z
    how = f"the file's units.len.f (now {length_factor:g} per m)"
    return make_profile(y, z, body, name, unit_how=how, **kwargs)


# ---------------------------------------------------------------------------- MiniProf


def read_miniprof(path, body: str, *, mirror_y: bool = True, z_up: bool = False, **kwargs) -> PointProfile:
    """Read a MiniProf ``.ban`` (or ``.whl``) file: header lines ``key=value``, ``ColumnDef``, rows.

    Args:
        path: file path.
        body: "wheel" or "rail".
        mirror_y: y = −X (default, the convention of the benchmark file shipped with CONTACT);
            False gives y = X.
        z_up: the file's Y points upwards.
        **kwargs: smoothing, y_range, inclination, check, warn (see :func:`make_profile`).
    """
    _check_body(body)
    text = _read_text(path)
    name = Path(path).name
    columns = ["X", "Y"]
    rows = []
    declared = None
    last = 0
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip().lstrip('"').strip()
        if not line:
            continue
        last = number
        if "=" in line and not rows:
            key, value = line.split("=", 1)
            if key.strip().lower() == "columndef":
                columns = [c.strip().upper() for c in value.split(",")]
            if key.strip().lower() == "xypoints" and value.strip():
                try:
                    declared = int(value.strip())
                except ValueError as exc:
                    raise InvalidInputError(f"{name}: line {number}: XYPoints={value.strip()!r} is not a count") from exc
            continue
        values = _number_row(line)
        if values is None:
            raise InvalidInputError(f"{name}: line {number} is not numeric: {raw!r}")
        rows.append(values)
    if "X" not in columns or "Y" not in columns:
        raise InvalidInputError(f"{name}: ColumnDef {columns} must name columns X and Y")
    ix, iy = columns.index("X"), columns.index("Y")
    if not rows:
        raise InvalidInputError(f"{name}: no data rows")
    if declared is not None and len(rows) != declared:
        raise InvalidInputError(
            f"{name}: line {last}: the header declares XYPoints={declared} but the file has {len(rows)} "
            "data rows: it is truncated or edited; use the complete file (or correct XYPoints)"
        )
    width = min(len(r) for r in rows)
    if width <= max(ix, iy):
        raise InvalidInputError(f"{name}: rows have {width} values, ColumnDef {columns} needs more")
    data = np.asarray([r[: max(ix, iy) + 1] for r in rows]) * MM  # MiniProf stores mm
    y = -data[:, ix] if mirror_y else data[:, ix]
    z = -data[:, iy] if z_up else data[:, iy]
    how = "nothing: MiniProf files are in mm (a damaged file or another unit? check it)"
    return make_profile(y, z, body, name, unit_how=how, **kwargs)


# ---------------------------------------------------------------------------- dispatch

_READERS = {".csv": read_csv, ".txt": read_csv, ".prw": read_simpack, ".prr": read_simpack,
            ".ban": read_miniprof, ".whl": read_miniprof}


def load_profile(spec: str | Profile, body: str, **kwargs) -> Profile:
    """A profile from a built-in name (s1002, uic60, 60e1, 60e1-en13674, 60e2) or a file path.

    The file reader is chosen by extension (.csv/.txt, .prw/.prr, .ban/.whl); keyword
    arguments go to it. A built-in of the wrong body is an error.
    """
    _check_body(body)
    if isinstance(spec, Profile):
        profile = spec
    elif str(spec).lower() in BUILTIN_NAMES:
        if kwargs:
            raise InvalidInputError(f"built-in profile {spec!r} takes no reader options ({', '.join(kwargs)})")
        profile = builtin(str(spec))
    else:
        suffix = Path(str(spec)).suffix.lower()
        reader = _READERS.get(suffix)
        if reader is None:
            raise InvalidInputError(
                f"profile {spec!r} is neither a built-in ({', '.join(BUILTIN_NAMES)}) nor a file with "
                f"a known extension ({', '.join(_READERS)})"
            )
        profile = reader(spec, body=body, **kwargs)
    if profile.body != body:
        raise InvalidInputError(f"profile {getattr(profile, 'name', spec)!r} is a {profile.body}, not a {body}")
    return profile
