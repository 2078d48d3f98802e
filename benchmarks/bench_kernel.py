"""The design-evaluation kernel against the tools a user would pick, in one run.

Run: ``python benchmarks/bench_kernel.py`` (python-control: ``pip install control``).

Evaluates ``T_pw`` and ``T_fw`` of N random designs (the nine variables of
Sec. 5.2, uniform in their bounds) over the high range's 9 bands, the
ungloved reference computed once, by:

- the kernel, ``avglove.metrics.designs.evaluate_designs`` (numba executor;
  the numpy executor is timed too);
- the straightforward numpy implementation: the dense ``(N, F, 6, 6)``
  dynamic stiffness and ``numpy.linalg.solve``;
- a Python loop over designs, each one ``numpy.linalg.solve`` over its 9
  frequencies (timed on a sample, extrapolated);
- python-control: a state-space model per design and
  ``control.frequency_response`` (on a sample, extrapolated).

It prints a table, the kernel's scaling with N (1e3 to 1e6, chunked, with
the peak memory of the call measured by ``tracemalloc``) and with the number
of frequencies, and as its last line one JSON object.
"""

from __future__ import annotations

import argparse
import json
import tracemalloc

import numpy as np
from _timing import best

from avglove import GEL_GLOVE, GLOVED, UNGLOVED, band_centre_hz, band_numbers, harmonic_response, wh_weighting
from avglove.metrics.designs import evaluate_designs
from avglove.optimize.space import DesignSpace
from avglove.solvers.kernel import HAVE_NUMBA
from avglove.solvers.timeseries import state_space

SPACE = DesignSpace.thesis()
F_HZ = band_centre_hz(band_numbers("high"))
GAIN = (2 * np.pi * F_HZ) ** 2 * wh_weighting(F_HZ)


def designs(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return SPACE.lower + rng.random((n, SPACE.lower.size)) * (SPACE.upper - SPACE.lower)


def reference() -> np.ndarray:
    h = harmonic_response(UNGLOVED.assemble(GEL_GLOVE), F_HZ)
    return np.array([np.sqrt(np.sum((GAIN * np.abs(h.dof(s))) ** 2)) for s in ("palm", "finger")])


def objectives(x_palm: np.ndarray, x_finger: np.ndarray, ref: np.ndarray) -> np.ndarray:
    return np.column_stack(
        [np.sqrt(np.sum((GAIN * np.abs(x)) ** 2, axis=-1)) / r for x, r in zip((x_palm, x_finger), ref)]
    )


def numpy_batched(X: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """The straightforward implementation: dense (N, F, 6, 6) matrices and numpy.linalg.solve."""
    s = GLOVED.assemble(SPACE.designs(X))
    w = 2 * np.pi * F_HZ[:, None, None]
    D = s.K[:, None] - w**2 * s.M[:, None] + 1j * w * s.C[:, None]
    f = s.k_base[:, None, :] + 1j * w[..., 0] * s.c_base[:, None, :]
    x = np.linalg.solve(D, f[..., None])[..., 0]
    return objectives(x[..., GLOVED.index("palm")], x[..., GLOVED.index("finger")], ref)


def loop(X: np.ndarray, ref: np.ndarray) -> np.ndarray:
    out = np.empty((len(X), 2))
    w = 2 * np.pi * F_HZ[:, None, None]
    for i, x in enumerate(X):
        s = GLOVED.assemble(GEL_GLOVE.replace(**dict(zip(SPACE.names, x))))
        D = s.K - w**2 * s.M + 1j * w * s.C
        f = s.k_base + 1j * w[:, :, 0] * s.c_base
        z = np.linalg.solve(D, f[..., None])[..., 0]
        out[i] = objectives(z[:, GLOVED.index("palm")], z[:, GLOVED.index("finger")], ref)
    return out


def python_control(X: np.ndarray, ref: np.ndarray) -> np.ndarray:
    import control

    out = np.empty((len(X), 2))
    omega = 2 * np.pi * F_HZ
    for i, x in enumerate(X):
        ss = state_space(GLOVED.assemble(GEL_GLOVE.replace(**dict(zip(SPACE.names, x)))))
        rows = [GLOVED.index("palm"), GLOVED.index("finger")]
        sys = control.ss(ss.A, ss.B[:, None], ss.C[rows], ss.D[rows, None])
        response = control.frequency_response(sys, omega)
        H = np.asarray(response.complex).reshape(2, -1)
        out[i] = objectives(H[0], H[1], ref)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=100_000)
    parser.add_argument("--loop-sample", type=int, default=2000)
    parser.add_argument("--control-sample", type=int, default=300)
    args = parser.parse_args()
    n = args.designs
    X = designs(n)
    ref = reference()
    backend = "numba" if HAVE_NUMBA else "numpy"

    evaluate_designs(X[:10], bands="high", backend=backend)  # compile / load the cached kernel
    kernel_F = evaluate_designs(X, bands="high", backend=backend).F
    kernel_s = best(lambda: evaluate_designs(X, bands="high", backend=backend), repeat=5)
    numpy_kernel_s = best(lambda: evaluate_designs(X, bands="high", backend="numpy"), repeat=1)
    baseline_F = numpy_batched(X, ref)
    numpy_s = best(lambda: numpy_batched(X, ref), repeat=1)
    m = min(args.loop_sample, n)
    loop_F = loop(X[:m], ref)
    loop_s = best(lambda: loop(X[:m], ref), repeat=1) * n / m
    try:
        k = min(args.control_sample, n)
        control_F = python_control(X[:k], ref)
        control_s = best(lambda: python_control(X[:k], ref), repeat=1) * n / k
        control_diff = float(np.max(np.abs(control_F / kernel_F[:k] - 1)))
    except ImportError:
        control_s, control_diff = float("nan"), float("nan")
    diff = float(np.max(np.abs(kernel_F / baseline_F - 1)))
    loop_diff = float(np.max(np.abs(loop_F / kernel_F[:m] - 1)))

    print(f"{n} designs x {F_HZ.size} bands (high range), T_pw and T_fw, gloved 6-DOF model")
    print(f"{'method':46s} {'time (s)':>10s} {'x kernel':>9s} {'max rel diff':>13s}")
    rows = [
        (f"kernel ({backend})", kernel_s, 0.0),
        (
            "kernel (numpy executor)",
            numpy_kernel_s,
            float(
                np.max(
                    np.abs(evaluate_designs(X[:5000], bands="high", backend="numpy").F / kernel_F[:5000] - 1)
                )
            ),
        ),
        ("numpy (N, F, 6, 6) + numpy.linalg.solve", numpy_s, diff),
        (f"loop over designs (extrapolated from {m})", loop_s, loop_diff),
        (f"python-control (extrapolated from {min(args.control_sample, n)})", control_s, control_diff),
    ]
    for name, seconds, d in rows:
        print(f"{name:46s} {seconds:10.4f} {seconds / kernel_s:9.1f} {d:13.2e}")

    print("\nscaling with N (9 bands), peak memory of the call (tracemalloc):")
    for size in (1_000, 10_000, 100_000, 1_000_000):
        Xs = designs(size, seed=1)
        seconds = best(lambda Xs=Xs: evaluate_designs(Xs, bands="high", backend=backend), repeat=2)
        tracemalloc.start()
        evaluate_designs(Xs, bands="high", backend=backend)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        print(
            f"  N = {size:>9,d}: {seconds:8.4f} s  {seconds / size * 1e9:7.1f} ns/design  "
            f"peak {peak / 2**20:7.1f} MiB (X itself {Xs.nbytes / 2**20:.1f} MiB)"
        )
    print("scaling with the number of frequencies (N = 10,000):")
    X4 = designs(10_000, seed=2)
    for n_bands in ((20, 22), (14, 23), (0, 43)):
        seconds = best(lambda b=n_bands: evaluate_designs(X4, bands=b, backend=backend), repeat=3)
        count = n_bands[1] - n_bands[0] + 1
        print(f"  {count:2d} bands: {seconds:8.4f} s  {seconds / (10_000 * count) * 1e9:6.1f} ns per solve")

    print(
        json.dumps(
            {
                "n_designs": n,
                "n_bands": int(F_HZ.size),
                "kernel_s": kernel_s,
                "numpy_batched_s": numpy_s,
                "loop_s": loop_s,
                "python_control_s": control_s,
                "ratio_numpy": numpy_s / kernel_s,
                "ratio_loop": loop_s / kernel_s,
                "max_rel_diff": diff,
            }
        )
    )


if __name__ == "__main__":
    main()
