"""numpydoc's validation of the public API, as python-control checks its own: every public function and class
of every module of the package (:data:`MODULES`).

Each public function and class has a summary, every parameter documented (a dataclass's fields as its
Attributes), no documented parameter it does not take, a Returns section (functions) and an Examples section.
"""

from __future__ import annotations

import importlib
import inspect

import pytest
from numpydoc.docscrape import ClassDoc
from numpydoc.validate import validate

CHECKS = {
    "GL08": "no docstring",
    "SS01": "no summary",
    "PR01": "a parameter is not documented",
    "PR02": "a documented parameter is not taken",
    "RT01": "no Returns section",
    "EX01": "no Examples section",
}


def _modules() -> list[str]:
    """Every module of the package but the private ones (a name part starting with ``_``) and ``__main__``."""
    import pkgutil

    import avglove

    found = [m.name for m in pkgutil.walk_packages(avglove.__path__, "avglove.")]
    return ["avglove", *(m for m in found if not any(part.startswith("_") for part in m.split(".")[1:]))]


MODULES = tuple(_modules())
"""The modules whose public names are validated."""

EXAMPLE_EXEMPT = {
    f"avglove.reproduce.sections.{name}.section": "a report section that runs NSGA-II, a Sobol study or a fit "
    "(tens of seconds): tests/test_reproduce.py runs it on a --quick run"
    for name in ("optimization", "convergence", "absorbers", "power", "sensitivity", "fitting", "hands")
} | {
    "avglove.reproduce.sections.summary.section": "the summary of the other sections, Tables 5.1-5.3's among them: "
    "tests/test_reproduce.py checks it on a --quick run",
    "avglove.reproduce.reproduce": "every section of the report (35 s --quick): tests/test_reproduce.py",
    "avglove.reproduce.scheduler.compute": "every section of the report, as reproduce runs it: "
    "tests/test_reproduce.py runs it on the cores and one section after the other",
    "avglove.parallel.cluster.local_cluster": "starts worker processes: tests/test_robust.py starts one",
    "avglove.parallel.scheduler.connect_scheduler": "needs a running Dask scheduler: tests/test_cli_cases.py "
    "connects to peers that are not one",
}
"""Names validated without an Examples section, and why."""


def _public(module: str) -> list[str]:
    """The functions and classes a module makes public: its ``__all__``, else those it defines without ``_``."""
    mod = importlib.import_module(module)
    names = getattr(mod, "__all__", None)
    if names is None:
        names = [
            n
            for n, obj in vars(mod).items()
            if not n.startswith("_") and getattr(obj, "__module__", None) == module
        ]
    return [
        f"{module}.{name}"
        for name in names
        if (inspect.isfunction(getattr(mod, name)) or inspect.isclass(getattr(mod, name)))
        and (module == "avglove" or getattr(getattr(mod, name), "__module__", module) == module)
    ]


PUBLIC = sorted({n for m in MODULES for n in _public(m)})


def test_the_public_api_is_checked():
    assert len(PUBLIC) >= 250 and {
        "avglove.fit_glove",
        "avglove.solvers.balance.response.balance_response",
        "avglove.reproduce.sections.modal.section",
        "avglove.cli.main",
        "avglove.studies.robust.subjects.Subjects",
    } <= set(PUBLIC)
    assert set(EXAMPLE_EXEMPT) <= set(PUBLIC)


@pytest.mark.parametrize("qualified", PUBLIC)
def test_numpydoc_validation(qualified):
    module, name = qualified.rsplit(".", 1)
    obj = getattr(importlib.import_module(module), name)
    report = validate(qualified)
    errors = [
        (code, message)
        for code, message in report["errors"]
        if code in CHECKS and not (code == "EX01" and qualified in EXAMPLE_EXEMPT)
    ]
    if inspect.isclass(obj):
        attributes = {a.name for a in ClassDoc(obj)["Attributes"]} | {
            n.strip() for a in ClassDoc(obj)["Attributes"] for n in a.name.split(",")
        }
        kept = []
        for code, message in errors:
            if code == "PR01" and getattr(obj, "_is_protocol", False):  # typing's (*args, **kwargs)
                continue
            if code == "PR01":  # a dataclass documents its fields as Attributes
                missing = {n.strip(" {}'") for n in message.split("{", 1)[1].split("}")[0].split(",")}
                if missing <= attributes:
                    continue
                message = f"not documented as parameters or attributes: {sorted(missing - attributes)}"
            kept.append((code, message))
        errors = kept
    assert not errors, "; ".join(f"{code} ({CHECKS[code]}): {message}" for code, message in errors)


def _documented_constants(module: str) -> tuple[set[str], set[str]]:
    """The module-level names a module assigns, and those of them with a docstring under the assignment."""
    import ast

    source = inspect.getsource(importlib.import_module(module))
    body = ast.parse(source).body
    assigned, documented = set(), set()
    for node, after in zip(body, [*body[1:], None]):
        targets = (
            node.targets
            if isinstance(node, ast.Assign)
            else [node.target]
            if isinstance(node, ast.AnnAssign)
            else []
        )
        names = {t.id for t in targets if isinstance(t, ast.Name)}
        assigned |= names
        if (
            isinstance(after, ast.Expr)
            and isinstance(after.value, ast.Constant)
            and isinstance(after.value.value, str)
        ):
            documented |= names
    return assigned, documented


def _public_constants() -> list[str]:
    """Every public constant (in a module's ``__all__``, neither a function, a class nor a module), where defined."""
    out = set()
    for module in MODULES:
        mod = importlib.import_module(module)
        lazy = getattr(mod, "_LAZY", {})
        for name in getattr(mod, "__all__", ()):
            obj = getattr(mod, name)
            if (
                inspect.isfunction(obj)
                or inspect.isclass(obj)
                or inspect.ismodule(obj)
                or name.startswith("__")
            ):
                continue
            where = f"{module}.{lazy[name]}" if name in lazy else module
            if name in _documented_constants(where)[0]:
                out.add(f"{where}.{name}")
    return sorted(out)


CONSTANTS = tuple(_public_constants())
"""Every public constant of the package, named by the module that assigns it."""


def test_every_public_constant_is_found():
    assert len(CONSTANTS) >= 60 and {
        "avglove.core.model.BASE",
        "avglove.core.parameters.GEL_GLOVE",
        "avglove.core.handarm.GLOVED",
        "avglove.limits.RANGES",
    } <= set(CONSTANTS), CONSTANTS[:10]


@pytest.mark.parametrize("qualified", CONSTANTS)
def test_every_public_constant_has_its_own_docstring(qualified):
    """A docstring under the assignment: what the API reference shows (not its type's)."""
    module, name = qualified.rsplit(".", 1)
    assert name in _documented_constants(module)[1], f"{qualified}: no docstring under its assignment"
