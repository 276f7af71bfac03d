"""Tangential (rolling) contact: Kalker's exact steady rolling on the grid and FASTSIM."""

from .coefficients import CreepageCoefficients, creepage_coefficients
from .problem import Creepage, TangentialResult, TangentialSettings
from .solve import TANGENTIAL_METHODS, solve_tangential

__all__ = [
    "TANGENTIAL_METHODS",
    "Creepage",
    "CreepageCoefficients",
    "TangentialResult",
    "TangentialSettings",
    "creepage_coefficients",
    "solve_tangential",
]
