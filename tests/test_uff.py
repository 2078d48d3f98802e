"""Universal File Format data-set 58: measured records read with their units, curves written as FRFs."""

import json

import numpy as np
import pytest

from avglove.cli import main
from avglove.metrics.exposure import weighted_rms_signal

pyuff = pytest.importorskip("pyuff", reason="pyuff is an optional extra (pip install 'avglove[uff]')")

FS = 5000.0


def _signal(seed=2, n=8000):
    t = np.arange(n) / FS
    rng = np.random.default_rng(seed)
    return t, 3 * np.sin(2 * np.pi * 12.5 * t) + np.sin(2 * np.pi * 80 * t) + 0.3 * rng.standard_normal(n)


def _time_set(t, data, *, node=1, direction=3, unit="m/s^2", binary=1, func_type=1):
    empty = {"len_unit_exp": 0, "force_unit_exp": 0, "temp_unit_exp": 0}
    out = {
        "type": 58,
        "binary": binary,
        "func_type": func_type,
        "func_id": 0,
        "ver_num": 0,
        "load_case_id": 0,
        "rsp_ent_name": "handle",
        "rsp_node": node,
        "rsp_dir": direction,
        "ref_ent_name": "NONE",
        "ref_node": 0,
        "ref_dir": 0,
        "ord_data_type": 4,
        "abscissa_spacing": 1,
        "z_axis_value": 0.0,
        "id1": f"handle {direction}",
        "id2": "",
        "id3": "",
        "id4": "",
        "id5": "",
        "data": data,
        "x": t,
        "abscissa_spec_data_type": 17,
        "ordinate_spec_data_type": 12,
        "orddenom_spec_data_type": 0,
        "z_axis_spec_data_type": 0,
    }
    for prefix, label, units in (("abscissa", "Time", "s"), ("ordinate", "Acceleration", unit)):
        out |= {f"{prefix}_{k}": v for k, v in empty.items()} | {
            f"{prefix}_axis_lab": label,
            f"{prefix}_axis_units_lab": units,
        }
    for prefix in ("orddenom", "z_axis"):
        out |= {f"{prefix}_{k}": v for k, v in empty.items()} | {
            f"{prefix}_axis_lab": "",
            f"{prefix}_axis_units_lab": "",
        }
    return out


def _uff(tmp_path, *sets, name="r.uff"):
    from avglove.uff import _write_sets

    path = tmp_path / name
    _write_sets(pyuff, path, sets)
    return str(path)


def _exposure(capsys, *argv):
    code = main(["exposure", *argv, "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


def test_a_record_gives_the_a_hw_of_the_csv_of_its_signal(capsys, tmp_path):
    t, a = _signal()
    path = _uff(tmp_path, _time_set(t, a))
    csv = tmp_path / "r.csv"
    csv.write_text("acceleration_m_s2\n" + "\n".join(repr(float(v)) for v in a) + "\n")
    from_uff = _exposure(capsys, "--signal", path)
    from_csv = _exposure(capsys, "--signal", str(csv), "--fs", "5000")
    for place in ("palm", "finger"):
        for condition in ("ungloved", "gloved"):
            assert from_uff[place][condition]["a_hw"] == pytest.approx(
                from_csv[place][condition]["a_hw"], rel=1e-12
            )
    assert from_uff["handle"]["a_hw"] == pytest.approx(weighted_rms_signal(a, FS), rel=1e-12)


@pytest.mark.parametrize("unit, factor", [("g", 9.80665), ("mm/s^2", 1e-3), ("G", 9.80665), ("m/s2", 1.0)])
def test_the_stated_unit_is_converted_to_si(capsys, tmp_path, unit, factor):
    t, a = _signal(n=3000)
    data = _exposure(capsys, "--signal", _uff(tmp_path, _time_set(t, a, unit=unit)))
    assert data["handle"]["a_hw"] == pytest.approx(factor * weighted_rms_signal(a, FS), rel=1e-12)


def test_a_nodes_three_directions_are_a_triaxial_record(capsys, tmp_path):
    t, a = _signal(n=3000)
    _, b = _signal(5, n=3000)
    sets = [_time_set(t, a, direction=1), _time_set(t, b, direction=2), _time_set(t, 2 * a, direction=-3)]
    sets.append(_time_set(t, b, node=2, direction=3))
    path = _uff(tmp_path, *sets)
    data = _exposure(capsys, "--signal", path, "--node", "1")
    handle = {axis: data["axes"][axis]["handle"] for axis in ("x_h", "y_h", "z_h")}
    assert handle["z_h"] == pytest.approx(2 * handle["x_h"], rel=1e-12)
    assert handle["y_h"] == pytest.approx(weighted_rms_signal(b, FS), rel=1e-12)
    one = _exposure(capsys, "--signal", path, "--node", "2")
    assert one["handle"]["a_hw"] == pytest.approx(weighted_rms_signal(b, FS), rel=1e-12)
    picked = _exposure(capsys, "--signal", path, "--node", "1", "--direction", "y")
    assert picked["handle"]["a_hw"] == pytest.approx(handle["y_h"], rel=1e-12)
    by_number = _exposure(capsys, "--signal", path, "--record", "3")
    assert by_number["handle"]["a_hw"] == pytest.approx(handle["z_h"], rel=1e-12)


def _one_line(capsys, argv, fragment, tmp_path):
    before = sorted(p.name for p in tmp_path.iterdir())
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 2 and out == "" and err.count("\n") == 1 and fragment in err, err
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_files_that_cannot_be_read_are_one_line(capsys, tmp_path):
    t, a = _signal(n=2000)
    unknown = _uff(tmp_path, _time_set(t, a, unit="furlong/fortnight^2"), name="unknown.uff")
    _one_line(capsys, ["exposure", "--signal", unknown], "unit 'furlong/fortnight^2' is not known", tmp_path)
    none = _uff(tmp_path, _time_set(t, a, unit=""), name="none.uff")
    _one_line(capsys, ["exposure", "--signal", none], "states no unit", tmp_path)
    good = _uff(tmp_path, _time_set(t, a), _time_set(t, a, direction=1), name="good.uff")
    _one_line(capsys, ["exposure", "--signal", good, "--record", "9"], "there is no record 9", tmp_path)
    _one_line(capsys, ["exposure", "--signal", good], "give --record N (one record)", tmp_path)
    raw = (tmp_path / "good.uff").read_bytes()
    (tmp_path / "cut.uff").write_bytes(raw[: len(raw) * 3 // 4])
    _one_line(capsys, ["exposure", "--signal", str(tmp_path / "cut.uff")], "truncated", tmp_path)
    (tmp_path / "text.uff").write_text("time_s,acceleration_m_s2\n0,1\n")
    _one_line(
        capsys,
        ["exposure", "--signal", str(tmp_path / "text.uff")],
        "is not a whole Universal File",
        tmp_path,
    )
    frf = _uff(tmp_path, _time_set(t, a, func_type=4), name="frf.uff")
    _one_line(capsys, ["exposure", "--signal", frf], "not a time response", tmp_path)
    _one_line(
        capsys,
        ["exposure", "--signal", good, "--record", "1", "--fs", "5000"],
        "states its sample rate",
        tmp_path,
    )
    csv = tmp_path / "r.csv"
    csv.write_text("acceleration_m_s2\n1\n2\n")
    _one_line(
        capsys,
        ["exposure", "--signal", str(csv), "--fs", "5000", "--record", "1"],
        "--record does not apply",
        tmp_path,
    )


def test_frfs_written_and_read_back(tmp_path):
    from avglove.uff import read_uff, write_frfs

    f = np.geomspace(1, 1000, 50)
    curves = {"palm": np.exp(-1j * f / 100) / (1 + f / 50), "finger": 1 / (1 + 1j * f / 300)}
    records = read_uff(write_frfs(tmp_path / "t.uff", f, curves), "--uff")
    assert [r.name for r in records] == ["palm", "finger"] and [r.rsp_dir for r in records] == [1, 2]
    for record, curve in zip(records, curves.values(), strict=True):
        np.testing.assert_array_equal(record.data, curve)
        np.testing.assert_array_equal(record.x, f)


def test_curves_written_by_one_command_are_read_by_the_next(capsys, tmp_path):
    """transmissibility --uff then compare --measured: the model against itself; impedance --uff then
    fit-hand --measured: the CSV's fit."""
    from avglove.studies.fit.hand import ImpedanceMeasurement
    from avglove.studies.measured import read_measured

    f = ["10", "20", "40", "80", "160", "315"]
    t = tmp_path / "t.uff"
    assert main(["transmissibility", "--freq", *f, "--uff", str(t), "--quiet"]) == 0
    freq, columns = read_measured(t)
    assert sorted(columns) == sorted(
        ["palm", "finger", "palm_ungloved", "finger_ungloved", "palm_relative", "finger_relative"]
    )
    from avglove import GEL_GLOVE, transmissibility

    model = transmissibility(GEL_GLOVE, freq)
    np.testing.assert_allclose(columns["palm_relative"], model.palm.relative, rtol=1e-14)
    np.testing.assert_allclose(columns["finger"], model.finger.gloved, rtol=1e-14)
    z = tmp_path / "z.uff"
    assert main(["impedance", "--uff", str(z), "--quiet"]) == 0
    capsys.readouterr()
    measured = ImpedanceMeasurement.from_csv(z)
    from avglove.metrics.impedance import driving_point

    point = driving_point("thesis")
    np.testing.assert_allclose(measured.modulus, point.modulus, rtol=1e-14)
    np.testing.assert_allclose(measured.phase_deg, point.phase_deg, rtol=1e-12, atol=1e-12)


def test_a_fit_reads_t_p_and_t_f_records(tmp_path):
    from avglove.studies.fit import Measurement
    from avglove.uff import write_frfs

    f = np.array([25.0, 31.5, 40.0, 50.0])
    path = write_frfs(tmp_path / "m.uff", f, {"T_p": 0.9 - 0.1j * f / 100, "finger_relative": 1.1 + 0j * f})
    m = Measurement.from_csv(path)
    np.testing.assert_array_equal(m.frequency_hz, f)
    np.testing.assert_allclose(m.T_p, np.abs(0.9 - 0.1j * f / 100), rtol=1e-15)
    np.testing.assert_allclose(m.T_f, 1.1, rtol=1e-15)


def test_frf_records_that_cannot_be_read(tmp_path):
    from avglove.errors import AvgloveError
    from avglove.uff import read_frfs, write_frfs

    f = np.array([10.0, 20.0])
    unnamed = write_frfs(tmp_path / "u.uff", f, {"H1": [1.0, 1.0]})
    with pytest.raises(AvgloveError, match="no record names a column"):
        read_frfs(unnamed, "--measured", ("palm_relative",))
    twice = write_frfs(tmp_path / "d.uff", f, {"T_p": [1.0, 1.0], "palm_relative": [1.0, 1.0]})
    with pytest.raises(AvgloveError, match="two records name T_p"):
        read_frfs(twice, "--measured", ("T_p",), aliases={"palm_relative": "T_p"})
    t, a = _signal(n=100)
    time = _uff(tmp_path, _time_set(t, a) | {"id1": "T_p"}, name="time.uff")
    with pytest.raises(AvgloveError, match="is a time response, not a frequency response function"):
        read_frfs(time, "--measured", ("T_p",))


def test_records_chosen_by_number_whatever_their_names(capsys, tmp_path):
    from avglove.studies.fit import Measurement
    from avglove.studies.measured import read_measured
    from avglove.uff import write_frfs

    f = np.array([25.0, 31.5, 40.0])
    path = write_frfs(tmp_path / "m.uff", f, {"H 1": [0.9, 0.8, 0.7], "H 2": [1.1, 1.2, 1.3]})
    _, columns = read_measured(path, "--measured", {"finger_relative": 1, "T_p": 2})
    np.testing.assert_array_equal(columns["finger_relative"], [0.9, 0.8, 0.7])
    np.testing.assert_array_equal(columns["palm_relative"], [1.1, 1.2, 1.3])
    m = Measurement.from_csv(path, "--measured", {"T_p": 1})
    np.testing.assert_array_equal(m.T_p, [0.9, 0.8, 0.7])
    assert m.T_f is None
    assert main(["compare", "--measured", str(path), "--record", "T_p=1", "T_p=2"]) == 2
    assert "--record gives T_p twice" in capsys.readouterr().err
    assert main(["compare", "--measured", str(path), "--record", "nose=1"]) == 2
    assert "'nose' is not one of" in capsys.readouterr().err
    csv = tmp_path / "m.csv"
    csv.write_text("frequency_hz,T_p\n25,1.0\n")
    assert main(["fit", "--measured", str(csv), "--record", "T_p=1", "--out", str(tmp_path / "fit")]) == 2
    assert "--record does not apply" in capsys.readouterr().err and not (tmp_path / "fit").exists()
