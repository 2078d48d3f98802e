"""A model as a Functional Mock-up Unit: an FMI 2.0 source FMU (Model Exchange and Co-Simulation) in C.

The FMU's parameters are the model's own symbols (``m_p``, ``k_1``, ``c_g3`` ...), named, with their SI
units and avglove's values as start values; its inputs are the base acceleration (the base-excited
systems) and forces on named masses, its outputs the motion of any mass and the base's force, as
:func:`avglove.core.state_space.state_space` names them. The C code assembles ``M``, ``C``, ``K`` and the
base vectors from the parameters as :meth:`avglove.core.model.Model.assemble` does (each entry a sum of
parameters with integer signs, found from the model and checked against it), inverts ``M`` once they are
fixed, and integrates ``M q'' + C q' + K q = m_b a + c_b z' + k_b z + sum F e`` (Model Exchange: the
importer's solver; Co-Simulation: classical Runge-Kutta steps of at most :data:`CS_STEP_S`, the inputs
linear over a step where their derivatives are set). A cubic spring has no such form: a nonlinear absorber
is not exported. :func:`compile_fmu` builds the platform binary with FMPy (and CMake with a C compiler).
"""

from __future__ import annotations

import contextlib
import io
import uuid
import zipfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np

from .._version import __version__
from ..core.state_space import identifier
from ..errors import AvgloveError
from .export import DEFAULT_IO, ExportedSystem

__all__ = ["CS_STEP_S", "FmuVariables", "fmu_variables", "write_fmu", "compile_fmu"]

CS_STEP_S = 1e-5
"""The longest Runge-Kutta step (s) of the Co-Simulation interface within a communication step."""

_UNITS = {
    "kg": {"kg": 1},
    "N/m": {"kg": 1, "s": -2},
    "N.s/m": {"kg": 1, "s": -1},
    "m": {"m": 1},
    "m/s": {"m": 1, "s": -1},
    "m/s2": {"m": 1, "s": -2},
    "N": {"kg": 1, "m": 1, "s": -2},
}
_MATRIX_UNITS = {"M": "kg", "C": "N.s/m", "K": "N/m"}
_NOMINAL = {"m": 1e-6, "m/s": 1e-3}


def _identifier(text: str) -> str:
    """A C identifier (:func:`~avglove.core.state_space.identifier`) without leading or trailing underscores."""
    return identifier(text).strip("_") or "avglove"


class FmuVariables:
    """The FMU's variables: parameters, inputs, outputs, states and their derivatives, with value references.

    Parameters
    ----------
    exported : ExportedSystem
        The model and its values.
    inputs, outputs : sequence of str
        As :func:`~avglove.core.state_space.state_space` names them (the base's motion as ``base_acceleration``).

    Attributes
    ----------
    parameters : dict of str to (float, str)
        Each symbol's start value and unit.
    inputs, outputs : list of (str, str)
        The state-space names (``base_acceleration``, ``force:tool``; ``acceleration:palm`` ...) and units.
    dofs : tuple of str
        The model's DOFs (its states are their displacements and velocities, then the base's).
    base : bool
        Whether the base acceleration is an input (the base's displacement and velocity are states).
    coefficients : dict
        ``{"M" | "C" | "K": (n, n, P)``, ``"m_base" | "c_base" | "k_base": (n, P)}``: the integer coefficient
        of each parameter in each entry.

    Examples
    --------
    >>> from avglove.studies.export import exported_system
    >>> v = FmuVariables(exported_system(), ["base_acceleration"], ["acceleration:palm"])
    >>> v.parameters["m_p"][1], v.outputs
    ('kg', [('acceleration:palm', 'm/s2')])
    """

    def __init__(self, exported: ExportedSystem, inputs: Sequence[str], outputs: Sequence[str]) -> None:
        model = exported.model
        if not model.is_linear:
            raise AvgloveError(f"model {model.name!r} is not linear (a cubic spring): it has no FMU here")
        base = [name for name in inputs if name.startswith("base_")]
        if base and base != ["base_acceleration"]:
            raise AvgloveError(
                f"input {base[0]!r}: the FMU takes the base's motion as base_acceleration (a base_displacement "
                "or base_velocity input is in the state space, avglove export state-space)"
            )
        # the state space checks the names (and that each output is proper)
        exported.model.state_space(exported.values, list(inputs), list(outputs))
        self.dofs = model.dof_names
        self.base = bool(base)
        units = _symbol_units(model)
        self.parameters = {s: (float(exported.values[s]), units[s]) for s in sorted(model.symbols)}
        ordered = base + [name for name in inputs if not name.startswith("base_")]  # the base's input first
        self.inputs = [(name, "m/s2" if name == "base_acceleration" else "N") for name in ordered]
        self.outputs = [(name, _output_unit(name)) for name in outputs]
        self.force_dofs = [
            model.index(name.removeprefix("force:")) for name in ordered if name.startswith("force:")
        ]
        self.output_rows = [
            ("base_force", -1)
            if name == "base_force"
            else (name.partition(":")[0], model.index(name.partition(":")[2]))
            for name in outputs
        ]
        self.coefficients = _coefficients(exported)

    @property
    def n(self) -> int:
        return len(self.dofs)

    @property
    def states(self) -> list[tuple[str, str]]:
        """The continuous states and their units."""
        out = [(f"displacement_{d}", "m") for d in self.dofs] + [(f"velocity_{d}", "m/s") for d in self.dofs]
        return out + ([("base_displacement", "m"), ("base_velocity", "m/s")] if self.base else [])


def fmu_variables(
    exported: ExportedSystem, inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None
) -> FmuVariables:
    """The variables of the FMU of ``exported`` (its :data:`~avglove.studies.export.DEFAULT_IO` by default).

    Parameters
    ----------
    exported : ExportedSystem
        The model and its values.
    inputs, outputs : sequence of str, optional
        Its inputs and outputs.

    Returns
    -------
    FmuVariables

    Examples
    --------
    >>> from avglove.studies.export import exported_system
    >>> v = fmu_variables(exported_system())
    >>> len(v.parameters) == len(exported_system().model.symbols), v.inputs, len(v.states)
    (True, [('base_acceleration', 'm/s2')], 14)
    """
    default_in, default_out = DEFAULT_IO[exported.system]
    return FmuVariables(exported, list(inputs or default_in), list(outputs or default_out))


def _output_unit(name: str) -> str:
    from ..core.state_space import OUTPUT_KINDS

    return "N" if name == "base_force" else OUTPUT_KINDS[name.partition(":")[0]]


def _symbol_units(model: Any) -> dict[str, str]:
    """Each symbol's unit from where the model uses it: a DOF's mass, a link's K, C or M (an inertance)."""
    units = {s: "kg" for d in model.dofs for s in d.mass}
    for link in model.links:
        for matrix, symbols in link.coefficients().items():
            units |= {s: _MATRIX_UNITS[matrix] for s in symbols}
    return units


def _coefficients(exported: ExportedSystem) -> dict[str, np.ndarray]:
    """The integer coefficient of each parameter in each entry of M, C, K and the base vectors, checked."""
    model, values = exported.model, dict(exported.values)
    names = sorted(model.symbols)
    keys = ("M", "C", "K", "m_base", "c_base", "k_base")
    nominal = model.assemble(values)
    parts = {key: [] for key in keys}
    for name in names:
        bumped = model.assemble({**values, name: values[name] + 1.0})
        for key in keys:
            parts[key].append(np.rint(getattr(bumped, key) - getattr(nominal, key)))
    out = {key: np.stack(parts[key], axis=-1) for key in keys}
    p = np.array([values[name] for name in names])
    for key in keys:  # the model is linear in its symbols: the coefficients give back its matrices
        rebuilt = out[key] @ p
        if not np.allclose(rebuilt, getattr(nominal, key), rtol=1e-12, atol=0):
            raise AvgloveError(
                f"model {model.name!r}: {key} is not a sum of its parameters"
            )  # pragma: no cover
    return out


def _sum(coefficients: np.ndarray) -> str:
    terms = [
        ("+ " if c > 0 else "- ") + (f"{abs(int(c))} * " if abs(c) != 1 else "") + f"P[{k}]"
        for k, c in enumerate(coefficients)
        if c != 0
    ]
    return " ".join(terms).removeprefix("+ ") if terms else "0.0"


def _c_source(v: FmuVariables, identifier: str, guid: str) -> str:
    n, c = v.n, v.coefficients
    assemble = []
    for key, short in (("M", "M"), ("C", "C"), ("K", "K")):
        for i in range(n):
            for j in range(n):
                if np.any(c[key][i, j]):
                    assemble.append(f"    m->{short}[{i}][{j}] = {_sum(c[key][i, j])};")
    for key, short in (("m_base", "mb"), ("c_base", "cb"), ("k_base", "kb")):
        for i in range(n):
            if np.any(c[key][i]):
                assemble.append(f"    m->{short}[{i}] = {_sum(c[key][i])};")
    forces = "\n".join(f"    rhs[{dof}] += U[{k + int(v.base)}];" for k, dof in enumerate(v.force_dofs))
    outputs = []
    for k, (kind, i) in enumerate(v.output_rows):
        if kind == "base_force":
            expr = "base_force(m, x, acc)"
        else:
            expr = {"displacement": f"x[{i}]", "velocity": f"x[{n + i}]", "acceleration": f"acc[{i}]"}[kind]
        outputs.append(f"    y[{k}] = {expr};")
    counts = {
        "NP": len(v.parameters),
        "NU": len(v.inputs),
        "NY": len(v.outputs),
        "NX": len(v.states),
        "N": n,
        "BASE": int(v.base),
    }
    defines = "\n".join(f"#define {key} {value}" for key, value in counts.items())
    starts = ", ".join(repr(value) for value, _ in v.parameters.values())
    nominals = ", ".join(repr(_NOMINAL[unit]) for _, unit in v.states)
    return (
        _C_TEMPLATE.replace("@DEFINES@", defines)
        .replace("@GUID@", guid)
        .replace("@IDENTIFIER@", identifier)
        .replace("@STARTS@", starts)
        .replace("@NOMINALS@", nominals)
        .replace("@ASSEMBLE@", "\n".join(assemble))
        .replace("@FORCES@", forces)
        .replace("@OUTPUTS@", "\n".join(outputs))
        .replace("@CS_STEP@", repr(CS_STEP_S))
    )


def _model_description(v: FmuVariables, identifier: str, guid: str, name: str) -> str:
    rows: list[str] = []
    index = 0

    def variable(name: str, vr: int, attributes: str, real: str, description: str = "") -> int:
        nonlocal index
        index += 1
        words = f" description={quoteattr(description)}" if description else ""
        rows.append(
            f'    <ScalarVariable name={quoteattr(name)} valueReference="{vr}"{words} {attributes}>\n'
            f"      <Real {real}/>\n    </ScalarVariable>"
        )
        return index

    vr = 0
    for symbol, (value, unit) in v.parameters.items():
        variable(
            symbol,
            vr,
            'causality="parameter" variability="fixed" initial="exact"',
            f'unit="{unit}" start="{value!r}"',
            "avglove parameter",
        )
        vr += 1
    for name, unit in v.inputs:
        variable(
            _identifier(name),
            vr,
            'causality="input" variability="continuous"',
            f'unit="{unit}" start="0.0"',
            name,
        )
        vr += 1
    outputs = []
    for name, unit in v.outputs:
        outputs.append(
            variable(
                _identifier(name),
                vr,
                'causality="output" variability="continuous" initial="calculated"',
                f'unit="{unit}"',
                name,
            )
        )
        vr += 1
    states = []
    for name, unit in v.states:
        states.append(
            variable(
                name,
                vr,
                'causality="local" variability="continuous" initial="exact"',
                f'unit="{unit}" start="0.0"',
            )
        )
        vr += 1
    derivatives = []
    for (name, unit), state in zip(v.states, states, strict=True):
        rate = {"m": "m/s", "m/s": "m/s2"}[unit]
        derivatives.append(
            variable(
                f"der({name})",
                vr,
                'causality="local" variability="continuous" initial="calculated"',
                f'unit="{rate}" derivative="{state}"',
            )
        )
        vr += 1
    units = "\n".join(
        f'    <Unit name="{unit}"><BaseUnit {" ".join(f"{k}={chr(34)}{e}{chr(34)}" for k, e in base.items())}/></Unit>'
        for unit, base in _UNITS.items()
    )

    def unknowns(indices: list[int]) -> str:
        return "\n".join(f'      <Unknown index="{i}"/>' for i in indices)

    sources = f'      <SourceFiles>\n        <File name="{identifier}.c"/>\n      </SourceFiles>'
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName={quoteattr(name)} guid="{guid}"
  description={quoteattr(f"avglove: {name}, linear, SI units")} generationTool="avglove {__version__}"
  variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="{identifier}" canNotUseMemoryManagementFunctions="true">
{sources}
  </ModelExchange>
  <CoSimulation modelIdentifier="{identifier}" canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true" canNotUseMemoryManagementFunctions="true">
{sources}
  </CoSimulation>
  <UnitDefinitions>
{units}
  </UnitDefinitions>
  <DefaultExperiment startTime="0.0" stopTime="2.0" tolerance="1e-08"/>
  <ModelVariables>
{chr(10).join(rows)}
  </ModelVariables>
  <ModelStructure>
    <Outputs>
{unknowns(outputs)}
    </Outputs>
    <Derivatives>
{unknowns(derivatives)}
    </Derivatives>
    <InitialUnknowns>
{unknowns(outputs + derivatives)}
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""


def write_fmu(
    exported: ExportedSystem,
    path: str | Path,
    inputs: Sequence[str] | None = None,
    outputs: Sequence[str] | None = None,
) -> Path:
    """Write the source FMU of ``exported`` (``modelDescription.xml`` and ``sources/ID.c``), atomically.

    Parameters
    ----------
    exported : ExportedSystem
        The model and its values (:func:`~avglove.studies.export.exported_system`).
    path : path
        The ``.fmu`` file; its stem (as a C identifier) is the model identifier.
    inputs, outputs : sequence of str, optional
        As :func:`~avglove.core.state_space.state_space` names them; the base's motion as
        ``base_acceleration`` (default: the system's :data:`~avglove.studies.export.DEFAULT_IO`).

    Returns
    -------
    Path

    Examples
    --------
    >>> import tempfile, zipfile
    >>> from avglove.studies.export import exported_system
    >>> fmu = write_fmu(exported_system(), Path(tempfile.mkdtemp()) / "wheel.fmu")
    >>> sorted(zipfile.ZipFile(fmu).namelist())
    ['modelDescription.xml', 'sources/wheel.c']
    """
    from ..files import atomic_write_bytes

    target = Path(path)
    identifier = _identifier(target.stem)
    if identifier[0].isdigit():
        identifier = f"m_{identifier}"
    v = fmu_variables(exported, inputs, outputs)
    guid = (
        "{"
        + str(
            uuid.uuid5(
                uuid.NAMESPACE_URL, f"avglove:{exported.model.name}:{v.parameters}:{v.inputs}:{v.outputs}"
            )
        )
        + "}"
    )
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("modelDescription.xml", _model_description(v, identifier, guid, exported.model.name))
        archive.writestr(f"sources/{identifier}.c", _c_source(v, identifier, guid))
    return atomic_write_bytes(target, buffer.getvalue())


def compile_fmu(path: str | Path) -> Path:
    """Build the FMU's binary for this platform with FMPy (CMake and a C compiler) and add it, atomically.

    Parameters
    ----------
    path : path
        A source FMU (:func:`write_fmu`).

    Returns
    -------
    Path

    Raises
    ------
    AvgloveError
        Where FMPy, CMake or a C compiler is missing, or the build fails (its last line said).

    Examples
    --------
    >>> import tempfile
    >>> from avglove.studies.export import exported_system
    >>> fmu = write_fmu(exported_system(), Path(tempfile.mkdtemp()) / "wheel.fmu")
    >>> "binaries/linux64/wheel.so" in zipfile.ZipFile(compile_fmu(fmu)).namelist()  # doctest: +SKIP
    True
    """
    import shutil
    import subprocess
    import tempfile

    from ..files import atomic_write_bytes

    try:
        from fmpy.build import build_platform_binary
    except ImportError:
        raise AvgloveError("compiling the FMU needs FMPy: pip install 'avglove[fmi]'") from None
    if shutil.which("cmake") is None:
        raise AvgloveError("compiling the FMU needs CMake and a C compiler (cmake is not on PATH)")
    source = Path(path)
    with tempfile.TemporaryDirectory(prefix="avglove-fmu-") as folder:
        unpacked = Path(folder) / "fmu"
        with zipfile.ZipFile(source) as archive:
            archive.extractall(unpacked)
        build = Path(folder) / "build"
        build.mkdir()
        log = Path(folder) / "build.log"
        try:
            with _output_to(log):  # CMake and the compiler talk on the process's stdout: not into our JSON
                build_platform_binary(unpacked, build)
        except (subprocess.CalledProcessError, OSError) as error:
            lines = [line for line in log.read_text(errors="replace").splitlines() if line.strip()]
            last = f": {lines[-1].strip()}" if lines else ""
            raise AvgloveError(f"the FMU's C code did not build ({error}){last}") from None
        buffer = io.BytesIO()
        with zipfile.ZipFile(buffer, "w", zipfile.ZIP_DEFLATED) as archive:
            for file in sorted(unpacked.rglob("*")):
                if file.is_file():
                    archive.write(file, file.relative_to(unpacked).as_posix())
        return atomic_write_bytes(source, buffer.getvalue())


@contextlib.contextmanager
def _output_to(log: Path) -> Any:
    """The process's stdout and stderr (file descriptors 1 and 2, which child processes inherit) into ``log``."""
    import os
    import sys

    sys.stdout.flush()
    sys.stderr.flush()
    saved = [os.dup(1), os.dup(2)]
    with open(log, "wb") as sink:
        os.dup2(sink.fileno(), 1)
        os.dup2(sink.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)


_C_TEMPLATE = r"""/* Generated by avglove: a linear lumped model as an FMI 2.0 FMU (Model Exchange and Co-Simulation). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "fmi2Functions.h"

@DEFINES@
#define GUID "@GUID@"
/* value references: parameters, inputs, outputs, states, derivatives */
#define VR_U (NP)
#define VR_Y (NP + NU)
#define VR_X (NP + NU + NY)
#define VR_DX (NP + NU + NY + NX)
#define NR (NP + NU + NY + 2 * NX)

typedef struct {
    double P[NP], U[NU], dU[NU], X[NX];
    double M[N][N], C[N][N], K[N][N], mb[N], cb[N], kb[N], Minv[N][N];
    double time, t0;
    int ready;
    fmi2CallbackFunctions cb_;
    char name[64];
} Model;

static const double START[NP] = {@STARTS@};
static const double NOMINAL[NX] = {@NOMINALS@};

static void logf_(Model *m, fmi2Status status, const char *message) {
    if (m->cb_.logger) m->cb_.logger(m->cb_.componentEnvironment, m->name, status, "avglove", message);
}

static int assemble(Model *m) {
    double a[N][2 * N];
    int i, j, k;
    double *P = m->P;
    memset(m->M, 0, sizeof m->M); memset(m->C, 0, sizeof m->C); memset(m->K, 0, sizeof m->K);
    memset(m->mb, 0, sizeof m->mb); memset(m->cb, 0, sizeof m->cb); memset(m->kb, 0, sizeof m->kb);
@ASSEMBLE@
    for (i = 0; i < N; i++) for (j = 0; j < N; j++) { a[i][j] = m->M[i][j]; a[i][N + j] = (i == j); }
    for (k = 0; k < N; k++) {  /* Gauss-Jordan with partial pivoting */
        int p = k; double big = fabs(a[k][k]);
        for (i = k + 1; i < N; i++) if (fabs(a[i][k]) > big) { big = fabs(a[i][k]); p = i; }
        if (!(big > 0.0)) return 0;
        if (p != k) for (j = 0; j < 2 * N; j++) { double s = a[k][j]; a[k][j] = a[p][j]; a[p][j] = s; }
        { double d = a[k][k]; for (j = 0; j < 2 * N; j++) a[k][j] /= d; }
        for (i = 0; i < N; i++) if (i != k) { double f = a[i][k]; for (j = 0; j < 2 * N; j++) a[i][j] -= f * a[k][j]; }
    }
    for (i = 0; i < N; i++) for (j = 0; j < N; j++) m->Minv[i][j] = a[i][N + j];
    return 1;
}

/* the accelerations of the DOFs for the states x and the inputs U */
static void accelerations(Model *m, const double *x, const double *U, double *acc) {
    double rhs[N];
    int i, j;
    const double *q = x, *v = x + N;
    for (i = 0; i < N; i++) {
        double r = 0.0;
        for (j = 0; j < N; j++) r -= m->K[i][j] * q[j] + m->C[i][j] * v[j];
#if BASE
        r += m->kb[i] * x[2 * N] + m->cb[i] * x[2 * N + 1] + m->mb[i] * U[0];
#endif
        rhs[i] = r;
    }
@FORCES@
    for (i = 0; i < N; i++) { double s = 0.0; for (j = 0; j < N; j++) s += m->Minv[i][j] * rhs[j]; acc[i] = s; }
}

static void derivatives(Model *m, const double *x, const double *U, double *dx) {
    double acc[N];
    int i;
    accelerations(m, x, U, acc);
    for (i = 0; i < N; i++) { dx[i] = x[N + i]; dx[N + i] = acc[i]; }
#if BASE
    dx[2 * N] = x[2 * N + 1];
    dx[2 * N + 1] = U[0];
#endif
}

#if BASE
static double base_force(Model *m, const double *x, const double *acc) {
    double f = 0.0;
    int i;
    for (i = 0; i < N; i++)
        f += m->kb[i] * (x[2 * N] - x[i]) + m->cb[i] * (x[2 * N + 1] - x[N + i]) + m->mb[i] * (m->U[0] - acc[i]);
    return f;
}
#endif

static void outputs(Model *m, double *y) {
    double acc[N];
    const double *x = m->X;
    accelerations(m, x, m->U, acc);
@OUTPUTS@
    (void)acc;
}

static double real_value(Model *m, fmi2ValueReference vr) {
    if (vr < VR_U) return m->P[vr];
    if (vr < VR_Y) return m->U[vr - VR_U];
    if (vr < VR_X) { double y[NY]; outputs(m, y); return y[vr - VR_Y]; }
    if (vr < VR_DX) return m->X[vr - VR_X];
    { double dx[NX]; derivatives(m, m->X, m->U, dx); return dx[vr - VR_DX]; }
}

/* ---- common ---- */
const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }
fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean on, size_t n, const fmi2String cats[]) {
    (void)c; (void)on; (void)n; (void)cats; return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String location,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible, fmi2Boolean logging) {
    Model *m;
    (void)type; (void)location; (void)visible; (void)logging;
    if (!guid || strcmp(guid, GUID) != 0) return NULL;
    m = (Model *)calloc(1, sizeof(Model));
    if (!m) return NULL;
    if (functions) m->cb_ = *functions;
    strncpy(m->name, name ? name : "avglove", sizeof m->name - 1);
    memcpy(m->P, START, sizeof m->P);
    return m;
}

void fmi2FreeInstance(fmi2Component c) { free(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean tol_on, fmi2Real tol, fmi2Real start,
                               fmi2Boolean stop_on, fmi2Real stop) {
    Model *m = (Model *)c;
    (void)tol_on; (void)tol; (void)stop_on; (void)stop;
    m->time = start;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c) { (void)c; return fmi2OK; }

fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    Model *m = (Model *)c;
    if (!assemble(m)) { logf_(m, fmi2Error, "the mass matrix is singular: every mass must be > 0"); return fmi2Error; }
    m->ready = 1;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c) { (void)c; return fmi2OK; }

fmi2Status fmi2Reset(fmi2Component c) {
    Model *m = (Model *)c;
    memcpy(m->P, START, sizeof m->P);
    memset(m->U, 0, sizeof m->U); memset(m->dU, 0, sizeof m->dU); memset(m->X, 0, sizeof m->X);
    m->ready = 0;
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real value[]) {
    Model *m = (Model *)c;
    size_t i;
    if (!m->ready) assemble(m);
    for (i = 0; i < n; i++) { if (vr[i] >= NR) return fmi2Error; value[i] = real_value(m, vr[i]); }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real value[]) {
    Model *m = (Model *)c;
    size_t i;
    for (i = 0; i < n; i++) {
        fmi2ValueReference r = vr[i];
        if (r < VR_U) {
            if (m->ready) { logf_(m, fmi2Error, "parameters are fixed after initialization"); return fmi2Error; }
            m->P[r] = value[i];
        } else if (r < VR_Y) m->U[r - VR_U] = value[i];
        else if (r >= VR_X && r < VR_DX) m->X[r - VR_X] = value[i];
        else return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[]) {
    (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK;
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[]) {
    (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK;
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[]) {
    (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[]) {
    (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[]) {
    (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK;
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[]) {
    (void)c; (void)vr; (void)v; return n ? fmi2Error : fmi2OK;
}
fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *s) { (void)c; (void)s; return fmi2Error; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate s, size_t *n) { (void)c; (void)s; (void)n; return fmi2Error; }
fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate s, fmi2Byte b[], size_t n) { (void)c; (void)s; (void)b; (void)n; return fmi2Error; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte b[], size_t n, fmi2FMUstate *s) { (void)c; (void)b; (void)n; (void)s; return fmi2Error; }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference u[], size_t nu,
                                        const fmi2ValueReference z[], size_t nz, const fmi2Real dv[], fmi2Real dz[]) {
    (void)c; (void)u; (void)nu; (void)z; (void)nz; (void)dv; (void)dz; return fmi2Error;
}

/* ---- Model Exchange ---- */
fmi2Status fmi2EnterEventMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info) {
    (void)c;
    info->newDiscreteStatesNeeded = fmi2False; info->terminateSimulation = fmi2False;
    info->nominalsOfContinuousStatesChanged = fmi2False; info->valuesOfContinuousStatesChanged = fmi2False;
    info->nextEventTimeDefined = fmi2False; info->nextEventTime = 0.0;
    return fmi2OK;
}
fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c) { (void)c; return fmi2OK; }
fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean no_set, fmi2Boolean *enter, fmi2Boolean *stop) {
    (void)c; (void)no_set; *enter = fmi2False; *stop = fmi2False; return fmi2OK;
}
fmi2Status fmi2SetTime(fmi2Component c, fmi2Real t) { ((Model *)c)->time = t; return fmi2OK; }
fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t n) {
    if (n != NX) return fmi2Error;
    memcpy(((Model *)c)->X, x, sizeof(double) * NX);
    return fmi2OK;
}
fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real dx[], size_t n) {
    Model *m = (Model *)c;
    if (n != NX) return fmi2Error;
    derivatives(m, m->X, m->U, dx);
    return fmi2OK;
}
fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real z[], size_t n) { (void)c; (void)z; return n ? fmi2Error : fmi2OK; }
fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    if (n != NX) return fmi2Error;
    memcpy(x, ((Model *)c)->X, sizeof(double) * NX);
    return fmi2OK;
}
fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x[], size_t n) {
    (void)c;
    if (n != NX) return fmi2Error;
    memcpy(x, NOMINAL, sizeof(double) * NX);
    return fmi2OK;
}

/* ---- Co-Simulation: classical Runge-Kutta, the inputs linear over the step where their derivatives are set ---- */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                       const fmi2Integer order[], const fmi2Real value[]) {
    Model *m = (Model *)c;
    size_t i;
    for (i = 0; i < n; i++) {
        if (vr[i] < VR_U || vr[i] >= VR_Y || order[i] != 1) return fmi2Error;
        m->dU[vr[i] - VR_U] = value[i];
    }
    return fmi2OK;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t n,
                                        const fmi2Integer order[], fmi2Real value[]) {
    (void)c; (void)vr; (void)order; (void)value; return n ? fmi2Error : fmi2OK;
}

static void inputs_at(Model *m, double t, double *U) {
    int k;
    for (k = 0; k < NU; k++) U[k] = m->U[k] + m->dU[k] * (t - m->t0);
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean no_set) {
    Model *m = (Model *)c;
    int steps = (int)ceil(h / @CS_STEP@ - 1e-9), s, i;
    double dt, k1[NX], k2[NX], k3[NX], k4[NX], y[NX], U[NU], tt;
    (void)no_set;
    if (!m->ready) return fmi2Error;
    if (steps < 1) steps = 1;
    dt = h / steps;
    m->t0 = t;
    for (s = 0; s < steps; s++) {
        tt = t + s * dt;
        inputs_at(m, tt, U); derivatives(m, m->X, U, k1);
        for (i = 0; i < NX; i++) y[i] = m->X[i] + 0.5 * dt * k1[i];
        inputs_at(m, tt + 0.5 * dt, U); derivatives(m, y, U, k2);
        for (i = 0; i < NX; i++) y[i] = m->X[i] + 0.5 * dt * k2[i];
        derivatives(m, y, U, k3);
        for (i = 0; i < NX; i++) y[i] = m->X[i] + dt * k3[i];
        inputs_at(m, tt + dt, U); derivatives(m, y, U, k4);
        for (i = 0; i < NX; i++) m->X[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    inputs_at(m, t + h, m->U);  /* the inputs at the step's end, until the importer sets them */
    memset(m->dU, 0, sizeof m->dU);
    m->time = t + h;
    return fmi2OK;
}
fmi2Status fmi2CancelStep(fmi2Component c) { (void)c; return fmi2Error; }
fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *v) { (void)c; (void)s; (void)v; return fmi2Discard; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *v) {
    if (s == fmi2LastSuccessfulTime) { *v = ((Model *)c)->time; return fmi2OK; }
    return fmi2Discard;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *v) { (void)c; (void)s; (void)v; return fmi2Discard; }
fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *v) { (void)c; (void)s; (void)v; return fmi2Discard; }
fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *v) { (void)c; (void)s; (void)v; return fmi2Discard; }
"""
