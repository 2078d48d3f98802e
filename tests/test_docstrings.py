"""numpydoc's validation of the public API (every name of ``avglove.__all__``), as python-control checks its own.

Each public function and class has a summary, every parameter documented (a dataclass's fields as its
Attributes), no documented parameter it does not take, a Returns section (functions) and an Examples section.
"""

from __future__ import annotations

import inspect

import pytest
from numpydoc.docscrape import ClassDoc
from numpydoc.validate import validate

import avglove

CHECKS = {
    "GL08": "no docstring",
    "SS01": "no summary",
    "PR01": "a parameter is not documented",
    "PR02": "a documented parameter is not taken",
    "RT01": "no Returns section",
    "EX01": "no Examples section",
}

PUBLIC = [name for name in avglove.__all__
          if inspect.isfunction(getattr(avglove, name)) or inspect.isclass(getattr(avglove, name))]


def test_the_public_api_is_checked():
    assert len(PUBLIC) >= 25 and "fit_glove" in PUBLIC and "Model" in PUBLIC


@pytest.mark.parametrize("name", PUBLIC)
def test_numpydoc_validation(name):
    obj = getattr(avglove, name)
    report = validate(f"avglove.{name}")
    errors = [(code, message) for code, message in report["errors"] if code in CHECKS]
    if inspect.isclass(obj):
        attributes = {a.name for a in ClassDoc(obj)["Attributes"]} | {
            n.strip() for a in ClassDoc(obj)["Attributes"] for n in a.name.split(",")}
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
