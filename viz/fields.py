"""Contact patches in 2D (pressure image, mask, outline) and the deformed surface in 3D.

Paths and units: :mod:`tcontact.viz.entities`. Every function takes the caller's
``rerun.RecordingStream`` (or None for the active one) and does nothing when there is none.
"""

from __future__ import annotations

import math

import numpy as np
import rerun as rr

from ..errors import InvalidInputError
from ..results import ContactResult, PressureField
from . import entities as ent
from .legend import log_legend, patch_window
from .stream import resolve
from .style import METHOD_COLORS, method_color, pressure_range_of  # noqa: F401  (re-exported)

#: Vertices per axis of the surface mesh at most: ≤ 129² vertices costs ~0.5 MB, while
#: the texture keeps the full resolution (rerun-notes: a vertex-coloured 1024² mesh is 22 MB).
MESH_VERTICES_PER_AXIS = 129
#: Longest side of the surface texture [px]: GPUs commonly cap 2D textures at 8192 (wgpu's
#: default limit); larger fields are strided down to fit, smaller ones keep every cell.
MAX_TEXTURE_SIDE = 4096
#: The highest point of the surface mesh is drawn at this fraction of the patch window's
#: larger side: the gap is ~1e-2 of the patch size and would look flat to scale.
MESH_RELIEF = 0.25


def image_transform(field: PressureField) -> rr.Transform3D:
    """Pixel → mm: pixel (ix, iy) spans [x_ix − dx/2, x_ix + dx/2] × [y_iy − dy/2, y_iy + dy/2]."""
    dx, dy = field.cell
    return rr.Transform3D(
        translation=[(field.x[0] - 0.5 * dx) * 1e3, (field.y[0] - 0.5 * dy) * 1e3, 0.0],
        scale=[dx * 1e3, dy * 1e3, 1.0],
    )


def outline_strips(field: PressureField) -> list[np.ndarray]:
    """Contact boundary [mm]: closed strips, each shape (k, 2) of (x, y).

    The 0.5 level of the contact mask interpolated between cell centres, so the line runs
    half a cell outside the outermost contact centres, where the mask changes.
    """
    import contourpy

    mask = np.zeros((field.shape[0] + 2, field.shape[1] + 2))
    mask[1:-1, 1:-1] = field.contact
    dx, dy = field.cell
    # Pad by one empty cell so patches touching the edge still close.
    x = np.concatenate(([field.x[0] - dx], field.x, [field.x[-1] + dx])) * 1e3
    y = np.concatenate(([field.y[0] - dy], field.y, [field.y[-1] + dy])) * 1e3
    gen = contourpy.contour_generator(x, y, mask, line_type=contourpy.LineType.Separate)
    return [np.asarray(line, dtype=np.float64) for line in gen.lines(0.5) if len(line) > 1]


def ellipse_strip(result: ContactResult, segments: int = 256) -> np.ndarray:
    """Closed ellipse with the result's semi-axes around its centroid [mm], shape (segments + 1, 2)."""
    s = result.summary
    cx, cy = (0.0 if not math.isfinite(c) else c for c in s.centroid)
    t = np.linspace(0.0, 2.0 * np.pi, segments + 1)
    return np.column_stack(((cx + s.semi_axis_x * np.cos(t)) * 1e3, (cy + s.semi_axis_y * np.sin(t)) * 1e3))


def log_patch(
    result: ContactResult,
    recording: rr.RecordingStream | None = None,
    *,
    name: str | None = None,
    root: str = ent.CONTACT,
    pressure_range: tuple[float, float] | None = None,
    static: bool = True,
    legend: bool = True,
) -> None:
    """Log one result's patch: pressure image, mask (grid), outline, centroid and legend.

    Args:
        result: any method's result; without a pressure field (closed forms) only the
            ellipse outline and the centroid are logged.
        recording: the caller's stream (None: the active one; nothing is logged without one).
        name: entity name of the result (default ``result.method``).
        root: entity root (``contact``; sweeps use ``sweep/contact``).
        pressure_range: colour range [Pa]; default 0 to this result's peak rounded up
            (:func:`~tcontact.viz.style.pressure_range`). Give one range to every result
            of a recording or study so that colours compare.
        static: log as static (final results) or at the stream's current time (sweeps).
        legend: also log the colour bar with its MPa ticks and the x/y arrows in mm
            (``.../legend``, see :mod:`tcontact.viz.legend`).
    """
    rec = resolve(recording)
    if rec is None:
        return
    lo, hi = (float(v) for v in (pressure_range or pressure_range_of([result])))
    if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo):
        raise InvalidInputError(f"pressure_range = {pressure_range!r} Pa must be two finite values, low < high")
    name = name or result.method
    color = method_color(result.method)
    field = result.pressure
    s = result.summary
    if field is not None:
        transform = image_transform(field)
        image = rr.DepthImage(
            np.asarray(field.pressure),
            meter=ent.PRESSURE_DISPLAY_UNIT_PA,
            colormap=ent.PRESSURE_COLORMAP,
            depth_range=[lo, hi],
        )
        rec.log(ent.pressure_path(name, root), transform, image, static=static)
        if result.convergence is not None:
            # A grid (iterative) result: the mask is the solver's active set.
            mask = rr.SegmentationImage(np.asarray(field.contact, dtype=np.uint8), opacity=0.6)
            rec.log(ent.mask_path(name, root), transform, mask, static=static)
            rec.log(
                ent.contact_path(name, root),
                rr.AnnotationContext([(0, "separated", (0, 0, 0, 0)), (1, "contact", (255, 80, 40, 255))]),
                static=True,
            )
        strips = outline_strips(field)
    else:
        strips = [ellipse_strip(result)] if s.semi_axis_x > 0 and s.semi_axis_y > 0 else []
    if strips:
        rec.log(
            ent.outline_path(name, root),
            rr.LineStrips2D(strips, colors=[color], radii=rr.Radius.ui_points(1.5), draw_order=50),
            static=static,
        )
    if all(math.isfinite(c) for c in s.centroid):
        rec.log(
            ent.centroid_path(name, root),
            rr.Points2D(
                [[s.centroid[0] * 1e3, s.centroid[1] * 1e3]],
                colors=[color],
                radii=rr.Radius.ui_points(4.0),
                draw_order=60,
            ),
            static=static,
        )
    if legend:
        log_legend(rec, ent.legend_path(name, root), patch_window(result), (lo, hi), static=static)


def colormap_rgb(pressure: np.ndarray, pressure_range: tuple[float, float]) -> np.ndarray:
    """Pressure [Pa], shape (ny, nx) → uint8 RGB, shape (ny, nx, 3), with the images' colormap."""
    from matplotlib import colormaps

    lo, hi = pressure_range
    t = np.clip((np.asarray(pressure, dtype=np.float64) - lo) / (hi - lo), 0.0, 1.0)
    lut = (colormaps[ent.PRESSURE_COLORMAP](np.linspace(0.0, 1.0, 256))[:, :3] * 255.0 + 0.5).astype(np.uint8)
    return lut[np.rint(t * 255.0).astype(np.intp)]


def surface_mesh(
    field: PressureField,
    height: np.ndarray,
    *,
    vertices_per_axis: int = MESH_VERTICES_PER_AXIS,
    relief: float = MESH_RELIEF,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """A coarse triangle mesh of ``height`` [m] (shape (ny, nx), at the cell centres).

    Returns (vertex positions [mm] shape (nv, 3), triangle indices shape (nt, 3), texture
    coordinates shape (nv, 2) with (0, 0) the top-left of the pressure image, vertical
    exaggeration [-]). The mesh spans the field's outer cell edges; heights are sampled
    bilinearly (clamped at the edges).
    """
    from scipy.ndimage import map_coordinates

    if vertices_per_axis < 2:
        raise InvalidInputError(f"vertices_per_axis = {vertices_per_axis} must be >= 2")
    ny, nx = field.shape
    mx, my = min(vertices_per_axis, nx + 1), min(vertices_per_axis, ny + 1)
    u = np.linspace(0.0, 1.0, mx)
    v = np.linspace(0.0, 1.0, my)
    uu, vv = np.meshgrid(u, v)
    # Cell-centre index coordinates of the vertices (vertex at the outer edge = index −½).
    h = map_coordinates(np.asarray(height, dtype=np.float64), [vv * ny - 0.5, uu * nx - 0.5], order=1, mode="nearest")
    dx, dy = field.cell
    x0, y0 = field.x[0] - 0.5 * dx, field.y[0] - 0.5 * dy
    width, depth = nx * dx, ny * dy
    span = float(np.max(np.abs(h)))
    exaggeration = relief * max(width, depth) / span if span > 0 else 1.0
    positions = np.column_stack(
        ((x0 + uu.ravel() * width) * 1e3, (y0 + vv.ravel() * depth) * 1e3, h.ravel() * exaggeration * 1e3)
    )
    idx = np.arange(mx * my).reshape(my, mx)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel()
    triangles = np.concatenate((np.column_stack((a, b, d)), np.column_stack((a, d, c)))).astype(np.uint32)
    texcoords = np.column_stack((uu.ravel(), vv.ravel()))
    return positions, triangles, texcoords, exaggeration


def _texture_pressure(pressure: np.ndarray) -> np.ndarray:
    """The pressure at full resolution, or strided to :data:`MAX_TEXTURE_SIDE` if larger."""
    stride = -(-max(pressure.shape) // MAX_TEXTURE_SIDE)
    return pressure if stride == 1 else pressure[::stride, ::stride]


def log_surface(
    result: ContactResult,
    recording: rr.RecordingStream | None = None,
    *,
    name: str | None = None,
    gap=None,
    pressure_range: tuple[float, float] | None = None,
    vertices_per_axis: int = MESH_VERTICES_PER_AXIS,
    static: bool = True,
) -> float | None:
    """Log the deformed gap h − δ + u as a coarse 3D mesh textured with the full pressure.

    The height is the result's deformed gap where it has one (grid), else ``gap(x, y)`` [m]
    (the undeformed gap, a callable on broadcast arrays) where given, else flat. Results
    without a pressure field are skipped. The gap is exaggerated vertically (see
    :func:`surface_mesh`); the factor is logged on the entity as ``vertical_exaggeration``
    and returned (None when nothing was logged or the surface is flat), so that a view can
    state it in its name.
    ``pressure_range`` [Pa]: colour range of the texture (default as :func:`log_patch`).
    """
    rec = resolve(recording)
    field = result.pressure
    if rec is None or field is None:
        return None
    pressure_range = pressure_range or pressure_range_of([result])
    name = name or result.method
    if field.deformed_gap is not None:
        height = field.deformed_gap
    elif gap is not None:
        height = np.broadcast_to(np.asarray(gap(field.x[None, :], field.y[:, None]), dtype=float), field.shape)
    else:
        height = np.zeros(field.shape)
    positions, triangles, texcoords, exaggeration = surface_mesh(field, height, vertices_per_axis=vertices_per_axis)
    flat = not np.any(height)
    # The gap opens upwards: z up, x and y as in the pressure images.
    rec.log(ent.SURFACE, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log(
        ent.surface_path(name),
        rr.Mesh3D(
            vertex_positions=positions,
            triangle_indices=triangles,
            vertex_texcoords=texcoords,
            albedo_texture=colormap_rgb(_texture_pressure(field.pressure), pressure_range),
        ),
        rr.AnyValues(vertical_exaggeration=exaggeration, height="deformed gap h - delta + u [mm]"),
        static=static,
    )
    return None if flat else exaggeration
