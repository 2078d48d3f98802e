"""Three axes (ISO 5349-1): the vibration total value a_hv of a triaxial record, at the handle and the hand."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from avglove import GEL_GLOVE, AvgloveError
from avglove.cli import main
from avglove.core.hands import hand_preset
from avglove.io import AXIS_COLUMNS
from avglove.metrics.exposure import daily_exposure, predict_exposure, weighted_rms_signal
from avglove.metrics.triaxial import AxisHand, predict_triaxial_exposure, vibration_total_value
from avglove.studies.samples import sample_path

FS = 5000.0


def _signal(seed: int = 3, n: int = 10000) -> np.ndarray:
    """A record with content across W_h's band: three tones and noise."""
    t = np.arange(n) / FS
    rng = np.random.default_rng(seed)
    tones = sum(
        a * np.sin(2 * np.pi * f * t + p) for a, f, p in [(3, 8.0, 0.1), (2, 40.0, 1.0), (1, 160.0, 2.0)]
    )
    return tones + 0.5 * rng.standard_normal(n)


def _write(tmp_path, columns: dict[str, np.ndarray], name: str = "r.csv") -> str:
    path = tmp_path / name
    names = list(columns)
    rows = zip(*(columns[c] for c in names), strict=True)
    path.write_text(
        ",".join(names) + "\n" + "\n".join(",".join(repr(float(v)) for v in row) for row in rows) + "\n"
    )
    return str(path)


def _exposure(capsys, *argv):
    code = main(["exposure", *argv, "--json"])
    out, err = capsys.readouterr()
    assert code == 0 and err == "", err
    return json.loads(out)


def test_iso_5349_2_worked_example():
    """ISO 5349-2: a_hv 7.4 m/s^2 for 2.5 h a day gives A(8) 4.1 m/s^2 (7.4 sqrt(2.5 / 8) = 4.137)."""
    assert round(daily_exposure(7.4, 2.5), 1) == 4.1
    assert daily_exposure(7.4, 2.5) == pytest.approx(4.136726, abs=1e-6)


def test_the_total_value_is_the_root_sum_of_squares():
    assert vibration_total_value([3.0, 4.0, 12.0]) == 13.0
    batch = vibration_total_value(np.array([[3.0, 4.0, 0.0], [0.0, 0.0, 2.0]]))
    np.testing.assert_array_equal(batch, [5.0, 2.0])
    with pytest.raises(AvgloveError, match="finite and >= 0"):
        vibration_total_value([1.0, float("nan"), 1.0])


def test_axes_scaled_1_2_2_give_three_times_the_first():
    s = _signal()
    result = predict_triaxial_exposure({"x_h": s, "y_h": 2 * s, "z_h": 2 * s}, fs_hz=FS)
    first = weighted_rms_signal(s, FS)
    assert result.handle_a_hw["x_h"] == pytest.approx(first, rel=1e-12)
    assert result.handle.a_hw == pytest.approx(3 * first, rel=1e-12)
    assert result.handle.A8 == pytest.approx(3 * first, rel=1e-12)  # 8 h


def test_the_cli_gives_three_times_the_first_axis_and_permuting_columns_permutes(capsys, tmp_path):
    s = _signal()
    x, y, z = AXIS_COLUMNS.values()
    data = _exposure(capsys, "--signal", _write(tmp_path, {x: s, y: 2 * s, z: 2 * s}), "--fs", "5000")
    first = weighted_rms_signal(s, FS)
    assert data["a_hv"]["handle"]["a_hv"] == pytest.approx(3 * first, rel=1e-12)
    u, v = _signal(5), _signal(7)
    straight = _exposure(capsys, "--signal", _write(tmp_path, {x: s, y: u, z: v}, "a.csv"), "--fs", "5000")
    # the same columns in another order, and the signals on other axes
    permuted = _exposure(capsys, "--signal", _write(tmp_path, {z: s, x: u, y: v}, "b.csv"), "--fs", "5000")
    a, b = straight["axes"], permuted["axes"]
    assert (a["x_h"]["handle"], a["y_h"]["handle"], a["z_h"]["handle"]) == (
        b["z_h"]["handle"],
        b["x_h"]["handle"],
        b["y_h"]["handle"],
    )
    assert straight["a_hv"]["handle"]["a_hv"] == pytest.approx(permuted["a_hv"]["handle"]["a_hv"], rel=1e-14)
    assert straight["dominant_axis"] == max(a, key=lambda axis: a[axis]["handle"])


def test_an_axis_with_a_hand_is_the_one_axis_prediction(capsys, tmp_path):
    """The hand's axis gives the palm and fingers of the one-axis prediction; axes without a hand, none."""
    s, u = _signal(), _signal(9)
    x, y, z = AXIS_COLUMNS.values()
    data = _exposure(capsys, "--signal", _write(tmp_path, {x: u, y: u, z: s}), "--fs", "5000", "--hours", "2")
    one = predict_exposure(GEL_GLOVE, signal=s, fs_hz=FS, hours=2.0)
    for site in ("palm", "finger"):
        for condition in ("ungloved", "gloved"):
            expected = getattr(one, site)[condition].a_hw
            assert data["axes"]["z_h"][site][condition] == pytest.approx(expected, rel=1e-12)
            assert data["a_hv"][site][condition]["a_hv"] == pytest.approx(expected, rel=1e-12)
    assert data["hand_axes"] == ["z_h"] and data["axes"]["x_h"] == {
        "handle": pytest.approx(weighted_rms_signal(u, FS), rel=1e-12),
        "hand": None,
    }
    assert any("x_h: no hand-arm model (--hand-x)" in line for line in data["notes"])


def test_a_hand_per_axis_and_the_glove_only_where_its_model_applies(capsys, tmp_path):
    s, u = _signal(), _signal(9)
    x, y, z = AXIS_COLUMNS.values()
    path = _write(tmp_path, {x: u, y: u, z: s})
    data = _exposure(capsys, "--signal", path, "--fs", "5000", "--hand-x", "dong2013-x", "--hand-y", "thesis")
    assert data["hand_axes"] == ["x_h", "y_h", "z_h"]
    x_axis, y_axis = data["axes"]["x_h"], data["axes"]["y_h"]
    assert x_axis["glove"] is False and x_axis["palm"]["gloved"] == x_axis["palm"]["ungloved"]
    # the thesis's hand on y_h sees the same record as dong2013-x on x_h: its own prediction of it
    one = predict_exposure(GEL_GLOVE, signal=u, fs_hz=FS)
    assert y_axis["palm"]["ungloved"] == pytest.approx(one.palm["ungloved"].a_hw, rel=1e-12)
    dong = AxisHand.of(hand_preset("dong2013-x"), GEL_GLOVE)
    alone = predict_exposure(dong.values, signal=u, fs_hz=FS, reference=dong.reference, model=dong.model)
    assert x_axis["finger"]["ungloved"] == pytest.approx(alone.finger["ungloved"].a_hw, rel=1e-12)
    palm = [data["axes"][a]["palm"]["gloved"] for a in ("x_h", "y_h", "z_h")]
    assert data["a_hv"]["palm"]["gloved"]["a_hv"] == pytest.approx(
        np.sqrt(np.sum(np.square(palm))), rel=1e-12
    )
    assert "y_h: hand thesis is a model of z_h, used here for y_h" in data["notes"]
    everywhere = _exposure(
        capsys, "--signal", path, "--fs", "5000", "--hand-y", "thesis", "--glove-axes", "y_h,z_h"
    )
    assert everywhere["axes"]["y_h"]["palm"]["gloved"] == pytest.approx(one.palm["gloved"].a_hw, rel=1e-12)


def test_the_shipped_triaxial_sample(capsys):
    data = _exposure(capsys, "--signal", str(sample_path("exposure-3axis")))
    assert data["recorded_axes"] == ["x_h", "y_h", "z_h"] and data["dominant_axis"] == "z_h"
    per_axis = [data["axes"][a]["handle"] for a in ("x_h", "y_h", "z_h")]
    assert data["a_hv"]["handle"]["a_hv"] == pytest.approx(np.sqrt(np.sum(np.square(per_axis))), rel=1e-12)


def test_a_record_of_one_axis_is_said_to_be_one(capsys, tmp_path):
    s = _signal()
    path = _write(tmp_path, {"acceleration_m_s2": s})
    assert main(["exposure", "--signal", path, "--fs", "5000"]) == 0
    out = capsys.readouterr().out
    assert "one axis, taken as z_h (the hand's): a_hv = its a_hw, the other two taken as zero" in out
    named = _exposure(capsys, "--signal", _write(tmp_path, {AXIS_COLUMNS["x_h"]: s}, "x.csv"), "--fs", "5000")
    assert named["recorded_axes"] == ["x_h"] and named["hand_axes"] == []
    assert named["a_hv"]["handle"]["a_hv"] == pytest.approx(weighted_rms_signal(s, FS), rel=1e-12)


def _malformed(kind: str, n: int, values: list[float]) -> str:
    x, y, z = AXIS_COLUMNS.values()
    rows = [values[i % len(values)] for i in range(3 * n)]
    lines = [",".join(repr(v) for v in rows[3 * i : 3 * i + 3]) for i in range(n)]
    if kind == "two of three":
        return f"{x},{z}\n" + "\n".join(line.rsplit(",", 1)[0] for line in lines) + "\n"
    if kind == "an axis twice":
        return f"{x},{y},{x}\n" + "\n".join(lines) + "\n"
    if kind == "an axis twice by another name":
        return f"{x},{y},acceleration_x_m_s2\n" + "\n".join(lines) + "\n"
    if kind == "unequal lengths":
        return f"{x},{y},{z}\n" + "\n".join(lines) + "\n" + repr(values[0]) + "\n"
    if kind == "one axis beside three":
        return f"acceleration_m_s2,{x},{y},{z}\n" + "\n".join("0.0," + line for line in lines) + "\n"
    lines[n // 2] = lines[n // 2].split(",", 1)[0] + ",nan,0.0"
    return f"{x},{y},{z}\n" + "\n".join(lines) + "\n"


MESSAGES = {
    "two of three": "has two axes of three: add acceleration_y_h_m_s2",
    "an axis twice": "columns ['acceleration_x_h_m_s2'] appear twice",
    "an axis twice by another name": "are the same quantity",
    "unequal lengths": "1 cells, the header has 3",
    "one axis beside three": "give either one column or the axes' columns",
    "NaN": "'nan' is not finite",
}


@settings(max_examples=30, deadline=None)
@given(
    kind=st.sampled_from(sorted(MESSAGES)),
    n=st.integers(2, 40),
    values=st.lists(st.floats(-100, 100, allow_nan=False), min_size=1, max_size=10),
)
def test_a_malformed_triaxial_record_is_one_line(tmp_path_factory, kind, n, values):
    folder = tmp_path_factory.mktemp("bad")
    path = folder / "r.csv"
    path.write_text(_malformed(kind, n, values))
    import contextlib
    import io

    err = io.StringIO()
    out = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        code = main(["exposure", "--signal", str(path), "--fs", "5000"])
    assert code == 2 and out.getvalue() == "", (kind, out.getvalue())
    line = err.getvalue()
    assert line.count("\n") == 1 and "Traceback" not in line and MESSAGES[kind] in line, (kind, line)
    assert sorted(p.name for p in folder.iterdir()) == ["r.csv"]


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--at", "base"], "at the base: x_h has no hand-arm model"),
        (["--hand", "dong2007-grip", "--hand-z", "thesis"], "both name the hand on z_h: give one"),
        (["--hand-x", "nonsense"], "--hand-x 'nonsense' is not a preset"),
        (["--glove-axes", "x_h,x_h"], "axes from x_h, y_h, z_h, comma-separated, each once"),
    ],
)
def test_triaxial_option_errors(capsys, tmp_path, argv, message):
    s = _signal(n=200)
    path = _write(tmp_path, dict(zip(AXIS_COLUMNS.values(), (s, s, s), strict=True)))
    assert main(["exposure", "--signal", path, "--fs", "5000", *argv]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and message in err, err


def test_axis_options_need_a_triaxial_record(capsys, tmp_path):
    one = _write(tmp_path, {"acceleration_m_s2": _signal(n=200)})
    assert main(["exposure", "--signal", one, "--fs", "5000", "--hand-x", "dong2013-x"]) == 2
    assert "apply to a triaxial --signal" in capsys.readouterr().err
    spectrum = tmp_path / "s.csv"
    spectrum.write_text("frequency_hz,acceleration_rms_m_s2\n16,1.0\n")
    assert main(["exposure", "--spectrum", str(spectrum), "--glove-axes", "z_h"]) == 2
    assert "apply to a triaxial --signal only" in capsys.readouterr().err
