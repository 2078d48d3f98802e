"""What reaches the hand from a tool's periodic force: each configuration's response, its ``a_hw`` at
the handle, palm and fingers, ``A(8)``, the power shares and the truncation bound."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...core.absorber import VARIANTS, AbsorberParameters, with_absorber
from ...core.checks import MAX_FREQUENCY_HZ
from ...core.handarm import GLOVED, UNGLOVED
from ...core.model import Model
from ...core.tool import HANDLE_DOF, ToolParameters, tool_model
from ...errors import AvgloveError
from ...excitation import ForceHarmonics, PulseTrain, RotatingUnbalance
from ...metrics.exposure import daily_exposure, exposure_verdict
from ...metrics.power import DEFAULT_GROUPS, damper_power, hand_groups, harmonic_power
from ...metrics.weighting import wh_weighting
from ...results import TabularResult
from ...solvers.balance.forced import MAX_FORCED_HARMONIC, forced_balance
from ...solvers.harmonic import harmonic_response

__all__ = [
    "SITES",
    "TOOL_GROUPS",
    "tool_groups",
    "BOUND_GRID_POINTS",
    "ToolConfiguration",
    "ToolResponse",
    "tool_response",
    "treatment_effects",
    "tool_values",
    "compare_configurations",
    "treatments",
    "ExampleTool",
    "PERCUSSIVE_TOOL",
    "ROTARY_TOOL",
]


SITES = {"handle": HANDLE_DOF, "palm": "palm", "fingers": "finger"}
"""The sites read, and the DOF or output of the tool model each is."""


def tool_groups(hand: Any = None) -> dict[str, tuple[str, ...]]:
    """The substructures whose share of the input power is reported, and their damping symbols: those of a
    hand on the wheel (:func:`~avglove.metrics.power.hand_groups`; None: the thesis's, ``DEFAULT_GROUPS``) with
    the handle mount in place of the steering column's pad.

    Parameters
    ----------
    hand : Hand, optional
        The hand holding the tool.

    Returns
    -------
    dict of str to tuple of str

    Examples
    --------
    >>> list(tool_groups())
    ['fingers', 'palm', 'arm', 'glove', 'absorber', 'mount']
    """
    groups = DEFAULT_GROUPS if hand is None else hand_groups(hand)
    return {**{name: symbols for name, symbols in groups.items() if name != "pad"}, "mount": ("c_h",)}


TOOL_GROUPS: dict[str, tuple[str, ...]] = tool_groups()
"""The thesis's hand's substructures on a tool (:func:`tool_groups`)."""


BOUND_GRID_POINTS = 4000
"""Points of the logarithmic grid (from the first harmonic left out to 100 kHz) on which the truncation bound's sup is taken."""


_ABSORBER_SITES = ("tool", "handle")


@dataclass(frozen=True)
class ToolConfiguration:
    """One way of holding the tool: bare hand or glove, a resilient handle mount or not, an absorber or not.

    Attributes
    ----------
    name : str
        Its name in tables and JSON.
    glove : bool
        The gloved (6-DOF) hand-arm model, else the bare hand (4 DOF).
    mounted : bool
        The handle on its resilient mount ``(k_h, c_h)``, else bolted to the tool body.
    absorber : str or None
        An absorber variant (:data:`~avglove.core.absorber.VARIANTS`) or None; the nonlinear ones are
        solved by harmonic balance of every harmonic of the force (:func:`~avglove.solvers.balance.forced.forced_balance`).
    absorber_on : {"tool", "handle"}
        Where the absorber hangs.
    hand : Hand or None
        The hand holding the tool (None: the thesis's).
    held : bool, default True
        False: no hand-arm model holds the tool (an axis without one): the tool alone, its handle read and
        no palm or finger (``glove`` then changes nothing).

    Examples
    --------
    >>> ToolConfiguration("glove", glove=True).model().n_dof
    6
    >>> ToolConfiguration("glove on a mounted handle", glove=True, mounted=True).model().n_dof
    7
    """

    name: str
    glove: bool = False
    mounted: bool = False
    absorber: str | None = None
    absorber_on: str = "tool"
    hand: Any = None
    held: bool = True

    def __post_init__(self) -> None:
        if self.hand is not None and self.hand.is_thesis:
            object.__setattr__(self, "hand", None)
        if self.absorber is not None:
            if self.absorber not in VARIANTS:
                raise AvgloveError(
                    f"absorber = {self.absorber!r} is not allowed; allowed: {', '.join(VARIANTS)}"
                )
        if self.absorber_on not in _ABSORBER_SITES:
            raise AvgloveError(f"absorber_on = {self.absorber_on!r} is not allowed; allowed: tool, handle")

    def model(self) -> Model:
        """The tool model of this configuration."""
        gloved, ungloved = (GLOVED, UNGLOVED) if self.hand is None else (self.hand.gloved, self.hand.ungloved)
        hand = (gloved if self.glove else ungloved) if self.held else None
        model = tool_model(hand, mounted=self.mounted)
        if self.absorber is None:
            return model
        attach = model.outputs["tool"] if self.absorber_on == "tool" else HANDLE_DOF
        return with_absorber(model, self.absorber, attach=attach)


@dataclass(frozen=True, eq=False)
class ToolResponse(TabularResult):
    """What reaches the hand of one configuration from one force.

    Attributes
    ----------
    configuration : ToolConfiguration
    model : Model
    force : ForceHarmonics
        The force's harmonics.
    X : ndarray, complex, shape (K, n)
        Displacement amplitude of every DOF at every harmonic (m).
    a_hw : dict of str to float
        W_h-weighted r.m.s. acceleration per site (m/s^2).
    a_rms : dict of str to float
        Unweighted r.m.s. acceleration per site (m/s^2).
    truncation_bound : dict of str to float or None
        Upper bound of the ``a_hw`` the harmonics left out would add, per site (m/s^2); None for a
        nonlinear absorber, whose response the linear transfer does not bound.
    input_power_w : float
        The mean power the force delivers (W).
    power_share : dict of str to float or None
        Each substructure's share of it (the model's substructures only); None where no power is delivered (a
        model without damping dissipates none in the steady state).

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> from avglove.core.tool import ToolParameters
    >>> from avglove.excitation import RotatingUnbalance
    >>> values = {**GEL_GLOVE.as_dict(), **ToolParameters(m_T=2.0, m_hd=0.2).values()}
    >>> r = tool_response(ToolConfiguration("bare"), values, RotatingUnbalance(1e-4, 100.0).harmonics())
    >>> r.a_hw["palm"] < r.a_hw["handle"], round(sum(r.power_share.values()), 12)
    (True, 1.0)
    """

    configuration: ToolConfiguration
    model: Model
    force: ForceHarmonics
    X: np.ndarray
    a_hw: dict[str, float]
    a_rms: dict[str, float]
    truncation_bound: dict[str, float | None]
    input_power_w: float
    power_share: dict[str, float]

    def acceleration(self, site: str) -> np.ndarray:
        """Complex acceleration amplitudes of a site at every harmonic (m/s^2), shape (K,)."""
        if site not in self.a_hw:
            raise AvgloveError(f"site = {site!r} is not allowed; allowed: {', '.join(self.a_hw)}")
        omega = 2 * np.pi * self.force.f_hz
        return -(omega**2) * self.X[:, self.model.index(SITES[site])]

    def A8(self, hours: float) -> float:
        """``A(8)`` (m/s^2) from the handle's ``a_hw`` for ``hours`` of trigger time a day."""
        return daily_exposure(self.a_hw["handle"], hours)

    def to_dict(self, hours: float) -> dict[str, Any]:
        """JSON-ready: ``a_hw_<site>``, ``a_rms_<site>``, ``A8``, the EU verdicts, ``harmonics``, power shares."""
        return {
            **{f"a_hw_{site}": value for site, value in self.a_hw.items()},
            **{f"a_rms_{site}": value for site, value in self.a_rms.items()},
            **exposure_verdict(self.a_hw["handle"], hours),
            "harmonics": self.force.n_harmonics,
            "truncated_force_rms_n": self.force.truncated_rms_n,
            "a_hw_truncation_bound": dict(self.truncation_bound),
            "input_power_w": self.input_power_w,
            "power_share": dict(self.power_share),
            "model": self.model.name,
        }

    def columns(self) -> dict[str, np.ndarray]:
        """Per harmonic: ``frequency_hz``, the force amplitude (N) and each site's acceleration amplitude (m/s^2)."""
        return {
            "frequency_hz": self.force.f_hz,
            "force_amplitude_n": np.abs(self.force.amplitude_n),
            **{f"a_{site}_amplitude_m_s2": np.abs(self.acceleration(site)) for site in self.a_hw},
        }


def _weighted_rms(f_hz: np.ndarray, amplitude: np.ndarray) -> np.ndarray:
    """``sqrt(sum_k |W_h(f_k) a_k|^2 / 2)`` over the last axis (harmonics) of acceleration amplitudes."""
    return np.sqrt(np.sum(np.abs(wh_weighting(f_hz) * amplitude) ** 2, axis=-1) / 2)


def _sites(model: Model) -> dict[str, str]:
    """The sites a tool model has (the handle; the palm and fingers where a hand holds it)."""
    return {site: dof for site, dof in SITES.items() if dof in model.dof_names or dof in model.outputs}


def _truncation_bounds(model: Model, system: Any, force: ForceHarmonics, blow_hz: float) -> dict[str, float]:
    """``F_rest sup_{f >= f_H + f_b} |W_h omega^2 X / F|`` per site (0 where nothing is left out)."""
    if force.truncated_rms_n == 0:
        return dict.fromkeys(_sites(model), 0.0)
    start = force.f_hz[-1] + blow_hz
    if start >= MAX_FREQUENCY_HZ:
        raise AvgloveError(
            f"the harmonics left out start at {start:g} Hz, above the {MAX_FREQUENCY_HZ:g} Hz the solver takes: "
            "keep fewer harmonics"
        )
    f_hz = np.geomspace(start, MAX_FREQUENCY_HZ, BOUND_GRID_POINTS)
    unit = harmonic_response(system, f_hz, force={"tool": 1.0}, check_singular=False)
    omega = 2 * np.pi * f_hz
    return {
        site: float(force.truncated_rms_n * np.max(np.abs(wh_weighting(f_hz) * omega**2 * unit.dof(dof))))
        for site, dof in _sites(model).items()
    }


def _balanced(model: Model, values: Mapping[str, Any], force: ForceHarmonics) -> np.ndarray:
    """The harmonics ``1 .. K`` of every DOF of a model with cubic springs under a periodic force (m)."""
    if model.free:
        raise AvgloveError(
            "a nonlinear absorber on a tool no hand holds (an axis without a hand-arm model): the free tool "
            "has no mean position to balance about; give that axis a hand or use tva or tva-inerter"
        )
    K = force.n_harmonics
    periodic = np.allclose(force.f_hz, force.f_hz[0] * np.arange(1, K + 1), rtol=1e-9, atol=0)
    if not periodic:
        raise AvgloveError(
            "a nonlinear absorber needs a periodic force (harmonics k f_1): measured tones at other "
            "frequencies are not balanced; use tva or tva-inerter"
        )
    if K > MAX_FORCED_HARMONIC:
        raise AvgloveError(
            f"harmonics = {K}: a nonlinear absorber is balanced with at most {MAX_FORCED_HARMONIC} harmonics"
        )
    F_h = np.concatenate([[force.mean_n], force.amplitude_n])
    return forced_balance(model, values, float(force.f_hz[0]), F_h, dof="tool").X_h[1:]


def tool_response(
    configuration: ToolConfiguration,
    values: Mapping[str, Any],
    force: ForceHarmonics,
    *,
    blow_hz: float | None = None,
) -> ToolResponse:
    """The response of one configuration to a force on the tool body, harmonic by harmonic.

    Parameters
    ----------
    configuration : ToolConfiguration
        How the tool is held.
    values : mapping
        Scalar values of every symbol the model reads: the hand-arm (and glove) parameters, the
        tool's (:meth:`~avglove.core.tool.ToolParameters.values`) and an absorber's.
    force : ForceHarmonics
        The operating force.
    blow_hz : float, optional
        The spacing of the harmonics left out (a pulse train's blow frequency); default: the first
        harmonic's frequency.

    Returns
    -------
    ToolResponse

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> from avglove.excitation import PulseTrain
    >>> values = tool_values(GEL_GLOVE.as_dict(), ToolParameters(m_T=5.0, m_hd=0.4, k_h=3e4, c_h=60.0))
    >>> blows = PulseTrain(blow_hz=40.0, peak_force_n=800.0, pulse_s=3e-3)
    >>> r = tool_response(ToolConfiguration("mount", mounted=True), values, blows.harmonics(200), blow_hz=40.0)
    >>> bool(r.truncation_bound["handle"] < 1e-4 * r.a_hw["handle"])
    True
    """
    model = configuration.model()
    system = model.assemble(values)
    if system.batch_shape != ():
        raise AvgloveError("tool_response needs one design (scalar parameter values)")
    if model.is_linear:
        X = harmonic_response(system, force.f_hz, force={"tool": force.amplitude_n}).X
        power = damper_power(values, force.f_hz, model, force_on="tool")  # per unit force, W per N^2
        weights = np.abs(force.amplitude_n) ** 2
        spacing = float(blow_hz) if blow_hz is not None else float(force.f_hz[0])
        bound: dict[str, float | None] = _truncation_bounds(model, system, force, spacing)
    else:
        X = _balanced(model, values, force)
        power = harmonic_power(model, values, force.f_hz, X, "tool", force.amplitude_n)  # W
        weights = np.ones(force.f_hz.size)
        bound = dict.fromkeys(_sites(model))  # the linear transfer bounds nothing for a nonlinear absorber
    omega = 2 * np.pi * force.f_hz
    a_hw, a_rms = {}, {}
    for site, dof in _sites(model).items():
        a = -(omega**2) * X[:, model.index(dof)]
        a_hw[site] = float(_weighted_rms(force.f_hz, a))
        a_rms[site] = float(np.sqrt(np.sum(np.abs(a) ** 2) / 2))
    supplied = float(np.sum(power.input[0] * weights))
    shares = {
        group: float(np.sum(part[0] * weights) / supplied) if supplied > 0 else None
        for group, symbols in tool_groups(configuration.hand).items()
        if (part := power.of(symbols)) is not None
    }
    return ToolResponse(
        configuration=configuration,
        model=model,
        force=force,
        X=X,
        a_hw=a_hw,
        a_rms=a_rms,
        truncation_bound=bound,
        input_power_w=supplied,
        power_share=shares,
    )


def treatment_effects(
    results: Mapping[str, ToolResponse], reference: str = "bare"
) -> dict[str, dict[str, float]]:
    """Each configuration's ``a_hw`` at every site against ``reference``'s: the relative change (-0.1: 10% lower).

    Parameters
    ----------
    results : mapping of str to ToolResponse
        The configurations' responses (:func:`compare_configurations`), ``reference`` among them.
    reference : str, default "bare"
        The configuration compared with.

    Returns
    -------
    dict
        ``{name: {"handle": r, "palm": r, "fingers": r}}`` for every configuration but ``reference``.

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> from avglove.core.tool import ToolParameters
    >>> from avglove.excitation import RotatingUnbalance
    >>> values = tool_values(GEL_GLOVE.as_dict(), ToolParameters(2.5, 0.3))
    >>> force = RotatingUnbalance(2e-4, 140.0).harmonics()
    >>> results = compare_configurations(treatments(glove=True, mounted=False, absorber=None), GEL_GLOVE.as_dict(),
    ...                                  ToolParameters(2.5, 0.3), force)
    >>> sorted(treatment_effects(results)["glove"])
    ['fingers', 'handle', 'palm']
    """
    if reference not in results:
        raise AvgloveError(f"reference = {reference!r} is not a configuration; allowed: {', '.join(results)}")
    base = results[reference].a_hw
    return {
        name: {site: r.a_hw[site] / base[site] - 1 for site in r.a_hw}
        for name, r in results.items()
        if name != reference
    }


def tool_values(
    hand: Mapping[str, Any], tool: ToolParameters, absorber: AbsorberParameters | None = None
) -> dict[str, Any]:
    """The values a tool model reads: the hand-arm and glove parameters, the tool's, an absorber's.

    Parameters
    ----------
    hand : mapping
        Hand-arm and glove parameters (e.g. :data:`~avglove.GEL_GLOVE` as a dict).
    tool : ToolParameters
    absorber : AbsorberParameters, optional

    Returns
    -------
    dict

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> sorted(tool_values(GEL_GLOVE.as_dict(), ToolParameters(2.0, 0.2)))[-3:]
    ['m_p', 'm_tf', 'm_tp']
    """
    return {**dict(hand), **tool.values(), **(absorber.as_dict() if absorber is not None else {})}


def compare_configurations(
    configurations: Sequence[ToolConfiguration],
    hand: Mapping[str, Any],
    tool: ToolParameters,
    force: ForceHarmonics,
    *,
    absorber: AbsorberParameters | None = None,
    blow_hz: float | None = None,
) -> dict[str, ToolResponse]:
    """:func:`tool_response` of each configuration, by name (a configuration with a mount needs ``tool.mounted``).

    Parameters
    ----------
    configurations : sequence of ToolConfiguration
        Distinct names.
    hand : mapping
        Hand-arm and glove parameters.
    tool : ToolParameters
        The tool (a finite ``k_h`` for configurations with a mount).
    force : ForceHarmonics
        The operating force.
    absorber : AbsorberParameters, optional
        For the configurations with an absorber.
    blow_hz : float, optional
        As for :func:`tool_response`.

    Returns
    -------
    dict of str to ToolResponse

    Examples
    --------
    >>> from avglove import GEL_GLOVE
    >>> from avglove.excitation import RotatingUnbalance
    >>> out = compare_configurations(
    ...     [ToolConfiguration("bare"), ToolConfiguration("glove", glove=True)],
    ...     GEL_GLOVE.as_dict(), ToolParameters(2.0, 0.2), RotatingUnbalance(1e-4, 100.0).harmonics())
    >>> sorted(out)
    ['bare', 'glove']
    """
    names = [c.name for c in configurations]
    if len(set(names)) != len(names):
        raise AvgloveError(f"configuration names repeat: {names}")
    out = {}
    for configuration in configurations:
        if configuration.mounted and not tool.mounted:
            raise AvgloveError(
                f"configuration {configuration.name!r} has a handle mount: give its stiffness k_h"
            )
        if configuration.absorber is not None and absorber is None:
            raise AvgloveError(f"configuration {configuration.name!r} has an absorber: give its parameters")
        values = tool_values(hand, tool, absorber if configuration.absorber else None)
        out[configuration.name] = tool_response(configuration, values, force, blow_hz=blow_hz)
    return out


def treatments(
    *, glove: bool, mounted: bool, absorber: str | None, absorber_on: str = "tool", hand: Any = None
) -> list[ToolConfiguration]:
    """The configurations a tool is compared in: bare; each treatment alone; all of them where two or more.

    Parameters
    ----------
    glove : bool
        Whether the gel glove is a treatment.
    mounted : bool
        Whether the handle's resilient mount is one.
    absorber : str or None
        The absorber's variant (``tva``, ...), or None.
    absorber_on : {"tool", "handle"}
        Where the absorber sits.
    hand : Hand, optional
        The hand holding the tool (default the thesis's).

    Returns
    -------
    list of ToolConfiguration
        ``bare``, then ``glove``, ``mount``, ``absorber`` (each alone, on the bare hand but the glove's) and
        ``combined`` where two or more apply.

    Examples
    --------
    >>> [c.name for c in treatments(glove=True, mounted=False, absorber="tva")]
    ['bare', 'glove', 'absorber', 'combined']
    """
    out = [ToolConfiguration("bare", hand=hand)]
    if glove:
        out.append(ToolConfiguration("glove", glove=True, hand=hand))
    if mounted:
        out.append(ToolConfiguration("mount", mounted=True, hand=hand))
    if absorber:
        out.append(ToolConfiguration("absorber", absorber=absorber, absorber_on=absorber_on, hand=hand))
    if glove + mounted + bool(absorber) >= 2:
        out.append(
            ToolConfiguration(
                "combined",
                glove=glove,
                mounted=mounted,
                absorber=absorber,
                absorber_on=absorber_on,
                hand=hand,
            )
        )
    return out


@dataclass(frozen=True)
class ExampleTool:
    """An illustrative tool (not a measured one): its values, its force and a day's trigger time.

    Attributes
    ----------
    name : str
        What it is.
    tool : ToolParameters
        Its body, handle and mount.
    force : PulseTrain or RotatingUnbalance
        Its operating force.
    hours : float
        Trigger time a day (h).
    harmonics : int
        Harmonics kept of a pulse train.
    absorber_ratio : float
        The mass ratio ``m_a / m_T`` of an absorber tuned to its first harmonic.

    Examples
    --------
    >>> PERCUSSIVE_TOOL.forcing().n_harmonics, ROTARY_TOOL.forcing().n_harmonics
    (200, 1)
    """

    name: str
    tool: ToolParameters
    force: Any
    hours: float
    harmonics: int = 200
    absorber_ratio: float = 0.1

    @property
    def description(self) -> str:
        """The tool in words, from its values."""
        t = self.tool
        return (
            f"{self.name}: a {t.m_T:g} kg body and a {t.m_hd:g} kg handle; {self.forcing().description}; "
            f"the resilient handle mount {t.k_h:g} N/m, {t.c_h:.3g} N s/m ({t.mount_hz:.3g} Hz on it)"
        )

    @property
    def blow_hz(self) -> float | None:
        """The spacing of a pulse train's harmonics; None for one tone."""
        return self.force.blow_hz if isinstance(self.force, PulseTrain) else None

    def forcing(self) -> ForceHarmonics:
        """The force's harmonics."""
        return self.force.harmonics(self.harmonics)

    def absorber(self, zeta: float = 0.1) -> AbsorberParameters:
        """A linear absorber on the tool body, tuned to the force's first harmonic."""
        return AbsorberParameters.tuned(
            self.tool.m_T, self.absorber_ratio, float(self.forcing().f_hz[0]), zeta
        )

    def configurations(self) -> list[ToolConfiguration]:
        """Bare hand, glove, mount and absorber alone, and all three together (:func:`treatments`)."""
        return treatments(glove=True, mounted=True, absorber="tva")


PERCUSSIVE_TOOL = ExampleTool(
    name="percussive tool",
    tool=ToolParameters(5.0, 0.4, 2.5e4, ToolParameters.mount_damping(2.5e4, 0.4, 0.1)),
    force=PulseTrain(blow_hz=40.0, peak_force_n=800.0, pulse_s=3e-3),
    hours=1.0,
)
"""A hammer-drill-like tool: a half-sine blow train on a 5 kg body, 1 h trigger time a day; its mount carries the
feed force (:data:`~avglove.studies.tool.design.FEED_FORCE_N`) within the deflection ``--optimize mount`` allows."""


ROTARY_TOOL = ExampleTool(
    name="rotary tool",
    tool=ToolParameters(2.5, 0.3, 5e4, ToolParameters.mount_damping(5e4, 0.3, 0.1)),
    force=RotatingUnbalance(unbalance_kg_m=2e-4, rotation_hz=140.0),
    hours=3.0,
)
"""A grinder-like tool: a rotating unbalance on a 2.5 kg body, 3 h trigger time a day."""
