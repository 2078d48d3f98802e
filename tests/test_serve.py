"""The glove designer: its JSON API (every error path) and the page in a real headless Chromium."""

import argparse
import json
import shutil
import threading
import urllib.error
import urllib.request

import pytest

from avglove import GEL_GLOVE, weighted_transmissibility
from avglove.cli import main
from avglove.serve.app import MAX_FREQUENCIES


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    """A folder with one finished optimize run, served on a free loopback port."""
    root = tmp_path_factory.mktemp("served")
    assert (
        main(
            [
                "optimize",
                "--range",
                "low",
                "--pop",
                "10",
                "--generations",
                "3",
                "--quiet",
                "--out",
                str(root / "run1"),
            ]
        )
        == 0
    )
    (root.parent / "secret").mkdir(exist_ok=True)
    with start_server(root) as url:
        yield root, url


class start_server:
    """The real server of ``avglove serve`` (waitress) on a free loopback port, in a thread."""

    def __init__(self, root, channel_timeout=30, allow_hosts=()):
        from avglove.cli.serve import make_server

        args = argparse.Namespace(
            host="127.0.0.1",
            port=0,
            data=str(root),
            allow_hosts=list(allow_hosts),
            threads=8,
            channel_timeout=channel_timeout,
        )
        self.server = make_server(args)
        self.port = self.server.effective_port

    def __enter__(self):
        self.closing = False
        self.thread = threading.Thread(target=self._serve, daemon=True)
        self.thread.start()
        return f"http://127.0.0.1:{self.port}"

    def _serve(self):
        try:
            self.server.run()
        except (OSError, ValueError):  # select() on the sockets __exit__ closed under it (EBADF)
            if not self.closing:
                raise

    def __exit__(self, *exc):
        self.closing = True
        self.server.close()
        self.thread.join(10)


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


@pytest.mark.parametrize(
    "query, message",
    [
        ("run=../secret&range=low", "is outside the served folder"),
        ("run=/etc&range=low", "is outside the served folder"),
        ("run=run1&range=mid", "range = 'mid' is not allowed"),
        ("run=nothing&range=low", "no finished run 'nothing'"),
        ("range=low", "run must be a folder name"),
    ],
)
def test_pareto_errors(served, query, message):
    _, url = served
    status, data = call(url, f"/api/pareto?{query}")
    assert status == 400 and message in data["error"]


def test_runs_pareto_and_limits(served):
    root, url = served
    status, data = call(url, "/api/runs")
    assert status == 200 and data["runs"] == [{"run": "run1", "label": "run1", "ranges": ["low"]}]
    status, front = call(url, "/api/pareto?run=run1&range=low")
    assert status == 200 and front["variables"][0] == "m_g3" and len(front["points"]) >= 1
    assert front["n_front"] == len(front["points"]), "a small front is sent whole"
    status, data = call(url, "/api/evaluate", raw=b'{"parameters": {"k_6": ' + b"1" * 20000 + b"}}")
    assert status == 413 and "over 16384 bytes" in data["error"]
    assert call(url, "/api/nothing")[0] == 404  # JSON, as every reply
    status, config = call(url, "/api/config")
    assert status == 200 and [v["name"] for v in config["variables"]][:3] == ["m_g3", "k_4", "k_5"]
    assert all(v["log"] for v in config["variables"] if v["name"][0] in "kc")


def test_the_served_run_is_named_and_a_large_front_says_it_is_subsampled(tmp_path):
    """``--data`` pointing at a run folder lists it by the folder's name, not "."; a front over
    MAX_PARETO_POINTS comes evenly spaced with ``n_front`` counting all its points (issue 33)."""
    from avglove.serve.app import MAX_PARETO_POINTS

    run = tmp_path / "my-run"
    (run / "low").mkdir(parents=True)
    n = MAX_PARETO_POINTS + 501
    rows = "\n".join(f"{0.05 + 1e-6 * i},{1 - i / n},{i / n}" for i in range(n))
    (run / "low" / "pareto.csv").write_text("m_g3,T_pw,T_fw\n" + rows + "\n")
    with start_server(run) as url:
        status, data = call(url, "/api/runs")
        assert status == 200 and data["runs"] == [
            {"run": ".", "label": "my-run (the folder served)", "ranges": ["low"]}
        ]
        status, front = call(url, "/api/pareto?run=.&range=low")
    assert status == 200 and front["n_front"] == n and len(front["points"]) == MAX_PARETO_POINTS
    assert front["points"][0]["T_pw"] == 1.0 and front["points"][-1]["T_fw"] == (n - 1) / n, "both ends kept"


def test_serve_binds_loopback_by_default():
    from avglove.cli import build_parser

    args = build_parser().parse_args(["serve"])
    assert (args.host, args.port) == ("127.0.0.1", 8765)


EVIL = "<img src=x onerror=window.__x=1>"
QUOTED = "run \"one\" 'two'"

WAIT_UPDATED = "([n]) => Number(document.body.dataset.updates) > n && !document.body.dataset.busy"
WAIT_FAILED = "([n]) => Number(document.body.dataset.failures || 0) > n && !document.body.dataset.busy"


def test_page_in_a_real_browser(served, tmp_path, chromium):
    sync_playwright, executable = chromium
    root, _ = served
    hostile = tmp_path / "hostile"
    for name in (EVIL, QUOTED, "run1"):
        shutil.copytree(root / "run1", hostile / name)
    (hostile / "broken" / "low").mkdir(parents=True)
    (hostile / "broken" / "low" / "pareto.csv").write_text("")
    args = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
    ]
    with start_server(hostile) as url, sync_playwright() as p:
        browser = p.chromium.launch(executable_path=executable, args=args)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        violations = []
        page.on(
            "console", lambda m: violations.append(m.text) if "Content Security Policy" in m.text else None
        )
        response = page.goto(url + "/")
        csp = response.headers["content-security-policy"]
        assert "script-src 'self'" in csp and "unsafe-inline" not in csp and "frame-ancestors 'none'" in csp
        assert response.headers["x-content-type-options"] == "nosniff"
        page.wait_for_selector("body[data-ready='1']", timeout=30000)
        # hostile run folders are listed as text and nothing they name runs
        options = page.eval_on_selector_all("#run option", "els => els.map(e => e.textContent)")
        assert EVIL in options and QUOTED in options
        assert page.evaluate("() => window.__x") is None and page.locator("#run img").count() == 0
        assert violations == [], violations
        # the layout fits a 1280 px window: nothing wider than the viewport
        assert page.evaluate("() => document.documentElement.scrollWidth") <= 1280
        for site in ("palm", "finger"):
            box = page.locator(f"#plot-{site}").bounding_box()
            assert box["x"] + box["width"] <= 1280
            legend = page.eval_on_selector_all(f"#legend-{site} text", "els => els.map(e => e.textContent)")
            assert legend == ["design", "gel glove (Table 4.1)", "T = 1"]
        gel = weighted_transmissibility(GEL_GLOVE, "low")
        assert float(page.get_attribute("#T_fw-low", "data-value")) == pytest.approx(gel.T_fw, rel=1e-12)
        # the gel glove's k_5 = 0 lies below its slider: the value and a hint are shown
        assert float(
            page.input_value("#value-k_5")
        ) == 0.0 and "below the slider's range" in page.text_content("#hint-k_5")
        before = page.get_attribute("#curve-finger", "d")
        updates = int(page.get_attribute("body", "data-updates"))
        # move the k_6 slider to its top (1e6 N/m), as a user dragging it would
        page.locator("#slider-k_6").evaluate(
            "el => { el.value = el.max; el.dispatchEvent(new Event('input', {bubbles: true})); }"
        )
        page.wait_for_function(WAIT_UPDATED, arg=[updates])
        k6 = float(page.input_value("#value-k_6"))
        assert k6 == pytest.approx(1e6)
        assert page.get_attribute("#curve-finger", "d") != before
        for name in ("low", "medium", "high"):
            w = weighted_transmissibility(GEL_GLOVE.replace(k_6=k6), name)
            assert float(page.get_attribute(f"#T_fw-{name}", "data-value")) == pytest.approx(
                w.T_fw, rel=1e-12
            )
            assert float(page.get_attribute(f"#T_pw-{name}", "data-value")) == pytest.approx(
                w.T_pw, rel=1e-12
            )
        assert "k_6=1000000" in page.get_attribute("#share-link", "href")
        # an emptied field is an error, not 0: nothing is evaluated and the results are marked stale
        updates = int(page.get_attribute("body", "data-updates"))
        page.fill("#value-c_7", "")
        page.dispatch_event("#value-c_7", "change")
        assert "c_7: enter a number" in page.text_content("#error")
        assert page.is_visible("#stale") and int(page.get_attribute("body", "data-updates")) == updates
        page.fill("#value-c_7", "60")
        page.dispatch_event("#value-c_7", "change")
        page.wait_for_function(WAIT_UPDATED, arg=[updates])
        assert not page.is_visible("#stale") and page.text_content("#error") == ""
        # a design the server refuses: the message shows and the old curves are marked stale
        failures = int(page.get_attribute("body", "data-failures") or 0)
        page.fill("#value-k_4", "-5")
        page.dispatch_event("#value-k_4", "change")
        page.wait_for_function(WAIT_FAILED, arg=[failures])
        assert "k_4 = -5.0 is outside its physical range" in page.text_content("#error") and page.is_visible(
            "#stale"
        )
        # a broken run says so
        page.select_option("#run", "broken")
        page.wait_for_function("() => document.getElementById('error').textContent.includes('broken')")
        assert "is empty" in page.text_content("#error") and page.is_disabled("#load-point")
        # load a Pareto point of a finished run (the hostile-named one)
        page.fill("#value-k_4", "1000")
        page.dispatch_event("#value-k_4", "change")
        _, front = call(url, "/api/pareto?run=run1&range=low")
        point = front["points"][-1]
        page.select_option("#run", EVIL)
        page.select_option("#range", "low")
        page.wait_for_function("() => !document.getElementById('load-point').disabled")
        page.locator("#point").evaluate(
            f"el => {{ el.value = {len(front['points']) - 1}; el.dispatchEvent(new Event('input')); }}"
        )
        updates = int(page.get_attribute("body", "data-updates"))
        page.click("#load-point")
        page.wait_for_function(WAIT_UPDATED, arg=[updates])
        assert float(page.input_value("#value-c_7")) == pytest.approx(point["parameters"]["c_7"], rel=1e-12)
        assert float(page.get_attribute("#T_pw-low", "data-value")) == pytest.approx(point["T_pw"], rel=1e-10)
        # a shared link opens the same design; bad URL parameters are named
        shared = page.get_attribute("#share-link", "href")
        page.goto(url + shared + "&k_6=abc&colour=red")
        page.wait_for_selector("body[data-ready='1']", timeout=30000)
        error = page.text_content("#error")
        assert 'URL parameter k_6 = "abc" is not a number' in error and 'URL parameter "colour"' in error
        page.goto(url + shared)
        page.wait_for_selector("body[data-ready='1']", timeout=30000)
        assert float(page.get_attribute("#T_pw-low", "data-value")) == pytest.approx(point["T_pw"], rel=1e-10)
        shot = tmp_path / "designer.png"
        page.screenshot(path=str(shot), full_page=True)
        assert page.evaluate("() => window.__x") is None
        browser.close()
    assert shot.stat().st_size > 10000
