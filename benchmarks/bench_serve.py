"""Latency of one update of the glove designer: request to redrawn curves, 400 frequencies.

Run: ``python benchmarks/bench_serve.py [--screenshot PATH]``.

Starts the app on a loopback port and measures (1) the HTTP round trip of
``POST /api/evaluate`` for 50 designs (k_6 swept), and (2) with Playwright and
Chromium installed, the in-page time from a slider ``input`` event to the
redrawn curves (the page's update counter), over 30 moves. Prints the median
and the 95th percentile; the target is 50 ms.
"""

from __future__ import annotations

import argparse
import json
import logging
import shutil
import tempfile
import threading
import time
import urllib.request

import numpy as np
from werkzeug.serving import make_server

from avglove.serve.app import create_app


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--screenshot", help="also save a screenshot of the page here")
    parser.add_argument("--data", help="serve this folder of optimize runs (default: an empty one)")
    args = parser.parse_args()
    logging.getLogger("werkzeug").setLevel(logging.ERROR)
    folder = args.data or tempfile.mkdtemp()
    server = make_server("127.0.0.1", 0, create_app(folder), threaded=True)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    url = f"http://127.0.0.1:{server.server_port}"

    def post(k6: float) -> None:
        body = json.dumps({"parameters": {"k_6": k6}, "n_frequencies": 400}).encode()
        request = urllib.request.Request(url + "/api/evaluate", data=body, headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(request) as response:
            response.read()

    post(4e5)
    times = []
    for k6 in np.geomspace(1e5, 1e6, 50):
        start = time.perf_counter()
        post(float(k6))
        times.append(time.perf_counter() - start)
    http = np.array(times) * 1e3
    print(f"HTTP round trip of /api/evaluate (400 frequencies): median {np.median(http):.1f} ms, "
          f"p95 {np.percentile(http, 95):.1f} ms")
    result = {"http_median_ms": float(np.median(http)), "http_p95_ms": float(np.percentile(http, 95))}

    executable = shutil.which("chromium")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        sync_playwright = None
    if sync_playwright is None or executable is None:
        print("browser timing skipped: needs playwright and Chromium")
    else:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=executable, args=[
                "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                "--disable-component-update", "--disable-sync", "--no-first-run"])
            page = browser.new_page(viewport={"width": 1300, "height": 820})
            page.goto(url + "/")
            page.wait_for_selector("body[data-ready='1']")
            updates = []
            for step in np.linspace(100, 900, 30).astype(int):
                ms = page.evaluate("""async (step) => {
                    const before = Number(document.body.dataset.updates);
                    const slider = document.getElementById('slider-k_6');
                    const t0 = performance.now();
                    slider.value = step; slider.dispatchEvent(new Event('input'));
                    while (Number(document.body.dataset.updates) === before || document.body.dataset.busy)
                        await new Promise(r => setTimeout(r, 1));
                    await new Promise(r => requestAnimationFrame(r));
                    return performance.now() - t0; }""", int(step))
                updates.append(ms)
            ui = np.array(updates)
            print(f"in the browser, slider input to redrawn curves: median {np.median(ui):.1f} ms, "
                  f"p95 {np.percentile(ui, 95):.1f} ms ")
            result.update(browser_median_ms=float(np.median(ui)), browser_p95_ms=float(np.percentile(ui, 95)))
            if args.screenshot:
                page.locator("#slider-k_6").evaluate(
                    "el => { el.value = 250; el.dispatchEvent(new Event('input')); }")
                page.wait_for_timeout(300)
                page.screenshot(path=args.screenshot, full_page=True)
            browser.close()
    server.shutdown()
    print(json.dumps(result))


if __name__ == "__main__":
    main()
