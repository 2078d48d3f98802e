"""The glove designer's server under load, and the latency of one update, 400 frequencies.

Run: ``python benchmarks/bench_serve.py [--clients 16] [--requests 100] [--screenshot PATH]``.

Starts ``avglove serve``'s real server (waitress, 8 threads) on a loopback port
and measures (1) the HTTP round trip of ``POST /api/evaluate`` for 50 designs
(k_6 swept), one client; (2) ``--clients`` concurrent clients sending
``--requests`` evaluations each: throughput, p50/p95/p99 latency and the
count of errors (any reply but 200); (3) whether the local user still gets
in: the latency of a health request (``GET /api/config`` on a new connection,
20 of them) while 500 idle keep-alive connections are held open, while 150
connections send their headers at one byte a second, and while 64 clients
post heavy evaluations (2,000 frequencies) back to back: p95 of each, the
target 2 s; (4) on a second server with a 2 s channel timeout (the test suite's), how soon an idle and a
half-sent connection are closed (as a ratio of the timeout) and how soon a body over the cap is refused
(413, from its headers); (5) with Playwright and Chromium installed, the in-page time from
a slider ``input`` event to the redrawn curves, over 30 moves. The
one-update target is 50 ms. The last line is one JSON object.
"""

from __future__ import annotations

import argparse
import http.client
import json
import logging
import shutil
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from avglove.cli.serve import CHANNEL_TIMEOUT_S, THREADS, make_server


def _load(port: int, clients: int, requests: int) -> dict[str, float]:
    """``clients`` threads, each on its own keep-alive connection, ``requests`` evaluations each."""

    def client(seed: int) -> tuple[list[float], int]:
        rng = np.random.default_rng(seed)
        connection = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
        times, errors = [], 0
        for _ in range(requests):
            body = json.dumps(
                {
                    "parameters": {
                        "k_6": float(10 ** rng.uniform(5, 6)),
                        "c_7": float(10 ** rng.uniform(1, 2.3)),
                    },
                    "n_frequencies": 400,
                }
            )
            start = time.perf_counter()
            connection.request(
                "POST", "/api/evaluate", body=body, headers={"Content-Type": "application/json"}
            )
            response = connection.getresponse()
            reply = response.read()
            times.append(time.perf_counter() - start)
            errors += response.status != 200 or not reply.startswith(b"{")
        connection.close()
        return times, errors

    start = time.perf_counter()
    with ThreadPoolExecutor(clients) as pool:
        results = list(pool.map(client, range(clients)))
    wall = time.perf_counter() - start
    latency = np.concatenate([np.array(t) for t, _ in results]) * 1e3
    return {
        "clients": clients,
        "requests": int(latency.size),
        "errors": int(sum(e for _, e in results)),
        "throughput_per_s": latency.size / wall,
        "p50_ms": float(np.percentile(latency, 50)),
        "p95_ms": float(np.percentile(latency, 95)),
        "p99_ms": float(np.percentile(latency, 99)),
    }


def _health(port: int, samples: int = 20, timeout: float = 5.0) -> dict[str, float]:
    """Latency of ``samples`` health requests, each on a new connection (a failure counts as ``timeout``)."""
    times = []
    for _ in range(samples):
        start = time.perf_counter()
        try:
            connection = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
            connection.request("GET", "/api/config")
            ok = connection.getresponse().status == 200
            connection.close()
        except OSError:
            ok = False
        times.append(time.perf_counter() - start if ok else timeout)
        time.sleep(0.1)
    t = np.array(times) * 1e3
    return {
        "p50_ms": float(np.median(t)),
        "p95_ms": float(np.percentile(t, 95)),
        "failed": int(np.sum(t >= timeout * 1e3)),
    }


def _reachability(port: int) -> dict[str, dict[str, float]]:
    """The health request's latency under 500 idle connections, 150 slow ones and 64 heavy clients."""
    import socket

    out = {}
    idle = []
    for _ in range(500):
        connection = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        connection.request("GET", "/api/config")
        connection.getresponse().read()
        idle.append(connection)  # kept alive, idle
    out["idle_500"] = _health(port)
    for connection in idle:
        connection.close()

    slow = [socket.create_connection(("127.0.0.1", port)) for _ in range(150)]
    stop = threading.Event()
    request = b"GET /api/config HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Pad: " + b"a" * 10000

    def drip() -> None:
        i = 0
        while not stop.is_set() and i < len(request):
            for sock in slow:
                try:
                    sock.send(request[i : i + 1])
                except OSError:
                    pass
            i += 1
            stop.wait(1.0)

    dripper = threading.Thread(target=drip, daemon=True)
    dripper.start()
    time.sleep(1.0)
    out["slow_150"] = _health(port)
    stop.set()
    dripper.join()
    for sock in slow:
        sock.close()

    stop = threading.Event()

    def heavy() -> None:
        connection = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
        body = json.dumps({"parameters": {"k_6": 3e5}, "n_frequencies": 2000})
        while not stop.is_set():
            connection.request(
                "POST", "/api/evaluate", body=body, headers={"Content-Type": "application/json"}
            )
            connection.getresponse().read()
        connection.close()

    workers = [threading.Thread(target=heavy, daemon=True) for _ in range(64)]
    for w in workers:
        w.start()
    time.sleep(1.0)
    out["heavy_64"] = _health(port)
    stop.set()
    for w in workers:
        w.join()
    return out


def _closing(folder: str, channel_timeout_s: int = 2) -> dict[str, float]:
    """Seconds until the server closes an idle and a half-sent connection, and until it refuses an
    over-cap body, on a server of its own with ``channel_timeout_s``."""
    import socket

    server = make_server(
        argparse.Namespace(
            host="127.0.0.1",
            port=0,
            data=folder,
            allow_hosts=[],
            threads=THREADS,
            channel_timeout=channel_timeout_s,
        )
    )
    threading.Thread(target=server.run, daemon=True).start()
    port = server.effective_port

    def until_closed(first: bytes) -> float:
        with socket.create_connection(("127.0.0.1", port), timeout=10 * channel_timeout_s) as connection:
            start = time.perf_counter()
            if first:
                connection.sendall(first)
            while connection.recv(65536):
                pass
            return time.perf_counter() - start

    out = {
        "channel_timeout_s": float(channel_timeout_s),
        "idle_close_s": until_closed(b""),
        "half_sent_close_s": until_closed(
            b"POST /api/evaluate HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: 100\r\n\r\n{"
        ),
        "over_cap_413_s": until_closed(
            f"POST /api/evaluate HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nContent-Type: application/json\r\n"
            f"Content-Length: {256 * 1024 * 1024}\r\nConnection: close\r\n\r\n{{".encode()
        ),
    }
    server.close()
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--screenshot", help="also save a screenshot of the page here")
    parser.add_argument("--data", help="serve this folder of optimize runs (default: an empty one)")
    parser.add_argument("--clients", type=int, default=16, help="concurrent clients (default 16)")
    parser.add_argument("--requests", type=int, default=100, help="evaluations per client (default 100)")
    args = parser.parse_args()
    logging.getLogger("waitress.queue").setLevel(
        logging.ERROR
    )  # "task queue depth": the load is the point here
    folder = args.data or tempfile.mkdtemp()
    server = make_server(
        argparse.Namespace(
            host="127.0.0.1",
            port=0,
            data=folder,
            allow_hosts=[],
            threads=THREADS,
            channel_timeout=CHANNEL_TIMEOUT_S,
        )
    )
    threading.Thread(target=server.run, daemon=True).start()
    url = f"http://127.0.0.1:{server.effective_port}"
    connection = http.client.HTTPConnection("127.0.0.1", server.effective_port, timeout=60)

    def post(k6: float) -> None:
        body = json.dumps({"parameters": {"k_6": k6}, "n_frequencies": 400})
        connection.request("POST", "/api/evaluate", body=body, headers={"Content-Type": "application/json"})
        response = connection.getresponse()
        response.read()
        if response.status != 200:
            raise SystemExit(f"evaluate answered {response.status}")

    post(4e5)
    times = []
    for k6 in np.geomspace(1e5, 1e6, 50):
        start = time.perf_counter()
        post(float(k6))
        times.append(time.perf_counter() - start)
    round_trip = np.array(times) * 1e3
    print(
        f"HTTP round trip of /api/evaluate (400 frequencies): median {np.median(round_trip):.1f} ms, "
        f"p95 {np.percentile(round_trip, 95):.1f} ms"
    )
    result = {
        "http_median_ms": float(np.median(round_trip)),
        "http_p95_ms": float(np.percentile(round_trip, 95)),
    }
    load = _load(server.effective_port, args.clients, args.requests)
    print(
        f"{load['clients']} concurrent clients x {args.requests} evaluations (400 frequencies), {THREADS} server "
        f"threads: {load['throughput_per_s']:.0f} evaluations/s, latency p50 {load['p50_ms']:.1f} ms, "
        f"p95 {load['p95_ms']:.1f} ms, p99 {load['p99_ms']:.1f} ms, {load['errors']} errors"
    )
    result["load"] = load
    reach = _reachability(server.effective_port)
    for name, r in reach.items():
        print(
            f"health request under {name.replace('_', ' ')}: p50 {r['p50_ms']:.1f} ms, p95 {r['p95_ms']:.1f} ms "
            f"(target 2000 ms), {r['failed']} failed"
        )
    result["reachability"] = reach
    closing = _closing(folder)
    print(
        f"channel timeout {closing['channel_timeout_s']:g} s: an idle connection closed after "
        f"{closing['idle_close_s']:.2f} s ({closing['idle_close_s'] / closing['channel_timeout_s']:.2f}x the "
        f"timeout), a half-sent one after {closing['half_sent_close_s']:.2f} s "
        f"({closing['half_sent_close_s'] / closing['channel_timeout_s']:.2f}x); a body over the cap refused "
        f"(413) after {closing['over_cap_413_s'] * 1e3:.1f} ms"
    )
    result["closing"] = closing

    executable = shutil.which("chromium")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        sync_playwright = None
    if sync_playwright is None or executable is None:
        print("browser timing skipped: needs playwright and Chromium")
    else:
        with sync_playwright() as p:
            browser = p.chromium.launch(
                executable_path=executable,
                args=[
                    "--headless",
                    "--no-sandbox",
                    "--disable-gpu",
                    "--disable-background-networking",
                    "--disable-component-update",
                    "--disable-sync",
                    "--no-first-run",
                ],
            )
            page = browser.new_page(viewport={"width": 1300, "height": 820})
            page.goto(url + "/")
            page.wait_for_selector("body[data-ready='1']")
            updates = []
            for step in np.linspace(100, 900, 30).astype(int):
                ms = page.evaluate(
                    """async (step) => {
                    const before = Number(document.body.dataset.updates);
                    const slider = document.getElementById('slider-k_6');
                    const t0 = performance.now();
                    slider.value = step; slider.dispatchEvent(new Event('input'));
                    while (Number(document.body.dataset.updates) === before || document.body.dataset.busy)
                        await new Promise(r => setTimeout(r, 1));
                    await new Promise(r => requestAnimationFrame(r));
                    return performance.now() - t0; }""",
                    int(step),
                )
                updates.append(ms)
            ui = np.array(updates)
            print(
                f"in the browser, slider input to redrawn curves: median {np.median(ui):.1f} ms, "
                f"p95 {np.percentile(ui, 95):.1f} ms "
            )
            result.update(browser_median_ms=float(np.median(ui)), browser_p95_ms=float(np.percentile(ui, 95)))
            if args.screenshot:
                page.locator("#slider-k_6").evaluate(
                    "el => { el.value = 250; el.dispatchEvent(new Event('input')); }"
                )
                page.wait_for_timeout(300)
                page.screenshot(path=args.screenshot, full_page=True)
            browser.close()
    server.close()
    print(json.dumps(result))
    if load["errors"]:
        raise SystemExit(f"{load['errors']} requests failed under load")


if __name__ == "__main__":
    main()
