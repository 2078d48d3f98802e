"""The designer's server: every request gets valid JSON (Hypothesis, 1,200 requests), each reported case, OpenAPI."""

from __future__ import annotations

import http.client
import json
import os
import socket

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_serve import start_server

from avglove.cli import main
from avglove.serve.app import CONTENT_SECURITY_POLICY, SECURITY_HEADERS, openapi


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """A served folder with a finished run and broken ones, on the real server (2 s channel timeout)."""
    root = tmp_path_factory.mktemp("site")
    assert (
        main(
            [
                "optimize",
                "--range",
                "low",
                "--pop",
                "6",
                "--generations",
                "2",
                "--quiet",
                "--out",
                str(root / "run1"),
            ]
        )
        == 0
    )
    for name, text in {
        "empty": "",
        "ragged": "m_g3,T_pw,T_fw\n0.1,0.5\n",
        "nan": "m_g3,T_pw,T_fw\n0.1,nan,0.5\n",
        "header": "m_g3,T_pw,T_fw\n",
        "foreign": "a,b\n1,2\n",
    }.items():
        (root / name / "low").mkdir(parents=True)
        (root / name / "low" / "pareto.csv").write_text(text)
    outside = tmp_path_factory.mktemp("outside")
    (outside / "low").mkdir()
    (outside / "low" / "pareto.csv").write_text((root / "run1" / "low" / "pareto.csv").read_text())
    os.symlink(outside, root / "escape")
    with start_server(root, channel_timeout=2) as url:
        yield root, url


def request(url, method, path, body=None, headers=None):
    host, port = url.removeprefix("http://").split(":")
    connection = http.client.HTTPConnection(host, int(port), timeout=30)
    try:
        connection.request(method, path, body=body, headers=headers or {})
        response = connection.getresponse()
        return response.status, dict(response.getheaders()), response.read()
    finally:
        connection.close()


def api(url, method, path, body=None, headers=None):
    status, head, raw = request(url, method, path, body, headers)
    data = json.loads(raw, parse_constant=lambda name: pytest.fail(f"{name} in a reply"))
    return status, head, data


@pytest.mark.parametrize(
    "method, path, body, status, fragment",
    [
        (
            "POST",
            "/api/evaluate",
            b'{"parameters": {"k_6": 1' + b"0" * 400 + b"}}",
            400,
            "is an integer of 401 digits",
        ),
        ("POST", "/api/evaluate", b"[" * 5000 + b"]" * 5000, 400, "the body must be a JSON object"),
        (
            "POST",
            "/api/evaluate",
            b'{"parameters": {"k_6": {"a": {"b": {"c": {"d": {"e": {"f": {"g": {}}}}}}}}}}',
            400,
            "nests deeper than 8 levels",
        ),
        (
            "POST",
            "/api/evaluate",
            b'{"parameters": {"m_0": 1e308}}',
            400,
            "m_0 = 1e+308 is outside its physical range",
        ),
        (
            "POST",
            "/api/evaluate",
            json.dumps(
                {"parameters": {k: 0 for k in ("k_4", "k_5", "k_6", "k_7", "c_4", "c_5", "c_6", "c_7")}}
            ).encode(),
            422,
            "are not tied to the base",
        ),
        (
            "POST",
            "/api/evaluate",
            json.dumps(
                {
                    "parameters": {
                        k: 0 for k in ("k_0", "k_w", "k_1", "k_2", "k_3", "c_0", "c_w", "c_1", "c_2", "c_3")
                    }
                }
            ).encode(),
            422,
            "not tied to ground or the base",
        ),
        ("POST", "/api/evaluate", b"\xff\xfe", 400, "the body must be a JSON object"),
        ("GET", "/api/pareto?run=a%00b&range=low", None, 400, "run must be a folder name"),
        ("GET", "/api/pareto?run=" + "x" * 400 + "&range=low", None, 400, "cannot be read"),
        ("GET", "/api/pareto?run=empty&range=low", None, 422, "is empty"),
        ("GET", "/api/pareto?run=ragged&range=low", None, 422, "line 2: 2 cells, the header has 3"),
        ("GET", "/api/pareto?run=nan&range=low", None, 422, "line 2: a value is not finite"),
        ("GET", "/api/pareto?run=header&range=low", None, 422, "has no points"),
        ("GET", "/api/pareto?run=foreign&range=low", None, 422, "is not an avglove front"),
        ("GET", "/api/pareto?run=escape&range=low", None, 400, "is outside the served folder"),
        ("DELETE", "/api/config", None, 405, "DELETE is not allowed on '/api/config'"),
        ("GET", "/api/evaluate", None, 405, "GET is not allowed"),
        ("GET", "/nothing/here", None, 404, "no such endpoint: '/nothing/here'"),
    ],
)
def test_each_reported_case_is_a_json_4xx(site, method, path, body, status, fragment):
    _, url = site
    got, head, data = api(url, method, path, body, {"Content-Type": "application/json"})
    assert got == status and fragment in data["error"] and "\n" not in data["error"], (got, data)
    assert head["Content-Type"] == "application/json"
    if path.startswith("/api/"):
        assert head["Cache-Control"] == "no-store"
    assert api(url, "GET", "/api/config")[0] == 200


def test_runs_outside_the_folder_are_not_listed(site):
    _, url = site
    status, _, data = api(url, "GET", "/api/runs")
    assert (
        status == 200
        and "escape" not in [r["run"] for r in data["runs"]]
        and "run1" in [r["run"] for r in data["runs"]]
    )


@pytest.mark.parametrize(
    "host, status",
    [
        ("evil.example", 421),
        ("evil.example:8765", 421),
        ("127.0.0.1.evil", 421),
        ("localhost", 200),
        ("127.0.0.1:1", 200),
        ("[::1]:80", 200),
        ("localhost:evil.com", 421),
        ("[::1]evil.com", 421),
        ("localhost:-1", 421),
        ("localhost:99999", 421),
        ("localhost:0", 421),
    ],
)
def test_host_allow_list(site, host, status):
    _, url = site
    got, _, data = api(url, "GET", "/api/config", headers={"Host": host})
    assert got == status, data
    if status == 421:
        assert "is not served here" in data["error"]


def test_security_headers_on_every_reply(site):
    _, url = site
    for path in ("/", "/designer.js", "/designer.css", "/api/config", "/nothing"):
        _, head, _ = request(url, "GET", path)
        assert (
            head["Content-Security-Policy"] == CONTENT_SECURITY_POLICY
            and "'unsafe-inline'" not in CONTENT_SECURITY_POLICY
        )
        assert head["X-Content-Type-Options"] == "nosniff" and head["X-Frame-Options"] == "DENY"
        assert head["Referrer-Policy"] == "no-referrer"
    status, _, page = request(url, "GET", "/")
    assert status == 200 and b"<script>" not in page and b"<style>" not in page and b" style=" not in page


def test_idle_connections_are_closed_within_the_timeout(site):
    _, url = site
    host, port = url.removeprefix("http://").split(":")
    idle = socket.create_connection((host, int(port)))
    idle.settimeout(15)
    half = socket.create_connection((host, int(port)))
    half.settimeout(15)
    half.sendall(b"POST /api/evaluate HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 100\r\n\r\n{")
    for connection in (idle, half):
        # the server ends both itself (the read returns b""); were it to keep either open, the 15 s guard
        # raises socket.timeout. How soon it closes them is measured in benchmarks/bench_serve.py.
        while connection.recv(65536):
            pass
        connection.close()
    assert api(url, "GET", "/api/config")[0] == 200


def test_openapi_describes_every_route_and_method(site):
    from avglove.serve.app import create_app

    root, url = site
    status, _, served = api(url, "GET", "/api/openapi.json")
    assert status == 200 and served == json.loads(json.dumps(openapi()))
    app = create_app(root)
    routes = {
        (rule.rule, method)
        for rule in app.url_map.iter_rules()
        if rule.rule.startswith("/api/")
        for method in rule.methods - {"HEAD", "OPTIONS"}
    }
    documented = {(path, method.upper()) for path, item in served["paths"].items() for method in item}
    assert routes == documented
    for path, item in served["paths"].items():
        for method, operation in item.items():
            assert "405" in operation["responses"], (path, method)
            wrong = "DELETE"
            code, _, data = api(url, wrong, path)
            assert code == 405 and "error" in data
    # what the description promises of /api/evaluate holds
    evaluate = served["paths"]["/api/evaluate"]["post"]
    code, _, data = api(
        url,
        "POST",
        "/api/evaluate",
        json.dumps({"parameters": {"k_6": 3e5}}).encode(),
        {"Content-Type": "application/json"},
    )
    assert code == 200 and set(
        evaluate["responses"]["200"]["content"]["application/json"]["schema"]["required"]
    ) <= set(data)
    schema = evaluate["requestBody"]["content"]["application/json"]["schema"]
    assert set(schema["properties"]) == {"parameters", "n_frequencies", "f_min_hz", "f_max_hz", "hand"}


JSONISH = st.recursive(
    st.none()
    | st.booleans()
    | st.integers(-(10**400), 10**400)
    | st.floats(allow_nan=True)
    | st.text(max_size=20),
    lambda children: (
        st.lists(children, max_size=4) | st.dictionaries(st.text(max_size=8), children, max_size=4)
    ),
    max_leaves=12,
)
NAMES = st.sampled_from(["k_6", "c_7", "m_g3", "k_0", "m_0", "c_s", "k6", "", "parameters"])
BODIES = st.one_of(
    st.builds(
        lambda p, n, lo, hi: {"parameters": p, "n_frequencies": n, "f_min_hz": lo, "f_max_hz": hi},
        st.dictionaries(
            NAMES,
            st.one_of(
                st.floats(allow_nan=True),
                st.integers(-(10**30), 10**30),
                st.sampled_from([0, -1, 1e308, 1e5, 50.0]),
            ),
            max_size=4,
        ),
        st.one_of(st.integers(-5, 3000), st.just(400), st.floats()),
        st.sampled_from([1.0, 0.0, -1.0, 1e308]),
        st.sampled_from([1250.0, 1.0, 2e4, 3e4]),
    ),
    JSONISH,
)
PATHS = st.sampled_from(
    [
        "/",
        "/api/config",
        "/api/evaluate",
        "/api/runs",
        "/api/pareto",
        "/api/openapi.json",
        "/designer.js",
        "/designer.css",
        "/api/",
        "/../etc/passwd",
        "/api/pareto/x",
        "/%00",
        "/favicon.ico",
        "/api/evaluate?x=1",
    ]
)
QUERIES = st.dictionaries(
    st.sampled_from(["run", "range", "x"]),
    st.one_of(
        st.sampled_from(
            [
                "run1",
                "empty",
                "ragged",
                "nan",
                "escape",
                "../..",
                "/etc",
                "low",
                "medium",
                "high",
                "",
                "<img src=x>",
                'a"b',
            ]
        ),
        st.text(max_size=30),
    ),
    max_size=3,
)


@settings(
    max_examples=1200,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(
    method=st.sampled_from(["GET", "POST", "PUT", "DELETE", "PATCH", "OPTIONS"]),
    path=PATHS,
    query=QUERIES,
    body=st.one_of(BODIES, st.binary(max_size=64)),
    host=st.sampled_from(["127.0.0.1", "localhost", "evil.example", "", "127.0.0.1:9"]),
    content_type=st.sampled_from(["application/json", "text/plain", ""]),
)
def test_every_request_gets_json_and_the_server_keeps_serving(
    site, method, path, query, body, host, content_type
):
    from urllib.parse import urlencode

    _, url = site
    raw = (
        body
        if isinstance(body, bytes)
        else json.dumps(body, allow_nan=True).encode()
        if method != "GET"
        else None
    )
    target = path + (("&" if "?" in path else "?") + urlencode(query) if query else "")
    headers = {"Host": host} if host else {}
    if content_type:
        headers["Content-Type"] = content_type
    status, head, reply = request(url, method, target, raw, headers)
    assert 200 <= status < 500, (method, target, status, reply[:200])
    if status < 300 and method == "GET" and path.split("?")[0] in ("/", "/designer.js", "/designer.css"):
        return
    if method == "OPTIONS" and status < 300:
        return
    data = json.loads(
        reply, parse_constant=lambda name: pytest.fail(f"{name} in a reply to {method} {target}")
    )
    if status >= 400:
        assert isinstance(data.get("error"), str) and "\n" not in data["error"]


def test_the_server_still_answers_after_the_generated_requests(site):
    _, url = site
    assert api(url, "GET", "/api/config")[0] == 200


def test_a_reply_that_would_hold_nan_is_a_422_naming_the_design(monkeypatch):
    import avglove.serve.app as app_module
    from avglove.serve.app import create_app

    real = app_module.screening_estimate

    class Broken:
        def __init__(self, design, **options):
            self.inner = real(design, **options)

        def to_dict(self):
            data = self.inner.to_dict()
            data["weighted"]["T_M"] = float("nan")
            return data

    monkeypatch.setattr(app_module, "screening_estimate", Broken)
    reply = create_app(".").test_client().post("/api/evaluate", json={"parameters": {"k_6": 3e5}})
    assert reply.status_code == 422 and reply.is_json
    assert (
        "the design (k_6 = 300000.0) gives a non-finite response at screen.weighted.T_M"
        in reply.get_json()["error"]
    )
    assert b"NaN" not in reply.data


def _raw(url, data: bytes, wait_s: float = 5.0) -> bytes:
    """Send raw bytes on a new connection; what the server answers within ``wait_s``."""
    host, port = url.removeprefix("http://").split(":")
    with socket.create_connection((host, int(port)), timeout=wait_s) as connection:
        connection.sendall(data)
        reply = b""
        try:
            while chunk := connection.recv(65536):
                reply += chunk
        except TimeoutError:
            pass
    return reply


def test_two_host_headers_and_an_absolute_uri_for_another_host_are_refused(site):
    _, url = site
    port = url.rsplit(":", 1)[1]
    two = _raw(
        url, f"GET /api/config HTTP/1.0\r\nHost: 127.0.0.1:{port}\r\nHost: evil.example\r\n\r\n".encode()
    )
    assert two.split(b"\r\n")[0].endswith(b"400 BAD REQUEST") and b"exactly one Host header" in two, two[:200]
    absolute = _raw(
        url, f"GET http://evil.example/api/config HTTP/1.0\r\nHost: 127.0.0.1:{port}\r\n\r\n".encode()
    )
    assert b" 400 " in absolute.split(b"\r\n")[0] and b"absolute URI" in absolute, absolute[:200]
    same = _raw(
        url, f"GET http://127.0.0.1:{port}/api/config HTTP/1.0\r\nHost: 127.0.0.1:{port}\r\n\r\n".encode()
    )
    assert b" 200 " in same.split(b"\r\n")[0], same[:80]


@pytest.mark.parametrize(
    "headers, status, fragment",
    [
        ({"Content-Type": "text/plain"}, 415, "must be application/json"),
        ({}, 415, "must be application/json"),
        ({"Content-Type": "application/json", "Origin": "http://evil.example"}, 403, "cross-site"),
        ({"Content-Type": "application/json", "Sec-Fetch-Site": "cross-site"}, 403, "cross-site"),
        ({"Content-Type": "application/json", "Origin": "null"}, 403, "cross-site"),
        ({"Content-Type": "application/json", "Sec-Fetch-Site": "same-origin"}, 200, ""),
    ],
)
def test_a_post_must_be_json_and_not_cross_site(site, headers, status, fragment):
    _, url = site
    body = json.dumps({"parameters": {"k_6": 3e5}, "n_frequencies": 10}).encode()
    got, head, data = api(url, "POST", "/api/evaluate", body, headers)
    assert got == status and fragment in data.get("error", ""), (got, data)
    assert head["X-Content-Type-Options"] == "nosniff"
    origin = "http://" + url.removeprefix("http://")
    same, _, _ = api(
        url, "POST", "/api/evaluate", body, {"Content-Type": "application/json", "Origin": origin}
    )
    assert same == 200


def test_a_body_over_the_cap_is_refused_from_its_headers_before_it_is_read(site):
    _, url = site
    port = url.rsplit(":", 1)[1]
    # one byte of a 256 MiB body is sent: a reply at all (before the guard's 3 s run out) is the refusal
    # from the headers alone; how soon it comes is measured in benchmarks/bench_serve.py
    reply = _raw(
        url,
        f"POST /api/evaluate HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nContent-Type: application/json\r\n"
        f"Content-Length: {256 * 1024 * 1024}\r\nConnection: close\r\n\r\n{{".encode(),
        wait_s=3.0,
    )
    assert reply.startswith(b"HTTP/1.1 413"), reply[:120]


@pytest.mark.parametrize(
    "request_bytes, status",
    [
        (b"POST /api/evaluate HTTP/1.1\r\nHost: {host}\r\nContent-Length: 999999999\r\n\r\n", 413),
        (b"GET /api/config HTTP/1.1\r\nHost: {host}\r\nContent-Length: -1\r\n\r\n", 400),
        (b"GET /api/config HTTP/1.1\r\nHost: {host}\r\nTransfer-Encoding: gzip\r\n\r\n", 501),
    ],
    ids=["body-over-cap", "bad-content-length", "unknown-transfer-encoding"],
)
def test_the_http_server_s_own_refusals_are_json_with_the_security_headers(site, request_bytes, status):
    """Refusals waitress makes before the app sees the request are shaped as the app's own."""
    _, url = site
    reply = _raw(url, request_bytes.replace(b"{host}", url.removeprefix("http://").encode()))
    head, _, body = reply.partition(b"\r\n\r\n")
    lines = head.decode("latin-1").split("\r\n")
    assert lines[0].startswith(f"HTTP/1.1 {status} "), lines[0]
    fields = {k.lower(): v.strip() for k, _, v in (line.partition(":") for line in lines[1:])}
    assert fields["content-type"] == "application/json", fields
    for name, value in SECURITY_HEADERS.items():
        assert fields[name.lower()] == value, (name, fields)
    message = json.loads(body)["error"]
    assert "\n" not in message and message, message


def test_merged_slashes_are_no_endpoint_and_no_redirect(site):
    _, url = site
    code, head, data = api(url, "GET", "//api//config")
    assert code == 404 and "no such endpoint" in data["error"] and head["Content-Type"] == "application/json"


def test_listing_tolerates_folders_that_appear_and_vanish(site):
    """Threads create and remove run folders (as an optimize run writing there does) while the API lists."""
    import shutil
    import threading

    root, url = site
    stop = threading.Event()

    def churn(k: int) -> None:
        n = 0
        while not stop.is_set():
            folder = root / f"churn{k}" / f"sub{n % 3}" / "low"
            folder.mkdir(parents=True, exist_ok=True)
            (folder / "pareto.csv").write_text("m_g3,T_pw,T_fw\n0.1,0.5,0.5\n")
            shutil.rmtree(root / f"churn{k}", ignore_errors=True)
            n += 1

    threads = [threading.Thread(target=churn, args=(k,)) for k in range(3)]
    for t in threads:
        t.start()
    try:
        codes = [api(url, "GET", "/api/runs")[0] for _ in range(500)]
    finally:
        stop.set()
        for t in threads:
            t.join()
    assert codes.count(200) == 500, {c: codes.count(c) for c in set(codes)}


def test_a_pareto_file_over_the_size_limit_is_a_422(site, monkeypatch):
    import avglove.serve.app as served

    root, url = site
    size = (root / "run1" / "low" / "pareto.csv").stat().st_size
    monkeypatch.setattr(served, "MAX_PARETO_BYTES", size - 1)
    code, _, data = api(url, "GET", "/api/pareto?run=run1&range=low")
    assert code == 422 and "over the" in data["error"], data


def test_a_remote_host_needs_allow_remote(capsys):
    import argparse

    from avglove.cli.serve import make_server

    code = main(["serve", "--host", "0.0.0.0", "--port", "8"])
    err = capsys.readouterr().err
    assert code == 2 and "--allow-remote" in err and err.count("\n") == 1, err
    args = argparse.Namespace(
        host="0.0.0.0", port=0, data=".", allow_hosts=[], threads=2, channel_timeout=30, allow_remote=True
    )
    make_server(args).close()
