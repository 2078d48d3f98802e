"""The interactive glove designer: a Flask app over the same core as the CLI.

Endpoints (JSON; every error is ``4xx {"error": "<one line>"}``, described by
``GET /api/openapi.json``):

- ``GET /``: the page; its script and style are static files (``/designer.js``,
  ``/designer.css``), so the Content-Security-Policy allows no inline script;
- ``GET /api/config``: the gel-glove parameters, the nine design variables
  with their optimization bounds and slider scales, the ranges and limits;
- ``POST /api/evaluate`` ``{"parameters": {name: value}, "n_frequencies": 400,
  "f_min_hz": 1, "f_max_hz": 1250}``: relative palm and finger
  transmissibility of the design and of the gel glove, ``T_pw`` and ``T_fw``
  per range, and the screening estimate; a design whose response is not
  finite, or whose glove does not connect the hand to the handle, is a 422;
- ``GET /api/runs``: the finished ``avglove optimize`` runs under the served
  folder (a run whose real path leaves the folder is not listed);
- ``GET /api/pareto?run=<folder>&range=<name>``: the points of one front.

Protection: no request reads a path outside the folder given at start;
request bodies are capped at :data:`MAX_BODY_BYTES` (refused from their
``Content-Length`` before they are read), frequency counts at
:data:`MAX_FREQUENCIES`, JSON nesting at :data:`MAX_JSON_DEPTH`, ``pareto.csv``
at :data:`MAX_PARETO_BYTES`; a request needs exactly one ``Host`` header, of
a well-formed name and port, in the allow-list (DNS rebinding), and an
absolute-form target must name the same host; a ``POST`` must be
``application/json`` (415) and not cross-site by its ``Origin`` or
``Sec-Fetch-Site`` (403); a folder that vanishes while runs are listed is
skipped; every reply carries
``X-Content-Type-Options: nosniff``, ``X-Frame-Options: DENY``,
``Referrer-Policy: no-referrer`` and the Content-Security-Policy
:data:`CONTENT_SECURITY_POLICY`; API replies ``Cache-Control: no-store``.
Replies are serialised with NaN and Infinity forbidden.
"""

from __future__ import annotations

import csv
import json
import math
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from flask import Flask, Response, request
from werkzeug.exceptions import HTTPException

from .._version import __version__
from ..core.handarm import UNGLOVED
from ..core.parameters import GEL_GLOVE, PARAMETER_NAMES, parameter_kind, parameter_unit
from ..errors import AvgloveError, ModelError, SingularSystemError
from ..limits import RANGES_SPAN
from ..metrics.screening import ScreeningResult, screening_estimate
from ..metrics.transmissibility import TransmissibilityResult, WeightedTransmissibility, transmissibility
from ..metrics.weighting import RANGES, band_centre_hz
from ..results import first_non_finite
from ..solvers.harmonic import HarmonicResponse, harmonic_response
from ..thesis import thesis_values

__all__ = [
    "create_app",
    "openapi",
    "MAX_FREQUENCIES",
    "MAX_BODY_BYTES",
    "MAX_PARETO_POINTS",
    "MAX_PARETO_BYTES",
    "MAX_JSON_DEPTH",
    "CONTENT_SECURITY_POLICY",
    "SECURITY_HEADERS",
    "LOOPBACK_HOSTS",
]

MAX_FREQUENCIES = 2000
"""The most frequencies one evaluation request may ask for."""
MAX_BODY_BYTES = 16 * 1024
"""The largest request body the API reads (bytes); larger ones get 413."""
MAX_PARETO_POINTS = 2000
"""The most points of a front sent to the page (a larger front is subsampled evenly)."""
MAX_PARETO_BYTES = 8 * 1024 * 1024
"""The largest ``pareto.csv`` the designer reads (bytes): a front of thousands of points is well under it."""
MAX_JSON_DEPTH = 8
"""The deepest nesting of a request body accepted (objects and arrays)."""
MAX_NUMBER = 1e300
"""The largest magnitude of a number in a request."""
CONTENT_SECURITY_POLICY = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
    "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)
"""The page's Content-Security-Policy: its own script and style only, no frames, forms or other hosts."""
SECURITY_HEADERS = {
    "Content-Security-Policy": CONTENT_SECURITY_POLICY,
    "X-Content-Type-Options": "nosniff",
    "X-Frame-Options": "DENY",
    "Referrer-Policy": "no-referrer",
    "Cross-Origin-Resource-Policy": "same-origin",
}
"""The headers on every reply: the page, the API and the HTTP server's own error replies (400, 413, 431)."""
LOOPBACK_HOSTS = ("localhost", "127.0.0.1", "[::1]", "::1")
"""Host names always allowed in the ``Host`` header, beside the bound host and ``allow_hosts``."""
_STATIC = {"designer.js": "text/javascript", "designer.css": "text/css"}


class BadRequest(AvgloveError):
    """A request the API refuses (400)."""

    status = 400


class Unprocessable(BadRequest):
    """A well-formed design the model cannot evaluate (422): not finite, or a glove that is not there."""

    status = 422


def _number(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise BadRequest(f"{name} = {_short(value)} is not a number")
    if isinstance(value, int) and abs(value) > MAX_NUMBER:
        raise BadRequest(
            f"{name} is an integer of {len(str(abs(value)))} digits: at most {MAX_NUMBER:g} in magnitude"
        )
    if not math.isfinite(value):
        raise BadRequest(f"{name} = {value!r} is not finite")
    return float(value)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _depth(value: Any, limit: int = MAX_JSON_DEPTH) -> int:
    """Nesting depth of parsed JSON, stopping past ``limit``."""
    if limit < 0 or not isinstance(value, (dict, list)):
        return 0
    children = value.values() if isinstance(value, dict) else value
    return 1 + max((_depth(v, limit - 1) for v in children), default=0)


def design_from(changes: Any) -> Any:
    """The gel glove with ``changes`` (a JSON object of parameter symbols) applied, validated."""
    if changes is None:
        return GEL_GLOVE
    if not isinstance(changes, dict):
        raise BadRequest("parameters must be an object of NAME: number")
    unknown = [name for name in changes if name not in PARAMETER_NAMES]
    if unknown:
        raise BadRequest(
            f"unknown parameter {_short(unknown[0])}; the names are the thesis's symbols "
            f"({PARAMETER_NAMES[0]} ... {PARAMETER_NAMES[-1]})"
        )
    if len(changes) > len(PARAMETER_NAMES):
        raise BadRequest(f"parameters has {len(changes)} entries; at most {len(PARAMETER_NAMES)}")
    values = {name: _number(value, name) for name, value in changes.items()}
    return GEL_GLOVE.replace(**values)


_BAND_CENTRES = band_centre_hz(np.arange(RANGES_SPAN[0], RANGES_SPAN[1] + 1))
"""The centres of every band of the named ranges (the weighted values and the screening read them)."""


@lru_cache(maxsize=64)
def _bare_hand(hand: tuple[tuple[str, float], ...], n: int, f_min: float, f_max: float) -> HarmonicResponse:
    """The bare hand's response on an update's frequencies, memoised: it stays while only the glove changes.

    ``hand`` holds the values of every parameter the ungloved model reads (:attr:`Model.symbols`)."""
    f_hz = np.concatenate([np.geomspace(f_min, f_max, n), _BAND_CENTRES])
    return harmonic_response(UNGLOVED.assemble(dict(hand)), f_hz, check_singular=False)


@lru_cache(maxsize=32)
def _gel_glove_curves(n: int, f_min: float, f_max: float) -> dict[str, list[float]]:
    """The gel glove's relative transmissibility on a grid (the page's grey reference), memoised."""
    reference = transmissibility(GEL_GLOVE, np.geomspace(f_min, f_max, n))
    return {"palm": reference.palm.relative.tolist(), "finger": reference.finger.relative.tolist()}


def reply_of(
    design: Any,
    result: TransmissibilityResult,
    weighted: dict[str, WeightedTransmissibility],
    screen: ScreeningResult,
    reference: dict[str, list[float]],
) -> dict[str, Any]:
    """The ``/api/evaluate`` reply of a design's curves, weighted values and screening (JSON-ready).

    Parameters
    ----------
    design : Parameters
        The design.
    result : TransmissibilityResult
        Its transmissibility on the curve's frequencies.
    weighted : dict of str to WeightedTransmissibility
        Its weighted values by range name.
    screen : ScreeningResult
        Its screening estimate.
    reference : dict
        The gel glove's relative curves on the same frequencies, ``{"palm": [...], "finger": [...]}``.

    Returns
    -------
    dict
        The reply: ``frequency_hz``, ``palm``, ``finger``, ``weighted``, ``screen``, ``parameters``.

    Examples
    --------
    >>> from avglove import GEL_GLOVE, screening_estimate, transmissibility, weighted_transmissibility
    >>> r = transmissibility(GEL_GLOVE, [10.0, 100.0])
    >>> same = {"palm": r.palm.relative.tolist(), "finger": r.finger.relative.tolist()}
    >>> w = {"high": weighted_transmissibility(GEL_GLOVE, "high")}
    >>> reply = reply_of(GEL_GLOVE, r, w, screening_estimate(GEL_GLOVE), same)
    >>> sorted(reply), reply["weighted"]["high"]["bands"][:2]
    (['finger', 'frequency_hz', 'palm', 'parameters', 'screen', 'weighted'], [23, 24])
    """
    return {
        "frequency_hz": result.frequency_hz.tolist(),
        "palm": {"relative": result.palm.relative.tolist(), "gel_glove": reference["palm"]},
        "finger": {"relative": result.finger.relative.tolist(), "gel_glove": reference["finger"]},
        "weighted": {
            name: {"T_pw": w.T_pw, "T_fw": w.T_fw, "bands": [int(b) for b in w.bands]}
            for name, w in weighted.items()
        },
        "screen": screen.to_dict(),
        "parameters": {name: design[name] for name in PARAMETER_NAMES},
    }


def _hand_of(body: dict[str, Any], served: Any) -> Any:
    """The hand a request names (``"hand"``: a preset, or the served hand's name), else the served one."""
    from ..core.hands import hand_preset
    from ..limits import HANDS

    name = body.get("hand")
    if name is None:
        return served
    allowed = [*HANDS] + ([served.name] if served.name not in HANDS else [])
    if not isinstance(name, str) or name not in allowed:
        raise BadRequest(f"hand = {_short(name)} is not allowed; allowed: {', '.join(allowed)}")
    return served if name == served.name else hand_preset(name)


def evaluate(body: dict[str, Any], hand: Any = None) -> dict[str, Any]:
    """The ``/api/evaluate`` computation, without HTTP (the benchmark times it too), on ``hand`` (default the
    thesis's; the body's ``"hand"`` may name a preset instead)."""
    from ..core.hands import hand_preset

    unknown = sorted(set(body) - {"parameters", "n_frequencies", "f_min_hz", "f_max_hz", "hand"})
    if unknown:
        raise BadRequest(
            f"unknown keys {unknown}; allowed: parameters, n_frequencies, f_min_hz, f_max_hz, hand"
        )
    chosen = _hand_of(body, hand_preset("thesis") if hand is None else hand)
    design = design_from(body.get("parameters"))
    n = body.get("n_frequencies", 400)
    if isinstance(n, bool) or not isinstance(n, int) or not 2 <= n <= MAX_FREQUENCIES:
        raise BadRequest(f"n_frequencies = {n!r} is not allowed: an integer from 2 to {MAX_FREQUENCIES}")
    f_min = _number(body.get("f_min_hz", 1.0), "f_min_hz")
    f_max = _number(body.get("f_max_hz", 1250.0), "f_max_hz")
    if not 0 < f_min < f_max <= 20000:
        raise BadRequest(f"frequencies ({f_min!r}, {f_max!r}) Hz: need 0 < f_min_hz < f_max_hz <= 20000")
    f = np.geomspace(f_min, f_max, n)
    changed = (
        ", ".join(f"{k} = {v!r}" for k, v in sorted((body.get("parameters") or {}).items()))
        or "the gel glove"
    )
    changed = changed if len(changed) <= 80 else changed[:77] + "..."
    try:  # assembly refuses a loose hand; a singular solve shows as a non-finite reply, refused below
        if chosen.is_thesis:
            bare: Any = _bare_hand(
                tuple((name, design[name]) for name in sorted(UNGLOVED.symbols)), n, f_min, f_max
            )
            gel = _gel_glove_curves(n, f_min, f_max)
        else:  # another hand: its bare response solved here (the memo keeps the thesis's)
            bare = chosen.ungloved
            reference = transmissibility(chosen.values_for(GEL_GLOVE), f, **chosen.on_wheel)
            gel = {"palm": reference.palm.relative.tolist(), "finger": reference.finger.relative.tolist()}
        both = transmissibility(
            chosen.values_for(design),
            np.concatenate([f, _BAND_CENTRES]),
            reference=bare,
            model=chosen.gloved,
            check_singular=False,
        )
        result = both.at(f)  # one assembly and one solve of each model for the curves and every range
        weighted = {name: both.weighted(name) for name in RANGES}
        screen = screening_estimate(design, response=both)
    except (ModelError, SingularSystemError) as error:
        raise Unprocessable(f"the design ({changed}) cannot be evaluated: {error}") from None
    reply = reply_of(design, result, weighted, screen, gel)
    if not chosen.is_thesis:
        reply["hand"] = chosen.name
    where = first_non_finite(reply)
    if where is not None:
        raise Unprocessable(f"the design ({changed}) gives a non-finite response at {where}")
    return reply


def _config(hand: Any = None) -> dict[str, Any]:
    opt = thesis_values()["optimization"]
    variables = [
        {
            "name": name,
            "lower": lo,
            "upper": hi,
            "log": parameter_kind(name) != "mass",
            "unit": parameter_unit(name),
            "gel_glove": GEL_GLOVE[name],
        }
        for name, lo, hi in zip(opt["variables"], opt["lower"], opt["upper"])
    ]
    out = {
        "parameters": GEL_GLOVE.as_dict(),
        "variables": variables,
        "ranges": {k: list(v) for k, v in RANGES.items()},
        "max_frequencies": MAX_FREQUENCIES,
    }
    if hand is not None and not hand.is_thesis:  # the thesis's hand's config is what it always was
        out["hand"] = hand.describe()
    return out


def _inside(root: Path, relative: Any) -> Path:
    if not isinstance(relative, str) or not relative or len(relative) > 500 or "\0" in relative:
        raise BadRequest("run must be a folder name under the served folder")
    try:
        candidate = (root / relative).resolve()
    except (OSError, ValueError, RuntimeError):
        raise BadRequest(f"run = {_short(relative)} is not a folder name this system accepts") from None
    if candidate != root and root not in candidate.parents:
        raise BadRequest(f"run = {_short(relative)} is outside the served folder")
    return candidate


def _pareto_files(root: Path, depth: int = 4) -> list[Path]:
    """Every ``pareto.csv`` up to ``depth`` folders below ``root``, sorted: a folder that vanishes, cannot be
    read or loops while it is listed (an ``optimize`` run writing there) is skipped, never an error."""
    import os

    found: list[Path] = []
    level = [root]
    for _ in range(depth):
        below: list[Path] = []
        for folder in level:
            try:
                with os.scandir(folder) as entries:
                    for entry in entries:
                        try:
                            if entry.is_dir():
                                below.append(Path(entry.path))
                        except OSError:
                            continue
            except OSError:
                continue
        level = below
        found += [folder / "pareto.csv" for folder in level if folder.name in RANGES]
    return sorted(found)


def _runs(root: Path) -> list[dict[str, Any]]:
    """Finished runs under ``root``: folders with ``<range>/pareto.csv`` whose real path stays inside."""
    out: list[dict[str, Any]] = []
    for pareto in _pareto_files(root):
        folder = pareto.parent
        try:
            if not pareto.is_file():
                continue
            real = pareto.resolve()
        except (OSError, RuntimeError):
            continue
        if folder.name not in RANGES or root not in real.parents:
            continue
        run = folder.parent.relative_to(root).as_posix() or "."
        entry = next((e for e in out if e["run"] == run), None)
        if entry is None:
            label = run if run != "." else f"{root.name or root.as_posix()} (the folder served)"
            entry = {"run": run, "label": label, "ranges": []}
            out.append(entry)
        entry["ranges"].append(folder.name)
    order = list(RANGES)
    for entry in out:
        entry["ranges"].sort(key=order.index)
    return out


def _pareto(root: Path, run: Any, range_name: Any) -> dict[str, Any]:
    if range_name not in RANGES:
        raise BadRequest(f"range = {_short(range_name)} is not allowed; allowed: {', '.join(RANGES)}")
    folder = _inside(root, run)
    path = folder / range_name / "pareto.csv"
    try:
        if not path.is_file() or root not in path.resolve().parents:
            raise BadRequest(
                f"no finished run {_short(run)} with range {range_name!r} under the served folder"
            )
        size = path.stat().st_size
        if size > MAX_PARETO_BYTES:
            raise Unprocessable(
                f"pareto.csv of run {_short(run)} is {size:,} bytes, over the {MAX_PARETO_BYTES:,} the designer reads"
            )
        with path.open(newline="", encoding="utf-8") as handle:
            rows = [row for row in csv.reader(handle) if row]
    except (OSError, UnicodeDecodeError, csv.Error):
        raise BadRequest(f"pareto.csv of run {_short(run)} cannot be read") from None
    where = f"pareto.csv of run {_short(run)}, range {range_name}"
    if not rows:
        raise Unprocessable(f"{where} is empty: the run did not finish")
    header, data = rows[0], rows[1:]
    if len(header) < 3 or header[-2:] != ["T_pw", "T_fw"]:
        raise Unprocessable(f"{where} is not an avglove front: its header must end with T_pw,T_fw")
    if not data:
        raise Unprocessable(f"{where} has no points")
    for i, row in enumerate(data, start=2):
        if len(row) != len(header):
            raise Unprocessable(f"{where}, line {i}: {len(row)} cells, the header has {len(header)}")
    n_front = len(data)
    if n_front > MAX_PARETO_POINTS:
        keep = np.unique(np.linspace(0, n_front - 1, MAX_PARETO_POINTS).round().astype(int))
        data = [data[i] for i in keep]
    try:
        values = np.array([[float(v) for v in row] for row in data])
    except ValueError:
        raise Unprocessable(f"{where} is not numeric") from None
    if not np.all(np.isfinite(values)):
        line = int(np.argmax(~np.all(np.isfinite(values), axis=1))) + 2
        raise Unprocessable(f"{where}, line {line}: a value is not finite")
    names = header[:-2]
    unknown = [n for n in names if n not in PARAMETER_NAMES]
    if unknown:
        raise Unprocessable(f"{where}: unknown variable {_short(unknown[0])}")
    return {
        "run": run,
        "range": range_name,
        "variables": names,
        "n_front": n_front,
        "points": [
            {"parameters": dict(zip(names, row[:-2])), "T_pw": row[-2], "T_fw": row[-1]}
            for row in values.tolist()
        ],
    }


def openapi() -> dict[str, Any]:
    """The OpenAPI 3.1 description of the JSON API (served at ``/api/openapi.json``).

    Returns
    -------
    dict
        The description, as served.

    Examples
    --------
    >>> sorted(openapi()["paths"])[:2]
    ['/api/config', '/api/evaluate']
    """
    error = {
        "description": "a refused request",
        "content": {"application/json": {"schema": {"$ref": "#/components/schemas/Error"}}},
    }

    def errors(*codes: int) -> dict[str, Any]:
        return {str(code): error for code in codes}

    return {
        "openapi": "3.1.0",
        "info": {
            "title": "avglove glove designer API",
            "version": __version__,
            "description": 'Every reply is JSON; every error is {"error": "<one line>"}.',
        },
        "paths": {
            "/api/config": {
                "get": {
                    "summary": "gel-glove parameters, design variables, ranges and limits",
                    "responses": {"200": {"description": "the configuration"}, **errors(400, 405)},
                }
            },
            "/api/evaluate": {"post": _evaluate_operation(errors(400, 403, 405, 413, 415, 422))},
            "/api/runs": {
                "get": {
                    "summary": 'finished optimize runs under the served folder: each run\'s folder (".": the '
                    "served folder itself), a label to show and its ranges",
                    "responses": {
                        "200": {
                            "description": "the runs",
                            "content": {
                                "application/json": {"schema": {"type": "object", "required": ["runs"]}}
                            },
                        },
                        **errors(400, 405),
                    },
                }
            },
            "/api/pareto": {
                "get": {
                    "summary": "the points of one front (at most MAX_PARETO_POINTS, evenly spaced; n_front "
                    "counts them all)",
                    "parameters": [
                        {"name": "run", "in": "query", "required": True, "schema": {"type": "string"}},
                        {"name": "range", "in": "query", "required": True, "schema": {"enum": list(RANGES)}},
                    ],
                    "responses": {
                        "200": {
                            "description": "the front",
                            "content": {
                                "application/json": {
                                    "schema": {
                                        "type": "object",
                                        "required": ["run", "range", "variables", "n_front", "points"],
                                    }
                                }
                            },
                        },
                        **errors(400, 405, 422),
                    },
                }
            },
            "/api/openapi.json": {
                "get": {
                    "summary": "this description",
                    "responses": {"200": {"description": "OpenAPI 3.1"}, **errors(405)},
                }
            },
        },
        "components": {
            "schemas": {
                "Error": {
                    "type": "object",
                    "required": ["error"],
                    "properties": {"error": {"type": "string"}},
                }
            }
        },
    }


def _evaluate_operation(errors: dict[str, Any]) -> dict[str, Any]:
    """The OpenAPI operation of ``POST /api/evaluate``, with the replies ``errors`` it may refuse with."""
    number = {"type": "number"}
    return {
        "summary": "transmissibility, T_pw/T_fw per range and the screening estimate of a design",
        "requestBody": {
            "required": True,
            "content": {
                "application/json": {
                    "schema": {
                        "type": "object",
                        "additionalProperties": False,
                        "properties": {
                            "parameters": {
                                "type": "object",
                                "additionalProperties": number,
                                "propertyNames": {"enum": list(PARAMETER_NAMES)},
                            },
                            "n_frequencies": {
                                "type": "integer",
                                "minimum": 2,
                                "maximum": MAX_FREQUENCIES,
                            },
                            "f_min_hz": {"type": "number", "exclusiveMinimum": 0},
                            "f_max_hz": {"type": "number", "maximum": 20000},
                            "hand": {
                                "type": "string",
                                "description": "a preset hand (avglove.limits.HANDS) or the served hand's name; "
                                "default the served hand (serve --hand, the thesis's)",
                            },
                        },
                    }
                }
            },
        },
        "responses": {
            "200": {
                "description": "the design evaluated",
                "content": {
                    "application/json": {
                        "schema": {
                            "type": "object",
                            "required": [
                                "frequency_hz",
                                "palm",
                                "finger",
                                "weighted",
                                "screen",
                                "parameters",
                            ],
                        }
                    }
                },
            },
            **errors,
        },
    }


def _json(data: Any, status: int = 200) -> Response:
    return Response(
        json.dumps(data, allow_nan=False, separators=(",", ":")) + "\n",
        status=status,
        mimetype="application/json",
    )


def _error(message: str, status: int) -> Response:
    return _json({"error": " ".join(str(message).split())[:500]}, status)


def _host_name(header: str) -> str:
    """The host of a ``Host`` header, without its port, lower case (``[::1]`` keeps its brackets).

    The header must be ``name``, ``name:port`` or ``[v6]`` / ``[v6]:port`` with a port of digits from 1 to
    65535; anything else (``localhost:evil.com``, ``[::1]evil.com``, ``localhost:-1``) is ``""``, which no
    allow-list holds.
    """
    text = header.strip().lower()
    if text.startswith("["):
        end = text.find("]")
        name, rest = (text[: end + 1], text[end + 1 :]) if end > 0 else ("", "")
    elif text.count(":") == 1:
        name, rest = text.split(":")
        rest = ":" + rest
    else:
        name, rest = text, ""
    if rest and not (
        rest.startswith(":") and rest[1:].isdigit() and rest[1:].isascii() and 0 < int(rest[1:]) < 65536
    ):
        return ""
    return name


def _same_origin(origin: str, allowed: set[str]) -> bool:
    """Whether an ``Origin`` header names this server: ``http://`` and an allowed host."""
    if not origin.startswith("http://"):
        return False
    return _host_name(origin.removeprefix("http://").split("/", 1)[0]) in allowed


def _host_refusal(allowed: set[str]) -> Response | None:
    """The refusal of a request whose Host is not one header of an allowed, well-formed name (None: served)."""
    hosts = request.headers.getlist("Host")
    if len(hosts) != 1 or "," in hosts[0]:  # the server joins repeated headers with commas
        count = max(len(hosts), hosts[0].count(",") + 1 if hosts else 0)
        return _error(f"a request needs exactly one Host header; this one has {count}", 400)
    raw = hosts[0]
    name = _host_name(raw)
    if name not in allowed:
        return _error(
            f"Host {_short(raw)} is not served here; allowed: {', '.join(sorted(allowed))} "
            "(avglove serve --allow-host NAME adds one)",
            421,
        )
    target = request.environ.get("REQUEST_URI") or request.environ.get("RAW_URI") or ""
    if target.lower().startswith(("http://", "https://")):
        absolute = target.split("://", 1)[1].split("/", 1)[0]
        if _host_name(absolute) != name:
            return _error(
                f"the request's absolute URI names host {_short(absolute)}, its Host header {_short(raw)}",
                400,
            )
    return None


def _post_refusal(allowed: set[str]) -> Response | None:
    """The refusal of a POST that is not JSON or comes from another site (None: served)."""
    if request.method != "POST":
        return None
    site = request.headers.get("Sec-Fetch-Site", "")
    origin = request.headers.get("Origin")
    if site not in ("", "same-origin", "none") or (origin is not None and not _same_origin(origin, allowed)):
        return _error(
            f"a cross-site request is refused (Origin {_short(origin)}, Sec-Fetch-Site {_short(site)})",
            403,
        )
    if request.mimetype != "application/json":
        return _error(
            f"the body must be application/json; this one is {_short(request.mimetype or 'untyped')}", 415
        )
    return None


def create_app(
    data_dir: str | Path = ".",
    *,
    host: str = "127.0.0.1",
    allow_hosts: tuple[str, ...] = (),
    hand: Any = None,
) -> Flask:
    """Build the app serving runs under ``data_dir`` (nothing outside it is read).

    Parameters
    ----------
    data_dir : path
        The folder of finished ``avglove optimize`` runs.
    host : str
        The address the server binds; allowed in the ``Host`` header beside
        :data:`LOOPBACK_HOSTS` and ``allow_hosts``.
    allow_hosts : tuple of str
        More host names a browser may use to reach the server.
    hand : Hand, optional
        The hand designs are evaluated on (default the thesis's); a request may name a preset instead.

    Returns
    -------
    flask.Flask
        The app (the designer page and its JSON API).

    Examples
    --------
    >>> app = create_app(".")
    >>> app.test_client().get("/api/config").status_code
    200
    >>> app.test_client().get("/api/config", headers={"Host": "evil.example"}).status_code
    421
    """
    root = Path(data_dir).resolve()
    if not root.is_dir():
        raise AvgloveError(f"--data {str(data_dir)!r} is not a folder")
    allowed = {_host_name(h) for h in (*LOOPBACK_HOSTS, host, *allow_hosts) if h}
    allowed |= {f"[{h}]" for h in allowed if ":" in h and not h.startswith("[")}
    app = Flask("avglove.serve")
    app.config["MAX_CONTENT_LENGTH"] = MAX_BODY_BYTES
    app.url_map.merge_slashes = False  # "//api//config" is no endpoint, not a redirect to one
    files = resources.files("avglove.serve")
    page = files.joinpath("index.html").read_text("utf-8")
    static = {name: files.joinpath(name).read_text("utf-8") for name in _STATIC}

    app.before_request(lambda: _host_refusal(allowed))
    app.before_request(lambda: _post_refusal(allowed))

    @app.after_request
    def _headers(response: Response) -> Response:
        response.headers.update(SECURITY_HEADERS)
        if request.path.startswith("/api/"):
            response.headers["Cache-Control"] = "no-store"
        return response

    @app.errorhandler(AvgloveError)
    def _bad(error: AvgloveError) -> Response:
        return _error(str(error), getattr(error, "status", 400))

    @app.errorhandler(HTTPException)
    def _http(error: HTTPException) -> Response:
        code = error.code or 500
        messages = {
            404: f"no such endpoint: {_short(request.path)}",
            405: f"{request.method} is not allowed on {_short(request.path)}",
            413: f"request body over {MAX_BODY_BYTES} bytes",
        }
        return _error(messages.get(code, error.description or error.name), code)

    @app.errorhandler(Exception)
    def _internal(error: Exception) -> Response:  # a bug: still one line of JSON, never a traceback page
        app.logger.exception("internal error")
        return _error(f"internal error ({type(error).__name__}); the server keeps serving", 500)

    @app.get("/")
    def _page() -> Response:
        return Response(page, mimetype="text/html")

    @app.get("/<any(designer.js, designer.css):name>")
    def _static(name: str) -> Response:
        return Response(static[name], mimetype=_STATIC[name])

    @app.get("/api/config")
    def _config_endpoint() -> Response:
        return _json(_config(hand))

    @app.post("/api/evaluate")
    def _evaluate() -> Response:
        raw = request.get_data(cache=False)
        try:
            body = json.loads(raw, parse_constant=lambda name: float(name))
        except (ValueError, RecursionError):
            raise BadRequest("the body must be a JSON object") from None
        if not isinstance(body, dict):
            raise BadRequest("the body must be a JSON object")
        if _depth(body) > MAX_JSON_DEPTH:
            raise BadRequest(f"the body nests deeper than {MAX_JSON_DEPTH} levels")
        return _json(evaluate(body, hand))

    @app.get("/api/runs")
    def _runs_endpoint() -> Response:
        return _json({"runs": _runs(root)})

    @app.get("/api/pareto")
    def _pareto_endpoint() -> Response:
        return _json(_pareto(root, request.args.get("run"), request.args.get("range")))

    @app.get("/api/openapi.json")
    def _openapi() -> Response:
        return _json(openapi())

    return app
