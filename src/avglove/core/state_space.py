"""A linear model as a continuous state-space system ``x' = A x + B u``, ``y = C x + D u``, with names.

The equations of motion ``M q'' + C_m q' + K q = m_b z'' + c_b z' + k_b z + sum_j F_j e_j``
(:class:`~avglove.core.model.LinearSystem`) become first order with the
states the DOFs' displacements and velocities, and, by input:

- ``base_acceleration`` (``u = z''``): the base's displacement and velocity are states too;
- ``base_velocity`` (``u = z'``): the base's displacement is a state, and the velocities are
  ``p = q' - M^{-1} m_b u`` so that no derivative of the input appears;
- ``base_displacement`` (``u = z``): the velocities are ``p = q' - M^{-1} c_b u`` (a model with a
  mass-like base term, an inerter to the base, needs the velocity or the acceleration);
- ``force:DOF``: a force (N) on a DOF or named output, added to any of the above or alone.

Outputs are ``displacement:NAME``, ``velocity:NAME``, ``acceleration:NAME`` of any DOF or named output
(m, m/s, m/s^2) and ``base_force``, the force the moving base applies to the model through its links
(N): ``sum_j k_b,j (z - q_j) + c_b,j (z' - q_j') + m_b,j (z'' - q_j'')``. The frequency response
``C (i omega I - A)^{-1} B + D`` equals :func:`~avglove.solvers.harmonic.harmonic_response` (tested to
1e-10). Only linear models: a cubic spring has no state-space form.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import AvgloveError

__all__ = ["BASE_INPUTS", "OUTPUT_KINDS", "StateSpace", "state_space", "identifier"]

BASE_INPUTS = {"base_displacement": "m", "base_velocity": "m/s", "base_acceleration": "m/s2"}
"""The base-motion inputs, each with its unit (FMI's unit names)."""

OUTPUT_KINDS = {"displacement": "m", "velocity": "m/s", "acceleration": "m/s2"}
"""The kinds of motion output, each with its unit; ``base_force`` is in N."""


@dataclass(frozen=True, eq=False)
class StateSpace:
    """``x' = A x + B u``, ``y = C x + D u``: plain arrays with the names and units of states, inputs, outputs.

    Attributes
    ----------
    A, B, C, D : ndarray
        The matrices, shapes (n, n), (n, m), (p, n), (p, m).
    states, inputs, outputs : tuple of str
        Their names (``displacement:z_p``, ``velocity:z_p``, ``base_displacement`` ...).
    state_units, input_units, output_units : tuple of str
        Their SI units.
    name : str
        The model's name.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, GLOVED
    >>> ss = state_space(GLOVED.assemble(GEL_GLOVE), ["base_acceleration"], ["acceleration:palm"])
    >>> ss.A.shape, ss.inputs, ss.output_units
    ((14, 14), ('base_acceleration',), ('m/s2',))
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    state_units: tuple[str, ...]
    input_units: tuple[str, ...]
    output_units: tuple[str, ...]
    name: str = ""

    def frequency_response(self, f_hz: Any) -> np.ndarray:
        """``C (i omega I - A)^{-1} B + D`` at each frequency, shape (F, p, m), complex.

        Parameters
        ----------
        f_hz : array_like
            Frequencies (Hz), > 0.

        Returns
        -------
        ndarray
            The output per unit input, output by input.

        Examples
        --------
        >>> from avglove import GEL_GLOVE, UNGLOVED
        >>> ss = state_space(UNGLOVED.assemble(GEL_GLOVE), ["base_acceleration"], ["acceleration:z_H"])
        >>> ss.frequency_response([1e-3]).shape
        (1, 1, 1)
        """
        from scipy.linalg import matrix_balance

        f = np.asarray(f_hz, dtype=float)
        if f.ndim != 1 or np.any(~np.isfinite(f)) or np.any(f <= 0):
            raise AvgloveError("f_hz must be a 1-D array of finite frequencies > 0 Hz")
        # a diagonal similarity that balances A (its rows and columns of like norm) keeps the solve exact
        # to rounding where the displacements' and velocities' scales differ by orders of magnitude
        A, (scale, _) = matrix_balance(self.A, permute=False, separate=True)
        B, C = self.B / scale[:, None], self.C * scale[None, :]
        resolvent = 2j * np.pi * f[:, None, None] * np.eye(A.shape[0]) - A
        return C @ np.linalg.solve(resolvent, np.broadcast_to(B, (f.size, *B.shape))) + self.D

    def to_scipy(self) -> Any:
        """The system as :class:`scipy.signal.StateSpace` (names are not kept there)."""
        from scipy.signal import StateSpace as ScipyStateSpace

        return ScipyStateSpace(self.A, self.B, self.C, self.D)

    def to_control(self) -> Any:
        """The system as a named ``control.StateSpace`` (python-control, the ``control`` extra)."""
        try:
            import control
        except ImportError:
            raise AvgloveError(
                "to_control needs python-control: pip install 'avglove[control]' (or control)"
            ) from None
        return control.ss(
            self.A,
            self.B,
            self.C,
            self.D,
            states=[identifier(s) for s in self.states],
            inputs=[identifier(s) for s in self.inputs],
            outputs=[identifier(s) for s in self.outputs],
            name=identifier(self.name) or "avglove",
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: the four matrices as nested lists and every name and unit."""
        return {
            "name": self.name,
            "form": "x' = A x + B u, y = C x + D u (continuous time, SI units)",
            **{key: getattr(self, key).tolist() for key in ("A", "B", "C", "D")},
            **{key: list(getattr(self, key)) for key in ("states", "inputs", "outputs")},
            **{key: list(getattr(self, key)) for key in ("state_units", "input_units", "output_units")},
        }

    def save(self, path: str | Path) -> Path:
        """Write the system as JSON (``.json``) or NumPy arrays with the names (``.npz``), atomically.

        Parameters
        ----------
        path : path
            The file; its suffix chooses the format.

        Returns
        -------
        Path
        """
        import json

        from ..files import atomic_write_bytes, atomic_write_text

        target = Path(path)
        if target.suffix == ".json":
            atomic_write_text(target, json.dumps(self.to_dict(), indent=1) + "\n")
        elif target.suffix == ".npz":
            import io

            buffer = io.BytesIO()
            np.savez(
                buffer,
                **{key: getattr(self, key) for key in ("A", "B", "C", "D")},
                **{
                    key: np.array(getattr(self, key), dtype=str)
                    for key in ("states", "inputs", "outputs", "state_units", "input_units", "output_units")
                },
                name=np.array(self.name),
            )
            atomic_write_bytes(target, buffer.getvalue())
        else:
            raise AvgloveError(f"path {str(target)!r}: the suffix must be .json or .npz")
        return target


def identifier(text: str) -> str:
    """A signal's name as a C (and MATLAB, Modelica) identifier: each other character an underscore.

    Parameters
    ----------
    text : str
        The name.

    Returns
    -------
    str

    Examples
    --------
    >>> identifier("acceleration:palm")
    'acceleration_palm'
    """
    return "".join(c if c.isalnum() else "_" for c in text)


def _base_maps(kind: str | None, inputs: list[str], n: int, ns: int) -> list[list[np.ndarray]]:
    """The base's displacement, velocity and acceleration, each as ``[x row, u row, u' row]``: the maps of the
    states, the inputs and the inputs' derivative they are (the base states follow the ``2 n`` of the DOFs)."""
    m_in = len(inputs)
    maps = [[np.zeros(ns), np.zeros(m_in), np.zeros(m_in)] for _ in range(3)]
    z, zd, zdd = maps
    if kind is not None:
        column = inputs.index(kind)
        if kind == "base_acceleration":
            z[0][2 * n], zd[0][2 * n + 1], zdd[1][column] = 1.0, 1.0, 1.0
        elif kind == "base_velocity":
            z[0][2 * n], zd[1][column], zdd[2][column] = 1.0, 1.0, 1.0
        else:
            z[1][column], zd[2][column] = 1.0, 1.0
    return maps


def _output(
    name: str, kind: str | None, model: Any, motion: dict, base: list, system: Any
) -> tuple[Any, Any, str]:
    """An output's rows of ``C`` and ``D`` and its unit; refused where it follows the input's derivative."""
    if name == "base_force":
        if kind is None:
            raise AvgloveError("output base_force needs a base input (the model is driven by forces only)")
        (z, zd, zdd), (kb, cb, mb) = base, (system.k_base, system.c_base, system.m_base)
        parts = [
            kb.sum() * z[k]
            - kb @ motion["displacement"][k]
            + cb.sum() * zd[k]
            - cb @ motion["velocity"][k]
            + mb.sum() * zdd[k]
            - mb @ motion["acceleration"][k]
            for k in range(3)
        ]
        unit = "N"
    else:
        what, colon, target = name.partition(":")
        if not colon or what not in OUTPUT_KINDS:
            raise AvgloveError(
                f"output {name!r} is not allowed; allowed: displacement:NAME, velocity:NAME, "
                "acceleration:NAME, base_force"
            )
        i = model.index(target)
        parts = [matrix[i] for matrix in motion[what]]
        unit = OUTPUT_KINDS[what]
    if np.any(parts[2] != 0):
        raise AvgloveError(
            f"output {name!r} with input {kind}: it follows the input's derivative (a damper or inerter "
            "to the base), which a state-space system cannot give; use base_velocity or base_acceleration"
        )
    return parts[0], parts[1], unit


def state_space(system: Any, inputs: Sequence[str], outputs: Sequence[str]) -> StateSpace:
    """The state-space form of an assembled linear system, with the inputs and outputs named.

    Parameters
    ----------
    system : LinearSystem
        One design (scalar parameter values) of a linear model (:meth:`~avglove.core.model.Model.assemble`).
    inputs : sequence of str
        At most one of :data:`BASE_INPUTS` and any number of ``force:DOF`` (a DOF or a named output).
    outputs : sequence of str
        ``displacement:NAME``, ``velocity:NAME``, ``acceleration:NAME`` (a DOF or a named output) or
        ``base_force``.

    Returns
    -------
    StateSpace

    Raises
    ------
    AvgloveError
        For a batch of designs, an unknown input or output, two base inputs, no input or output,
        ``base_force`` without a base input, or a displacement input to a model with a mass-like
        base term.

    Examples
    --------
    A 1-DOF oscillator on a moving base, ``m x'' + c (x' - z') + k (x - z) = 0``:

    >>> from avglove.core.model import BASE, Dof, Model, SpringDamper
    >>> one = Model("1-DOF", [Dof("x", "m")], [SpringDamper(BASE, "x", k="k", c="c")])
    >>> ss = state_space(one.assemble({"m": 2.0, "k": 800.0, "c": 4.0}), ["base_displacement"], ["displacement:x"])
    >>> ss.states
    ('displacement:x', 'shifted_velocity:x')
    >>> ss.A.tolist(), ss.B.ravel().tolist()   # p = x' - (c/m) z: B = (c/m, k/m - (c/m)^2)
    ([[0.0, 1.0], [-400.0, -2.0]], [2.0, 396.0])
    """
    if system.batch_shape != ():
        raise AvgloveError(f"state_space needs one design; the system has batch shape {system.batch_shape}")
    if not system.model.is_linear:
        raise AvgloveError(
            f"model {system.model.name!r} is not linear (a cubic spring): it has no state-space form"
        )
    inputs, outputs = list(inputs), list(outputs)
    if not inputs or not outputs:
        raise AvgloveError("state_space: give at least one input and one output")
    model, n = system.model, system.n_dof
    base = [name for name in inputs if name in BASE_INPUTS]
    forces = [name for name in inputs if name not in BASE_INPUTS]
    unknown = [name for name in forces if not name.startswith("force:")]
    if unknown:
        raise AvgloveError(
            f"input {unknown[0]!r} is not allowed; allowed: {', '.join(BASE_INPUTS)}, force:DOF"
        )
    if len(base) > 1:
        raise AvgloveError(f"inputs {base}: give one base input at most")
    if len(set(inputs)) != len(inputs):
        raise AvgloveError(f"inputs {inputs} repeat")
    M, Cm, K = system.M, system.C, system.K
    mb, cb, kb = system.m_base, system.c_base, system.k_base
    kind = base[0] if base else None
    if kind == "base_displacement" and np.any(mb != 0):
        raise AvgloveError(
            f"model {model.name!r} has a mass-like term to the base (an inerter): give base_velocity or "
            "base_acceleration, not base_displacement"
        )
    extra = {"base_acceleration": 2, "base_velocity": 1}.get(kind, 0)
    ns, m_in = 2 * n + extra, len(inputs)
    z, zd, zdd = _base_maps(kind, inputs, n, ns)
    Minv = np.linalg.solve(M, np.eye(n))
    # the velocity states p = q' - S u, S chosen so that p' has no u': S = M^-1 (c_b z'_u' + m_b z''_u')
    S = Minv @ (np.outer(cb, zd[2]) + np.outer(mb, zdd[2]))
    Qx = np.hstack([np.eye(n), np.zeros((n, n + extra))])
    Vx = np.hstack([np.zeros((n, n)), np.eye(n), np.zeros((n, extra))])
    E = np.zeros((n, m_in))
    for j, name in enumerate(inputs):
        if name.startswith("force:"):
            E[model.index(name.removeprefix("force:")), j] = 1.0
    motion = {
        "displacement": (Qx, np.zeros((n, m_in)), np.zeros((n, m_in))),
        "velocity": (Vx, S, np.zeros((n, m_in))),
        "acceleration": (
            Minv @ (-K @ Qx - Cm @ Vx + np.outer(kb, z[0]) + np.outer(cb, zd[0]) + np.outer(mb, zdd[0])),
            Minv @ (-Cm @ S + np.outer(kb, z[1]) + np.outer(cb, zd[1]) + np.outer(mb, zdd[1]) + E),
            S,
        ),
    }
    A, B = np.zeros((ns, ns)), np.zeros((ns, m_in))
    A[:n], B[:n] = Vx, S
    A[n : 2 * n], B[n : 2 * n] = motion["acceleration"][:2]  # p' = q'' - S u': the u' terms cancel
    if kind == "base_acceleration":  # z' = the base velocity state, and its derivative the input
        A[2 * n, 2 * n + 1], B[2 * n + 1, inputs.index(kind)] = 1.0, 1.0
    elif kind == "base_velocity":
        B[2 * n, inputs.index(kind)] = 1.0
    names = model.dof_names
    shifted = np.any(S != 0, axis=1)
    states = [f"displacement:{d}" for d in names]
    states += [
        f"shifted_velocity:{d}" if shift else f"velocity:{d}" for d, shift in zip(names, shifted, strict=True)
    ]
    units = ["m"] * n + ["m/s"] * n + ["m", "m/s"][:extra]
    states += ["base_displacement", "base_velocity"][:extra]
    rows = [_output(name, kind, model, motion, [z, zd, zdd], system) for name in outputs]
    rows_x, rows_u, out_units = zip(*rows, strict=True)
    return StateSpace(
        A=A,
        B=B,
        C=np.array(rows_x),
        D=np.array(rows_u),
        states=tuple(states),
        inputs=tuple(inputs),
        outputs=tuple(outputs),
        state_units=tuple(units),
        input_units=tuple(BASE_INPUTS.get(name, "N") for name in inputs),
        output_units=tuple(out_units),
        name=model.name,
    )
