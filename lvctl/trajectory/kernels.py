"""Per-interval derivative kernels of the shooting NLP, compiled to C and cached on disk.

The NLP's only nonlinear parts are the RK4 step ``F`` of each interval and the node
outputs ``Y`` (dynamic pressure, angle of attack, ``q alpha``, axial acceleration).
Their Jacobians and the Hessians of ``lambda^T F`` and ``mu^T Y`` are built once per
model as CasADi SX functions of the local inputs (:mod:`.problem` assembles the NLP's
sparse Jacobian and Hessian from them with constant linear maps). Evaluated in CasADi's
virtual machine the Hessian kernel costs about 40,000 instructions per interval and
dominates the IPOPT iteration; generated as C and compiled by the system compiler
(``$CC``, else ``cc``, ``-O1``) it runs about seven times faster.

Compiled libraries are cached in ``$LVCTL_CACHE_DIR`` (default
``~/.cache/lvctl/kernels``) under the SHA-256 of the CasADi version and the generated C
code of the value kernels, so a vehicle, wind and rotation setting compiles once (a few seconds) and
later runs load the library. Without a compiler, or if compiling fails, the same
kernels run in the virtual machine (identical mathematics, slower).

References
----------
Griewank, A. and Walther, A., *Evaluating Derivatives* (2008), ch. 4 (Hessians by
second-order algorithmic differentiation). Andersson, J. A. E. et al. (2019), "CasADi",
Math. Prog. Comp. 11, 1-36 (code generation).
"""

from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import casadi as ca

from lvctl.trajectory.phases import rk4_step, state_scale
from lvctl.trajectory.warmstart import interval_functions

__all__ = ["Kernels", "shooting_kernels", "node_output_function", "cache_dir"]

_VERSION = "2"  # bump when the kernel definitions change
_NAMES = ("F", "Y", "R", "K", "JF", "HF", "JY", "HY")
_memo: dict = {}


@dataclass(frozen=True)
class Kernels:
    """The per-interval functions of one model.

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
        True if the derivative kernels are a compiled C library, False for the virtual
        machine. ``F`` and ``Y`` (the values) are always SX functions, so that CasADi's
        own algorithmic differentiation of the NLP still works.
    source : str
        ``"compiled"`` (built now), ``"cache"`` (library loaded from the disk cache),
        ``"memory"`` (already loaded in this process) or ``"virtual machine"``.
    F_c, Y_c : casadi.Function
        ``F`` and ``Y`` from the compiled library (values only, no derivatives; the
        SX functions when not compiled).
    R_c, K_c : casadi.Function
        The warm-start interval functions (:func:`lvctl.trajectory.warmstart.interval_functions`),
        compiled, or the SX functions.
    """

    F: ca.Function
    JF: ca.Function
    HF: ca.Function
    Y: ca.Function
    JY: ca.Function
    HY: ca.Function
    compiled: bool
    source: str = "virtual machine"
    F_c: ca.Function | None = None
    Y_c: ca.Function | None = None
    R_c: ca.Function | None = None
    K_c: ca.Function | None = None


def node_output_function(model, m0_kg: float) -> ca.Function:
    """Node outputs ``(z[6], t, par[7]) -> [q, alpha, q alpha, axial accel]`` (scaled state)."""
    sc = state_scale(m0_kg)
    z = ca.SX.sym("z", 6)
    t = ca.SX.sym("t")
    par = ca.SX.sym("par", 7)
    x = z * sc
    thr = par[0] + par[1] * (t - par[2])
    prop = ca.vertcat(thr * par[3], thr * par[4], thr * par[5], par[6])
    y = model.out(x[0:5], x[5], prop)
    return ca.Function("node_out", [z, t, par], [ca.vertcat(y[0], y[2], y[4], y[5])])


def _values(model, m0_kg: float) -> dict:
    step = rk4_step(model, m0_kg)
    out = node_output_function(model, m0_kg)
    w = ca.SX.sym("w", 9)
    v = ca.SX.sym("v", 7)
    par = ca.SX.sym("par", 7)
    roll, kick = interval_functions(model, m0_kg)
    return {"F": ca.Function("lvk_F", [w, par], [step(w[0:6], w[6], w[7], w[8], par)]),
            "Y": ca.Function("lvk_Y", [v, par], [out(v[0:6], v[6], par)]),
            "R": roll, "K": kick}


def _vm(funcs: dict) -> Kernels:
    d = _derivatives(funcs)
    return Kernels(F=d["F"], Y=d["Y"], JF=d["JF"], HF=d["HF"], JY=d["JY"], HY=d["HY"],
                   compiled=False, F_c=d["F"], Y_c=d["Y"], R_c=d["R"], K_c=d["K"])


def _derivatives(funcs: dict) -> dict:
    """Add the Jacobians and Lagrangian Hessians of ``F`` and ``Y`` (SX, exact AD)."""
    out = dict(funcs)
    for name, n_in, n_out, mult in (("F", 9, 6, "lam"), ("Y", 7, 4, "mu")):
        a = ca.SX.sym("a", n_in)
        par = ca.SX.sym("par", 7)
        lam = ca.SX.sym(mult, n_out)
        f = funcs[name](a, par)
        h, _ = ca.hessian(ca.dot(lam, f), a)
        out["J" + name] = ca.Function("lvk_J" + name, [a, par], [ca.jacobian(f, a)])
        out["H" + name] = ca.Function("lvk_H" + name, [a, par, lam], [ca.densify(h)])
    return out


def cache_dir() -> Path:
    """Directory of the compiled kernel libraries (``$LVCTL_CACHE_DIR`` or ``~/.cache``)."""
    env = os.environ.get("LVCTL_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "lvctl" / "kernels"


def _compiler() -> str | None:
    cc = os.environ.get("CC", "cc")
    return shutil.which(cc)


def _compile(funcs: dict, key: str, folder: Path) -> Path | None:
    """Generate C for the kernels and compile them (two compiler processes); None on failure."""
    cc = _compiler()
    if cc is None:
        return None
    lib = folder / f"lvk_{key}.so"
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(prefix="lvk_", dir=folder) as tmp:
            groups = (("HF",), ("F", "JF", "Y", "JY", "HY", "R", "K"))
            objs, procs = [], []
            for gi, names in enumerate(groups):
                src = Path(tmp) / f"k{gi}.c"
                cg = ca.CodeGenerator(src.name, {"with_header": False})
                for n in names:
                    cg.add(funcs[n])
                cg.generate(tmp + os.sep)
                obj = Path(tmp) / f"k{gi}.o"
                objs.append(str(obj))
                procs.append(subprocess.Popen([cc, "-O1", "-fPIC", "-c", str(src), "-o", str(obj)],
                                              stdout=subprocess.DEVNULL,
                                              stderr=subprocess.DEVNULL))
            if any(p.wait() != 0 for p in procs):
                return None
            out = Path(tmp) / "lib.so"
            if subprocess.run([cc, "-shared", "-o", str(out), *objs, "-lm"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode:
                return None
            os.replace(out, lib)  # atomic: a concurrent run sees the whole library or none
    except OSError:
        return None
    return lib


def _key(funcs: dict) -> str:
    """SHA-256 of the C code of the value functions ``F``, ``Y``, ``R``, ``K``.

    Not of ``serialize()``: that holds the derivative functions CasADi caches on the
    shared atmosphere interpolants, so it changes during a session.
    """
    with tempfile.TemporaryDirectory(prefix="lvk_key_") as tmp:
        cg = ca.CodeGenerator("key.c", {"with_header": False})
        for n in ("F", "Y", "R", "K"):
            cg.add(funcs[n])
        cg.generate(tmp + os.sep)
        src = (Path(tmp) / "key.c").read_text()
    return hashlib.sha256((ca.__version__ + _VERSION + src).encode()).hexdigest()[:24]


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
    funcs = _values(model, m0_kg)
    if not compile:
        return _vm(funcs)
    key = _key(funcs)
    if key in _memo:
        return replace(_memo[key], source="memory") if _memo[key].compiled else _memo[key]
    folder = cache_dir()
    lib = folder / f"lvk_{key}.so"
    source = "cache"
    if not lib.exists():
        funcs = _derivatives(funcs)
        lib = _compile(funcs, key, folder)
        source = "compiled"
    kern = None
    if lib is not None:
        try:
            ext = {n: ca.external(f"lvk_{n}", str(lib)) for n in _NAMES}
            kern = Kernels(F=funcs["F"], Y=funcs["Y"], F_c=ext.pop("F"), Y_c=ext.pop("Y"),
                           R_c=ext.pop("R"), K_c=ext.pop("K"), **ext, compiled=True,
                           source=source)
        except RuntimeError:
            kern = None
    if kern is None:
        kern = _vm(funcs)
    _memo[key] = kern
    return kern
