import os
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")
os.environ.setdefault("MPLBACKEND", "Agg")



@pytest.fixture(scope="session")
def shared_values_path():
    """The project's shared/thesis-values.json beside the checkout (absent in some clones)."""
    return Path(__file__).resolve().parents[2] / "shared" / "thesis-values.json"


@pytest.fixture(scope="session")
def thesis():
    from avglove.thesis import thesis_values

    return thesis_values()
