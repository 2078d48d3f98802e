"""``avglove export state-space|fmu``: a model for another tool, as a state-space system or an FMU."""

from __future__ import annotations

import argparse
from typing import Any

from ..errors import AvgloveError
from ._common import Command, choice, or_default, real, refuse_with, table
from ._options import (
    add_hand_option,
    add_parameter_options,
    add_report_options,
    hand_and_parameters,
    output_file,
    with_hand,
)

__all__ = ["STATE_SPACE", "FMU"]

DEFAULTS = {
    "system": "wheel",
    "glove": "gel",
    "tool_mass": 5.0,
    "handle_mass": 0.3,
    "mount_damping_ratio": 0.1,
    "mass_ratio": 0.1,
    "damping_ratio": 0.1,
    "inertance_ratio": 0.05,
}

_TOOL = ("tool_mass", "handle_mass", "mount_stiffness", "mount_damping_ratio")
_ABSORBER = ("mass_ratio", "tuning_hz", "damping_ratio", "inertance_ratio")


def _names(text: str) -> tuple[str, ...]:
    items = tuple(item.strip() for item in text.split(","))
    if not all(items):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed: names separated by commas, none empty")
    return items


def _add_arguments(parser: argparse.ArgumentParser, suffixes: tuple[str, ...], what: str) -> None:
    from ..limits import EXPORT_IO as DEFAULT_IO
    from ..limits import EXPORT_SYSTEMS as SYSTEMS
    from ..limits import LINEAR_ABSORBERS

    parser.add_argument(
        "--out",
        dest="out_file",  # a file, not a run's folder (no folder lock)
        required=True,
        metavar="PATH",
        help=f"the file written ({what}; {' or '.join(suffixes)})",
    )
    parser.add_argument(
        "--overwrite", action="store_true", help="replace an existing --out (default: refuse)"
    )
    parser.add_argument(
        "--system",
        type=choice(*SYSTEMS),
        metavar="SYSTEM",
        help="wheel (the hand on the steering wheel, base-excited), hand (the hand alone at its driving point) "
        "or tool (the hand holding a force-driven tool) (default: wheel)",
    )
    parser.add_argument(
        "--glove",
        type=choice("gel", "none"),
        metavar="GLOVE",
        help="gel: the gloved hand (the gel glove of Table 4.1 with --set/--config); none: the bare hand "
        "(default: gel; the hand alone has none)",
    )
    parser.add_argument(
        "--input",
        dest="inputs",
        type=_names,
        metavar="NAMES",
        help="the inputs, comma-separated: one of base_displacement, base_velocity, base_acceleration and any "
        "force:DOF (a DOF or output, e.g. force:tool) (default: "
        + "; ".join(f"{k}: {','.join(v[0])}" for k, v in DEFAULT_IO.items())
        + ")",
    )
    parser.add_argument(
        "--output",
        dest="outputs",
        type=_names,
        metavar="NAMES",
        help="the outputs, comma-separated: displacement:NAME, velocity:NAME, acceleration:NAME (a DOF or an "
        "output: palm, finger, handle ...) or base_force (default: "
        + "; ".join(f"{k}: {','.join(v[1])}" for k, v in DEFAULT_IO.items())
        + ")",
    )
    tool = "with --system tool: "
    for name, kind, metavar, text, default in (
        ("--tool-mass", real(0.1, 100, unit="kg"), "KG", f"{tool}tool body mass m_T in kg, 0.1 to 100", None),
        ("--handle-mass", real(0.01, 20, unit="kg"), "KG", f"{tool}handle mass m_hd in kg, 0.01 to 20", None),
        (
            "--mount-stiffness",
            real(100, 1e8, unit="N/m"),
            "K",
            f"{tool}stiffness k_h of a resilient handle mount in N/m, 100 to 1e+08",
            "none, bolted",
        ),
        (
            "--mount-damping-ratio",
            real(0, 2),
            "ZETA",
            f"{tool}the mount's damping ratio for the handle mass, 0 to 2",
            None,
        ),
        (
            "--absorber",
            choice(*LINEAR_ABSORBERS),
            "VARIANT",
            "a linear absorber on the handle (wheel) or the tool body (tool): tva or tva-inerter, tuned with --tuning-hz",
            "none",
        ),
        ("--mass-ratio", real(0.001, 1), "MU", "absorber mass / its host's, 0.001 to 1", None),
        (
            "--tuning-hz",
            real(0.5, 5000, unit="Hz"),
            "HZ",
            "the absorber's tuning in Hz, 0.5 to 5000",
            "none; required with --absorber",
        ),
        ("--damping-ratio", real(0.001, 1), "ZETA", "the absorber's damping ratio, 0.001 to 1", None),
        ("--inertance-ratio", real(0, 1), "R", "tva-inerter: inertance / absorber host mass, 0 to 1", None),
    ):
        shown = default if default is not None else f"{DEFAULTS[name[2:].replace('-', '_')]:g}"
        parser.add_argument(name, type=kind, metavar=metavar, help=f"{text} (default: {shown})")
    add_hand_option(parser)
    add_parameter_options(parser)
    add_report_options(parser)


def exported(args: argparse.Namespace) -> Any:
    """The model the options name (:func:`avglove.studies.export.exported_system`)."""
    from ..core.absorber import AbsorberParameters
    from ..core.tool import ToolParameters
    from ..studies.export import exported_system

    system = or_default(args, "system", DEFAULTS)
    if system != "tool":
        refuse_with(args, _TOOL, f"to --system {system} (it is for tool)")
    if system == "hand":
        refuse_with(args, ("glove",), "to --system hand (the hand alone wears no glove)")
    if args.absorber is None:
        refuse_with(args, _ABSORBER, "without --absorber")
    elif args.tuning_hz is None:
        raise AvgloveError(f"--absorber {args.absorber} needs --tuning-hz")
    if args.absorber == "tva":
        refuse_with(args, ("inertance_ratio",), "to --absorber tva (it has no inerter)")
    hand, params = hand_and_parameters(args)
    tool = None
    if system == "tool":
        m_hd = or_default(args, "handle_mass", DEFAULTS)
        if args.mount_stiffness is None:
            refuse_with(args, ("mount_damping_ratio",), "without --mount-stiffness")
            tool = ToolParameters(or_default(args, "tool_mass", DEFAULTS), m_hd)
        else:
            c_h = ToolParameters.mount_damping(
                args.mount_stiffness, m_hd, or_default(args, "mount_damping_ratio", DEFAULTS)
            )
            tool = ToolParameters(
                or_default(args, "tool_mass", DEFAULTS), m_hd, args.mount_stiffness, float(c_h)
            )
    absorber = None
    if args.absorber is not None:
        from ..core.parameters import as_values

        host = tool.m_T if tool is not None else float(as_values(hand.values_for(params))["m_H"])
        ratio = or_default(args, "inertance_ratio", DEFAULTS) if args.absorber == "tva-inerter" else 0.0
        absorber = AbsorberParameters.tuned(
            host,
            or_default(args, "mass_ratio", DEFAULTS),
            args.tuning_hz,
            or_default(args, "damping_ratio", DEFAULTS),
            b_a=ratio * host,
        )
    return hand, exported_system(
        hand,
        params,
        system=system,
        glove=or_default(args, "glove", DEFAULTS) == "gel",
        tool=tool,
        absorber=args.absorber,
        absorber_parameters=absorber,
    )


def _modes(A: Any) -> list[dict[str, float]]:
    """The system's modes from the eigenvalues of ``A``: frequency (Hz) and damping ratio, lowest first."""
    import numpy as np

    poles = np.linalg.eigvals(A)
    poles = poles[(poles.imag > 0) & (np.abs(poles) > 1e-9)]
    return [
        {"frequency_hz": float(abs(p) / (2 * np.pi)), "damping_ratio": float(-p.real / abs(p))}
        for p in sorted(poles, key=abs)
    ]


def run_state_space(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from ..studies.export import export_state_space

    target = output_file(args, "out_file", "--out", (".json", ".npz"))
    hand, system = exported(args)
    ss = export_state_space(system, args.inputs, args.outputs)
    ss.save(target)
    modes = _modes(ss.A)
    data = {
        "file": str(target),
        "model": ss.name,
        "states": list(ss.states),
        "inputs": list(ss.inputs),
        "outputs": list(ss.outputs),
        "modes": modes,
    }
    text = (
        f"{ss.name}: {len(ss.states)} states, inputs {', '.join(ss.inputs)}; outputs {', '.join(ss.outputs)}\n"
        + table(
            ["mode", "frequency (Hz)", "damping ratio"],
            [[i + 1, m["frequency_hz"], m["damping_ratio"]] for i, m in enumerate(modes)],
        )
        + f"\nwritten to {target}"
    )
    return with_hand(hand, data, text)


STATE_SPACE = Command(
    "state-space",
    "the model as a continuous state-space system (A, B, C, D with names and units), JSON or npz",
    "Write any assembled linear model (the hand on the steering wheel, the hand alone, the hand on a tool; "
    "gloved or bare; a linear absorber) as x' = A x + B u, y = C x + D u with named inputs (base motion or "
    "forces) and outputs (motion of any mass, the base's force), in SI units, for python-control, scipy, "
    "MATLAB or Simulink.",
    lambda parser: _add_arguments(parser, (".json", ".npz"), "the state space"),
    run_state_space,
)
"""The ``avglove export state-space`` command."""


def _add_fmu_arguments(parser: argparse.ArgumentParser) -> None:
    _add_arguments(parser, (".fmu",), "the FMU; its name, as a C identifier, is the model identifier")
    parser.add_argument(
        "--compile",
        action="store_true",
        help="also build the binary for this platform with FMPy (pip install 'avglove[fmi]'), CMake and the C "
        "compiler on PATH (default: a source FMU, which an importer compiles)",
    )


def run_fmu(args: argparse.Namespace) -> tuple[dict[str, Any], str]:
    from ..studies.fmu import compile_fmu, fmu_variables, write_fmu

    target = output_file(args, "out_file", "--out", (".fmu",))
    hand, system = exported(args)
    variables = fmu_variables(system, args.inputs, args.outputs)
    write_fmu(system, target, args.inputs, args.outputs)
    if args.compile:
        compile_fmu(target)
    data = {
        "file": str(target),
        "model": system.model.name,
        "fmi_version": "2.0",
        "interfaces": ["ModelExchange", "CoSimulation"],
        "parameters": {
            name: {"start": value, "unit": unit} for name, (value, unit) in variables.parameters.items()
        },
        "inputs": [name for name, _ in variables.inputs],
        "outputs": [name for name, _ in variables.outputs],
        "states": len(variables.states),
        "compiled": bool(args.compile),
    }
    text = (
        f"{system.model.name}: an FMI 2.0 FMU (Model Exchange and Co-Simulation), {len(variables.parameters)} "
        f"parameters, inputs {', '.join(data['inputs'])}; outputs {', '.join(data['outputs'])}\n"
        f"written to {target} ({'with the binary for this platform' if args.compile else 'C sources: the importer compiles them, or give --compile'})"
    )
    return with_hand(hand, data, text)


FMU = Command(
    "fmu",
    "the model as an FMI 2.0 FMU (Model Exchange and Co-Simulation), C sources, for Simulink, Modelica tools, FMPy",
    "Write a linear model (as export state-space chooses it) as a Functional Mock-up Unit whose parameters are the "
    "model's own (names, SI units, avglove's values as start values), its input the base acceleration (or forces "
    "on named masses) and its outputs the motion of any mass or the base's force; --compile builds it with FMPy.",
    _add_fmu_arguments,
    run_fmu,
)
"""The ``avglove export fmu`` command."""
