"""Per-interval derivative kernels of the shooting NLP, compiled to C once and cached.

The NLP's only nonlinear parts are the RK4 step ``F`` of each interval and the node
outputs ``Y`` (dynamic pressure, angle of attack, ``q alpha``, axial acceleration).
Their Jacobians and the Hessians of ``lambda^T F`` and ``mu^T Y`` are built once as
CasADi functions of the local inputs (:mod:`.problem` assembles the NLP's sparse
Jacobian and Hessian from them with constant linear maps).

Every number of the vehicle and the wind is a run-time input of these kernels: the
model constants and lift-off mass, the wind profile and the Mach table, both as
padded Hermite tables (:mod:`lvctl.core.tables`). The generated code therefore
depends only on the *structure*: the atmosphere form, the table capacities (512 wind
rows, 64 Mach rows; a longer table doubles its capacity until it fits) and the CasADi
version. One library serves every vehicle and every wind of that structure: a new wind
or a new vehicle loads it from the disk cache and does not compile (a wind of more
than 512 rows compiles once per doubling of the capacity).

Cache (``$LVCTL_CACHE_DIR``, default ``~/.cache/lvctl/kernels``). A library is built in
a private temporary folder inside the cache and renamed into place only when
complete, with its SHA-256 recorded beside it (written the same way); a stopped or
failed compile leaves nothing. A library is loaded only if the folder belongs to the
user and is not writable by others, and the recorded checksum matches. The compile
is bounded: generated code over ``LVCTL_KERNEL_MAX_C_BYTES`` (default 8 MB) or a
compiler running past ``LVCTL_COMPILE_TIMEOUT_S`` (default 120 s) is abandoned, and
the same kernels run in CasADi's virtual machine (identical mathematics, slower),
with a note on standard error. ``LVCTL_COMPILE_KERNELS=0`` or
``AscentOptions(compile_kernels=False)`` choose the virtual machine directly.

References
----------
Griewank, A. and Walther, A., *Evaluating Derivatives* (2008), ch. 4 (Hessians by
second-order algorithmic differentiation). Andersson, J. A. E. et al. (2019), "CasADi",
Math. Prog. Comp. 11, 1-36 (code generation).
"""

from __future__ import annotations

import functools
import hashlib
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import casadi as ca
import numpy as np

from lvctl.models.ascent import CONSTANT_NAMES, AscentFunctions
from lvctl.core.tables import capacity_for, hermite_locate, hermite_local
from lvctl.trajectory.kernel_cache import (
    cache_dir,
    compile_library,
    folder_problem,
    load_library,
)
from lvctl.trajectory.kernel_cache import note as note_
from lvctl.trajectory.phases import _scale, rk4
from lvctl.trajectory.warmstart import interval_functions

__all__ = ["Kernels", "KernelStructure", "shooting_kernels", "kernel_structure",
           "node_output_function", "cache_dir"]

_NAMES = ("F", "Y", "R", "K", "JF", "HF", "JY", "HY")
_OWN_INPUTS = {"F": 2, "Y": 2, "R": 2, "K": 2, "JF": 2, "HF": 3, "JY": 2, "HY": 3}
_WIND_CAPACITY = 512
_AERO_CAPACITY = 64
_memo: dict = {}


@dataclass(frozen=True)
class KernelStructure:
    """What the generated code depends on (the cache key, with the CasADi version).

    Attributes
    ----------
    atmosphere : str
        ``"bspline"`` or ``"smooth"``.
    wind_capacity : int
        Padded wind-table length (0: a fixed wind function, baked into the code).
    aero_capacity : int
        Padded Mach-table length.
    wind_key : str
        SHA-256 of a fixed wind function's serialisation ("" for a wind table).
    """

    atmosphere: str
    wind_capacity: int
    aero_capacity: int
    wind_key: str = ""

    def key(self) -> str:
        """Cache key: the structure, the CasADi version and the kernels' source code.

        The source of the modules that define the kernels is part of the key, so a
        library built by another version of lvctl is never loaded.
        """
        text = f"{ca.__version__}|{_source_digest()}|{self.atmosphere}|" \
               f"{self.wind_capacity}|{self.aero_capacity}|{self.wind_key}"
        return hashlib.sha256(text.encode()).hexdigest()[:24]


@functools.lru_cache(maxsize=1)
def _source_digest() -> str:
    """SHA-256 of the source of every module the kernels' definition depends on."""
    h = hashlib.sha256()
    for name in ("lvctl.models.ascent_core", "lvctl.core.tables", "lvctl.trajectory.phases",
                 "lvctl.trajectory.warmstart", __name__):  # all imported by this module
        h.update(Path(sys.modules[name].__file__).read_bytes())
    return h.hexdigest()


def kernel_structure(model) -> KernelStructure:
    """The :class:`KernelStructure` of an :class:`~lvctl.models.ascent.AscentModel`."""
    wt = model.wind_table
    if isinstance(wt, ca.Function):
        wind_cap, wkey = 0, hashlib.sha256(wt.serialize().encode()).hexdigest()[:24]
    else:
        wind_cap, wkey = capacity_for(wt.n, _WIND_CAPACITY), ""
    return KernelStructure(model.atmosphere, wind_cap,
                           capacity_for(model.aero_table.n, _AERO_CAPACITY), wkey)


def _symbols(st: KernelStructure) -> list:
    c = ca.MX.sym("c", len(CONSTANT_NAMES) + 1)  # model constants, then lift-off mass
    wind = [] if st.wind_capacity == 0 else [
        ca.MX.sym("wind_grid", st.wind_capacity), ca.MX.sym("wind_data", 2 * st.wind_capacity),
        ca.MX.sym("wind_ends", 3)]
    aero = [ca.MX.sym("aero_grid", st.aero_capacity),
            ca.MX.sym("aero_data", 4 * st.aero_capacity), ca.MX.sym("aero_ends", 3)]
    return [c, *wind, *aero]


def kernel_inputs(model, m0_kg: float, st: KernelStructure) -> tuple:
    """The numeric run-time inputs of the kernels of ``model`` (see :func:`_symbols`)."""
    vals = [ca.DM(np.append(model.constants, m0_kg))]
    if st.wind_capacity:
        vals += [ca.DM(v) for v in model.wind_table.inputs(st.wind_capacity)]
    vals += [ca.DM(v) for v in model.aero_table.inputs(st.aero_capacity)]
    return tuple(vals)


def node_output_function(model, m0_kg, *, inputs=()) -> ca.Function:
    """Node outputs ``(z[6], t, par[7], *inputs) -> [q, alpha, q alpha, axial accel]``."""
    z = ca.MX.sym("z", 6)
    t = ca.MX.sym("t")
    par = ca.MX.sym("par", 7)
    return ca.Function("node_out", [z, t, par, *inputs], [_node_out(model, m0_kg, z, t, par)])


def _node_out(model, m0_kg, z, t, par):
    sc = _scale(m0_kg)
    x = z * sc
    thr = par[0] + par[1] * (t - par[2])
    prop = ca.vertcat(thr * par[3], thr * par[4], thr * par[5], par[6])
    y = model.out(x[0:5], x[5], prop)
    return ca.vertcat(y[0], y[2], y[4], y[5])


class _Locating(AscentFunctions):
    """Evaluates the tables and records each evaluation's interval data, in order."""

    def __init__(self, *args):
        super().__init__(*args)
        self.records: list = []

    def _table(self, x, inputs, k):
        loc = hermite_locate(x, *inputs, k=k)
        self.records.append(loc)
        return hermite_local(x, loc, k=k)


class _Local(AscentFunctions):
    """Evaluates the tables from given interval data (SX symbols), in the same order."""

    def __init__(self, atmosphere, constants, wind, slots):
        super().__init__(atmosphere, constants, wind, ())
        self._slots = list(slots)

    def _table(self, x, inputs, k):
        return hermite_local(x, self._slots.pop(0), k=k)


def _split(name: str, expr_of, own: list, syms: list, st: KernelStructure, fixed_wind):
    """Value, Jacobian and Lagrangian-Hessian kernels of ``expr_of(model, m0, *own)``.

    The tables' interval data are located in MX (bisection, parametric indexing) and
    passed to an SX function of the local cubics, whose derivatives are CasADi's SX
    algorithmic differentiation: the located data are constant on each interval, so
    these are the exact derivatives of the piecewise-cubic tables (the interval index
    has derivative zero), and the SX code does not grow with the tables.
    """
    nc = len(CONSTANT_NAMES)
    c = syms[0]
    wind, aero = _table_inputs(st, syms, fixed_wind)
    finder = _Locating(st.atmosphere, c[:nc], wind, aero)
    expr_of(finder, c[nc], *own)
    loc = ca.vertcat(*finder.records)
    sizes = [r.numel() for r in finder.records]
    own_s = [ca.SX.sym(o.name(), o.sparsity()) for o in own]
    c_s = ca.SX.sym("c", nc + 1)
    loc_s = ca.SX.sym("loc", max(loc.numel(), 1))
    slots = ca.vertsplit(loc_s, list(np.cumsum([0, *sizes]))) if sizes else []
    local = _Local(st.atmosphere, c_s[:nc], fixed_wind if st.wind_capacity == 0 else (),
                   slots)
    val = expr_of(local, c_s[nc], *own_s)
    a = own_s[0]
    lam = ca.SX.sym("lam", val.numel())
    hess, _ = ca.hessian(ca.dot(lam, val), a)
    args_s = [*own_s, c_s, loc_s]
    f_s = ca.Function(f"lvk_{name}_local", args_s, [val])
    j_s = ca.Function(f"lvk_J{name}_local", args_s, [ca.jacobian(val, a)])
    h_s = ca.Function(f"lvk_H{name}_local", [*own_s, lam, c_s, loc_s], [ca.densify(hess)])
    lam_m = ca.MX.sym("lam", val.numel())
    loc_m = loc if sizes else ca.MX(1, 1)
    return {name: ca.Function(f"lvk_{name}", [*own, *syms], [f_s(*own, c, loc_m)]),
            "J" + name: ca.Function(f"lvk_J{name}", [*own, *syms], [j_s(*own, c, loc_m)]),
            "H" + name: ca.Function(f"lvk_H{name}", [*own, lam_m, *syms],
                                    [h_s(*own, lam_m, c, loc_m)])}


def _table_inputs(st: KernelStructure, syms: list, fixed_wind):
    if st.wind_capacity:
        return tuple(syms[1:4]), tuple(syms[4:7])
    return fixed_wind, tuple(syms[1:4])


def _parametric(st: KernelStructure, fixed_wind=None) -> dict:
    """The kernels as MX functions ``(own inputs..., *run-time inputs)``."""
    syms = _symbols(st)
    nc = len(CONSTANT_NAMES)
    w = ca.MX.sym("w", 9)
    v = ca.MX.sym("v", 7)
    par = ca.MX.sym("par", 7)
    funcs = _split("F", lambda m, m0, w, par: rk4(m, m0, w[0:6], w[6], w[7], w[8], par),
                   [w, par], syms, st, fixed_wind)
    funcs.update(_split("Y", lambda m, m0, v, par: _node_out(m, m0, v[0:6], v[6], par),
                        [v, par], syms, st, fixed_wind))
    wind, aero = _table_inputs(st, syms, fixed_wind)
    fn = AscentFunctions(st.atmosphere, syms[0][:nc], wind, aero)
    funcs["R"], funcs["K"] = interval_functions(fn, syms[0][nc], inputs=syms)
    return funcs


def _bind(f: ca.Function, n_own: int, data: tuple, name: str | None = None) -> ca.Function:
    """``f`` with its run-time inputs (after the first ``n_own``) fixed to ``data``."""
    own = [ca.MX.sym(f.name_in(i), f.sparsity_in(i)) for i in range(n_own)]
    return ca.Function(name or f.name(), own, f.call([*own, *data]),
                       [f.name_in(i) for i in range(n_own)],
                       [f.name_out(i) for i in range(f.n_out())])


class Kernels:
    """The per-interval functions of one model, bound to its numbers.

    Attributes
    ----------
    F : casadi.Function
        ``(w[9], par[7]) -> z_next[6]`` with ``w = [z (6), rate, t0, dt]``.
    JF : casadi.Function
        ``(w, par) -> dF/dw`` (6 x 9).
    HF : casadi.Function
        ``(w, par, lam[6]) -> d2(lam^T F)/dw2`` (9 x 9).
    Y : casadi.Function
        ``(v[7], par[7]) -> [q, alpha, q alpha, axial accel]`` with ``v = [z (6), t]``.
    JY, HY : casadi.Function
        Its Jacobian (4 x 7) and ``d2(mu^T Y)/dv2`` (7 x 7) for ``mu[4]``.
    compiled : bool
        True if the kernels are a compiled C library, False for the virtual machine.
        ``F`` and ``Y`` are always the CasADi graphs, so that CasADi's own
        algorithmic differentiation of an NLP built on them still works.
    source : str
        ``"compiled"`` (built now), ``"cache"`` (library loaded from the disk cache),
        ``"memory"`` (already loaded in this process) or ``"virtual machine"``.
    F_c, Y_c : casadi.Function
        ``F`` and ``Y`` from the compiled library (the graphs when not compiled).
    R_c, K_c : casadi.Function
        The warm-start interval functions (:func:`lvctl.trajectory.warmstart.interval_functions`),
        compiled, or the graphs.
    structure : KernelStructure
        What the code depends on.
    note : str
        Why the kernels run in the virtual machine although compiling was asked ("").
    """

    def __init__(self, raw, fast: dict, data: tuple, *, compiled: bool, source: str,
                 structure: KernelStructure, note: str = ""):
        self._raw = raw  # dict, or a callable building it (the graphs are built on demand)
        self._fast = fast
        self._data = data
        self._maps: dict = {}
        self.compiled = compiled
        self.source = source
        self.structure = structure
        self.note = note

    def __getattr__(self, name: str) -> ca.Function:
        """The bound kernels of the docstring, each built on first use and kept."""
        if name in ("F", "Y"):  # the graphs (built on demand when compiled)
            if callable(self._raw):
                self._raw = self._raw()
            f = _bind(self._raw[name], 2, self._data)
        elif name in ("JF", "HF", "JY", "HY"):
            f = _bind(self._fast[name], _OWN_INPUTS[name], self._data)
        elif name in ("F_c", "Y_c", "R_c", "K_c"):
            f = _bind(self._fast[name[0]], 2, self._data, f"lvk_{name}")
        else:
            raise AttributeError(name)
        setattr(self, name, f)
        return f

    def map(self, name: str, n: int) -> ca.Function:
        """Kernel ``name`` (``"F"``, ``"Y"``, ``"JF"``, ...) over ``n`` columns.

        The run-time inputs are passed once to all ``n`` evaluations (not copied per
        column); compiled kernels when available.
        """
        key = (name, n)
        if key not in self._maps:
            f = self._fast[name]
            k = _OWN_INPUTS[name]
            mkey = ("map", id(f), name, n)  # the mapped function serves every model
            if mkey not in _memo:
                _memo[mkey] = (f, f.map(f"{f.name()}_map{n}", "serial", n,
                                        list(range(k, f.n_in())), []))
            self._maps[key] = _bind(_memo[mkey][1], k, self._data)
        return self._maps[key]


def shooting_kernels(model, m0_kg: float, *, compile: bool = True) -> Kernels:
    """Kernels of ``model`` (compiled and cached if ``compile`` and a compiler exists).

    Parameters
    ----------
    model : lvctl.models.ascent.AscentModel
    m0_kg : float
        Lift-off mass (the state scale).
    compile : bool
        Use (and if needed build) the compiled library; False: virtual machine.

    Returns
    -------
    Kernels
    """
    st = kernel_structure(model)
    fixed = model.wind_table if st.wind_capacity == 0 else None
    if not compile:
        return _vm_kernels(model, m0_kg, fixed)
    data = kernel_inputs(model, m0_kg, st)
    key = st.key()

    def raw():
        if ("raw", key) not in _memo:
            _memo[("raw", key)] = _parametric(st, fixed)
        return _memo[("raw", key)]

    if ("lib", key) in _memo:
        fast, note = _memo[("lib", key)]
        if fast is None:
            return _vm_kernels(model, m0_kg, fixed, note)
        return Kernels(raw, fast, data, compiled=True, source="memory", structure=st)
    folder = cache_dir()
    lib = folder / f"lvk_{key}.so"
    fast, source, note = None, "cache", ""
    try:
        folder.mkdir(parents=True, exist_ok=True, mode=0o700)
    except OSError as exc:
        note = f"cannot create the kernel cache {folder} ({exc.strerror})"
    if not note:
        note = folder_problem(folder)
    if not note:
        if lib.exists():
            fast = load_library(lib, _NAMES)
        if fast is None:
            t0 = time.perf_counter()
            note_(f"compiling the optimiser kernels once into {folder} (about 20 s; "
                  "later runs load them)")
            built, note = compile_library(raw(), key, folder)
            source = "compiled"
            if built is not None:
                fast = load_library(built, _NAMES)
                if fast is None:
                    note = "the compiled library did not load"
            if fast is not None:
                note_(f"kernels compiled in {time.perf_counter() - t0:.1f} s")
    if fast is None:
        note_(f"{note}: the optimiser kernels run in CasADi's virtual machine (same "
              "results, slower)")
        _memo[("lib", key)] = (None, note)
        return _vm_kernels(model, m0_kg, fixed, note)
    _memo[("lib", key)] = (fast, "")
    return Kernels(raw, fast, data, compiled=True, source=source, structure=st)


def _vm_kernels(model, m0_kg: float, fixed, note: str = "") -> Kernels:
    """Virtual-machine kernels: the tables at their own length (nothing is compiled)."""
    st = KernelStructure(model.atmosphere, 0 if fixed is not None else model.wind_table.n,
                         model.aero_table.n, kernel_structure(model).wind_key)
    key = ("vm", st)  # a fixed wind function is told apart by its serialisation's hash
    if key not in _memo:
        _memo[key] = _parametric(st, fixed)
    raw = _memo[key]
    return Kernels(raw, raw, kernel_inputs(model, m0_kg, st), compiled=False,
                   source="virtual machine", structure=st, note=note)
