"""Draw docs/geometry_patches.png: grid pressure of S1002 on UIC60 1:40, 100 kN, three shifts.

Run: .venv/bin/python docs/geometry_figure.py   (about 15 s on 2 cores)
Each panel is the patch in its own contact-plane frame (x rolling, s along the common
tangent, + towards the field side), with the Hertz ellipse of the same contact point.
Orientation and colours as every tcontact figure and recording (tcontact.viz.style): x to
the right, the lateral coordinate downwards, the turbo map from 0 to the largest peak
rounded up.
"""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from tcontact.viz import style  # noqa: E402

from tcontact import STEEL, combined_modulus  # noqa: E402
from tcontact.geometry import Installation, s1002, solve_wheel_rail, uic60  # noqa: E402

MM = 1e-3
SHIFTS = (0.0, 3.0, 5.0)


def main() -> None:
    e_star = combined_modulus(STEEL, STEEL)
    fig, axes = plt.subplots(1, len(SHIFTS), figsize=(4.2 * len(SHIFTS), 4.6), constrained_layout=True)
    panels = []
    for shift in SHIFTS:
        inst = Installation(shift=shift * MM)
        grid = solve_wheel_rail(s1002(), uic60(), inst, load=1e5, e_star=e_star)
        hertz = solve_wheel_rail(s1002(), uic60(), inst, load=1e5, e_star=e_star, method="hertz")
        panels.append((shift, grid, hertz))
    vmax = style.pressure_range_of([r for _, grid, _ in panels for r in grid.results])[1] / 1e6
    for ax, (shift, grid, hertz) in zip(axes, panels):
        res, patch = grid.results[0], grid.patches[0]
        f = res.pressure
        im = ax.pcolormesh(f.x / MM, f.y / MM, np.where(f.contact, f.pressure / 1e6, np.nan),
                           shading="nearest", cmap=style.PRESSURE_COLORMAP, vmin=0, vmax=vmax)
        hs = hertz.results[0].summary
        t = np.linspace(0, 2 * np.pi, 200)
        ax.plot(hs.semi_axis_x / MM * np.cos(t), hs.semi_axis_y / MM * np.sin(t), "k--", lw=1.2,
                label=f"Hertz, p_max {hs.p_max / 1e6:.0f} MPa")
        s = res.summary
        ax.set_title(
            f"shift {shift:+.0f} mm, γ = {np.degrees(patch.contact_angle):.1f}°, {len(patch.points)} point(s)\n"
            f"grid p_max {s.p_max / 1e6:.0f} MPa, area {s.area / MM**2:.0f} mm²", fontsize=9)
        ax.set_xlabel(style.X_LABEL)
        ax.set_aspect("equal")
        ax.invert_yaxis()  # lateral downwards, as in the viewer and tcontact solve --png
        ax.legend(loc="lower right", fontsize=7)
    axes[0].set_ylabel("s [mm] (contact plane, + field side, ↓ down)")
    fig.colorbar(im, ax=axes, label="pressure [MPa]", shrink=0.8)
    fig.suptitle("S1002 on UIC60 1:40, Q = 100 kN, R0 = 460 mm: grid solver vs Hertz", fontsize=10)
    out = Path(__file__).with_name("geometry_patches.png")
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
