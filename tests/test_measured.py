import json

import numpy as np
import pytest

from avglove import GEL_GLOVE, transmissibility
from avglove.cli import main
from avglove.studies.measured import compare_measured


def test_a_measurement_ten_percent_high_everywhere():
    f = np.geomspace(10, 500, 60)
    model = transmissibility(GEL_GLOVE, f)
    c = compare_measured(
        GEL_GLOVE, f, {"finger_relative": 1.1 * model.finger.relative, "palm": model.palm.gloved}
    )
    fr = c.comparisons["finger_relative"]
    assert fr.rms_log10_error == pytest.approx(np.log10(1.1), rel=1e-12)
    assert fr.max_deviation == pytest.approx(0.1, rel=1e-10)
    np.testing.assert_allclose(fr.band_max_deviation, 0.1, rtol=1e-10)
    assert fr.bands.tolist() == list(range(10, 28))
    assert c.comparisons["palm"].rms_log10_error < 1e-14


def test_band_maximum_is_per_band():
    f = np.array([10.0, 10.5, 20.0, 21.0])
    model = transmissibility(GEL_GLOVE, f).palm.relative
    measured = model * np.array([1.05, 0.9, 1.0, 1.2])
    c = compare_measured(GEL_GLOVE, f, {"palm_relative": measured}).comparisons["palm_relative"]
    assert c.bands.tolist() == [10, 13]
    np.testing.assert_allclose(c.band_max_deviation, [0.1, 0.2], rtol=1e-10)


def _csv(tmp_path, text):
    path = tmp_path / "measured.csv"
    path.write_text(text)
    return str(path)


def test_cli_compare_with_figures(capsys, tmp_path):
    f = np.geomspace(10, 500, 25)
    model = transmissibility(GEL_GLOVE, f)
    rows = "\n".join(
        f"{float(fi)!r},{float(1.05 * p)!r},{float(q)!r}"
        for fi, p, q in zip(f, model.palm.relative, model.finger.relative)
    )
    path = _csv(tmp_path, "frequency_hz,palm_relative,finger_relative\n" + rows)
    code = main(["compare", "--measured", path, "--json", "--out", str(tmp_path / "out")])
    out, err = capsys.readouterr()
    assert code == 0 and err == ""
    data = json.loads(out)["columns"]
    assert data["palm_relative"]["rms_error_db"] == pytest.approx(20 * np.log10(1.05), rel=1e-10)
    assert data["finger_relative"]["max_relative_deviation"] < 1e-12
    for name in ("measured_comparison.csv", "measured_overlay.png", "measured_errors.png"):
        assert (tmp_path / "out" / name).exists()


@pytest.mark.parametrize(
    "content, message",
    [
        ("palm_relative\n1.0\n", "missing columns ['frequency_hz']"),
        ("frequency_hz,palm_rel\n10,1\n", "unknown columns ['palm_rel']"),
        ("frequency_hz\n10\n", "no measured column"),
        ("frequency_hz,palm\n10,-1\n", "palm must be > 0"),
        ("frequency_hz,palm\n20,1\n10,1\n", "frequency_hz must be > 0 and increasing"),
        ("frequency_hz,palm\n20,x\n", "'x' is not a number"),
    ],
)
def test_cli_compare_errors(capsys, tmp_path, content, message):
    code = main(["compare", "--measured", _csv(tmp_path, content)])
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and message in err and err.count("\n") == 1, err
