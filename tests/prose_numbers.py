"""Numbers in the report's prose, traced to the data or settings its section recorded (``test_reproduce``)."""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator, Mapping
from typing import Any

import numpy as np

NUMBER = re.compile(r"(?<![\w.^])((?:\d{1,3}(?:,\d{3})+|\d+)(?:\.\d+)?(?:e[-+]?\d+)?)(%?)")
"""A number as prose prints it: not part of a name (``k_7``, ``S1``), an exponent (``^2``) or a version's tail."""

REFERENCES = (
    r"\b(?:Figs?\.|Tables?|Secs?\.|Eqs?\.|Chapter)\s+\d+(?:\.\d+)?[a-e]?(?:\s*[-,]\s*\d+(?:\.\d+)?[a-e]?)*",
    r"\bISO\s+\d+(?:-\d+)?(?::\d{4})?",
    r"\bSets?\s+\d(?:-\d)?",
    r"\b(?:19|20)\d\d edition",
    r"\bDong et al\., Vibration \d+\(\d+\), \d{4}",
    r"\b1-DOF\b",
    r"sqrt\(2\)",
    r"0\.5 c omega\^2",
)
"""What prose may print without a recorded value: figure, table, section, equation and set numbers, standards
and their editions, one citation, the thesis's name of a model, and the constants of two formulas."""


def _strip(text: str) -> str:
    for pattern in REFERENCES:
        text = re.sub(pattern, " ", text)
    return text


def printed(text: str) -> Iterator[tuple[str, float, float, bool]]:
    """Each number of ``text`` outside :data:`REFERENCES`: as printed, its value, half its last digit, percent."""
    for match in NUMBER.finditer(_strip(text)):
        token, percent = match.group(1), bool(match.group(2))
        plain = token.replace(",", "")
        mantissa = plain.split("e")[0]
        decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
        exponent = int(plain.split("e")[1]) if "e" in plain else 0
        yield token + match.group(2), float(plain), 0.5 * 10.0 ** (exponent - decimals), percent


def values(facts: Any) -> Iterator[float]:
    """Every number in ``facts``: scalars, sequences, mappings, arrays, and the numbers written in strings."""
    if isinstance(facts, (bool, np.bool_)):
        yield float(facts)
    elif isinstance(facts, (int, float, np.integer, np.floating)):
        if np.isfinite(facts):
            yield float(facts)
    elif isinstance(facts, str):
        for _, value, _, percent in printed(facts):
            yield value / 100 if percent else value
            yield value
    elif isinstance(facts, Mapping):
        for value in facts.values():
            yield from values(value)
    elif isinstance(facts, np.ndarray):
        yield from (float(v) for v in facts.ravel() if np.isfinite(v))
    elif isinstance(facts, Iterable):
        for value in facts:
            yield from values(value)


def _significant(token: str) -> int:
    """Significant digits of a printed number (an integer's trailing zeros not counted)."""
    digits = token.replace(",", "").split("e")[0].replace(".", "").lstrip("0")
    return max(len(digits if "." in token else digits.rstrip("0")), 1)


def _matches(recorded: np.ndarray, value: float, half: float, significant: int) -> bool:
    """Whether a recorded value prints as ``value``: rounded to ``significant`` or more digits it equals it."""
    close = recorded[np.abs(recorded - value) <= half * (1 + 1e-9)]
    return any(float(f"{f:.{k}g}") == value for f in close for k in range(significant, 18))


def unexplained(prose: Iterable[str], recorded: Iterable[float]) -> list[str]:
    """The numbers of ``prose`` that no recorded value prints as (to the digits printed, or more)."""
    known = np.abs(np.array(sorted(set(recorded)), dtype=float))
    missing = []
    for text in prose:
        for token, value, half, percent in printed(text):
            digits = _significant(token.rstrip("%"))
            candidates = [(value / 100, half / 100), (value, half)] if percent else [(value, half)]
            if not any(_matches(known, float(f"{v:.{digits}g}"), h, digits) for v, h in candidates):
                missing.append(f"{token!r} in {text[:90]!r}")
    return missing
