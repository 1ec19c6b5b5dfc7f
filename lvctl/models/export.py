"""Export of stacked linear models (one per time slice) to MATLAB ``.mat`` and numpy ``.npz``.

Both formats hold the same variables, slice axis first (as everywhere in lvctl)::

    format        "lvctl-linear-models"       version   1
    t_s           (n,)            flight time of each slice, s
    A, B, C, D    (n, nx, nx), (n, nx, nu), (n, ny, nx), (n, ny, nu)
    sample_time_s 0 for continuous models (the plant), else the sample period, s
    state_names, input_names, output_names
                  cell arrays of char in .mat, string arrays in .npz
    name          system name prefix; slice k is "<name>_t<t_s[k]:.2f>" ("." as "p")
    description   free text (what the models are, where they come from)

In MATLAB slice ``k`` is ``ss(squeeze(A(k,:,:)), squeeze(B(k,:,:)), ...)`` (mind
``squeeze`` of a 1-by-1 block). In Python :func:`read_linear_models` gives the list of
named ``control.StateSpace`` back (either format); :func:`load_linear_models` the
arrays. The ``.npz`` is read with ``allow_pickle=False`` (the names are unicode
arrays, not objects).

References
----------
.. [1] Mori (1999), section 5: stability examined in time slices along the trajectory.
"""

from __future__ import annotations

import io
import os
from dataclasses import dataclass, field
from pathlib import Path

import control
import numpy as np

from lvctl.errors import InputError
from lvctl.io import atomic_write

__all__ = ["MODEL_FORMATS", "ExportedModels", "exported_models", "write_linear_models",
           "load_linear_models", "read_linear_models"]

#: File suffixes of the formats, and their names.
MODEL_FORMATS = {".mat": "mat", ".npz": "npz"}
_FORMAT, _VERSION = "lvctl-linear-models", 1


@dataclass(frozen=True, eq=False)
class ExportedModels:
    """Linear models at ``n`` slices as written to / read from a file (slice axis first).

    Attributes
    ----------
    t_s : ndarray, shape (n,)
        Flight time of each slice, s.
    A, B, C, D : ndarray
        Shapes ``(n, nx, nx)``, ``(n, nx, nu)``, ``(n, ny, nx)``, ``(n, ny, nu)``.
    state_names, input_names, output_names : tuple of str
    sample_time_s : float
        0 for continuous models, else the sample period of discrete ones, s.
    name : str
        System name prefix (slice ``k`` is named ``<name>_t<t>``, as
        :meth:`lvctl.models.LinearModels.statespace` names it).
    description : str
        Free text.
    meta : dict of str to str
        Further text variables (e.g. ``vehicle``); only plain identifiers as keys.
    """

    t_s: np.ndarray
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]
    sample_time_s: float = 0.0
    name: str = "flex"
    description: str = ""
    meta: dict = field(default_factory=dict)

    def __post_init__(self):
        t = np.atleast_1d(np.asarray(self.t_s, dtype=float))
        mats = [np.asarray(m, dtype=float) for m in (self.A, self.B, self.C, self.D)]
        n = t.size
        nx, nu, ny = len(self.state_names), len(self.input_names), len(self.output_names)
        want = {"A": (n, nx, nx), "B": (n, nx, nu), "C": (n, ny, nx), "D": (n, ny, nu)}
        for (k, shape), m in zip(want.items(), mats, strict=True):
            if m.shape != shape:
                raise InputError(f"{self.name}: {k} has shape {m.shape}, expected {shape} for "
                                 f"{n} slices, {nx} states, {nu} inputs, {ny} outputs")
        dt = float(self.sample_time_s)
        if not (np.isfinite(dt) and dt >= 0):
            raise InputError(f"{self.name}: sample_time_s = {self.sample_time_s!r} must be "
                             "finite and >= 0 (0: continuous)")
        for k, v in (("t_s", t), *zip("ABCD", mats, strict=True)):
            object.__setattr__(self, k, v)
        object.__setattr__(self, "sample_time_s", dt)
        for k in ("state_names", "input_names", "output_names"):
            object.__setattr__(self, k, tuple(str(s) for s in getattr(self, k)))

    def __len__(self) -> int:
        """Number of slices."""
        return int(self.t_s.size)

    def statespace(self, k: int) -> control.StateSpace:
        """Slice ``k`` as a named ``control.StateSpace`` (discrete when ``sample_time_s``)."""
        args = (self.A[k], self.B[k], self.C[k], self.D[k])
        if self.sample_time_s > 0:
            args = (*args, self.sample_time_s)
        return control.ss(*args, states=list(self.state_names), inputs=list(self.input_names),
                          outputs=list(self.output_names),
                          name=f"{self.name}_t{self.t_s[k]:.2f}".replace(".", "p"))

    def systems(self) -> list[control.StateSpace]:
        """Every slice as a named ``control.StateSpace``."""
        return [self.statespace(k) for k in range(len(self))]


def exported_models(models, *, name: str | None = None, description: str = "",
                    meta: dict | None = None) -> ExportedModels:
    """The arrays and names of stacked models, ready to write.

    Parameters
    ----------
    models : LinearModels or object
        :class:`lvctl.models.LinearModels` (the open-loop plant), or any stack with
        ``t_s``, ``A``, ``B``, ``C``, ``D`` (slice axis first) and, when it has them,
        ``state_names`` / ``input_names`` / ``output_names`` (else the labels of its
        ``statespace(0)``, else ``x0..``, ``u0..``, ``y0..``) and a sample period ``dt``
        or ``sample_time_s`` (else continuous),
        e.g. :class:`lvctl.signoff.vehicle_loops.LoopSet` or
        :class:`lvctl.signoff.loops.SampledLoops`.
    name : str, optional
        System name prefix (default ``"flex"``, the name
        :meth:`~lvctl.models.LinearModels.statespace` uses).
    description : str
        Free text stored with the models.
    meta : dict, optional
        Further text variables (keys: identifiers not used by the format).

    Returns
    -------
    ExportedModels
    """
    if isinstance(models, ExportedModels):
        return models
    try:
        t, A, B, C, D = (np.asarray(getattr(models, k), dtype=float)
                         for k in ("t_s", "A", "B", "C", "D"))
    except AttributeError as exc:
        raise InputError(f"export: {type(models).__name__} is not a stack of linear models "
                         f"(needs t_s, A, B, C, D): {exc}") from None

    sys0 = None
    if t.size and any(getattr(models, k, None) is None for k in
                      ("state_names", "input_names", "output_names")) and hasattr(
                          models, "statespace"):
        sys0 = models.statespace(0)  # e.g. SampledLoops: inputs v, outputs L

    def names(attr, prefix, size):
        v = getattr(models, attr, None)
        if v is None and sys0 is not None:
            v = getattr(sys0, attr.replace("_names", "_labels"))
        return tuple(v) if v is not None else tuple(f"{prefix}{i}" for i in range(size))

    dt = getattr(models, "sample_time_s", getattr(models, "dt", 0.0)) or 0.0
    return ExportedModels(
        t_s=t, A=A, B=B, C=C, D=D, state_names=names("state_names", "x", A.shape[-1]),
        input_names=names("input_names", "u", B.shape[-1]),
        output_names=names("output_names", "y", C.shape[-2]), sample_time_s=float(dt),
        name=name or "flex", description=description,
        meta={str(k): str(v) for k, v in (meta or {}).items()})


def _model_format(path, format: str | None) -> str:
    if format is not None:
        if format not in MODEL_FORMATS.values():
            raise InputError(f"{path}: format {format!r} is not one of "
                             f"{sorted(MODEL_FORMATS.values())}")
        return format
    suffix = Path(path).suffix.lower()
    if suffix not in MODEL_FORMATS:
        raise InputError(f"{path}: unknown extension {suffix or '(none)'!r}; linear models are "
                         f"written as {' or '.join(MODEL_FORMATS)}")
    return MODEL_FORMATS[suffix]


_RESERVED = {"format", "version", "t_s", "A", "B", "C", "D", "sample_time_s", "state_names",
             "input_names", "output_names", "name", "description"}


def write_linear_models(path: str | os.PathLike, models, *, format: str | None = None,
                        name: str | None = None, description: str = "",
                        meta: dict | None = None) -> Path:
    """Write stacked linear models to ``.mat`` (:func:`scipy.io.savemat`) or ``.npz``.

    Parameters
    ----------
    path : path-like
        Destination, written atomically (:func:`lvctl.io.atomic_write`).
    models : LinearModels, ExportedModels or object
        The models (see :func:`exported_models`).
    format : {"mat", "npz"}, optional
        Default: from the extension of ``path`` (``.mat`` or ``.npz``).
    name, description, meta :
        As for :func:`exported_models` (ignored for an :class:`ExportedModels`).

    Returns
    -------
    pathlib.Path

    Raises
    ------
    InputError
        Unknown extension or format; inconsistent shapes; a ``meta`` key that is not an
        identifier or is one of the format's variables.
    """
    fmt = _model_format(path, format)
    em = exported_models(models, name=name, description=description, meta=meta)
    for k in ("A", "B", "C", "D"):
        m = np.asarray(getattr(em, k))
        if not np.all(np.isfinite(m)):
            i = tuple(int(x) for x in np.argwhere(~np.isfinite(m))[0])
            raise InputError(f"the linear models: matrix {k} of slice {i[0]} (t = "
                             f"{float(np.asarray(em.t_s)[i[0]]):g} s) has a non-finite entry "
                             f"at {i[1:]}: the model is not exported (check the vehicle's "
                             "modal data and the design)")
    bad = sorted(k for k in em.meta if not k.isidentifier() or k in _RESERVED)
    if bad:
        raise InputError(f"{path}: meta keys {bad} are not identifiers or clash with the "
                         f"format's variables {sorted(_RESERVED)}")
    doc = {"format": _FORMAT, "version": _VERSION, "t_s": em.t_s, "A": em.A, "B": em.B,
           "C": em.C, "D": em.D, "sample_time_s": em.sample_time_s, "name": em.name,
           "description": em.description, **em.meta}
    if fmt == "mat":
        import scipy.io

        for k in ("state_names", "input_names", "output_names"):
            cell = np.empty(len(getattr(em, k)), dtype=object)  # a MATLAB cell array
            cell[:] = list(getattr(em, k))
            doc[k] = cell
        buf = io.BytesIO()
        scipy.io.savemat(buf, doc, do_compression=True)
    else:
        for k in ("state_names", "input_names", "output_names"):
            doc[k] = np.array(getattr(em, k), dtype=str)
        buf = io.BytesIO()
        np.savez(buf, **{k: np.asarray(v) for k, v in doc.items()})
    with atomic_write(path, mode="wb") as fh:
        fh.write(buf.getvalue())
    return Path(path)


def _text(v) -> str:
    a = np.asarray(v)
    if a.dtype == object:
        a = np.asarray(a.ravel()[0]) if a.size else np.array("")
    return "".join(str(x) for x in a.ravel()) if a.size else ""


def _names(v) -> tuple[str, ...]:
    a = np.asarray(v)
    if a.dtype == object:  # a cell array from loadmat
        return tuple(_text(c) for c in a.ravel())
    return tuple(str(x) for x in a.ravel())


def load_linear_models(path: str | os.PathLike) -> ExportedModels:
    """Read a file written by :func:`write_linear_models` (``.mat`` or ``.npz``).

    Parameters
    ----------
    path : path-like

    Returns
    -------
    ExportedModels

    Raises
    ------
    InputError
        Missing or unreadable file, unknown extension, not an lvctl linear-model file,
        a missing variable or inconsistent shapes (the message names the file).
    """
    p = Path(path)
    fmt = _model_format(p, None)
    if not p.is_file():
        raise InputError(f"{p}: no such file")
    import zipfile

    import scipy.io

    try:
        with open(p, "rb") as fh:  # closed here whatever the readers do on a bad file
            if fmt == "mat":
                raw = scipy.io.loadmat(fh)
            else:
                z = np.load(fh, allow_pickle=False)
                if not isinstance(z, np.lib.npyio.NpzFile):
                    raise ValueError("a single array, not an npz archive")
                with z:
                    raw = {k: z[k] for k in z.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile,
            scipy.io.matlab.MatReadError) as exc:
        raise InputError(f"{p}: not a readable {fmt} file ({exc})") from None
    if _text(raw.get("format", "")) != _FORMAT:
        raise InputError(f"{p}: format = {_text(raw.get('format', ''))!r}, expected "
                         f"{_FORMAT!r} (a file of lvctl export linear-models)")
    version = int(np.asarray(raw.get("version", 0)).ravel()[0])
    if version != _VERSION:
        raise InputError(f"{p}: version = {version}, expected {_VERSION}")
    missing = sorted(_RESERVED - set(raw))
    if missing:
        raise InputError(f"{p}: missing variables {missing}")
    names = {k: _names(raw[k]) for k in ("state_names", "input_names", "output_names")}
    n = np.asarray(raw["t_s"]).size
    sizes = (len(names["state_names"]), len(names["input_names"]), len(names["output_names"]))
    nx, nu, ny = sizes
    # savemat drops neither axis, but an empty or a 1-by-1 block may come back 2-D
    mats = {k: np.asarray(raw[k], dtype=float).reshape(shape) if np.asarray(raw[k]).size
            == int(np.prod(shape)) else np.asarray(raw[k], dtype=float)
            for k, shape in (("A", (n, nx, nx)), ("B", (n, nx, nu)), ("C", (n, ny, nx)),
                             ("D", (n, ny, nu)))}
    skip = _RESERVED | {k for k in raw if k.startswith("__")}
    try:
        return ExportedModels(
            t_s=np.asarray(raw["t_s"], dtype=float).ravel(), **mats, **names,
            sample_time_s=float(np.asarray(raw["sample_time_s"]).ravel()[0]),
            name=_text(raw["name"]) or "flex", description=_text(raw["description"]),
            meta={k: _text(v) for k, v in raw.items() if k not in skip})
    except InputError as exc:
        raise InputError(f"{p}: {exc}") from None


def read_linear_models(path: str | os.PathLike) -> list[control.StateSpace]:
    """The models of a ``.npz`` (or ``.mat``) export as named ``control.StateSpace``.

    Parameters
    ----------
    path : path-like
        A file written by :func:`write_linear_models` (``lvctl export linear-models``).

    Returns
    -------
    list of control.StateSpace
        One per slice, in time order, with the state, input and output names of the
        export and the system name ``<name>_t<t_s>`` (e.g. ``flex_t75p00``); discrete
        when the file's ``sample_time_s`` is positive.

    Examples
    --------
    >>> systems = read_linear_models("plant.npz")            # doctest: +SKIP
    >>> systems[0].input_labels                             # doctest: +SKIP
    ['beta_cmd', 'alpha_w']
    """
    return load_linear_models(path).systems()
