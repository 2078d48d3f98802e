"""A tool's treatment designed with NSGA-II: the resilient handle mount or an absorber on the tool (and
the glove), against the handle's and the fingers' ``a_hw``."""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from typing import Any

import numpy as np

from ...core.parameters import GEL_GLOVE, Parameters, as_values
from ...core.tool import ToolParameters
from ...errors import AvgloveError
from ...excitation import ForceHarmonics
from ...metrics.objectives import TOOL_OBJECTIVES
from ...metrics.weighting import BAND_LIMITS
from ...optimize.nsga2 import run_fingerprint
from ...optimize.problem import GloveProblem
from ...optimize.settings import OptimizationSettings
from ...optimize.space import DesignSpace
from ...solvers.harmonic import harmonic_response
from .response import SITES, ToolConfiguration, _weighted_rms, tool_response, tool_values

__all__ = [
    "DESIGNS",
    "MOUNT_BOUNDS",
    "FEED_FORCE_N",
    "MAX_DEFLECTION_M",
    "ABSORBER_BOUNDS",
    "mount_sag",
    "ToolProblem",
    "optimize_tool",
    "optimization_summary",
]


def optimization_summary(problem: ToolProblem, summary: dict[str, Any]) -> dict[str, Any]:
    """A tool optimization as ``tool.json`` holds it: the design, its variables, the front's sets and settings.

    Parameters
    ----------
    problem : ToolProblem
        The problem optimized.
    summary : dict
        Its run's summary (:func:`optimize_tool`).

    Returns
    -------
    dict
        ``design``, ``glove``, ``variables``, ``objectives``, ``sets``, ``hypervolume``, ``reference_point``,
        ``n_front``, ``untreated``, ``n_evaluations``, ``seed`` and ``settings``.

    Examples
    --------
    >>> from avglove.excitation import RotatingUnbalance
    >>> problem = ToolProblem(ToolParameters(2.5, 0.3), RotatingUnbalance(2e-4, 140.0).harmonics())
    >>> summary, _ = optimize_tool(problem, OptimizationSettings(pop_size=8, n_generations=2))
    >>> list(optimization_summary(problem, summary))[:3]
    ['design', 'glove', 'variables']
    """
    keys = (
        "objectives",
        "sets",
        "hypervolume",
        "reference_point",
        "n_front",
        "untreated",
        "n_evaluations",
        "seed",
    )
    return {
        "design": problem.design,
        "glove": problem.glove,
        "variables": problem.space.as_dict(),
        **{key: summary[key] for key in keys},
        "settings": summary["settings"],
    }


DESIGNS = ("mount", "absorber")
"""What :class:`ToolProblem` designs: the resilient handle mount or an absorber on the tool."""


MOUNT_BOUNDS = {"k_h": (1e3, 1e6), "zeta_h": (0.02, 1.0)}
"""The mount's variables: stiffness (N/m) and damping ratio for the handle mass, ``c_h = 2 zeta sqrt(k_h m_hd)``;
the stiffness's lower bound is raised to what keeps the handle's static deflection under the feed force
within its limit (:class:`ToolProblem`)."""


FEED_FORCE_N = 100.0
"""The operator's feed force on the handle (N), which a resilient mount must carry."""


MAX_DEFLECTION_M = 5e-3
"""The largest static deflection of the handle on its mount under the feed force (m)."""


def mount_sag(
    tool: ToolParameters, feed_force_n: float = FEED_FORCE_N, max_deflection_m: float = MAX_DEFLECTION_M
) -> dict[str, Any] | None:
    """How far the handle sinks on its mount under the feed force, and whether that is within the limit.

    Parameters
    ----------
    tool : ToolParameters
        The tool (None is returned for a handle bolted on).
    feed_force_n : float, default FEED_FORCE_N
        The operator's feed force (N).
    max_deflection_m : float, default MAX_DEFLECTION_M
        The largest static deflection allowed (m), the bound ``--optimize mount`` keeps.

    Returns
    -------
    dict or None
        ``sag_mm``, ``feed_force_n``, ``max_deflection_mm``, ``admissible`` and ``least_stiffness_n_per_m``.

    Examples
    --------
    >>> mount_sag(ToolParameters(5.0, 0.4, 1e4, 30.0))["sag_mm"], mount_sag(ToolParameters(5.0, 0.4))
    (10.0, None)
    """
    if not tool.mounted:
        return None
    sag = float(feed_force_n) / float(tool.k_h)
    return {
        "sag_mm": sag * 1e3,
        "feed_force_n": float(feed_force_n),
        "max_deflection_mm": float(max_deflection_m) * 1e3,
        "admissible": sag <= max_deflection_m,
        "least_stiffness_n_per_m": float(feed_force_n) / float(max_deflection_m),
    }


ABSORBER_BOUNDS = {"mass_ratio": (0.01, 0.2), "f_a_hz": (0.5, 2.0), "zeta_a": (0.02, 0.5)}
"""The absorber's variables: mass / tool mass, tuning frequency (as multiples of the force's first
harmonic) and damping ratio."""


class ToolProblem(GloveProblem):
    """Minimise ``(a_hw handle, a_hw fingers)`` of a tool over its handle mount or an absorber (and the glove).

    Vectorized: a population is one batched solve over designs and harmonics.

    Parameters
    ----------
    tool : ToolParameters
        The tool (its ``k_h``, ``c_h`` are replaced by the variables when the mount is designed).
    force : ForceHarmonics
        The operating force.
    design : {"mount", "absorber"}
        What is designed.
    glove : bool
        Hold the tool in the glove and optimize the glove's nine variables (Sec. 5.2) too; else the
        bare hand.
    absorber_on : {"tool", "handle"}
        Where the absorber hangs (``design="absorber"``).
    base : Parameters
        The hand-arm and glove parameters that are not variables.
    name : str
        The run's name (its sub-folder).
    feed_force_n, max_deflection_m : float
        The feed force (N) and the static deflection it may cause on the mount (m): the mount's
        stiffness is at least their ratio (a softer mount isolates better but lets the handle sink).
    hand : Hand, optional
        The hand holding the tool (default the thesis's).

    Examples
    --------
    >>> import numpy as np
    >>> from avglove.excitation import RotatingUnbalance
    >>> problem = ToolProblem(ToolParameters(2.5, 0.3), RotatingUnbalance(2e-4, 140.0).harmonics())
    >>> problem.space.names, float(problem.xl[0]), problem.evaluate(np.vstack([problem.xl, problem.xu])).shape
    (('k_h', 'zeta_h'), 20000.0, (2, 2))
    """

    objectives = TOOL_OBJECTIVES

    def __init__(
        self,
        tool: ToolParameters,
        force: ForceHarmonics,
        *,
        design: str = "mount",
        glove: bool = False,
        absorber_on: str = "tool",
        base: Parameters = GEL_GLOVE,
        name: str = "tool",
        feed_force_n: float = FEED_FORCE_N,
        max_deflection_m: float = MAX_DEFLECTION_M,
        hand: Any = None,
    ) -> None:
        if design not in DESIGNS:
            raise AvgloveError(f"design = {design!r} is not allowed; allowed: {', '.join(DESIGNS)}")
        self.tool, self.force, self.design, self.glove = tool, force, design, bool(glove)
        first = float(force.f_hz[0])
        stiffest = MOUNT_BOUNDS["k_h"][1]
        softest = max(MOUNT_BOUNDS["k_h"][0], float(feed_force_n) / float(max_deflection_m))
        if softest >= stiffest:
            raise AvgloveError(
                f"a feed force of {feed_force_n:g} N within {max_deflection_m * 1e3:g} mm needs a mount stiffer than "
                f"{stiffest:g} N/m, the stiffest designed"
            )
        self.feed = (float(feed_force_n), float(max_deflection_m))
        bounds = (
            {"k_h": (softest, stiffest), "zeta_h": MOUNT_BOUNDS["zeta_h"]}
            if design == "mount"
            else {
                k: (lo * first, hi * first) if k == "f_a_hz" else (lo, hi)
                for k, (lo, hi) in ABSORBER_BOUNDS.items()
            }
        )
        names, lower, upper = list(bounds), [b[0] for b in bounds.values()], [b[1] for b in bounds.values()]
        if self.glove:
            thesis = DesignSpace.thesis()
            names, lower, upper = [*thesis.names, *names], [*thesis.lower, *lower], [*thesis.upper, *upper]
        space = DesignSpace(tuple(names), lower, upper, extra=dict.fromkeys(bounds, "positive"))
        self.configuration = ToolConfiguration(
            name,
            glove=self.glove,
            mounted=design == "mount" or tool.mounted,
            absorber="tva" if design == "absorber" else None,
            absorber_on=absorber_on,
            hand=hand,
        )
        self.model = self.configuration.model()
        super().__init__(BAND_LIMITS, space, base, name=name, hand=hand)
        untreated = ToolConfiguration(
            "untreated", glove=self.glove, mounted=tool.mounted and design != "mount", hand=hand
        )
        before = tool_response(untreated, tool_values(self._hand_values(), tool), force)
        self.untreated = (before.a_hw["handle"], before.a_hw["fingers"])

    def _hand_values(self) -> dict[str, Any]:
        """The hand-arm, glove and wheel values of the base set on this problem's hand."""
        base, _ = self.on_hand(self.base)
        return as_values(base)

    def _values(self, X: np.ndarray) -> dict[str, Any]:
        column = {n: X[:, j] for j, n in enumerate(self.space.names)}
        values = {**self._hand_values(), **{n: column[n] for n in self.space.names if n in self.base.names()}}
        values |= {"m_T": self.tool.m_T, "m_hd": self.tool.m_hd}
        if self.design == "mount":
            k_h = column["k_h"]
            return values | {
                "k_h": k_h,
                "c_h": ToolParameters.mount_damping(k_h, self.tool.m_hd, column["zeta_h"]),
            }
        if self.tool.mounted:
            values |= {"k_h": self.tool.k_h, "c_h": self.tool.c_h}
        m_a = column["mass_ratio"] * self.tool.m_T
        k_a = m_a * (2 * np.pi * column["f_a_hz"]) ** 2
        return values | {"m_a": m_a, "k_a": k_a, "c_a": 2 * column["zeta_a"] * np.sqrt(k_a * m_a), "b_a": 0.0}

    def design_values(self, parameters: Mapping[str, float]) -> dict[str, float]:
        """Every value the model reads for one design ``{variable: value}`` (a Set of the front).

        Parameters
        ----------
        parameters : mapping
            A value for each variable.

        Returns
        -------
        dict of str to float
            For :func:`tool_response` with :attr:`configuration`.
        """
        row = np.array([[float(parameters[n]) for n in self.space.names]])
        return {k: float(np.asarray(v, dtype=float).reshape(-1)[0]) for k, v in self._values(row).items()}

    def evaluate_designs(self, X: np.ndarray) -> np.ndarray:
        """``[a_hw handle, a_hw fingers]`` (m/s^2) of each row of ``X``, shape (N, 2)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        system = self.model.assemble(self._values(X))
        response = harmonic_response(system, self.force.f_hz, force={"tool": self.force.amplitude_n})
        omega2 = (2 * np.pi * self.force.f_hz) ** 2
        return np.stack(
            [_weighted_rms(self.force.f_hz, omega2 * response.dof(SITES[s])) for s in ("handle", "fingers")],
            axis=-1,
        )

    def default_reference_point(self, range_name: str) -> tuple[float, float]:
        """The untreated tool's ``a_hw`` at the handle and the fingers, times 1.1."""
        return (1.1 * self.untreated[0], 1.1 * self.untreated[1])

    def fingerprint(self) -> dict[str, Any]:
        """Everything that shapes the front (for checkpoints and a finished run's summary)."""
        digest = hashlib.sha256(
            np.ascontiguousarray(self.force.f_hz).tobytes()
            + np.ascontiguousarray(self.force.amplitude_n).tobytes()
        ).hexdigest()
        return {
            **super().fingerprint(),
            "problem": type(self).__name__,
            "design": self.design,
            "glove": self.glove,
            "absorber_on": self.configuration.absorber_on,
            "tool": self.tool.values(),
            "force_sha256": digest,
            "feed_force_n": self.feed[0],
            "max_deflection_m": self.feed[1],
        }


def optimize_tool(
    problem: ToolProblem,
    settings: OptimizationSettings,
    folder: Any = None,
    *,
    resume: bool = False,
    on_generation: Any = None,
) -> tuple[dict[str, Any], bool]:
    """NSGA-II on a :class:`ToolProblem`, checkpointed and resumable in ``folder`` as ``optimize`` is.

    Parameters
    ----------
    problem : ToolProblem
    settings : OptimizationSettings
    folder : path, optional
        Where ``pareto.csv``, ``front.png``, ``summary.json`` (written last) and the checkpoint go.
    resume : bool
        Return a finished run's summary, or continue its checkpoint.
    on_generation : callable, optional
        ``on_generation(done, total)`` after each generation.

    Returns
    -------
    summary : dict
        ``sets`` (Set 1-3 with their variables and objectives), ``hypervolume``, ``untreated``, ...
    skipped : bool
        Whether a finished run was found.

    Examples
    --------
    >>> from avglove.excitation import RotatingUnbalance
    >>> problem = ToolProblem(ToolParameters(2.5, 0.3), RotatingUnbalance(2e-4, 140.0).harmonics())
    >>> summary, _ = optimize_tool(problem, OptimizationSettings(pop_size=8, n_generations=3))
    >>> summary["objectives"], summary["sets"]["set1"]["a_hw_handle"] < problem.untreated[0]
    (['a_hw_handle', 'a_hw_fingers'], True)
    """
    from pathlib import Path

    from ...optimize.runs import run_in_folder, write_front

    return run_in_folder(
        problem,
        settings,
        Path(folder) if folder is not None else None,
        fingerprint=run_fingerprint(problem, settings, problem.range_name),
        write=write_front,
        resume=resume,
        on_generation=on_generation,
        summary=lambda result: {"untreated": dict(zip(problem.objectives, problem.untreated, strict=True))},
    )
