"""Taichi kernels of tcontact (installed as ``tcontact.kernels``).

Every kernel takes ndarray arguments (numpy arrays on the CPU work directly) and reads no
module globals but constants (the slot numbers of the solver's stacked fields in
:mod:`tcontact.kernels.projection`), so one compiled kernel serves every grid size. Nothing here calls ``ti.init``:
``tcontact.backend.ensure_initialized`` does, once per process. Precision is :data:`REAL`.
"""

from .precision import REAL

__all__ = ["REAL"]
