"""The interactive glove designer: a Flask app over the same core as the CLI.

Endpoints (JSON; every error is ``400 {"error": "<one line>"}``):

- ``GET /``: the page (self-contained HTML, no external resources);
- ``GET /api/config``: the gel-glove parameters, the nine design variables
  with their optimization bounds and slider scales, the ranges and limits;
- ``POST /api/evaluate`` ``{"parameters": {name: value}, "n_frequencies": 400,
  "f_min_hz": 1, "f_max_hz": 1250}``: relative palm and finger
  transmissibility of the design and of the gel glove, ``T_pw`` and ``T_fw``
  per range, and the screening estimate;
- ``GET /api/runs``: the finished ``avglove optimize`` runs under the served
  folder;
- ``GET /api/pareto?run=<folder>&range=<name>``: the points of one front.

No request reads a path outside the folder given at start; request bodies
are capped at 16 KiB and frequency counts at :data:`MAX_FREQUENCIES`.
"""

from __future__ import annotations

import csv
import math
from functools import lru_cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
from flask import Flask, Response, jsonify, request

from ..core.parameters import GEL_GLOVE, PARAMETER_NAMES, parameter_kind, parameter_unit
from ..errors import AvgloveError
from ..metrics.screening import screening_estimate
from ..metrics.transmissibility import transmissibility, weighted_transmissibility
from ..metrics.weighting import RANGES
from ..thesis import thesis_values

__all__ = ["create_app", "MAX_FREQUENCIES", "MAX_BODY_BYTES", "MAX_PARETO_POINTS"]

MAX_FREQUENCIES = 2000
MAX_BODY_BYTES = 16 * 1024
MAX_PARETO_POINTS = 2000


class BadRequest(AvgloveError):
    """A request the API refuses (400)."""


def _number(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise BadRequest(f"{name} = {value!r} is not a number")
    if not math.isfinite(value):
        raise BadRequest(f"{name} = {value!r} is not finite")
    return float(value)


def design_from(changes: Any) -> Any:
    """The gel glove with ``changes`` (a JSON object of parameter symbols) applied, validated."""
    if changes is None:
        return GEL_GLOVE
    if not isinstance(changes, dict):
        raise BadRequest("parameters must be an object of NAME: number")
    if len(changes) > len(PARAMETER_NAMES):
        raise BadRequest(f"parameters has {len(changes)} entries; at most {len(PARAMETER_NAMES)}")
    values = {name: _number(value, name) for name, value in changes.items()}
    return GEL_GLOVE.replace(**values)


@lru_cache(maxsize=32)
def _gel_glove_curves(n: int, f_min: float, f_max: float) -> dict[str, list[float]]:
    """The gel glove's relative transmissibility on a grid (the page's grey reference), memoised."""
    reference = transmissibility(GEL_GLOVE, np.geomspace(f_min, f_max, n))
    return {"palm": reference.palm.relative.tolist(), "finger": reference.finger.relative.tolist()}


def evaluate(body: dict[str, Any]) -> dict[str, Any]:
    """The ``/api/evaluate`` computation, without HTTP (the benchmark times it too)."""
    unknown = sorted(set(body) - {"parameters", "n_frequencies", "f_min_hz", "f_max_hz"})
    if unknown:
        raise BadRequest(f"unknown keys {unknown}; allowed: parameters, n_frequencies, f_min_hz, f_max_hz")
    design = design_from(body.get("parameters"))
    n = body.get("n_frequencies", 400)
    if isinstance(n, bool) or not isinstance(n, int) or not 2 <= n <= MAX_FREQUENCIES:
        raise BadRequest(f"n_frequencies = {n!r} is not allowed: an integer from 2 to {MAX_FREQUENCIES}")
    f_min = _number(body.get("f_min_hz", 1.0), "f_min_hz")
    f_max = _number(body.get("f_max_hz", 1250.0), "f_max_hz")
    if not 0 < f_min < f_max <= 20000:
        raise BadRequest(f"frequencies ({f_min!r}, {f_max!r}) Hz: need 0 < f_min_hz < f_max_hz <= 20000")
    f = np.geomspace(f_min, f_max, n)
    # every link of the hand-arm model is damped: no singular system, and non-finite results still raise
    result = transmissibility(design, f, check_singular=False)
    reference = _gel_glove_curves(n, f_min, f_max)
    weighted = {name: weighted_transmissibility(design, name, check_singular=False) for name in RANGES}
    screen = screening_estimate(design)
    return {
        "frequency_hz": f.tolist(),
        "palm": {"relative": result.palm.relative.tolist(), "gel_glove": reference["palm"]},
        "finger": {"relative": result.finger.relative.tolist(), "gel_glove": reference["finger"]},
        "weighted": {name: {"T_pw": w.T_pw, "T_fw": w.T_fw, "bands": [int(b) for b in w.bands]}
                     for name, w in weighted.items()},
        "screen": screen.to_dict(),
        "parameters": {name: design[name] for name in PARAMETER_NAMES},
    }


def _config() -> dict[str, Any]:
    opt = thesis_values()["optimization"]
    variables = [
        {"name": name, "lower": lo, "upper": hi, "log": parameter_kind(name) != "mass",
         "unit": parameter_unit(name),
         "gel_glove": GEL_GLOVE[name]}
        for name, lo, hi in zip(opt["variables"], opt["lower"], opt["upper"])
    ]
    return {"parameters": GEL_GLOVE.as_dict(), "variables": variables,
            "ranges": {k: list(v) for k, v in RANGES.items()}, "max_frequencies": MAX_FREQUENCIES}


def _inside(root: Path, relative: Any) -> Path:
    if not isinstance(relative, str) or not relative or len(relative) > 500:
        raise BadRequest("run must be a folder name under the served folder")
    candidate = (root / relative).resolve()
    if candidate != root and root not in candidate.parents:
        raise BadRequest(f"run = {relative!r} is outside the served folder")
    return candidate


def _runs(root: Path) -> list[dict[str, Any]]:
    out: list[dict[str, Any]] = []
    found = sorted(p for depth in range(1, 5) for p in root.glob("/".join(["*"] * depth) + "/pareto.csv"))
    for pareto in found:
        folder = pareto.parent
        if folder.name in RANGES:
            run = folder.parent.relative_to(root).as_posix() or "."
            entry = next((e for e in out if e["run"] == run), None)
            if entry is None:
                entry = {"run": run, "ranges": []}
                out.append(entry)
            entry["ranges"].append(folder.name)
    order = list(RANGES)
    for entry in out:
        entry["ranges"].sort(key=order.index)
    return out


def _pareto(root: Path, run: Any, range_name: Any) -> dict[str, Any]:
    if range_name not in RANGES:
        raise BadRequest(f"range = {range_name!r} is not allowed; allowed: {', '.join(RANGES)}")
    path = _inside(root, run) / range_name / "pareto.csv"
    if not path.is_file():
        raise BadRequest(f"no finished run {run!r} with range {range_name!r} under the served folder")
    with path.open(newline="") as handle:
        rows = list(csv.reader(handle))
    header, data = rows[0], rows[1:]
    if data and len(data) > MAX_PARETO_POINTS:
        keep = np.unique(np.linspace(0, len(data) - 1, MAX_PARETO_POINTS).round().astype(int))
        data = [data[i] for i in keep]
    try:
        values = [[float(v) for v in row] for row in data]
    except ValueError:
        raise BadRequest(f"{path.name} of run {run!r} is not a numeric pareto.csv") from None
    names = header[:-2]
    return {"run": run, "range": range_name, "variables": names,
            "points": [{"parameters": dict(zip(names, row[:-2])), "T_pw": row[-2], "T_fw": row[-1]} for row in values]}


def create_app(data_dir: str | Path = ".") -> Flask:
    """Build the app serving runs under ``data_dir`` (nothing outside it is read).

    Examples
    --------
    >>> app = create_app(".")
    >>> app.test_client().get("/api/config").status_code
    200
    """
    root = Path(data_dir).resolve()
    if not root.is_dir():
        raise AvgloveError(f"--data {str(data_dir)!r} is not a folder")
    app = Flask("avglove.serve")
    app.config["MAX_CONTENT_LENGTH"] = MAX_BODY_BYTES
    app.json.sort_keys = False  # ranges in their order: low, medium, high
    page = resources.files("avglove.serve").joinpath("index.html").read_text("utf-8")

    @app.errorhandler(AvgloveError)
    def _bad(error: AvgloveError) -> tuple[Response, int]:
        return jsonify(error=str(error)), 400

    @app.errorhandler(413)
    def _too_large(_: Any) -> tuple[Response, int]:
        return jsonify(error=f"request body over {MAX_BODY_BYTES} bytes"), 413

    @app.errorhandler(404)
    def _missing(_: Any) -> tuple[Response, int]:
        return jsonify(error=f"no such endpoint: {request.path}"), 404

    @app.get("/")
    def _page() -> Response:
        return Response(page, mimetype="text/html")

    @app.get("/api/config")
    def _config_endpoint() -> Response:
        return jsonify(_config())

    @app.post("/api/evaluate")
    def _evaluate() -> Response:
        body = request.get_json(silent=True)
        if not isinstance(body, dict):
            raise BadRequest("the body must be a JSON object")
        return jsonify(evaluate(body))

    @app.get("/api/runs")
    def _runs_endpoint() -> Response:
        return jsonify(runs=_runs(root))

    @app.get("/api/pareto")
    def _pareto_endpoint() -> Response:
        return jsonify(_pareto(root, request.args.get("run"), request.args.get("range")))

    return app
