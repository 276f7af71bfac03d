"""How to read one profile file: smoothing, curvature fit, crop, orientation, unit, inclination.

:class:`ProfileOptions` is what the command line (``--wheel-smoothing`` ...) and a study's
``[wheel_profile]`` / ``[rail_profile]`` tables set, in SI. It turns a profile spec (a
built-in name or a file path) into a :class:`~tcontact.geometry.profiles.Profile`.

Defaults for files: gap smoothing "auto" (where the points scatter by more than 0.1 µm an
adaptive length, 0.5–3 mm along the profile from the noise and how fast the shape changes,
:func:`~tcontact.geometry.smoothing.adaptive_lengths`; else none: removes µm measurement
noise from the gap and its spurious contact points, keeps arc joints' curvature jumps,
leaves tabulated exact shapes exact),
automatic curvature fit length, no crop, the format's own
orientation and unit, a rail not inclined (checked). Built-in profiles are exact: they are
never smoothed, and any option given for one is an error.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from pathlib import Path

from ..errors import InvalidInputError
from ..units import parse_length, parse_ratio
from .profiles import BUILTIN_NAMES, Profile
from .readers import LENGTH_UNITS, load_profile

MM = 1e-3

#: Option name -> (TOML key, CLI suffix after --wheel-/--rail-, what it is in railway units).
OPTION_NAMES = {
    "smoothing": ("smoothing", "smoothing", "gap smoothing length [mm], 0 for none"),
    "curvature_length": ("curvature_length", "curvature-length", "curvature fit length [mm]"),
    "crop": ("crop", "crop", "lateral range A:B [mm] to keep"),
    "z_up": ("z_up", "z-up", "the file's z points up"),
    "mirror": ("mirror", "mirror", "the file's lateral axis is the other way round"),
    "unit": ("unit", "unit", f"length unit of a CSV file ({', '.join(LENGTH_UNITS)})"),
    "file_inclination": ("file_inclination", "file-inclination", "inclination stored in a rail file (1/40, 0)"),
}


@dataclass(frozen=True)
class ProfileOptions:
    """Reader options for one body's profile file (SI; None = the default).

    Attributes:
        smoothing: gap smoothing length [m] (None: "auto", see the module docstring).
        curvature_length: curvature fit length [m] (None: automatic from the point noise).
        crop: (y_lo, y_hi) [m] to keep, in the package frame after un-inclining.
        z_up: the file's z points upwards.
        mirror: the file's lateral axis points the other way than its format's convention.
        unit: length unit of a CSV file (a key of :data:`LENGTH_UNITS`).
        file_inclination: rail files: inclination stored in the file (1/40), 0 for none.
    """

    smoothing: float | None = None
    curvature_length: float | None = None
    crop: tuple[float, float] | None = None
    z_up: bool = False
    mirror: bool = False
    unit: str | None = None
    file_inclination: float | None = None

    def given(self) -> list[str]:
        """Names of the options that differ from their defaults."""
        return [f.name for f in fields(self) if getattr(self, f.name) != f.default]

    def pairs(self) -> tuple:
        """The non-default options as sorted (name, value) pairs (hashable, for study cases)."""
        return tuple(sorted((name, getattr(self, name)) for name in self.given()))

    @classmethod
    def from_pairs(cls, pairs) -> ProfileOptions:
        return cls(**dict(pairs))

    def reader_kwargs(self, spec: str, body: str) -> dict:
        """Keyword arguments of the file reader for ``spec`` (see :func:`load_profile`)."""
        suffix = Path(spec).suffix.lower()
        kwargs: dict = {"smoothing": "auto" if self.smoothing is None else self.smoothing}
        if self.curvature_length is not None:
            kwargs["curvature_length"] = self.curvature_length
        if self.crop is not None:
            kwargs["y_range"] = self.crop
        if self.z_up:
            kwargs["z_up"] = True
        if self.mirror:
            # MiniProf's own convention is y = −X (mirror_y=True); "mirror" flips whatever it is.
            kwargs["mirror_y"] = suffix not in (".ban", ".whl")
        if self.unit is not None:
            if suffix not in (".csv", ".txt"):
                raise InvalidInputError(
                    f"{spec}: --{body}-unit applies to CSV files only; SIMPACK files state their unit "
                    "(units.len.f) and MiniProf files are in mm"
                )
            kwargs["unit"] = self.unit
        if self.file_inclination is not None:
            if body != "rail":
                raise InvalidInputError("--rail-file-inclination applies to rail profiles only")
            kwargs["inclination"] = self.file_inclination
        return kwargs

    def load(self, spec: str | Profile, body: str) -> Profile:
        """The profile ``spec`` (built-in name, file path or Profile) read with these options."""
        if isinstance(spec, Profile) or str(spec).lower() in BUILTIN_NAMES:
            if self.given():
                names = ", ".join(f"--{body}-{OPTION_NAMES[n][1]}" for n in self.given())
                raise InvalidInputError(
                    f"{names}: the built-in profile {getattr(spec, 'name', spec)!r} is exact; reader "
                    "options apply to profile files only (drop them)"
                )
            return load_profile(spec, body)
        return load_profile(str(spec), body, **self.reader_kwargs(str(spec), body))


def _crop(text, what: str) -> tuple[float, float]:
    parts = str(text).split(":")
    if len(parts) != 2:
        raise InvalidInputError(f"{what} {text!r}: expected A:B in mm, e.g. -60:60")
    lo, hi = (parse_length(p.strip(), what) for p in parts)
    if not lo < hi:
        raise InvalidInputError(f"{what} {text!r}: the start must be below the end")
    return lo, hi


def _flag(value, what: str) -> bool:
    if not isinstance(value, bool):
        raise InvalidInputError(f"{what} = {value!r} must be true or false")
    return value


def options_from_mapping(mapping: dict, body: str, where: str) -> ProfileOptions:
    """:class:`ProfileOptions` from railway-unit values (a TOML table or CLI strings).

    ``where`` names the source for messages, e.g. "[wheel_profile]" or "--wheel-"; keys are
    those of :data:`OPTION_NAMES`. Lengths: a bare number is mm.
    """
    unknown = sorted(set(mapping) - set(OPTION_NAMES))
    if unknown:
        raise InvalidInputError(f"{where}: unknown key(s) {', '.join(unknown)}; known: {', '.join(OPTION_NAMES)}")

    def name(key: str) -> str:
        return f"{where}{OPTION_NAMES[key][1]}" if where.startswith("--") else f"{where} {key}"

    out: dict = {}
    if mapping.get("smoothing") is not None:
        out["smoothing"] = parse_length(mapping["smoothing"], name("smoothing"))
        if not out["smoothing"] >= 0:
            raise InvalidInputError(f"{name('smoothing')} = {mapping['smoothing']!r} must be >= 0 mm (0: none)")
    if mapping.get("curvature_length") is not None:
        out["curvature_length"] = parse_length(mapping["curvature_length"], name("curvature_length"))
        if not out["curvature_length"] > 0:
            raise InvalidInputError(f"{name('curvature_length')} = {mapping['curvature_length']!r} must be > 0 mm")
    if mapping.get("crop") is not None:
        out["crop"] = _crop(mapping["crop"], name("crop"))
    for key in ("z_up", "mirror"):
        if mapping.get(key) is not None:
            out[key] = _flag(mapping[key], name(key))
    if mapping.get("unit") is not None:
        unit = str(mapping["unit"])
        if unit not in LENGTH_UNITS:
            raise InvalidInputError(f"{name('unit')} {unit!r} must be one of {', '.join(LENGTH_UNITS)}")
        out["unit"] = unit
    if mapping.get("file_inclination") is not None:
        if body != "rail":
            raise InvalidInputError(f"{name('file_inclination')}: applies to rail profiles only")
        out["file_inclination"] = parse_ratio(mapping["file_inclination"], name("file_inclination"))
    return ProfileOptions(**out)
