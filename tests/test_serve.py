"""The glove designer: its JSON API (every error path) and the page in a real headless Chromium."""

import json
import shutil
import threading
import urllib.error
import urllib.request

import pytest
from werkzeug.serving import make_server

from avglove import GEL_GLOVE, weighted_transmissibility
from avglove.cli import main
from avglove.serve.app import MAX_FREQUENCIES, create_app


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    """A folder with one finished optimize run, served on a free loopback port."""
    root = tmp_path_factory.mktemp("served")
    assert main(["optimize", "--range", "low", "--pop", "10", "--generations", "3", "--quiet",
                 "--out", str(root / "run1")]) == 0
    (root.parent / "secret").mkdir(exist_ok=True)
    server = make_server("127.0.0.1", 0, create_app(root), threaded=True)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield root, f"http://127.0.0.1:{server.server_port}"
    server.shutdown()


def call(url, path, body=None, raw=None):
    data = raw if raw is not None else (None if body is None else json.dumps(body).encode())
    request = urllib.request.Request(url + path, data=data, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(request, timeout=30) as response:
            return response.status, json.loads(response.read())
    except urllib.error.HTTPError as error:
        return error.code, json.loads(error.read())


def test_evaluate_equals_the_core_and_the_cli(served, capsys):
    _, url = served
    status, data = call(url, "/api/evaluate", {"parameters": {"k_6": 2.5e5}, "n_frequencies": 400})
    assert status == 200 and len(data["frequency_hz"]) == 400
    for name in ("low", "medium", "high"):
        w = weighted_transmissibility(GEL_GLOVE.replace(k_6=2.5e5), name)
        assert data["weighted"][name]["T_pw"] == pytest.approx(w.T_pw, rel=1e-12)
        assert data["weighted"][name]["T_fw"] == pytest.approx(w.T_fw, rel=1e-12)
    assert main(["weighted", "--set", "k_6=250000", "--json"]) == 0
    cli = json.loads(capsys.readouterr().out)
    assert cli["high"]["T_fw"] == pytest.approx(data["weighted"]["high"]["T_fw"], rel=1e-12)
    assert data["screen"]["verdict"] in ("pass", "fail")


ERRORS = [
    ({"parameters": {"k_66": 1.0}}, None, "unknown parameter 'k_66'"),
    (None, b'{"parameters": {"k_6": NaN}}', "k_6 = nan is not finite"),
    ({"parameters": {"k_6": "stiff"}}, None, "k_6 = 'stiff' is not a number"),
    ({"parameters": {"k_6": -5}}, None, "k_6 = -5.0 is outside its physical range"),
    ({"n_frequencies": MAX_FREQUENCIES + 1}, None, f"n_frequencies = {MAX_FREQUENCIES + 1} is not allowed"),
    ({"f_min_hz": 500, "f_max_hz": 10}, None, "need 0 < f_min_hz < f_max_hz"),
    ({"colour": "red"}, None, "unknown keys ['colour']"),
    (None, b"not json", "the body must be a JSON object"),
    ({"parameters": [1, 2]}, None, "parameters must be an object"),
]


@pytest.mark.parametrize("body, raw, message", ERRORS)
def test_malformed_evaluations_get_400_and_the_server_keeps_serving(served, body, raw, message):
    _, url = served
    status, data = call(url, "/api/evaluate", body, raw)
    assert status == 400 and message in data["error"] and "\n" not in data["error"]
    assert call(url, "/api/evaluate", {})[0] == 200


@pytest.mark.parametrize("query, message", [
    ("run=../secret&range=low", "is outside the served folder"),
    ("run=/etc&range=low", "is outside the served folder"),
    ("run=run1&range=mid", "range = 'mid' is not allowed"),
    ("run=nothing&range=low", "no finished run 'nothing'"),
    ("range=low", "run must be a folder name"),
])
def test_pareto_errors(served, query, message):
    _, url = served
    status, data = call(url, f"/api/pareto?{query}")
    assert status == 400 and message in data["error"]


def test_runs_pareto_and_limits(served):
    root, url = served
    status, data = call(url, "/api/runs")
    assert status == 200 and data["runs"] == [{"run": "run1", "ranges": ["low"]}]
    status, front = call(url, "/api/pareto?run=run1&range=low")
    assert status == 200 and front["variables"][0] == "m_g3" and len(front["points"]) >= 1
    status, data = call(url, "/api/evaluate", raw=b'{"parameters": {"k_6": ' + b"1" * 20000 + b"}}")
    assert status == 413 and "over 16384 bytes" in data["error"]
    assert call(url, "/api/nothing")[0] == 404
    status, config = call(url, "/api/config")
    assert status == 200 and [v["name"] for v in config["variables"]][:3] == ["m_g3", "k_4", "k_5"]
    assert all(v["log"] for v in config["variables"] if v["name"][0] in "kc")


def test_serve_binds_loopback_by_default():
    from avglove.cli import build_parser

    args = build_parser().parse_args(["serve"])
    assert (args.host, args.port) == ("127.0.0.1", 8765)


def _browser():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("the browser test needs playwright (pip install playwright); skipped")
    executable = shutil.which("chromium") or shutil.which("chromium-browser")
    if executable is None:
        pytest.skip("the browser test needs Chromium (apt-get install chromium); none found, skipped")
    return sync_playwright, executable


def test_page_in_a_real_browser(served, tmp_path):
    sync_playwright, executable = _browser()
    root, url = served
    args = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
            "--disable-background-networking", "--disable-component-update", "--disable-sync"]
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=executable, args=args)
        page = browser.new_page(viewport={"width": 1300, "height": 900})
        page.goto(url + "/")
        page.wait_for_selector("body[data-ready='1']", timeout=30000)
        gel = weighted_transmissibility(GEL_GLOVE, "low")
        assert float(page.get_attribute("#T_fw-low", "data-value")) == pytest.approx(gel.T_fw, rel=1e-12)
        before = page.get_attribute("#curve-finger", "d")
        updates = int(page.get_attribute("body", "data-updates"))
        # move the k_6 slider to its top (1e6 N/m), as a user dragging it would
        page.locator("#slider-k_6").evaluate(
            "el => { el.value = el.max; el.dispatchEvent(new Event('input', {bubbles: true})); }")
        page.wait_for_function(f"Number(document.body.dataset.updates) > {updates} && !document.body.dataset.busy")
        k6 = float(page.input_value("#value-k_6"))
        assert k6 == pytest.approx(1e6)
        assert page.get_attribute("#curve-finger", "d") != before
        for name in ("low", "medium", "high"):
            w = weighted_transmissibility(GEL_GLOVE.replace(k_6=k6), name)
            assert float(page.get_attribute(f"#T_fw-{name}", "data-value")) == pytest.approx(w.T_fw, rel=1e-12)
            assert float(page.get_attribute(f"#T_pw-{name}", "data-value")) == pytest.approx(w.T_pw, rel=1e-12)
        assert "k_6=1000000" in page.get_attribute("#share-link", "href")
        # load a Pareto point of the finished run
        _, front = call(url, "/api/pareto?run=run1&range=low")
        point = front["points"][-1]
        page.select_option("#run", "run1")
        page.select_option("#range", "low")
        page.wait_for_function("document.getElementById('point').max !== '0' || true")
        page.locator("#point").evaluate(
            f"el => {{ el.value = {len(front['points']) - 1}; el.dispatchEvent(new Event('input')); }}")
        updates = int(page.get_attribute("body", "data-updates"))
        page.click("#load-point")
        page.wait_for_function(f"Number(document.body.dataset.updates) > {updates} && !document.body.dataset.busy")
        assert float(page.input_value("#value-c_7")) == pytest.approx(point["parameters"]["c_7"], rel=1e-12)
        assert float(page.get_attribute("#T_pw-low", "data-value")) == pytest.approx(point["T_pw"], rel=1e-10)
        # a shared link opens the same design
        shared = page.get_attribute("#share-link", "href")
        page.goto(url + shared)
        page.wait_for_selector("body[data-ready='1']", timeout=30000)
        assert float(page.get_attribute("#T_pw-low", "data-value")) == pytest.approx(point["T_pw"], rel=1e-10)
        shot = tmp_path / "designer.png"
        page.screenshot(path=str(shot), full_page=True)
        browser.close()
    assert shot.stat().st_size > 10000
