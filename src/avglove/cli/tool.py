"""``avglove tool``: a hand-held power tool driven by its own force, held bare, gloved, mounted, with an absorber."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ._axes import axes_given
from ._common import Command, or_default, refuse_with, table
from ._options import hand_and_parameters, output_folder, stop_settings, with_hand
from ._tool_force import force_from
from ._tool_options import DEFAULTS, add_arguments, parse_tasks
from ._tool_report import day, eu_value, run_axes, settings, verdicts

__all__ = ["COMMAND", "DEFAULTS"]

FINISHED = ("tool.json", "optimization/summary.json")


def _absorber(args: argparse.Namespace, force: Any) -> Any:
    """The absorber's parameters, tuned on the tool mass; None without ``--absorber``."""
    from ..core.absorber import AbsorberParameters

    variant = or_default(args, "absorber", DEFAULTS)
    if variant == "none":
        refuse_with(
            args,
            ("mass_ratio", "tuning_hz", "damping_ratio", "inertance_ratio", "k_nl"),
            "without --absorber",
        )
        if args.optimize != "absorber":
            refuse_with(args, ("absorber_on",), "without --absorber or --optimize absorber")
        return None
    if not variant.endswith("inerter"):
        refuse_with(args, ("inertance_ratio",), f"to --absorber {variant} (it has no inerter)")
    if not variant.startswith("nl"):
        refuse_with(args, ("k_nl",), f"to --absorber {variant} (it has no cubic spring)")
    m_T = or_default(args, "tool_mass", DEFAULTS)
    inertance = or_default(args, "inertance_ratio", DEFAULTS) * m_T if variant.endswith("inerter") else 0.0
    tuning = args.tuning_hz if args.tuning_hz is not None else float(force.f_hz[0])
    return AbsorberParameters.tuned(
        m_T,
        or_default(args, "mass_ratio", DEFAULTS),
        tuning,
        or_default(args, "damping_ratio", DEFAULTS),
        b_a=inertance,
        k_nl=or_default(args, "k_nl", DEFAULTS) if variant.startswith("nl") else 0.0,
    )


def run(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    import numpy as np

    from ..core.parameters import as_values
    from ..core.tool import ToolParameters
    from ..studies.tool import (
        SITES,
        compare_configurations,
        optimization_summary,
        treatment_effects,
        treatments,
    )

    tasks = parse_tasks(args.tasks)  # before any work: a bad --task is refused at once
    hand, params = hand_and_parameters(args)
    values = as_values(hand.values_for(params))
    out = output_folder(args)
    m_T, m_hd = or_default(args, "tool_mass", DEFAULTS), or_default(args, "handle_mass", DEFAULTS)
    if args.mount_stiffness is None:
        refuse_with(args, ("mount_damping_ratio",), "without --mount-stiffness")
        tool = ToolParameters(m_T=m_T, m_hd=m_hd)
    else:
        zeta = or_default(args, "mount_damping_ratio", DEFAULTS)
        c_h = ToolParameters.mount_damping(args.mount_stiffness, m_hd, zeta)
        tool = ToolParameters(m_T=m_T, m_hd=m_hd, k_h=args.mount_stiffness, c_h=c_h)
    forces, blow_hz = force_from(args)
    absorber = _absorber(args, next(iter(forces.values())))
    hours = or_default(args, "hours", DEFAULTS)
    variant = or_default(args, "absorber", DEFAULTS)
    if None not in forces or axes_given(args):
        if args.optimize is not None:
            raise AvgloveError(
                "--optimize designs for one axis: leave out --hand-x/-y/-z, --glove-axes, --force-axis, "
                "--rotation-axis and a force per axis"
            )
        data, text, columns = run_axes(args, hand, params, tool, forces, blow_hz, absorber, tasks)
        _warn_sag(tool, data)
        return _written(out, data, text, columns)
    force = forces[None]
    configurations = treatments(
        glove=or_default(args, "glove", DEFAULTS) == "gel",
        mounted=tool.mounted,
        absorber=None if variant == "none" else variant,
        absorber_on=or_default(args, "absorber_on", DEFAULTS),
        hand=hand,
    )
    results = compare_configurations(configurations, values, tool, force, absorber=absorber, blow_hz=blow_hz)
    optimization = _optimize(args, tool, force, params, out, hand)
    if optimization is not None:
        from ..studies.tool import tool_response

        problem, summary = optimization
        values = problem.design_values(summary["sets"]["set2"]["parameters"])
        results["optimized"] = tool_response(problem.configuration, values, force, blow_hz=blow_hz)
    data = {
        "configurations": {name: r.to_dict(hours) for name, r in results.items()},
        "settings": settings(
            args,
            tool,
            {
                "description": force.description,
                "excitation": or_default(args, "excitation", DEFAULTS),
                "harmonics": force.n_harmonics,
                "mean_n": force.mean_n,
                "rms_n": force.rms_n,
                "truncated_rms_n": force.truncated_rms_n,
            },
            absorber,
            "handle",
        ),
    }
    if optimization is not None:
        data["optimization"] = optimization_summary(*optimization)
    data["day"] = day(tasks, {name: r.a_hw["handle"] for name, r in results.items()}, hours)
    data["versus_bare"] = treatment_effects(results)
    _warn_sag(tool, data)
    rows = [
        [
            name,
            *(d[f"a_hw_{site}"] for site in SITES),
            d["A8"],
            eu_value(d),
        ]
        for name, d in data["configurations"].items()
    ]
    text = f"{force.description}; A(8) from the handle for {hours:g} h a day\n" + verdicts(
        data["versus_bare"]
    )
    text += table(
        ["configuration", *(f"a_hw {site} (m/s^2)" for site in SITES), "A(8) (m/s^2)", "EU value"], rows
    )
    columns = {"frequency_hz": force.f_hz, "force_amplitude_n": np.abs(force.amplitude_n)}
    for name, r in results.items():
        columns |= {f"{name}_a_{site}_amplitude_m_s2": np.abs(r.acceleration(site)) for site in SITES}
    return _written(out, *with_hand(hand, data, text), columns)


def _written(
    out: Any, data: dict[str, Any], text: str, columns: dict[str, Any]
) -> tuple[dict[str, Any], str]:
    """Write ``tool.csv`` (``columns``) and ``tool.json`` (``data``) into ``out``, if given; the output."""
    if out is not None:
        import json

        from ..files import atomic_write_text
        from ..results import write_csv

        write_csv(columns, out / "tool.csv")
        atomic_write_text(out / "tool.json", json.dumps(data, indent=2, allow_nan=False) + "\n")
    return data, text


def _warn_sag(tool: Any, data: dict[str, Any]) -> None:
    """Record the mount's sag under the feed force in the settings; warn where it is more than allowed."""
    from ..studies.tool import mount_sag

    sag = mount_sag(tool)
    if sag is None:
        return
    data["settings"]["mount_sag"] = sag
    if not sag["admissible"]:
        import sys

        print(
            f"avglove tool: warning: --mount-stiffness {tool.k_h:g} N/m lets the handle sink {sag['sag_mm']:.3g} mm "
            f"under a {sag['feed_force_n']:g} N feed force, more than the {sag['max_deflection_mm']:g} mm "
            f"--optimize mount allows (at least {sag['least_stiffness_n_per_m']:g} N/m)",
            file=sys.stderr,
        )


def _optimize(
    args: argparse.Namespace, tool: Any, force: Any, params: Any, out: Any, hand: Any = None
) -> tuple[Any, dict] | None:
    """Run ``--optimize`` (resumable in ``out/optimization``); None without it."""
    from ..optimize.settings import OptimizationSettings
    from ..progress import Progress
    from ..studies.tool import ToolProblem, optimize_tool

    if args.optimize is None:
        refuse_with(
            args,
            (
                "optimize_glove",
                "pop",
                "generations",
                "seed",
                "stop_tolerance",
                "stop_window",
                "feed_force_n",
                "max_deflection_mm",
                "resume",
            ),
            "without --optimize",
        )
        return None
    if args.optimize != "mount":
        refuse_with(
            args, ("feed_force_n", "max_deflection_mm"), f"to --optimize {args.optimize} (it is for mount)"
        )
    if args.optimize_glove and or_default(args, "glove", DEFAULTS) == "none":
        raise AvgloveError("--optimize-glove does not apply with --glove none")
    if args.resume and out is None:
        raise AvgloveError("--resume needs --out: the folder of the run to continue")
    from ..studies.tool import MOUNT_BOUNDS

    feed, deflection = (
        or_default(args, "feed_force_n", DEFAULTS),
        or_default(args, "max_deflection_mm", DEFAULTS),
    )
    if args.optimize == "mount" and feed / (deflection / 1e3) >= MOUNT_BOUNDS["k_h"][1]:
        raise AvgloveError(
            f"--feed-force-n {feed:g} with --max-deflection-mm {deflection:g} is not allowed: it needs a mount "
            f"stiffer than {MOUNT_BOUNDS['k_h'][1]:g} N/m, the stiffest designed; give a smaller force or allow "
            "more deflection"
        )
    problem = ToolProblem(
        tool,
        force,
        design=args.optimize,
        glove=args.optimize_glove,
        absorber_on=or_default(args, "absorber_on", DEFAULTS),
        base=params,
        name="optimized",
        feed_force_n=or_default(args, "feed_force_n", DEFAULTS),
        max_deflection_m=or_default(args, "max_deflection_mm", DEFAULTS) / 1e3,
        hand=hand,
    )
    settings = OptimizationSettings(
        pop_size=or_default(args, "pop", DEFAULTS),
        n_generations=or_default(args, "generations", DEFAULTS),
        seed=or_default(args, "seed", DEFAULTS),
        **stop_settings(args),
    )
    bar = Progress(settings.n_generations, "optimize", "generations", enabled=False if args.quiet else None)
    try:
        summary, _ = optimize_tool(
            problem,
            settings,
            None if out is None else out / "optimization",
            resume=args.resume,
            on_generation=lambda g, n: bar.update(g),
        )
    finally:
        bar.close()
    return problem, summary


COMMAND = Command(
    "tool",
    "a hand-held power tool driven by its own force: bare hand, glove, resilient handle, absorber",
    "The W_h-weighted acceleration a_hw (ISO 5349-1) at the handle, the palm and the fingers, the daily "
    "exposure A(8) from the handle's value against the EU action and limit values, and the share of the "
    "input power each substructure dissipates, for a tool body driven by a percussive pulse train, a "
    "rotating unbalance or measured force tones, held bare, gloved, on a resilient handle mount or with a "
    "tuned absorber (linear, or nonlinear by harmonic balance), side by side.",
    add_arguments,
    run,
    FINISHED,
)
"""The ``avglove tool`` command: its options and what it runs."""
