"""Where the subsurface stresses peak: maxima over a block and the depth profile under the peak.

The maxima are taken over the block's sample points (cell centres × depths), so their
location is resolved to one cell and one depth step; :func:`depth_profile` samples the exact
point solution along z for a finer look.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..results import PressureField
from .block import SubsurfaceBlock, block_stresses, check_depths
from .point import SubsurfaceStress, stresses


@dataclass(frozen=True)
class StressPeak:
    """A maximum of a stress measure.

    Attributes:
        value: the maximum [Pa].
        location: (x, y, z) of the sample where it occurs [m]; z is the depth below the surface.
    """

    value: float
    location: tuple[float, float, float]

    @property
    def depth(self) -> float:
        """Depth below the surface [m]."""
        return self.location[2]


@dataclass(frozen=True)
class SubsurfacePeaks:
    """Maxima of one patch's subsurface field.

    Attributes:
        von_mises: largest von Mises stress.
        tresca: largest σ1 − σ3.
        tau_orth: largest orthogonal-shear amplitude ½(max_x τxz − min_x τxz) over the
            lines along x (rolling); its location is the sample of largest |τxz| on that line.
    """

    von_mises: StressPeak
    tresca: StressPeak
    tau_orth: StressPeak


def _peak(block: SubsurfaceBlock, values: np.ndarray, index) -> StressPeak:
    k, j, i = index
    return StressPeak(float(values[k, j, i]), (float(block.x[i]), float(block.y[j]), float(block.z[k])))


def block_peaks(block: SubsurfaceBlock) -> SubsurfacePeaks:
    """Maxima of von Mises, Tresca and the orthogonal shear amplitude over a block."""
    vm = np.unravel_index(np.argmax(block.von_mises), block.von_mises.shape)
    tr = np.unravel_index(np.argmax(block.tresca), block.tresca.shape)
    amplitude = 0.5 * (block.tau_xz.max(axis=2) - block.tau_xz.min(axis=2))  # (nz, ny)
    k, j = np.unravel_index(np.argmax(amplitude), amplitude.shape)
    i = int(np.argmax(np.abs(block.tau_xz[k, j])))
    tau = StressPeak(float(amplitude[k, j]), (float(block.x[i]), float(block.y[j]), float(block.z[k])))
    return SubsurfacePeaks(_peak(block, block.von_mises, vm), _peak(block, block.tresca, tr), tau)


def subsurface_peaks(field: PressureField, depths, poisson: float) -> SubsurfacePeaks:
    """Maxima of the subsurface field of ``field`` over its cell centres at ``depths`` [m]."""
    return block_peaks(block_stresses(field, depths, poisson, keep_components=False))


def depth_profile(field: PressureField, depths, poisson: float, young: float | None = None) -> SubsurfaceStress:
    """Exact stresses along z through the cell of peak pressure, at ``depths`` (nz,) [m]."""
    z = check_depths(depths)
    j, i = np.unravel_index(np.argmax(field.pressure), field.shape)
    pts = np.column_stack([np.full(z.size, field.x[i]), np.full(z.size, field.y[j]), z])
    return stresses(field, pts, poisson, young=young)
