import os

# One BLAS thread per worker, set before numpy loads: the two xdist workers share two cores, and
# OpenBLAS's threads spin against each other's over many small solves (4x slower, measured).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

from pathlib import Path  # noqa: E402

import matplotlib  # noqa: E402
import pytest  # noqa: E402

matplotlib.use("Agg")
os.environ.setdefault("MPLBACKEND", "Agg")


SLOW_FIRST = (
    "test_reproduce.py",
    "test_robust.py",
    "test_cli_contract.py",
    "test_fitting.py",
    "test_optimize_cli.py",
    "test_harmonic_balance.py",
    "test_absorber.py",
    "test_attractors.py",
    "test_cli_cases.py",
)
"""The test files that take longest, run first: with ``--dist loadfile`` the workers then end together."""


OPTIONAL_EXAMPLES = {"avglove.uff.": ("pyuff", "uff")}
"""Modules whose docstring examples need an optional extra: by name prefix, the import and the extra."""


def pytest_collection_modifyitems(config, items):
    """Order the items file by file with :data:`SLOW_FIRST` ahead (the order within a file is kept); skip the
    examples of :data:`OPTIONAL_EXAMPLES` where their extra is not installed, saying which."""
    import importlib.util

    rank = {name: i for i, name in enumerate(SLOW_FIRST)}
    items.sort(key=lambda item: rank.get(Path(str(item.fspath)).name, len(rank)))
    for prefix, (module, extra) in OPTIONAL_EXAMPLES.items():
        if importlib.util.find_spec(module) is not None:
            continue
        reason = f"the example needs {module}, an optional extra (pip install 'avglove[{extra}]'); skipped"
        for item in items:
            if type(item).__name__ == "DoctestItem" and item.name.startswith(prefix):
                item.add_marker(pytest.mark.skip(reason=reason))


@pytest.fixture(scope="session")
def shared_values_path():
    """The project's shared/thesis-values.json beside the checkout (absent in some clones)."""
    return Path(__file__).resolve().parents[2] / "shared" / "thesis-values.json"


@pytest.fixture(scope="session")
def thesis():
    from avglove.thesis import thesis_values

    return thesis_values()


@pytest.fixture
def chromium():
    """``(sync_playwright, path to Chromium)`` for the real-browser tests; skipped, saying why, without them."""
    import shutil

    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("the browser test needs playwright (pip install playwright); skipped")
    executable = shutil.which("chromium") or shutil.which("chromium-browser")
    if executable is None:
        pytest.skip("the browser test needs Chromium (apt-get install chromium); none found, skipped")
    return sync_playwright, executable


@pytest.fixture
def kill_9_when():
    """``kill_9_when(argv, path)``: run ``python -m avglove argv`` and SIGKILL it once ``path`` exists (or at 120 s)."""
    import signal
    import subprocess
    import sys
    import time

    def run(argv, path):
        process = subprocess.Popen([sys.executable, "-m", "avglove", *map(str, argv)])
        deadline = time.monotonic() + 120
        while not path.exists() and process.poll() is None and time.monotonic() < deadline:
            time.sleep(0.002)
        os.kill(process.pid, signal.SIGKILL)
        process.wait()

    return run


@pytest.fixture
def interrupt_at():
    """``interrupt_at(problem, settings, checkpoint, generation)``: run NSGA-II and stop it (Ctrl-C) there."""
    from avglove.optimize.nsga2 import run_nsga2

    def run(problem, settings, checkpoint, generation):
        def stop(done, total):
            if done == generation:
                raise KeyboardInterrupt

        with pytest.raises(KeyboardInterrupt):
            run_nsga2(problem, settings, checkpoint=checkpoint, on_generation=stop)

    return run
