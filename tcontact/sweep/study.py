"""Study definitions: swept parameters, fixed settings, and their expansion into cases.

A study is the Cartesian product of its swept parameters (method, load, shift, rx, ry,
wheel, rail), with one installation, material and grid setting. It comes from a TOML file
(read with :mod:`tomllib`) or from the command line; both go through
:func:`study_from_mapping`, which rejects unknown keys and bad values before anything runs.

Values are in railway units with optional suffixes (bare numbers: mm, N, MPa), read by
:func:`tcontact.units.parse_values`: a range is ``start:stop:step`` in exact decimal steps
with ``stop`` included when it lies on the step, lists are comma separated or TOML lists:
``"-10:10:0.5"``, ``"60kN,100kN"``, ``["hertz", "grid"]``.

TOML layout (every key optional except the swept load and either rx/ry or shift)::

    name = "S1002/UIC60"
    [sweep]
    method = ["hertz", "strip", "grid"]
    load = ["60kN", "100kN"]
    shift = "-10:10:0.5"        # mm, with wheel and rail
    wheel = "S1002"
    rail = "UIC60"
    # rx = "300,460"  ry = 300   # a quadratic gap instead of wheel/rail
    # y = "0:10:0.5"  yaw_per_y = "2.4mrad/mm"  roll = "auto"   # a wheelset study instead
    #   (yaw = "0,2mrad": every y with every yaw; positions = "pos.csv": y_mm,yaw_rad,roll_rad rows)
    [installation]              # passed to the geometry layer (SI after parsing)
    inclination = "1/40"
    [material]
    young = "2.1e5MPa"
    poisson = 0.277
    [grid]
    cells = 128
    tolerance = 1e-8
    max_iterations = 2000
    [strip]                     # the strip, kp and kpec methods
    strips = 61
    [subsurface]                # subsurface maxima in every row (columns *_MPa, *_depth_mm)
    depth = "0:10:0.25mm"       # optional; this is the default
    [tangential]                # creep forces of every patch (tcontact.casework.tangential)
    friction = 0.3
    creepage_long = "0:0.01:0.001"   # swept like [sweep]; or speed = "20m/s" in a wheelset study
    [output]
    csv = true
    plots = true
"""

from __future__ import annotations

import csv
import itertools
import math
import os
import sys
import warnings
from dataclasses import dataclass, field, replace
from pathlib import Path

from ..casework.cases import Case, GridSpec
from ..casework.tangential import TangentialStudy, tangential_study
from ..errors import InvalidInputError
from ..geometry.installation import Installation
from ..geometry.options import ProfileOptions, options_from_mapping
from ..geometry.wheelset import WheelsetPosition
from ..materials import Material
from ..normal.methods import available_methods
from ..subsurface import parse_depths
from ..units import parse_angle, parse_length, parse_ratio, parse_stress, parse_values

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

SWEEP_KEYS = ("method", "load", "shift", "rx", "ry", "wheel", "rail", "y", "yaw", "yaw_per_y", "roll", "positions")
#: [sweep] keys that make a wheelset study (both wheels of a wheelset at (y, yaw, roll)).
WHEELSET_KEYS = ("y", "yaw", "yaw_per_y", "roll", "positions")
#: Header of a wheelset positions CSV file.
POSITION_COLUMNS = ("y_mm", "yaw_rad", "roll_rad")
SECTIONS = ("name", "sweep", "installation", "material", "grid", "strip", "output", "wheel_profile", "rail_profile",
            "subsurface", "tangential")
STRIP_KEYS = ("strips",)
MATERIAL_KEYS = ("young", "poisson", "wheel_young", "wheel_poisson", "rail_young", "rail_poisson")
GRID_KEYS = ("cells", "cell", "tolerance", "max_iterations", "margin")
OUTPUT_KEYS = ("csv", "plots")
SUBSURFACE_KEYS = ("depth",)

def _parse_datum(text) -> str:
    if text not in ("gauge", "axis"):
        raise InvalidInputError(f"[installation] datum = {text!r} must be 'gauge' or 'axis'")
    return text


#: Installation settings: name -> (parser to SI, unit in messages). The wheel/rail layer maps
#: them onto its own installation type; unknown names are rejected here.
INSTALLATION_KEYS = {
    "inclination": (parse_ratio, "-"),
    "gauge": (parse_length, "mm"),
    "gauge_depth": (parse_length, "mm"),
    "flange_back": (parse_length, "mm"),
    "taping_line_offset": (parse_length, "mm"),
    "wheel_radius": (parse_length, "mm"),
    "roll": (parse_angle, "rad"),
    "datum": (_parse_datum, "gauge or axis"),
}

@dataclass(frozen=True)
class Study:
    """A parameter study: swept values (SI) and the fixed settings.

    Attributes:
        name: free text.
        methods: method names.
        loads: normal loads [N].
        shifts: lateral shifts [m] (wheel/rail studies; empty for quadratic gaps and wheelsets).
        rx, ry: relative radii [m] (quadratic-gap studies; empty for wheel/rail).
        wheels, rails: profile names or paths (wheel/rail studies).
        installation: sorted (name, SI value) pairs (fields of tcontact.geometry.Installation).
        material: material of both bodies (of the wheel / body 1 if rail_material is set).
        rail_material: material of the rail / body 2 when it differs, else None.
        grid: grid-solver settings.
        strips: strip count of the strip, kp and kpec methods (None: their defaults).
        profile_options: ((body, option pairs), ...) from [wheel_profile] / [rail_profile]
            (see :class:`tcontact.geometry.options.ProfileOptions`).
        csv: also write results.csv.
        plots: write PNG plots.
        subsurface: depths [m] of the subsurface maxima of every row, or None (no subsurface).
        positions: wheelset positions (y [m], yaw [rad], roll [rad] or None = the rigid
            wheelset's roll) of a wheelset study (kind "wheelset"); empty otherwise.
        tangential: the ``[tangential]`` section (creepage axes, friction, wheelset motion),
            or None (no tangential problem).
    """

    name: str
    methods: tuple[str, ...]
    loads: tuple[float, ...]
    shifts: tuple[float, ...] = ()
    rx: tuple[float, ...] = ()
    ry: tuple[float, ...] = ()
    wheels: tuple[str, ...] = ()
    rails: tuple[str, ...] = ()
    installation: tuple[tuple[str, float], ...] = ()
    material: Material = field(default_factory=Material)
    grid: GridSpec = field(default_factory=GridSpec)
    strips: int | None = None
    profile_options: tuple = ()
    rail_material: Material | None = None
    csv: bool = False
    plots: bool = True
    subsurface: tuple[float, ...] | None = None
    positions: tuple[tuple[float, float, float | None], ...] = ()
    tangential: TangentialStudy | None = None

    @property
    def kind(self) -> str:
        if self.rx:
            return "quadratic"
        return "wheelset" if self.positions else "wheel_rail"

    def cases(self) -> list[Case]:
        """All cases, in sweep order (outer loops: profiles, radii, load, method; inner: shift),
        each with every tangential combination (:meth:`TangentialStudy.specs`) innermost."""
        specs = self.tangential.specs() if self.tangential is not None else [None]
        return [replace(case, tangential=spec) for case in self.normal_cases() for spec in specs]

    def normal_cases(self) -> list[Case]:
        """The cases of the normal problem, in sweep order (see :meth:`cases`)."""
        common = {"installation": self.installation, "material": self.material, "grid": self.grid,
                  "strips": self.strips, "rail_material": self.rail_material, "subsurface": self.subsurface}
        out = []
        if self.kind == "quadratic":
            for rx, ry, load, method in itertools.product(self.rx, self.ry, self.loads, self.methods):
                out.append(Case(method=method, load=load, rx=rx, ry=ry, **common))
        elif self.kind == "wheelset":
            for wheel, rail, load, method, position in itertools.product(
                self.wheels, self.rails, self.loads, self.methods, self.positions
            ):
                out.append(Case(method=method, load=load, wheel=wheel, rail=rail, wheelset=position,
                                profile_options=self.profile_options, **common))
        else:
            for wheel, rail, load, method, shift in itertools.product(
                self.wheels, self.rails, self.loads, self.methods, self.shifts
            ):
                out.append(Case(method=method, load=load, wheel=wheel, rail=rail, shift=shift,
                                profile_options=self.profile_options, **common))
        return out

    def swept(self) -> dict[str, tuple]:
        """Parameters with more than one value, as row column name -> values (railway units)."""
        axes = {
            "shift_mm": tuple(s * 1e3 for s in self.shifts),
            "y_mm": tuple(dict.fromkeys(p[0] * 1e3 for p in self.positions)),
            "load_N": self.loads,
            "rx_mm": tuple(r * 1e3 for r in self.rx),
            "ry_mm": tuple(r * 1e3 for r in self.ry),
            "wheel": self.wheels,
            "rail": self.rails,
            "method": self.methods,
        }
        swept = {k: v for k, v in axes.items() if len(v) > 1}
        return {**swept, **(self.tangential.swept() if self.tangential is not None else {})}

    def definition(self) -> dict:
        """JSON-ready description in railway units (written as study.json)."""
        extra = {} if self.subsurface is None else {"subsurface_depth_mm": [z * 1e3 for z in self.subsurface]}
        if self.tangential is not None:
            extra["tangential"] = self.tangential.definition()
        return {
            **extra,  # only when given: folders of studies without it keep their definition
            "name": self.name,
            "kind": self.kind,
            "cases": len(self.cases()),
            "sweep": {
                "method": list(self.methods),
                "load_N": list(self.loads),
                "shift_mm": [s * 1e3 for s in self.shifts],
                "rx_mm": [r * 1e3 for r in self.rx],
                "ry_mm": [r * 1e3 for r in self.ry],
                "wheel": list(self.wheels),
                "rail": list(self.rails),
                "positions": [[y * 1e3, yaw, "auto" if roll is None else roll] for y, yaw, roll in self.positions],
            },
            "installation_SI": dict(self.installation),
            "profile_options_SI": {body: dict(pairs) for body, pairs in self.profile_options},
            "material": {"young_MPa": self.material.young_modulus / 1e6, "poisson": self.material.poisson_ratio},
            "rail_material": None if self.rail_material is None else {
                "young_MPa": self.rail_material.young_modulus / 1e6, "poisson": self.rail_material.poisson_ratio},
            "grid": {
                "cells": self.grid.cells,
                "cell_mm": None if self.grid.cell is None else self.grid.cell * 1e3,
                "tolerance": self.grid.tolerance,
                "max_iterations": self.grid.max_iterations,
                "margin": self.grid.margin,
            },
            "strips": self.strips,
        }


def parse_names(value, parse, what: str) -> tuple:
    """Names (methods, profiles) from a comma list or a TOML list, each read by ``parse``."""
    items = value if isinstance(value, (list, tuple)) else [value]
    out: list = []
    for item in items:
        if not isinstance(item, str):
            raise InvalidInputError(f"{what}: {item!r} must be a name (a string)")
        for part in item.split(","):
            if not part.strip():
                raise InvalidInputError(f"{what}: empty item in {value!r}")
            out.append(parse(part.strip()))
    if not out:
        raise InvalidInputError(f"{what}: no values given")
    if len(set(out)) != len(out):
        raise InvalidInputError(f"{what}: repeated values in {value!r}")
    return tuple(out)


def _parse_method(text) -> str:
    name = str(text).strip()
    known = available_methods()
    if name not in known:
        raise InvalidInputError(f"unknown method {name!r}; available: {', '.join(known)}")
    return name


def _parse_profile(base_dir: Path):
    def parse(text) -> str:
        name = str(text).strip()
        if not name:
            raise InvalidInputError("empty profile name")
        candidate = base_dir / name
        if ("/" in name or os.sep in name or "." in name) and candidate.exists():
            return str(candidate.resolve())
        return name

    return parse


def _check_keys(mapping: dict, allowed, where: str) -> None:
    if not isinstance(mapping, dict):
        raise InvalidInputError(f"{where} must be a table of keys, got {mapping!r}")
    unknown = sorted(set(mapping) - set(allowed))
    if unknown:
        raise InvalidInputError(
            f"unknown key{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))} in {where}; "
            f"allowed: {', '.join(allowed)}"
        )


def _positive_int(value, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, str)):
        raise InvalidInputError(f"{what} = {value!r} must be a positive integer")
    try:
        number = int(value)
    except ValueError as exc:
        raise InvalidInputError(f"{what} = {value!r} must be a positive integer") from exc
    if number < 1:
        raise InvalidInputError(f"{what} = {number} must be >= 1")
    return number


def _float(value, what: str) -> float:
    if isinstance(value, bool):
        raise InvalidInputError(f"{what} = {value!r} must be a number")
    try:
        number = float(value)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{what} = {value!r} must be a number") from exc
    if not math.isfinite(number):
        raise InvalidInputError(f"{what} = {value!r} must be finite")
    return number


def _bool(value, what: str) -> bool:
    if not isinstance(value, bool):
        raise InvalidInputError(f"{what} = {value!r} must be true or false")
    return value


def _sweep_values(sweep: dict, base: Path) -> dict:
    """The swept values of ``[sweep]`` as :class:`Study` keyword arguments (SI)."""
    _check_keys(sweep, SWEEP_KEYS, "[sweep]")
    out: dict = {"methods": parse_names(sweep.get("method", "grid"), _parse_method, "sweep method")}
    if "load" not in sweep:
        raise InvalidInputError("the study needs a load (e.g. load = [\"60kN\", \"100kN\"])")
    out["loads"] = parse_values(sweep["load"], "force", "sweep load [N]")
    for q in out["loads"]:
        if not q > 0:
            raise InvalidInputError(f"sweep load = {q:g} N must be > 0")
    quadratic = "rx" in sweep or "ry" in sweep
    if any(k in sweep for k in WHEELSET_KEYS):
        if quadratic or "shift" in sweep:
            raise InvalidInputError("a wheelset study (y, yaw, yaw_per_y, roll, positions) takes no shift, rx or ry")
        out["positions"] = wheelset_positions(sweep, base)
        out["wheels"] = parse_names(sweep.get("wheel", "S1002"), _parse_profile(base), "sweep wheel")
        out["rails"] = parse_names(sweep.get("rail", "UIC60"), _parse_profile(base), "sweep rail")
        return out
    wheel_rail = any(k in sweep for k in ("shift", "wheel", "rail"))
    if quadratic and wheel_rail:
        raise InvalidInputError("a study sweeps either a quadratic gap (rx, ry) or wheel/rail (shift, wheel, rail)")
    if not quadratic and not wheel_rail:
        raise InvalidInputError("the study needs rx and ry (quadratic gap) or shift (wheel/rail)")
    if quadratic:
        if "rx" not in sweep or "ry" not in sweep:
            raise InvalidInputError("a quadratic-gap study needs both rx and ry (mm)")
        out["rx"] = parse_values(sweep["rx"], "length", "sweep rx [mm]")
        out["ry"] = parse_values(sweep["ry"], "length", "sweep ry [mm]")
        for r in out["rx"] + out["ry"]:
            if not r > 0:
                raise InvalidInputError(f"sweep radius = {r * 1e3:g} mm must be > 0")
        return out
    if "shift" not in sweep:
        raise InvalidInputError("a wheel/rail study needs shift (mm), e.g. shift = \"-10:10:0.5\"")
    out["shifts"] = parse_values(sweep["shift"], "length", "sweep shift [mm]")
    out["wheels"] = parse_names(sweep.get("wheel", "S1002"), _parse_profile(base), "sweep wheel")
    out["rails"] = parse_names(sweep.get("rail", "UIC60"), _parse_profile(base), "sweep rail")
    return out


def parse_yaw_per_y(text) -> float:
    """Yaw per lateral displacement [rad/m] from e.g. ``"2.4mrad/mm"`` (angle / length)."""
    if not isinstance(text, str) or text.count("/") != 1:
        raise InvalidInputError(
            f"sweep yaw_per_y = {text!r}: expected an angle per length such as \"2.4mrad/mm\" (CLI --yaw-per-y)")
    angle, length = text.split("/")
    return parse_angle(angle.strip(), "sweep yaw_per_y angle") / parse_length("1" + length.strip(), "sweep yaw_per_y length")


def read_positions(path: Path) -> tuple[tuple[float, float, float], ...]:
    """(y [m], yaw [rad], roll [rad]) rows of a CSV file with header ``y_mm,yaw_rad,roll_rad``."""
    try:
        with open(path, newline="") as fh:
            rows = list(csv.reader(line for line in fh if line.strip() and not line.lstrip().startswith("#")))
    except OSError as exc:
        raise InvalidInputError(f"sweep positions file {str(path)!r}: {exc}") from exc
    if not rows or tuple(c.strip() for c in rows[0]) != POSITION_COLUMNS:
        raise InvalidInputError(f"sweep positions file {str(path)!r}: the first line must be {','.join(POSITION_COLUMNS)}")
    out = []
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != 3:
            raise InvalidInputError(f"sweep positions file {str(path)!r} line {n}: expected 3 values, got {row!r}")
        y, yaw, roll = (_float(v.strip(), f"positions line {n} {c}") for v, c in zip(row, POSITION_COLUMNS))
        out.append((y * 1e-3, yaw, roll))
    if not out:
        raise InvalidInputError(f"sweep positions file {str(path)!r} holds no positions")
    return tuple(out)


def wheelset_positions(sweep: dict, base: Path) -> tuple:
    """The (y [m], yaw [rad], roll [rad] or None = auto) positions of a wheelset study's [sweep].

    Either ``positions`` (a CSV file, see :func:`read_positions`) or ``y`` (mm) with ``yaw``
    (angles, every combination) or ``yaw_per_y`` (yaw = k·y), and ``roll`` (one angle or "auto").
    """
    if "positions" in sweep:
        others = [k for k in ("y", "yaw", "yaw_per_y", "roll") if k in sweep]
        if others:
            raise InvalidInputError(f"sweep positions (a CSV file) gives y, yaw and roll: drop {', '.join(others)}")
        if not isinstance(sweep["positions"], str):
            raise InvalidInputError(f"sweep positions = {sweep['positions']!r} must be a CSV file name")
        positions = read_positions(base / sweep["positions"])
    else:
        if "y" not in sweep:
            raise InvalidInputError("a wheelset study needs y (mm), e.g. y = \"0:10:0.5\", or positions = \"file.csv\"")
        ys = parse_values(sweep["y"], "length", "sweep y [mm]")
        if "yaw" in sweep and "yaw_per_y" in sweep:
            raise InvalidInputError("give sweep yaw or yaw_per_y, not both")
        roll_text = sweep.get("roll", "0")
        roll = None if str(roll_text).strip() == "auto" else parse_angle(roll_text, "sweep roll")
        if "yaw_per_y" in sweep:
            k = parse_yaw_per_y(sweep["yaw_per_y"])
            positions = tuple((y, k * y, roll) for y in ys)
        else:
            yaws = parse_values(sweep.get("yaw", "0"), "angle", "sweep yaw [rad]")
            positions = tuple((y, yaw, roll) for y, yaw in itertools.product(ys, yaws))
    for y, yaw, roll in positions:
        try:
            WheelsetPosition(y, yaw, 0.0 if roll is None else roll)
        except InvalidInputError as exc:
            raise InvalidInputError(f"sweep wheelset position: {exc}") from exc
    if len(set(positions)) != len(positions):
        raise InvalidInputError("sweep wheelset positions repeat")
    return positions


def _installation(inst: dict, quadratic: bool) -> tuple:
    """Sorted (name, SI value) pairs of ``[installation]``."""
    _check_keys(inst, tuple(INSTALLATION_KEYS), "[installation]")
    installation = []
    for key, value in inst.items():
        parse, unit = INSTALLATION_KEYS[key]
        try:
            installation.append((key, parse(value)))
        except (TypeError, ValueError) as exc:
            raise InvalidInputError(f"[installation] {key} = {value!r}: expected a value in {unit}") from exc
    if quadratic and installation:
        raise InvalidInputError("[installation] applies to wheel/rail studies, not to a quadratic gap")
    return tuple(sorted(installation))


def _material(mat: dict) -> tuple[Material, Material | None]:
    """(wheel or body-1 material, rail or body-2 material if it differs else None)."""
    _check_keys(mat, MATERIAL_KEYS, "[material]")
    young = parse_stress(mat.get("young", "2.1e5MPa"), "[material] young")
    poisson = _float(mat.get("poisson", 0.277), "poisson")
    # Per body (wheel = body 1, rail = body 2 of a quadratic gap); each defaults to young/poisson.
    per_body = [
        Material(young_modulus=parse_stress(mat[f"{b}_young"], f"[material] {b}_young") if f"{b}_young" in mat else young,
                 poisson_ratio=_float(mat[f"{b}_poisson"], f"{b}_poisson") if f"{b}_poisson" in mat else poisson)
        for b in ("wheel", "rail")
    ]
    return per_body[0], (per_body[1] if per_body[1] != per_body[0] else None)


def _grid(grid: dict) -> GridSpec:
    _check_keys(grid, GRID_KEYS, "[grid]")
    return GridSpec(
        cells=None if grid.get("cells") is None else _positive_int(grid["cells"], "[grid] cells"),
        cell=None if grid.get("cell") is None else parse_length(grid["cell"], "[grid] cell"),
        tolerance=_float(grid.get("tolerance", 1e-8), "[grid] tolerance"),
        max_iterations=_positive_int(grid.get("max_iterations", 2000), "[grid] max_iterations"),
        margin=_float(grid.get("margin", 1.25), "[grid] margin"),
    )


def _strips(strip: dict) -> int | None:
    _check_keys(strip, STRIP_KEYS, "[strip]")
    if strip.get("strips") is None:
        return None
    strips = _positive_int(strip["strips"], "[strip] strips")
    if strips < 3:
        raise InvalidInputError(f"[strip] strips = {strips} must be >= 3 (the CLI option --strips)")
    return strips


def _profile_options(data: dict, quadratic: bool) -> tuple:
    """((body, option pairs), ...) of [wheel_profile] / [rail_profile] (empty sections dropped)."""
    profile_options = tuple(
        (body, options_from_mapping(data[f"{body}_profile"], body, f"[{body}_profile]").pairs())
        for body in ("rail", "wheel") if data.get(f"{body}_profile")
    )
    if quadratic and profile_options:
        raise InvalidInputError("[wheel_profile] / [rail_profile] apply to wheel/rail studies, not to a quadratic gap")
    return tuple(p for p in profile_options if p[1])


def _subsurface(data: dict) -> tuple[float, ...] | None:
    """Depths [m] of ``[subsurface]`` (the default depths when it has no ``depth``), or None without it."""
    if "subsurface" not in data:
        return None
    section = data["subsurface"]
    _check_keys(section, SUBSURFACE_KEYS, "[subsurface]")
    try:
        depths = parse_depths(section.get("depth"), "[subsurface] depth / --depth")
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"[subsurface] depth = {section.get('depth')!r}: expected depths in mm") from exc
    if any(not (math.isfinite(z) and z >= 0.0) for z in depths):
        raise InvalidInputError(f"[subsurface] depth = {section.get('depth')!r}: depths must be >= 0 mm (into the body)")
    return tuple(depths)


def _tangential(data: dict, values: dict) -> TangentialStudy | None:
    """The ``[tangential]`` section (:func:`tcontact.casework.tangential.tangential_study`), or None."""
    if "tangential" not in data:
        return None
    kind = "quadratic" if "rx" in values else "wheelset" if values.get("positions") else "wheel_rail"
    section = data["tangential"]
    if not isinstance(section, dict):
        raise InvalidInputError(f"[tangential] must be a table of keys, got {section!r}")
    return tangential_study(section, kind)


def check_wheel_rail(study: Study) -> None:
    """Refuse, before any case runs, what every case of a wheel/rail or wheelset study would
    fail on: a profile file that is missing or unreadable, an installation value out of its
    range, an installation roll beside the wheelset's own."""
    if study.kind == "quadratic":
        return
    if study.kind == "wheelset":
        refused = sorted({"roll", "datum"} & set(dict(study.installation)))
        if refused:
            raise InvalidInputError(
                f"[installation] {', '.join(refused)} do not apply to a wheelset study: the wheelset's roll is "
                "[sweep] roll (or the positions file), and its wheels sit on the axle")
    for shift in study.shifts or (0.0,):
        try:
            Installation(**dict(study.installation), shift=shift)
        except InvalidInputError as exc:
            raise InvalidInputError(f"[installation] / shift: {exc}") from exc
    options = dict(study.profile_options)
    for body, specs in (("wheel", study.wheels), ("rail", study.rails)):
        for spec in specs:
            try:
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore")  # notices are the cases' to give, once
                    ProfileOptions.from_pairs(options.get(body, ())).load(spec, body)
            except (InvalidInputError, OSError) as exc:
                raise InvalidInputError(f"sweep {body} {spec!r}: {exc}") from exc


def study_from_mapping(data: dict, base_dir: str | os.PathLike = ".") -> Study:
    """Build and validate a :class:`Study` from a TOML-shaped mapping (see module doc).

    Every value is checked here, before the first case runs (:func:`check_wheel_rail`)."""
    _check_keys(data, SECTIONS, "the study")
    values = _sweep_values(data.get("sweep", {}), Path(base_dir))
    output = data.get("output", {})
    _check_keys(output, OUTPUT_KEYS, "[output]")
    material, rail_material = _material(data.get("material", {}))
    study = Study(
        name=str(data.get("name", "study")),
        installation=_installation(data.get("installation", {}), "rx" in values),
        material=material,
        rail_material=rail_material,
        grid=_grid(data.get("grid", {})),
        strips=_strips(data.get("strip", {})),
        profile_options=_profile_options(data, "rx" in values),
        csv=_bool(output.get("csv", False), "[output] csv"),
        plots=_bool(output.get("plots", True), "[output] plots"),
        subsurface=_subsurface(data),
        tangential=_tangential(data, values),
        **values,
    )
    check_wheel_rail(study)
    return study


def read_study_file(path: str | os.PathLike) -> dict:
    """The raw mapping of a TOML study file (validate with :func:`study_from_mapping`)."""
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError as exc:
        raise InvalidInputError(f"study file {str(path)!r} does not exist") from exc
    except tomllib.TOMLDecodeError as exc:
        raise InvalidInputError(f"study file {str(path)!r} is not valid TOML: {exc}") from exc


def load_study(path: str | os.PathLike, overrides: dict | None = None) -> Study:
    """Read, merge ``overrides`` (same layout, section by section) and validate a study file."""
    data = read_study_file(path)
    for section, values in (overrides or {}).items():
        if isinstance(values, dict):
            current = data.get(section, {})
            if not isinstance(current, dict):
                raise InvalidInputError(f"{section} in {str(path)!r} must be a table")
            data[section] = {**current, **values}
        else:
            data[section] = values
    return study_from_mapping(data, base_dir=Path(path).parent)
