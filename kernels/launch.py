"""Kernel launches with less of Taichi's Python-side work: a kernel bound to the arrays of one solve.

On a small grid an ordinary call of a Taichi kernel costs far more in Python than the launch
itself: ``Kernel.__call__`` extracts a template key from every argument (``mapper.lookup``),
walks the arguments generically (``recursive_set_args``), looks the compiled kernel up again
and builds a fresh launch context, about 40–50 µs for a solver kernel on 25×43 cells, of
which the C++ launch is 3–7 µs (Taichi 1.7.4, measured with ``benchmarks/bench_launch.py``).

:class:`KernelLauncher` binds a kernel to the arguments that stay the same for a whole solve
(the stacked fields, the work buffer, the sums, the compile-time loop switch) and takes the
others at each call. The first call resolves the compiled instance for the arguments and its
compiled data once (``Kernel.ensure_compiled``, which compiles or loads it as an ordinary call
would, or, where a launcher already resolved it in this Taichi program, by the arguments'
signature) and makes one launch context with the fixed arguments set in it. Every later call
sets only the free arguments in that context (the external-array pointer, byte size and shape
of a numpy array; a scalar when it is another object than the one set last) and launches it,
as ``Kernel.launch_kernel`` does after its argument walk.

Re-launching one context is safe on Taichi's CPU backend (1.7): setting an argument only
overwrites its slot of the context's argument buffer, and the CPU launcher copies the
external-array pointers into that buffer at every launch and changes nothing else in the
context but the runtime pointer (taichi/runtime/cpu/kernel_launcher.cpp); the launch is
synchronous, so a free array need only be alive during the call. Checked by experiment
(``tests/test_launch.py``: every kernel, fields bit for bit the same as with ordinary calls).

The fast path is taken only on the CPU (x64, arm64), with Taichi in :data:`TAICHI_VERSIONS`,
when the internals it uses are there, for kernels whose arguments are all numpy arrays,
scalars and compile-time templates and that return nothing and do not print; and not where
``TCONTACT_FAST_LAUNCH=0`` is set or :func:`set_enabled` turned it off, nor while Taichi
records for autodiff (a tape or forward mode). Anywhere else every
call is the ordinary ``kernel(*args)`` (CUDA included), with the same checks of the
arguments, so the results and the errors are the same either way. Taichi re-initialised
(``ti.reset``/``ti.init``) makes the next call bind afresh.

Arguments are checked when they are bound (fixed) and, for free arrays, at each call:
exactly a numpy ndarray, C-contiguous, the dtype of the annotation (or, for an untyped
annotation, the dtype of the first call: one compiled instance per launcher), the ndim of
the annotation (or of the first call), at most 2³¹ − 1 elements (Taichi indexes in int32);
anything else raises ValueError naming the argument. A launcher is for one thread.
"""

from __future__ import annotations

import functools
import inspect
import os

import numpy as np
import taichi as ti
from taichi.lang import impl

#: Taichi versions the fast path was written against and tested with: [first, last) (pyproject pins the same).
TAICHI_VERSIONS = ((1, 7, 2), (1, 8, 0))
#: Environment variable: "0" turns the fast path off for the whole process.
ENV_SWITCH = "TCONTACT_FAST_LAUNCH"
#: Taichi indexes ndarrays in int32: an array may have at most this many elements.
MAX_ELEMENTS = 2**31 - 1

_switch = {"enabled": os.environ.get(ENV_SWITCH, "1") != "0"}
#: (kernel, argument signature) → (Taichi runtime, program, compiled instance, compiled data); see BoundLaunch.resolve.
_INSTANCES: dict = {}


def set_enabled(enabled: bool) -> bool:
    """Turn the fast path on or off for launchers bound from now on; return the previous setting."""
    previous = _switch["enabled"]
    _switch["enabled"] = bool(enabled)
    return previous


def fast_path_refusal() -> str | None:
    """Why this process cannot take the fast path now (Taichi must be initialised), or None if it can."""
    if not _switch["enabled"]:
        return f"the fast path is turned off ({ENV_SWITCH}=0 or set_enabled(False))"
    version = tuple(getattr(ti, "__version__", ())[:3])
    if not TAICHI_VERSIONS[0] <= version < TAICHI_VERSIONS[1]:
        return f"Taichi {version} is outside the tested range {TAICHI_VERSIONS}"
    arch = impl.current_cfg().arch
    if arch not in (ti.x64, ti.arm64):
        return f"arch {arch.name} is not the CPU"
    runtime = impl.get_runtime()
    if runtime.target_tape or runtime.fwd_mode_manager is not None:
        return "Taichi is recording for autodiff (a tape or forward mode)"
    return None


class UnfitKernel(Exception):
    """A kernel the fast path does not take (it returns a value, prints, or takes other arguments)."""


def _kind(annotation) -> str:
    """'array', 'real', 'int', 'template' or 'other' for a kernel parameter's annotation."""
    if isinstance(annotation, ti.types.ndarray_type.NdarrayType):
        plain = annotation.dtype is None or id(annotation.dtype) in ti.types.primitive_types.type_ids
        return "array" if plain else "other"
    if isinstance(annotation, ti.template):
        return "template"
    if id(annotation) in ti.types.primitive_types.real_type_ids:
        return "real"
    if id(annotation) in ti.types.primitive_types.integer_type_ids:
        # Unsigned integers (set_arg_uint in Taichi) are left to the ordinary call.
        return "int" if ti.types.utils.is_signed(annotation) else "other"
    return "other"


def check_array(name: str, value, dtype: np.dtype | None, ndim: int | None) -> np.ndarray:
    """``value`` if it is a C-contiguous numpy array of ``dtype`` and ``ndim`` (None: any) under the int32 bound.

    Raises ValueError naming the argument otherwise.
    """
    if type(value) is not np.ndarray:
        raise ValueError(f"kernel argument {name!r} must be a numpy ndarray, got {type(value).__name__}")
    if not value.flags.c_contiguous:
        raise ValueError(f"kernel argument {name!r} must be C-contiguous (np.ascontiguousarray), "
                         f"got strides {value.strides} for shape {value.shape}")
    if dtype is not None and value.dtype != dtype:
        raise ValueError(f"kernel argument {name!r} must have dtype {dtype}, got {value.dtype}")
    if ndim is not None and value.ndim != ndim:
        raise ValueError(f"kernel argument {name!r} must have {ndim} dimensions, got shape {value.shape}")
    if value.size > MAX_ELEMENTS:
        raise ValueError(f"kernel argument {name!r} has {value.size} elements; Taichi indexes in int32 "
                         f"(at most {MAX_ELEMENTS})")
    return value


def check_scalar(name: str, kind: str, value):
    """``value`` if Taichi takes it for a ``kind`` ('real' or 'int') parameter, else TypeError naming it."""
    allowed = (float, int, np.floating, np.integer) if kind == "real" else (int, np.integer)
    if not isinstance(value, allowed):
        what = "a real" if kind == "real" else "an integer"
        raise TypeError(f"kernel argument {name!r} must be {what} scalar, got {type(value).__name__}")
    return value


class Parameter:
    """One kernel parameter: its name, kind ('array', 'real', 'int', 'template', 'other') and array rule.

    ``dtype``/``ndim`` of an array parameter: the annotation's, else (None) set from the first
    value checked by :meth:`check`, so that every launch of one launcher uses one compiled instance.
    """

    def __init__(self, name: str, annotation):
        self.name, self.kind = name, _kind(annotation)
        dtype = getattr(annotation, "dtype", None) if self.kind == "array" else None
        self.dtype = None if dtype is None else np.dtype(ti.lang.util.to_numpy_type(dtype))
        self.ndim = getattr(annotation, "ndim", None) if self.kind == "array" else None

    def copy(self) -> Parameter:
        """A parameter of the same name, kind and array rule (its own, for :meth:`check` to set)."""
        twin = Parameter.__new__(Parameter)
        twin.name, twin.kind, twin.dtype, twin.ndim = self.name, self.kind, self.dtype, self.ndim
        return twin

    def check(self, value):
        """``value`` checked against this parameter's rule (see :func:`check_array`, :func:`check_scalar`)."""
        if self.kind == "array":
            check_array(self.name, value, self.dtype, self.ndim)
            self.dtype, self.ndim = value.dtype, value.ndim
            return value
        if self.kind in ("real", "int"):
            return check_scalar(self.name, self.kind, value)
        return value


@functools.cache
def kernel_parameters(kernel) -> tuple[Parameter, ...]:
    """The parameters of ``kernel`` in order, read from its signature once per kernel.

    A solve binds five launchers, and ``inspect.signature`` of a solver kernel took 11–12 µs
    (a launcher's whole binding 21–23 µs; 25×43 cells, 2026-12-25): parsed once, each launcher
    takes copies (:meth:`Parameter.copy`), since :meth:`Parameter.check` fixes their array rule.
    """
    return tuple(Parameter(p.name, p.annotation) for p in inspect.signature(kernel).parameters.values())


class KernelLauncher:
    """``kernel`` with the arguments named in ``fixed`` bound for every launch; call it with the others.

    ``kernel``: a ``@ti.kernel`` function; ``fixed``: parameter name → value, held alive by the
    launcher (every template parameter must be among them: it selects the compiled instance).
    A call takes the remaining parameters positionally, in the kernel's order. See the module
    docstring for when the fast path is taken; ``fast`` says whether it is (None before the
    first call) and ``refusal`` why not.
    """

    def __init__(self, kernel, **fixed):
        self.kernel = kernel
        params = [p.copy() for p in kernel_parameters(kernel)]
        unknown = set(fixed) - {p.name for p in params}
        if unknown:
            raise TypeError(f"{kernel.__name__} has no parameter {', '.join(sorted(unknown))}")
        for p in params:
            if p.kind == "template" and p.name not in fixed:
                raise TypeError(f"{kernel.__name__}: the template parameter {p.name!r} must be fixed")
        self._args = [p.check(fixed[p.name]) if p.name in fixed else None for p in params]
        self._free = [(i, p) for i, p in enumerate(params) if p.name not in fixed]
        self._params = params
        self._bound: BoundLaunch | None = None
        # Why this kernel can never take the fast path (not a Taichi 1.7 kernel), once known.
        self._unfit = None if hasattr(kernel, "_primal") else f"{kernel.__name__} is not a Taichi 1.7 kernel (no _primal)"
        self.fast: bool | None = None
        self.refusal: str | None = None
        #: How often a context was bound (1 after the first fast call; +1 after each re-initialisation of Taichi).
        self.binds = 0

    @property
    def free_names(self) -> list[str]:
        """The names of the arguments a call takes, in order."""
        return [p.name for _, p in self._free]

    def __call__(self, *free):
        """Launch with the free arguments ``free`` (positional, in the kernel's order).

        Returns what the ordinary call returns where that is taken, None on the fast path
        (which only takes kernels that return nothing).
        """
        if len(free) != len(self._free):
            raise TypeError(f"{self.kernel.__name__} takes {len(self._free)} free argument(s) "
                            f"({', '.join(self.free_names)}), got {len(free)}")
        bound = self._bound
        if bound is not None and bound.current():
            bound.launch(free)
            return None
        return self._first(free)

    def _first(self, free: tuple):
        """Check the free arguments, bind where the fast path applies and launch; else the ordinary call.

        Runs at the first call and after Taichi was re-initialised (and at every call where the
        fast path does not apply). Binding compiles (or loads) the instance as an ordinary call would.
        """
        args = list(self._args)
        for (i, p), value in zip(self._free, free, strict=True):
            args[i] = p.check(value)
        self._bound = None
        self.refusal = self._unfit or fast_path_refusal()
        if self.refusal is None:
            try:
                self._bound = BoundLaunch(self.kernel, self._params, args, self._free)
                self.binds += 1
            except UnfitKernel as exc:
                self.refusal = self._unfit = f"{self.kernel.__name__} does not fit the fast path: {exc}"
            except (AttributeError, KeyError, TypeError) as exc:
                self.refusal = self._unfit = (f"Taichi's launch internals are not as expected "
                                              f"({type(exc).__name__}: {exc})")
        self.fast = self.refusal is None
        if self._bound is not None:
            self._bound.launch(free)
            return None
        return self.kernel(*args)


class BoundLaunch:
    """A compiled kernel instance, its compiled data and one launch context with the fixed arguments set.

    ``args``: every argument of the kernel, checked; ``free``: (position, Parameter) of the
    arguments set at each launch, their array rules already fixed by ``args``. Compiles or
    loads the instance for ``args`` where no launcher resolved it yet (:meth:`resolve`).
    Raises :class:`UnfitKernel` for a kernel that returns a value, prints or takes other
    arguments, AttributeError, KeyError or TypeError where Taichi's internals are not those of 1.7.
    """

    def __init__(self, kernel, params: list[Parameter], args: list, free: list):
        primal = kernel._primal
        if primal.return_type is not None:
            raise UnfitKernel("it returns a value")
        if any(p.kind == "other" for p in params):
            raise UnfitKernel("an argument is neither a numpy array, a signed or real scalar nor a template")
        self.primal = primal
        instance, self.data = self.resolve(kernel, params, args)
        if primal.has_print:  # known once compiled: its output needs the sync of the ordinary call
            raise UnfitKernel("it prints")
        self.runtime, self.prog = primal.runtime, primal.runtime.prog
        self.context = instance.make_launch_context()
        # Template parameters take no slot in the context (as in Kernel.launch_kernel).
        slots, slot = {}, 0
        for i, p in enumerate(params):
            if p.kind != "template":
                slots[i], slot = (slot,), slot + 1
        free_positions = {i for i, _ in free}
        for i, p in enumerate(params):
            if i in slots and i not in free_positions:
                self.set(slots[i], p.kind, args[i])
        #: Per free argument: its slot, kind, name, and for arrays the dtype and ndim of this instance.
        self.free = [(slots[i], p.kind, p.name, p.dtype, p.ndim) for i, p in free]
        #: The scalar objects last set per free argument (arrays: None, set at every launch).
        self.last: list = [None] * len(free)

    def resolve(self, kernel, params: list[Parameter], args: list) -> tuple:
        """(compiled instance, compiled data) of ``kernel`` for ``args``, from :data:`_INSTANCES` where known.

        Taichi's instance key of an argument list of numpy arrays, scalars and primitive
        templates is a function of the arrays' dtypes and ndims and the template values
        (``TaichiCallableTemplateMapper.extract_arg``), so that signature finds the instance
        without ``Kernel.ensure_compiled`` (its key extraction and ``materialize``: ~0.2 ms a
        call, measured, once per launcher and solve). Entries of another Taichi program are stale.
        """
        primal = self.primal
        signature = tuple((p.kind, args[i] if p.kind == "template" else (p.dtype.str, p.ndim) if p.kind == "array"
                           else None) for i, p in enumerate(params))
        cacheable = all(type(args[i]) in (bool, int) for i, p in enumerate(params) if p.kind == "template")
        found = _INSTANCES.get((kernel, signature)) if cacheable else None
        if found is not None and found[0] is primal.runtime and found[1] is primal.runtime.prog:
            return found[2], found[3]
        key = primal.ensure_compiled(*args)
        instance = primal.compiled_kernels[key]
        prog = primal.runtime.prog
        data = prog.compile_kernel(prog.config(), prog.get_device_caps(), instance)
        if cacheable:
            _INSTANCES[(kernel, signature)] = (primal.runtime, prog, instance, data)
        return instance, data

    def set(self, slot: tuple, kind: str, value) -> None:
        """Set one argument in the context (an array: pointer, bytes, shape; a scalar by its kind)."""
        if kind == "array":
            self.context.set_arg_external_array_with_shape(slot, value.ctypes.data, value.nbytes, value.shape, 0)
        elif kind == "real":
            self.context.set_arg_float(slot, float(value))
        else:
            self.context.set_arg_int(slot, int(value))

    def current(self) -> bool:
        """Whether Taichi still runs the program this was bound in, with no autodiff recording."""
        runtime = self.primal.runtime
        return (runtime is self.runtime and runtime.prog is self.prog and not runtime.target_tape
                and runtime.fwd_mode_manager is None)

    def launch(self, free: tuple) -> None:
        """Set the free arguments (as many as bound; checked: arrays as bound, scalars as Taichi takes them), launch.

        A scalar that is the very object set at the previous launch (the solver passes the same
        float objects, ``conv.scale``, ``offset``, every iteration) is already in the context and
        is not set again; an equal value of another object is (0.0 and -0.0 are equal, not the same bits).
        """
        last = self.last
        for j, ((slot, kind, name, dtype, ndim), value) in enumerate(zip(self.free, free)):
            if kind == "array":
                if (type(value) is not np.ndarray or value.dtype is not dtype or value.ndim != ndim
                        or not value.flags.c_contiguous or value.size > MAX_ELEMENTS):
                    check_array(name, value, dtype, ndim)  # raises, unless only the dtype object differs
                self.set(slot, kind, value)
            elif value is not last[j]:
                self.set(slot, kind, check_scalar(name, kind, value))
                last[j] = value
        self.prog.launch_kernel(self.data, self.context)
