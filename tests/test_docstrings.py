"""numpydoc's validation of the public API, as python-control checks its own: every function and class of
``avglove.__all__`` and of the modules in :data:`MODULES`.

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

MODULES = ("avglove.studies.fitting", "avglove.solvers.nonlinear", "avglove.metrics.balanced")
"""Modules validated beyond the package's own names (those of the newest work; the others are not yet)."""


def _public(module: str) -> list[str]:
    mod = importlib.import_module(module)
    return [
        f"{module}.{name}"
        for name in mod.__all__
        if inspect.isfunction(getattr(mod, name)) or inspect.isclass(getattr(mod, name))
    ]


PUBLIC = sorted(set(_public("avglove")) | {n for m in MODULES for n in _public(m)})


def test_the_public_api_is_checked():
    assert (
        len(PUBLIC) >= 40
        and "avglove.fit_glove" in PUBLIC
        and "avglove.solvers.nonlinear.balance_response" in PUBLIC
    )


@pytest.mark.parametrize("qualified", PUBLIC)
def test_numpydoc_validation(qualified):
    module, name = qualified.rsplit(".", 1)
    obj = getattr(importlib.import_module(module), name)
    report = validate(qualified)
    errors = [(code, message) for code, message in report["errors"] if code in CHECKS]
    if inspect.isclass(obj):
        attributes = {a.name for a in ClassDoc(obj)["Attributes"]} | {
            n.strip() for a in ClassDoc(obj)["Attributes"] for n in a.name.split(",")
        }
        kept = []
        for code, message in errors:
            if code == "PR01":  # a dataclass documents its fields as Attributes
                missing = {n.strip(" {}'") for n in message.split("{", 1)[1].split("}")[0].split(",")}
                if missing <= attributes:
                    continue
                message = f"not documented as parameters or attributes: {sorted(missing - attributes)}"
            kept.append((code, message))
        errors = kept
    assert not errors, "; ".join(f"{code} ({CHECKS[code]}): {message}" for code, message in errors)
