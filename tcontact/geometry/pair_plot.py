"""PNG of a :class:`~tcontact.geometry.pair.PairReport` (matplotlib, Agg backend).

Six panels: the pair as installed at the middle shift with the contact points of every
shift on both profiles (cf. the paper's Fig. 7), the contact positions over the shift
(cf. its Fig. 15), Δr(y), the lateral radii at the touching point (open markers: curvature
not trusted), and per point profile the smoothed − raw distance of its points.
"""

from __future__ import annotations

import numpy as np

from ..files import save_figure_atomic
from .pair import PairReport, smoothing_label

MM = 1e-3


def _installed(ax, report: PairReport) -> None:
    found = [(s, x) for s, x in zip(report.shifts, report.searches) if x is not None]
    if not found:
        return
    _, mid = found[len(found) // 2]
    for placed, colour, label in ((mid.rail, "0.3", "rail"), (mid.wheel, "tab:blue", "wheel")):
        p = placed.profile
        u = np.linspace(p.y_min, p.y_max, 2000)
        y, z = placed.track_of(u)
        ax.plot(y / MM, z / MM, color=colour, lw=1, label=f"{label} ({p.name})")
    # Touching points of every shift, on the rail and on the wheel (drawn at the middle shift).
    u_rail = np.array([x.contact.y_rail for _, x in found])
    u_wheel = np.array([x.contact.y_wheel for _, x in found])
    yr, zr = mid.rail.track_of(u_rail)
    yw, zw = mid.wheel.track_of(u_wheel)
    ax.plot(yr / MM, zr / MM, "x", color="tab:red", ms=4, label="contact points on the rail")
    ax.plot(yw / MM, zw / MM - 2.0, "v", color="tab:red", ms=3, label="on the wheel (drawn 2 mm above)")
    ax.invert_yaxis()
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("track y [mm]")
    ax.set_ylabel("z [mm] (down)")
    ax.set_title("pair as installed; contact points over the shifts")
    ax.legend(fontsize=7)


def _positions(ax, report: PairReport) -> None:
    for key, label in (("y_wheel", "wheel"), ("y_rail", "rail")):
        xs, ys = [], []
        for s, search in zip(report.shifts, report.searches):
            if search is None:
                continue
            for p in search.points:
                if p.clearance == 0.0:
                    xs.append(s / MM)
                    ys.append(getattr(p, key) / MM)
        ax.plot(xs, ys, "o", ms=3, label=label)
    ax.set_xlabel("shift [mm]")
    ax.set_ylabel("contact position on the profile [mm]")
    ax.set_title("contact points")
    ax.legend(fontsize=7)


def _delta_r(ax, report: PairReport) -> None:
    ax.plot(report.shifts / MM, report.delta_r / MM, "o-", ms=3)
    title = "rolling-radius difference"
    if report.conicity is not None:
        title += f"; λ_eq({report.amplitude / MM:g} mm) = {report.conicity:.3f}"
    ax.set_title(title)
    ax.set_xlabel("shift y [mm]")
    ax.set_ylabel("Δr [mm]")


def _radii(ax, report: PairReport) -> None:
    for key, colour in (("wheel_radius", "tab:blue"), ("rail_radius", "0.3")):
        for trusted, fill in ((True, colour), (False, "none")):
            xs = [s / MM for s, x in zip(report.shifts, report.searches)
                  if x is not None and x.contact.curvature_trusted is trusted]
            ys = [abs(getattr(x.contact, key)) / MM for x in report.searches
                  if x is not None and x.contact.curvature_trusted is trusted]
            label = f"|{key.split('_')[0]} R|" + ("" if trusted else " (not trusted)")
            ax.semilogy(xs, ys, "o", ms=4, mec=colour, mfc=fill, label=label)
    ax.set_xlabel("shift [mm]")
    ax.set_ylabel("|lateral radius| at the contact [mm]")
    ax.set_title("curvature at the touching point")
    ax.legend(fontsize=7)


def _smoothing(ax, profile, summary) -> None:
    if summary.points == 0:
        ax.text(0.5, 0.5, f"{summary.name}: exact profile", ha="center", transform=ax.transAxes)
        ax.set_axis_off()
        return
    d = np.hypot(profile.y_smoothed - profile.y_points, profile.z_smoothed - profile.z_points)
    ax.plot(profile.y_points / MM, d * 1e6, lw=0.6)
    ax.set_xlabel(f"{summary.body} y [mm]")
    ax.set_ylabel("|smoothed − raw| [µm]")
    ax.set_title(f"{summary.name}: smoothing {smoothing_label(summary)}, noise {summary.noise * 1e6:.2g} µm")


def pair_figure(report: PairReport, wheel, rail):
    """A matplotlib Figure of ``report`` (``wheel``, ``rail``: the profiles it was made from)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 2, figsize=(12, 13))
    _installed(axes[0, 0], report)
    _positions(axes[0, 1], report)
    _delta_r(axes[1, 0], report)
    _radii(axes[1, 1], report)
    _smoothing(axes[2, 0], wheel, report.wheel)
    _smoothing(axes[2, 1], rail, report.rail)
    fig.tight_layout()
    return fig


def save_pair_png(report: PairReport, wheel, rail, path) -> None:
    """Write the figure of ``report`` to ``path`` (PNG)."""
    import matplotlib.pyplot as plt

    fig = pair_figure(report, wheel, rail)
    save_figure_atomic(fig, path, dpi=110)
    plt.close(fig)
