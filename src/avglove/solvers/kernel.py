"""A structure-aware batched solver for ``(K - w^2 M + i w C) x = f`` over many designs x frequencies.

The dynamic stiffness of a lumped model is symmetric and sparse: the
gloved hand-arm model has 12 distinct nonzeros of 36. :func:`compile_program`
turns a model's assembly program (:attr:`Model.stamps`) into a fixed
sequence of Gaussian-elimination steps on those nonzeros (minimum-degree
order, fill-in included, no pivoting: the diagonal of a damped,
grounded mechanical system stays dominant enough), followed by back
substitution. Executing that sequence is a few dozen complex operations per
solve instead of a dense LU with ``n^3 / 3`` multiply-adds and its
bookkeeping.

Two executors run the same sequence:

- ``"numpy"``: every step on whole arrays of designs x frequencies, in
  chunks of designs (bounded memory);
- ``"numba"``: a compiled loop over blocks of designs, each step a
  vectorisable loop over the block, in parallel over blocks (used when
  numba is installed; :data:`HAVE_NUMBA`).

The numba executor runs without fastmath, so each row gets the same IEEE
arithmetic wherever it runs (any chunk, block position or Dask worker); the
robust studies rely on that for identical numbers. The executors agree to
rounding; both agree with ``numpy.linalg.solve`` on the dense matrices to
about 1e-13 (tested).
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..core.model import Model
from ..errors import AvgloveError, CompileCacheWarning

__all__ = [
    "Program",
    "Coefficients",
    "compile_program",
    "slot_coefficients",
    "solve_outputs",
    "compile_kernel",
    "HAVE_NUMBA",
    "BACKENDS",
]

try:  # the optional accelerator
    import numba as _numba
except ImportError:  # pragma: no cover - depends on the environment
    _numba = None

HAVE_NUMBA = _numba is not None
"""Whether the numba executor is available."""
BACKENDS = ("auto", "numpy", "numba")
"""The kernel's executors: chosen by size, numpy, or numba."""

# opcodes of the elimination sequence; row = (code, t, a, b, q)
_INVERT = 0  # P[t] = 1 / D[a]                        (pivot inverse)
_UPDATE = 1  # D[t] -= D[a] * D[b] * P[q]             (Schur complement)
_RHS = 2  # r[t] -= D[a] * r[b] * P[q]                (forward substitution)
_BACK_INIT = 3  # x[t] = r[t]
_BACK_SUB = 4  # x[t] -= D[a] * x[b]
_BACK_DIV = 5  # x[t] *= P[q]


@dataclass(frozen=True, eq=False)
class Program:
    """A compiled elimination sequence for one model's sparsity pattern.

    Attributes
    ----------
    model : Model
    slots : tuple of (int, int)
        The stored entries ``(i, j)``, ``i <= j``, of the symmetric matrix (fill-in included).
    order : tuple of int
        Elimination order of the DOFs.
    ops : ndarray of int, shape (n_ops, 5)
        ``(code, t, a, b, q)`` rows (see the module's opcodes).
    outputs : tuple of int
        DOF indices returned by the solve.
    model : Model
        The model compiled.

    Examples
    --------
    >>> from avglove import GLOVED
    >>> program = compile_program(GLOVED, ["palm", "finger"])
    >>> program.outputs == tuple(GLOVED.dof_names.index(d) for d in ("z_p", "z_f"))
    True
    """

    model: Model
    slots: tuple[tuple[int, int], ...]
    order: tuple[int, ...]
    ops: np.ndarray
    outputs: tuple[int, ...]

    @property
    def n_slots(self) -> int:
        return len(self.slots)

    @property
    def n_dof(self) -> int:
        return self.model.n_dof

    @property
    def n_pivots(self) -> int:
        return self.n_dof


def compile_program(model: Model, outputs: Sequence[str]) -> Program:
    """Compile the elimination sequence of ``model`` returning the DOFs or outputs ``outputs``.

    Parameters
    ----------
    model : Model
        A linear model.
    outputs : sequence of str
        DOF names or output names (``"palm"``, ``"finger"``) returned by the solve.

    Returns
    -------
    Program
        The sequence, reused for every design and frequency.

    Examples
    --------
    >>> from avglove import GLOVED
    >>> program = compile_program(GLOVED, ["palm", "finger"])
    >>> program.n_slots, len(program.ops) < 60
    (14, True)
    """
    n = model.n_dof
    pattern = {(min(s.row, s.col), max(s.row, s.col)) for s in model.stamps if s.col is not None}
    pattern |= {(i, i) for i in range(n)}
    neighbours = {i: set() for i in range(n)}
    for i, j in pattern:
        if i != j:
            neighbours[i].add(j)
            neighbours[j].add(i)
    remaining = set(range(n))
    order: list[int] = []
    filled = set(pattern)
    while remaining:  # minimum degree, ties to the lower index
        p = min(remaining, key=lambda v: (len(neighbours[v] & remaining), v))
        near = sorted(neighbours[p] & remaining - {p})
        for x in near:
            for y in near:
                if x < y and (x, y) not in filled:
                    filled.add((x, y))
                    neighbours[x].add(y)
                    neighbours[y].add(x)
        order.append(p)
        remaining.remove(p)
    slots = tuple(sorted(filled))
    index = {s: k for k, s in enumerate(slots)}

    def slot(i: int, j: int) -> int:
        return index[(min(i, j), max(i, j))]

    ops: list[tuple[int, int, int, int, int]] = []
    later: dict[int, list[int]] = {}
    done: set[int] = set()
    for p in order:
        near = sorted(neighbours[p] - done - {p})
        later[p] = near
        ops.append((_INVERT, p, slot(p, p), 0, 0))
        for x in near:
            for y in near:
                if x <= y:
                    ops.append((_UPDATE, slot(x, y), slot(p, x), slot(p, y), p))
            ops.append((_RHS, x, slot(p, x), p, p))
        done.add(p)
    for p in reversed(order):
        ops.append((_BACK_INIT, p, 0, 0, 0))
        for x in later[p]:
            ops.append((_BACK_SUB, p, slot(p, x), x, 0))
        ops.append((_BACK_DIV, p, 0, 0, p))
    return Program(
        model, slots, tuple(order), np.array(ops, dtype=np.int64), tuple(model.index(o) for o in outputs)
    )


@dataclass(frozen=True, eq=False)
class Coefficients:
    """The entries of a batch of systems as constants plus per-design terms.

    ``constant[m, s]`` is the design-independent part of coefficient ``m``
    (0: K, 1: C, 2: M) of stored entry ``s``; ``base[m, i]`` likewise for the
    base force at DOF ``i``. Each row ``(kind, index, column, sign)`` of
    ``terms`` adds ``sign * X[:, column]`` to entry ``index`` of coefficient
    ``kind`` (0-2: entries, 3-5: base force). ``X`` (N, V) holds the values
    of the symbols that vary from design to design.

    Attributes
    ----------
    constant : ndarray, shape (3, S)
        The design-independent K, C and M parts of each stored entry.
    base : ndarray, shape (3, n)
        The design-independent K, C and M parts of each DOF's base force.
    terms : ndarray of int, shape (T, 4)
        ``(kind, index, column, sign)`` per varying term.
    X : ndarray, shape (N, V)
        The values of the varying symbols per design.

    Examples
    --------
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE, GLOVED
    >>> program = compile_program(GLOVED, ["palm", "finger"])
    >>> values = {**GEL_GLOVE.as_dict(), "k_6": np.array([3e5, 5e5])}
    >>> c = slot_coefficients(program, values, 2)
    >>> c.constant.shape == (3, program.n_slots), c.X.shape
    (True, (2, 1))
    """

    constant: np.ndarray
    base: np.ndarray
    terms: np.ndarray
    X: np.ndarray

    @property
    def n_designs(self) -> int:
        return self.X.shape[0]


_KIND = {"K": 0, "C": 1, "M": 2}


def slot_coefficients(program: Program, values: Mapping[str, Any], n_designs: int) -> Coefficients:
    """Split the model's stamps into constants and per-design terms (see :class:`Coefficients`).

    ``values`` holds, per symbol, a scalar or an array of shape (N,).

    Parameters
    ----------
    program : Program
        The compiled model.
    values : mapping of str to float or ndarray
        Parameter values.
    n_designs : int
        N.

    Returns
    -------
    Coefficients
        The constants and the per-design terms.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, GLOVED
    >>> c = slot_coefficients(compile_program(GLOVED, ["palm"]), GEL_GLOVE.as_dict(), 1)
    >>> c.X.shape, c.terms.shape[0]
    ((1, 0), 0)
    """
    varying = tuple(k for k in _sorted_symbols(program) if np.ndim(values[k]))
    plan = _split(program, varying)
    constant = np.zeros((3, program.n_slots))
    base = np.zeros((3, program.n_dof))
    fixed = [float(values[symbol]) for symbol in plan.symbols]
    # added one at a time in the stamps' order (np.add.at is unbuffered): the sums of the loop it replaces
    for target, rows in ((constant, plan.constant), (base, plan.base)):
        if rows.size:
            np.add.at(target, (rows[:, 0], rows[:, 1]), plan.sign[rows[:, 2]] * np.take(fixed, rows[:, 2]))
    X = np.empty((n_designs, len(varying)))
    for j, symbol in enumerate(varying):
        X[:, j] = np.broadcast_to(np.asarray(values[symbol], dtype=float), (n_designs,))
    return Coefficients(constant, base, plan.terms, X)


@functools.lru_cache(maxsize=64)
def _sorted_symbols(program: Program) -> tuple[str, ...]:
    return tuple(sorted(program.model.symbols))


@dataclass(frozen=True, eq=False)
class _Split:
    """A program's stamps split for one set of varying symbols: what :func:`slot_coefficients` repeats.

    ``terms`` are the varying terms (:class:`Coefficients`); each row ``(kind, position, k)`` of
    ``constant`` and ``base`` adds ``sign[k] * values[symbols[k]]`` to that entry."""

    terms: np.ndarray
    constant: np.ndarray
    base: np.ndarray
    symbols: tuple[str, ...]
    sign: np.ndarray


@functools.lru_cache(maxsize=256)
def _split(program: Program, varying: tuple[str, ...]) -> _Split:
    index = {s: k for k, s in enumerate(program.slots)}
    column = {k: j for j, k in enumerate(varying)}
    terms, rows, symbols, signs = [], {"constant": [], "base": []}, [], []
    for stamp in program.model.stamps:
        if stamp.col is not None and stamp.row > stamp.col:
            continue  # the symmetric twin
        kind = _KIND[stamp.matrix]
        target, position = (
            ("base", stamp.row) if stamp.col is None else ("constant", index[(stamp.row, stamp.col)])
        )
        for symbol in stamp.symbols:
            if symbol in column:
                terms.append(
                    (kind + (3 if stamp.col is None else 0), position, column[symbol], int(stamp.sign))
                )
            else:
                rows[target].append((kind, position, len(symbols)))
                symbols.append(symbol)
                signs.append(stamp.sign)
    return _Split(
        np.array(terms, dtype=np.int64).reshape(-1, 4),
        np.array(rows["constant"], dtype=np.int64).reshape(-1, 3),
        np.array(rows["base"], dtype=np.int64).reshape(-1, 3),
        tuple(symbols),
        np.array(signs, dtype=float),
    )


def _run_numpy(ops: np.ndarray, co: Coefficients, omega: np.ndarray, n: int, outputs, gain):
    """Execute the sequence on arrays of shape (N, F); weighted sums (gain) or responses."""
    N = co.n_designs
    entries = [np.repeat(co.constant[:, :, None], N, axis=2), np.repeat(co.base[:, :, None], N, axis=2)]
    for kind, position, col, sign in co.terms.tolist():
        entries[kind // 3][kind % 3, position] += sign * co.X[:, col]
    w = omega[None, None, :]

    def dynamic(k: np.ndarray, c: np.ndarray, m: np.ndarray) -> list[np.ndarray]:
        """``k - omega^2 m + i omega c`` of every entry at once, shape (entries, N, F), as a list."""
        return list(k[:, :, None] - w**2 * m[:, :, None] + 1j * w * c[:, :, None])

    D = dynamic(*entries[0])
    r = dynamic(*entries[1][:, :n])
    P: list[Any] = [None] * n
    x: list[Any] = [None] * n
    for code, t, a, b, q in ops.tolist():
        if code == _INVERT:
            P[t] = 1.0 / D[a]
        elif code == _UPDATE:
            D[t] = D[t] - D[a] * D[b] * P[q]
        elif code == _RHS:
            r[t] = r[t] - D[a] * r[b] * P[q]
        elif code == _BACK_INIT:
            x[t] = r[t]
        elif code == _BACK_SUB:
            x[t] = x[t] - D[a] * x[b]
        else:
            x[t] = x[t] * P[q]
    if gain is None:
        return np.stack([x[o] for o in outputs], axis=-1)
    return np.stack([(x[o].real ** 2 + x[o].imag ** 2) @ gain for o in outputs], axis=-1)


def compile_cached(function: Any, njit: Any = None, **options: Any) -> Any:
    """``function`` compiled by numba, kept in numba's on-disk cache where it can be.

    Where numba finds no folder it may write its cache to (no writable home, a read-only install), the
    function is compiled without the cache and a :class:`~avglove.CompileCacheWarning` says so: it runs
    the same, but compiles anew in each process. The warning's text is the same for every function, so
    Python's default filter shows it once per process.

    Parameters
    ----------
    function : callable
        The Python function.
    njit : callable, optional
        ``numba.njit`` (a stand-in for tests).
    **options
        Options for ``numba.njit``; without any, a parallel kernel (``parallel=True, nogil=True,
        fastmath=False``).

    Returns
    -------
    callable
        The compiled function.

    Examples
    --------
    >>> def refuse_cache(**options):
    ...     if options.get("cache"):
    ...         raise RuntimeError("cannot cache function 'f': no locator available")
    ...     return lambda f: f
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     compiled = compile_cached(abs, njit=refuse_cache)
    >>> compiled(-2), caught[0].category.__name__
    (2, 'CompileCacheWarning')
    """
    njit = njit if njit is not None else _numba.njit
    options = options or {"parallel": True, "nogil": True, "fastmath": False}
    try:
        return njit(cache=True, **options)(function)
    except RuntimeError as error:  # numba: "cannot cache function ...: no locator available"
        if "locator" not in str(error):
            raise
        warnings.warn(_NO_CACHE, CompileCacheWarning, stacklevel=1)
        return njit(**options)(function)


_NO_CACHE = (
    "numba finds no writable folder for its cache (no writable home; set NUMBA_CACHE_DIR to keep it): "
    "it compiles in each run instead"
)


if HAVE_NUMBA:  # pragma: no branch

    @_numba.njit(inline="always")
    def _minus_product(tr, ti, ar, ai, br, bi, pr, pi):  # pragma: no cover
        """``t - a b p`` in real arithmetic: returns the real and imaginary parts."""
        ur = ar * br - ai * bi
        ui = ar * bi + ai * br
        return tr - (ur * pr - ui * pi), ti - (ur * pi + ui * pr)

    def _run_numba(
        ops, constant, base, terms, X, omega, n, outputs, gain, sums, responses, weighted
    ):  # pragma: no cover
        N = X.shape[0]
        S = constant.shape[1]
        F = omega.size
        block = 128
        n_blocks = (N + block - 1) // block
        for blk in _numba.prange(n_blocks):
            d0 = blk * block
            nb = min(N, d0 + block) - d0
            coef = np.empty((3, S, block))
            bcoef = np.empty((3, n, block))
            for m in range(3):
                for s in range(S):
                    coef[m, s, :] = constant[m, s]
                for i in range(n):
                    bcoef[m, i, :] = base[m, i]
            for k in range(terms.shape[0]):
                kind, position, col, sign = terms[k, 0], terms[k, 1], terms[k, 2], terms[k, 3]
                for j in range(nb):
                    if kind < 3:
                        coef[kind, position, j] += sign * X[d0 + j, col]
                    else:
                        bcoef[kind - 3, position, j] += sign * X[d0 + j, col]
            Dr = np.empty((S, block))
            Di = np.empty((S, block))
            rr = np.empty((n, block))
            ri = np.empty((n, block))
            xr = np.empty((n, block))
            xi = np.empty((n, block))
            Pr = np.empty((n, block))
            Pi = np.empty((n, block))
            for f in range(F):
                w = omega[f]
                w2 = w * w
                for s in range(S):
                    for j in range(nb):
                        Dr[s, j] = coef[0, s, j] - w2 * coef[2, s, j]
                        Di[s, j] = w * coef[1, s, j]
                for i in range(n):
                    for j in range(nb):
                        rr[i, j] = bcoef[0, i, j] - w2 * bcoef[2, i, j]
                        ri[i, j] = w * bcoef[1, i, j]
                for k in range(ops.shape[0]):
                    code, t, a, b, q = ops[k, 0], ops[k, 1], ops[k, 2], ops[k, 3], ops[k, 4]
                    if code == 0:  # P = 1 / D[a]
                        for j in range(nb):
                            inv = 1.0 / (Dr[a, j] * Dr[a, j] + Di[a, j] * Di[a, j])
                            Pr[t, j] = Dr[a, j] * inv
                            Pi[t, j] = -Di[a, j] * inv
                    elif code == 1:  # D[t] -= D[a] D[b] P[q]
                        for j in range(nb):
                            Dr[t, j], Di[t, j] = _minus_product(
                                Dr[t, j], Di[t, j], Dr[a, j], Di[a, j], Dr[b, j], Di[b, j], Pr[q, j], Pi[q, j]
                            )
                    elif code == 2:  # r[t] -= D[a] r[b] P[q]
                        for j in range(nb):
                            rr[t, j], ri[t, j] = _minus_product(
                                rr[t, j], ri[t, j], Dr[a, j], Di[a, j], rr[b, j], ri[b, j], Pr[q, j], Pi[q, j]
                            )
                    elif code == 3:
                        for j in range(nb):
                            xr[t, j] = rr[t, j]
                            xi[t, j] = ri[t, j]
                    elif code == 4:  # x[t] -= D[a] x[b]
                        for j in range(nb):
                            xr[t, j] -= Dr[a, j] * xr[b, j] - Di[a, j] * xi[b, j]
                            xi[t, j] -= Dr[a, j] * xi[b, j] + Di[a, j] * xr[b, j]
                    else:  # x[t] *= P[q]
                        for j in range(nb):
                            vr = xr[t, j] * Pr[q, j] - xi[t, j] * Pi[q, j]
                            xi[t, j] = xr[t, j] * Pi[q, j] + xi[t, j] * Pr[q, j]
                            xr[t, j] = vr
                for o in range(outputs.size):
                    p = outputs[o]
                    for j in range(nb):
                        if weighted:
                            sums[d0 + j, o] += gain[f] * (xr[p, j] * xr[p, j] + xi[p, j] * xi[p, j])
                        else:
                            responses[d0 + j, f, o] = complex(xr[p, j], xi[p, j])

    _run_numba = compile_cached(_run_numba)


PARALLEL_MIN_DESIGNS = 128
"""Below this many designs the compiled kernel runs on the calling thread alone.

Its threads share out blocks of designs: below about 128-200 designs they gain nothing (18 or 200
frequencies, 2 cores: 0.12 against 0.11 ms for one design, 0.17 against 0.18 ms for 100), and on a
loaded machine a second thread's wake-up costs more than the solve (one design's 95th percentile 4.0 ms
against 0.14 ms with a busy loop on the other core). From 200 designs they pay (0.20 against 0.24 ms,
18 frequencies; 1.0 against 1.6 ms, 200 frequencies)."""


@contextmanager
def _threads_for(n_designs: int) -> Iterator[None]:
    """numba's thread count for one call: one below :data:`PARALLEL_MIN_DESIGNS` (this thread's setting only)."""
    if n_designs >= PARALLEL_MIN_DESIGNS:
        yield
        return
    before = _numba.get_num_threads()
    _numba.set_num_threads(1)
    try:
        yield
    finally:
        _numba.set_num_threads(before)


def solve_outputs(
    program: Program,
    values: Mapping[str, Any],
    n_designs: int,
    omega_rad_s: np.ndarray,
    *,
    gain: np.ndarray | None = None,
    backend: str = "auto",
    chunk_size: int = 20000,
) -> np.ndarray:
    """Solve for the program's outputs at every design and frequency.

    Parameters
    ----------
    program : Program
    values : mapping
        Parameter values: scalars or arrays of shape (N,).
    n_designs : int
        N.
    omega_rad_s : ndarray, shape (F,)
    gain : ndarray, shape (F,), optional
        If given, return ``sum_f gain_f |x_o|^2`` per design and output,
        shape (N, n_out), without keeping the responses.
    backend : {"auto", "numpy", "numba"}
    chunk_size : int
        Designs per chunk (bounds memory).

    Returns
    -------
    ndarray
        Complex responses (N, F, n_out) per unit base displacement, or the
        weighted sums (N, n_out).

    Examples
    --------
    >>> import numpy as np
    >>> from avglove import GEL_GLOVE, GLOVED, harmonic_response
    >>> program = compile_program(GLOVED, ["palm"])
    >>> x = solve_outputs(program, GEL_GLOVE.as_dict(), 1, np.array([2 * np.pi * 100.0]))
    >>> dense = harmonic_response(GLOVED.assemble(GEL_GLOVE), [100.0]).dof("z_p")[0]
    >>> bool(np.allclose(x[0, 0, 0], dense, rtol=1e-12))
    True
    """
    if backend not in BACKENDS:
        raise AvgloveError(f"backend = {backend!r} is not allowed; allowed: {', '.join(BACKENDS)}")
    if backend == "numba" and not HAVE_NUMBA:
        raise AvgloveError("backend = 'numba' needs numba installed (pip install numba)")
    use_numba = backend == "numba" or (backend == "auto" and HAVE_NUMBA)
    omega = np.ascontiguousarray(omega_rad_s, dtype=float)
    outputs = np.array(program.outputs, dtype=np.int64)
    weighted = gain is not None
    shape = (n_designs, len(outputs)) if weighted else (n_designs, omega.size, len(outputs))
    result = np.zeros(shape, dtype=float if weighted else complex)
    for start in range(0, n_designs, chunk_size):
        stop = min(n_designs, start + chunk_size)
        part = (
            values
            if n_designs <= chunk_size
            else {k: (v[start:stop] if np.ndim(v) else v) for k, v in values.items()}
        )
        co = slot_coefficients(program, part, stop - start)
        if use_numba:
            g = np.ascontiguousarray(gain if weighted else np.zeros(1), dtype=float)
            sums = result[start:stop] if weighted else np.zeros((0, 0))
            responses = np.zeros((0, 0, 0), dtype=complex) if weighted else result[start:stop]
            with _threads_for(stop - start):
                _run_numba(
                    program.ops,
                    co.constant,
                    co.base,
                    co.terms,
                    np.ascontiguousarray(co.X),
                    omega,
                    program.n_dof,
                    outputs,
                    g,
                    sums,
                    responses,
                    weighted,
                )
        else:
            result[start:stop] = _run_numpy(program.ops, co, omega, program.n_dof, program.outputs, gain)
    return result


def compile_kernel() -> bool:
    """Compile the kernel in this process now, or load it from numba's on-disk cache.

    Worker processes started afterwards then load it from the cache instead of each compiling it at
    once (:func:`avglove.parallel.processes.process_pool` calls this first).

    Returns
    -------
    bool
        Whether there is a compiled kernel (numba is installed).

    Examples
    --------
    >>> compile_kernel() == HAVE_NUMBA
    True
    """
    if not HAVE_NUMBA:
        return False
    from ..core.model import BASE, Dof, Model, SpringDamper

    tiny = Model("one mass", (Dof("x", ("m",)),), (SpringDamper("x", BASE, ("k",), ("c",)),), {"out": "x"})
    solve_outputs(
        compile_program(tiny, ["out"]), {"m": 1.0, "k": 1.0, "c": 1.0}, 1, np.ones(1), backend="numba"
    )
    return True
