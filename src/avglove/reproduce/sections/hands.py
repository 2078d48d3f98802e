"""Beyond the thesis: other hands. The thesis's hand against ISO 10068, the published hand-arm models and hands
fitted to the ISO mean, and which of the thesis's optimization conclusions hold on every one of them."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ...core.hands import Hand, hand_preset
from ...core.parameters import GEL_GLOVE, Parameters
from ...limits import HANDS
from ...metrics.impedance import ISO10068_SOURCE, driving_point, iso10068_range
from ...metrics.screening import SCREENING_CENTRES_HZ, screening_estimate
from ...metrics.transmissibility import transmissibility, weighted_transmissibility
from ...metrics.weighting import RANGES
from ...plotting import plot_impedance
from ...studies.fit import ImpedanceMeasurement, fit_hand
from ...thesis import table_set
from ..claims import quote
from ..context import Context, Section

NEEDS = ("optimization",)
"""The sections whose results this one reads (:func:`avglove.reproduce.reproduce` runs them first)."""

RUN_S = 30.0
"""Its time in a full run (s, one core, measured 2026-12-25): the two hands fitted to the ISO means most of it."""

FIGURES = ("fig_hands_z_h", "fig_hands_x_h")
"""The figures this section writes (``figures/<name>.png``, ``data/<name>.csv``)."""

FITTED = {"z_h": "thesis", "x_h": "dong2013-x"}
"""The ISO 10068 mean of each axis a hand is fitted to, and the preset whose topology it is fitted with."""

SETS = ("set1", "set2", "set3")
SEED = 1
"""The seed of the fitted hands' Sobol samples."""


def _fitted(axis: str, topology: str, candidates: int) -> Hand:
    """A hand of ``topology``'s topology fitted to the ISO mean of ``axis`` (all its parameters)."""
    reference = iso10068_range(axis)
    data = ImpedanceMeasurement(
        reference.frequency_hz,
        reference.modulus_mean,
        reference.phase_mean_deg,
        source=f"the ISO 10068 {axis} mean",
    )
    fit = fit_hand(data, topology, name=f"iso-{axis}-mean", axis=axis, candidates=candidates, rng=SEED)
    return fit.hand


def _objectives(hand: Hand, design: Parameters, range_name: str) -> tuple[float, float]:
    w = weighted_transmissibility(hand.values_for(design), range_name, **hand.on_wheel)
    return float(w.T_pw), float(w.T_fw)


def _impedance(s: Section, hands: Mapping[str, Hand]) -> dict[str, Any]:
    """Each hand against the ISO range of its axis: a figure per axis, a table, the thesis's hand's centres."""
    rows, checks = [], {}
    for axis in dict.fromkeys(hand.axis for hand in hands.values()):
        mine = {name: hand for name, hand in hands.items() if hand.axis == axis}
        if not mine:
            continue
        reference = iso10068_range(axis)
        results = {name: driving_point(hand) for name, hand in mine.items()}
        data: dict[str, Any] = {
            "frequency_hz": reference.frequency_hz,
            "iso_lower": reference.modulus_lower,
            "iso_mean": reference.modulus_mean,
            "iso_upper": reference.modulus_upper,
        }
        for name, r in results.items():
            data[f"{name} |Z| (N s/m)"] = r.modulus
            data[f"{name} phase (deg)"] = r.phase_deg
            check = r.check(axis)
            checks[name] = check.to_dict()
            outside = [row for row in checks[name]["centres"] if not row["modulus_inside"]]
            rows.append(
                [
                    name,
                    axis,
                    f"{checks[name]['modulus_inside']} of {checks[name]['n']}",
                    f"{checks[name]['phase_inside']} of {checks[name]['n']}",
                    ", ".join(f"{row['frequency_hz']:g} Hz ({row['modulus_excess']:+.0%})" for row in outside)
                    or "-",
                ]
            )
        s.figure(
            f"fig_hands_{axis}",
            plot_impedance(
                list(results.values()), reference, f"Driving-point impedance, {axis}, against ISO 10068"
            ),
            f"|Z| and the phase of Z = F/v of each hand of axis {axis}, the handle's motion prescribed and the skin "
            f"masses moving with it, against the ISO 10068:2012 range of {axis} (shaded) and its mean (dashed).",
            data,
        )
    s.record(
        {"iso_checks": {name: {k: v for k, v in c.items() if k != "centres"} for name, c in checks.items()}}
    )
    s.table(
        ["hand", "axis", "|Z| inside", "phase inside", "|Z| outside at (beyond the nearer limit)"],
        rows,
        caption="Each hand against the ISO 10068 range of its axis at the standard's one-third-octave centres; "
        "the hands fitted to the ISO means are fitted to every centre's mean modulus and phase.",
    )
    return checks


def _designs(runs: Mapping[str, Any], seed: int) -> dict[str, dict[str, Parameters]]:
    """Per range: the thesis's Sets 1-3, avglove's Sets 1-3 (seed ``seed``) and the gel glove."""
    out = {}
    for name in RANGES:
        gloves = {f"thesis {k[:3].title()} {k[-1]}": GEL_GLOVE.replace(**table_set(name, k)[0]) for k in SETS}
        gloves.update({f"avglove Set {k[-1]}": runs[name][seed].set_design(k) for k in SETS})
        gloves["gel glove"] = GEL_GLOVE
        out[name] = gloves
    return out


def _conclusions(
    s: Section, hands: Mapping[str, Hand], objectives: Mapping[tuple[str, str, str], Any]
) -> None:
    """The thesis's optimization conclusions, each decided on every hand."""
    tables = {"low": "Table 5.1", "medium": "Table 5.2", "high": "Table 5.3"}
    figures = {"low": "Fig. 5.5", "medium": "Fig. 5.6", "high": "Fig. 5.7"}

    def decide(figure: str, claim: str, thesis_text: str, judge: Any) -> None:
        """``judge(hand) -> (holds, evidence)`` on every hand, as one claim."""
        outcomes = {hand: judge(hand) for hand in hands}
        s.claims.add_across(figure, claim, outcomes, section="Sec. 5.2", thesis_text=thesis_text)

    def sets(hand: str, name: str) -> Any:
        pw, fw = zip(*(objectives[(hand, name, f"thesis Set {k}")] for k in "123"))
        evidence = "T_pw " + "/".join(f"{v:.4g}" for v in pw) + ", T_fw " + "/".join(f"{v:.4g}" for v in fw)
        return int(np.argmin(pw)) == 0 and int(np.argmin(fw)) == 2, evidence

    def against(name: str, other: str, both: bool) -> Any:
        def judge(hand: str) -> tuple[bool, str]:
            (pw2, fw2), (pw, fw) = objectives[(hand, name, "thesis Set 2")], objectives[(hand, name, other)]
            if both:
                return pw2 < pw and fw2 < fw, f"T_pw {pw2:.4g} vs {pw:.4g}, T_fw {fw2:.4g} vs {fw:.4g}"
            return fw2 < fw, f"T_fw {fw2:.4g} vs {fw:.4g}"

        return judge

    def k_4(hand: str) -> tuple[bool, str]:
        (pw2, fw2), (pw1, fw1) = (
            objectives[(hand, "low", "thesis Set 2")],
            objectives[(hand, "low", "k_4 of Set 1")],
        )
        return pw1 < pw2 and fw1 > fw2, f"T_pw {pw2:.4g} to {pw1:.4g}, T_fw {fw2:.4g} to {fw1:.4g}"

    for name in RANGES:
        decide(
            f"{tables[name]}, every hand",
            f"{name} range: the thesis's Set 1 gives the least T_pw and its Set 3 the least T_fw of its three sets",
            quote("tables_5_1_5_3_set_1_set_3"),
            lambda hand, name=name: sets(hand, name),
        )
    decide(
        "Fig. 5.5, every hand",
        "low range: the thesis's Set 2 attenuates more at the fingers than the gel glove",
        quote("fig_5_5_more_effective"),
        against("low", "gel glove", both=False),
    )
    decide(
        "Table 5.1, every hand",
        "low range: lowering k_4 from the thesis's Set 2 to its Set 1 value lowers T_pw and raises T_fw",
        quote("table_5_1_k_4"),
        k_4,
    )
    for name in ("medium", "high"):
        decide(
            f"{figures[name]}, every hand",
            f"{name} range: the thesis's Set 2 performs better than the gel glove (T_pw and T_fw)",
            quote("fig_5_6_better_than_gel"),
            against(name, "gel glove", both=True),
        )


def section(context: Context) -> Section:
    """The hands, their impedance against ISO 10068, every set on every hand, and the conclusions decided.

    Parameters
    ----------
    context : Context
        The run's folder and settings, and the sections run before this one.

    Returns
    -------
    Section
    """
    s = context.section("hands")
    optimization = context.results_of("optimization")
    runs, settings = optimization["runs"], optimization["settings"]
    hands: dict[str, Hand] = {name: hand_preset(name) for name in HANDS}
    for axis, topology in FITTED.items():
        fitted = _fitted(axis, topology, context.settings.hand_fit_candidates)
        hands[fitted.name] = fitted
    s.heading("Beyond the thesis: other hands, and ISO 10068")
    s.record(
        {
            "hands": {
                name: {"title": h.title, "citation": h.citation, "axis": h.axis} for name, h in hands.items()
            },
            "fitted": FITTED,
            "source": ISO10068_SOURCE,
            "hand_fit_candidates": context.settings.hand_fit_candidates,
            "seed": SEED,
        }
    )
    s.text(
        "Every number above rests on the thesis's hand. Here it stands beside the published hand-arm models of "
        "Dong and co-workers, each a preset of avglove with its citation ("
        + "; ".join(f"{name}: {h.title}" for name, h in hands.items() if name in HANDS[1:])
        + "), and beside hands fitted to the ISO 10068 mean of an axis ("
        + "; ".join(f"{axis}, the {topology} topology" for axis, topology in FITTED.items())
        + f", every parameter, {context.settings.hand_fit_candidates:,} Sobol candidates, seed {SEED}). Each is "
        "compared with the reference driving-point impedance of its axis (ISO 10068:2012, as transcribed: "
        f"{ISO10068_SOURCE}). On every hand the glove's layers sit between the skin and the handle as the "
        "thesis puts them on its own (Fig. 3.1b)."
    )
    checks = _impedance(s, hands)
    s.results["iso_checks"] = checks
    designs = _designs(runs, settings.seed)
    objectives: dict[tuple[str, str, str], tuple[float, float]] = {}
    for hand_name, hand in hands.items():
        for name, gloves in designs.items():
            for glove, design in gloves.items():
                objectives[(hand_name, name, glove)] = _objectives(hand, design, name)
        low2 = designs["low"]["thesis Set 2"]
        objectives[(hand_name, "low", "k_4 of Set 1")] = _objectives(
            hand, low2.replace(k_4=designs["low"]["thesis Set 1"].k_4), "low"
        )
    s.table(
        ["range", "glove", *hands],
        [
            [
                name,
                glove,
                *(
                    f"{objectives[(h, name, glove)][0]:.4g} / {objectives[(h, name, glove)][1]:.4g}"
                    for h in hands
                ),
            ]
            for name, gloves in designs.items()
            for glove in gloves
        ],
        caption="T_pw / T_fw of each glove over the range it was optimized for, on every hand: the thesis's Sets "
        f"1-3 (Tables 5.1-5.3), avglove's (seed {settings.seed}) and the gel glove of Table 4.1.",
    )
    screening = {}
    for hand_name, hand in hands.items():
        response = transmissibility(hand.values_for(GEL_GLOVE), SCREENING_CENTRES_HZ, **hand.on_wheel)
        screening[hand_name] = screening_estimate(None, response=response).weighted
    s.record({"screening": {h: (c.medium, c.high, c.passed) for h, c in screening.items()}})
    s.table(
        ["hand", "T_M", "T_H", "verdict"],
        [[h, c.medium, c.high, "pass" if c.passed else "fail"] for h, c in screening.items()],
        caption="The gel glove's ISO 10819 screening estimate (the thesis's weighted form) on every hand.",
    )
    s.results["screening"] = {h: c.passed for h, c in screening.items()}
    _conclusions(s, hands, objectives)
    s.results["conclusions"] = list(s.claims.claims)
    s.results["hands"] = list(hands)
    return s
