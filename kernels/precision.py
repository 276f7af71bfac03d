"""The one precision alias of the kernels."""

from ..interrupts import sigint_deferred

# The first import of Taichi in a process is this one; its import would swallow a Ctrl-C
# (bare ``except:`` clauses, see tcontact.interrupts), so the Ctrl-C is held back until it is done.
with sigint_deferred():
    import taichi as ti

#: Floating-point type of every kernel argument and local. f64: the solver reaches force
#: balance to ~1e-12 and Hertz quantities to the discretisation error.
REAL = ti.f64
