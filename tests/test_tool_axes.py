"""A tool along more than one axis: forces by axis, a hand per axis, the handle's and the hand's a_hv."""

import json

import numpy as np
import pytest

from avglove import GEL_GLOVE, AvgloveError
from avglove.cli import main
from avglove.core.tool import ToolParameters
from avglove.excitation import RotatingUnbalance
from avglove.metrics.weighting import wh_weighting
from avglove.studies.tool import ToolAxis, triaxial_tool_response, unbalance_forces

MOUNTED = ["--tool-mass", "2.5", "--handle-mass", "0.3", "--mount-stiffness", "5e4"]


def _tool(capsys, *argv):
    code = main(["tool", *argv, "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    return json.loads(out)


def test_an_unbalance_across_a_symmetric_tool_and_hand_is_sqrt_2_times_one_axis(capsys):
    """The same hand on x_h and z_h, the glove on both, one mount: a_hv = sqrt(2) x the one-axis a_hw."""
    one = _tool(capsys, "--excitation", "unbalance", *MOUNTED)
    both = _tool(
        capsys,
        "--excitation",
        "unbalance",
        "--rotation-axis",
        "y_h",
        "--hand-x",
        "thesis",
        "--glove-axes",
        "x_h,z_h",
        *MOUNTED,
    )
    assert (
        list(both["configurations"]) == list(one["configurations"]) == ["bare", "glove", "mount", "combined"]
    )
    for name, single in one["configurations"].items():
        total = both["configurations"][name]
        for site in ("handle", "palm", "fingers"):
            assert total[f"a_hv_{site}"] == pytest.approx(np.sqrt(2) * single[f"a_hw_{site}"], rel=1e-12), (
                name,
                site,
            )
            for axis in ("x_h", "z_h"):
                assert total["a_hw"][axis][site] == pytest.approx(single[f"a_hw_{site}"], rel=1e-12)
        assert total["A8"] == pytest.approx(np.sqrt(2) * single["A8"], rel=1e-12)
        assert total["A8_axis"]["z_h"] == pytest.approx(single["A8"], rel=1e-12)
        assert both["day"][name]["A8"] == pytest.approx(total["A8"], rel=1e-12)
    assert both["hand_axes"] == ["x_h", "z_h"]
    assert both["versus_bare"]["mount"]["handle"] == pytest.approx(
        one["versus_bare"]["mount"]["handle"], rel=1e-9
    )


def test_the_two_axes_of_an_unbalance_are_90_degrees_apart():
    forces = unbalance_forces(RotatingUnbalance(2e-4, 140.0), "x_h")
    y, z = forces["y_h"].amplitude_n[0], forces["z_h"].amplitude_n[0]
    assert list(forces) == ["y_h", "z_h"]
    assert abs(y) == pytest.approx(abs(z), rel=1e-15) and np.angle(z / y) == pytest.approx(
        -np.pi / 2, abs=1e-15
    )


def test_an_axis_without_a_hand_is_the_tool_alone_in_closed_form():
    """The free tool: rigid, a = F / (m_T + m_hd); on its mount, the 2-DOF solution written out."""
    rotor = RotatingUnbalance(2e-4, 140.0)
    f = rotor.harmonics()
    omega, F = 2 * np.pi * 140.0, rotor.amplitude_n
    w = float(wh_weighting(np.array([140.0]))[0])
    rigid = triaxial_tool_response([ToolAxis("y_h", f)], GEL_GLOVE, ToolParameters(2.5, 0.3))
    assert rigid.hand_axes == () and set(rigid.a_hv("bare")) == {"handle"}
    assert rigid.a_hv("glove")["handle"] == pytest.approx(w * F / 2.8 / np.sqrt(2), rel=1e-12)
    k, c, m_T, m_hd = 5e4, 12.0, 2.5, 0.3
    mounted = triaxial_tool_response([ToolAxis("y_h", f)], GEL_GLOVE, ToolParameters(m_T, m_hd, k, c))
    K = k + 1j * omega * c
    A = np.array([[K - omega**2 * m_T, -K], [-K, K - omega**2 * m_hd]])
    x_handle = np.linalg.solve(A, [F, 0.0])[1]
    expected = w * omega**2 * abs(x_handle) / np.sqrt(2)
    assert mounted.a_hv("mount")["handle"] == pytest.approx(expected, rel=1e-12)


def test_a_force_along_one_named_axis_gives_the_one_axis_numbers(capsys):
    one = _tool(capsys, "--blow-hz", "25", "--harmonics", "60")
    named = _tool(capsys, "--blow-hz", "25", "--harmonics", "60", "--force-axis", "z_h")
    for name, single in one["configurations"].items():
        assert named["configurations"][name]["a_hv_handle"] == pytest.approx(single["a_hw_handle"], rel=1e-15)
        assert named["configurations"][name]["a_hv_fingers"] == pytest.approx(
            single["a_hw_fingers"], rel=1e-15
        )
    # the blows along x_h, where no hand is given: the tool alone, no palm or finger value
    along_x = _tool(capsys, "--blow-hz", "25", "--harmonics", "60", "--force-axis", "x_h")
    assert along_x["hand_axes"] == [] and "a_hv_palm" not in along_x["configurations"]["bare"]
    assert "x_h: no hand-arm model (--hand-x): the handle only, no palm or finger value" in along_x["notes"]


def test_a_force_per_axis_is_the_root_sum_of_each_axis_alone(capsys, tmp_path):
    both = tmp_path / "both.csv"
    both.write_text("frequency_hz,amplitude_x_h_n,amplitude_z_h_n\n60,20,30\n120,5,0\n")
    data = _tool(capsys, "--excitation", "spectrum", "--force-spectrum", str(both), "--hand-x", "dong2013-x")
    alone = {}
    for axis, column in (("x_h", "20\n120,5"), ("z_h", "30\n120,0")):
        path = tmp_path / f"{axis}.csv"
        path.write_text(f"frequency_hz,amplitude_n\n60,{column}\n")
        hand = ["--hand", "dong2013-x"] if axis == "x_h" else []
        alone[axis] = _tool(capsys, "--excitation", "spectrum", "--force-spectrum", str(path), *hand)
    for name, total in data["configurations"].items():
        for site in ("handle", "palm", "fingers"):
            # the glove's model is not for x_h (--glove-axes): the bare hand there
            parts = [
                alone["x_h"]["configurations"]["bare"][f"a_hw_{site}"],
                alone["z_h"]["configurations"][name][f"a_hw_{site}"],
            ]
            assert total[f"a_hv_{site}"] == pytest.approx(np.sqrt(np.sum(np.square(parts))), rel=1e-12)
    assert data["axes"]["x_h"]["glove"] is False and data["axes"]["z_h"]["glove"] is True
    glove = data["configurations"]["glove"]["a_hw"]["x_h"]
    assert glove == pytest.approx(data["configurations"]["bare"]["a_hw"]["x_h"], rel=1e-15)


def test_the_three_axis_files(capsys, tmp_path):
    out = tmp_path / "out"
    argv = ["tool", "--excitation", "unbalance", "--rotation-axis", "z_h", "--out", str(out), "--quiet"]
    assert main(argv) == 0
    capsys.readouterr()
    columns = (out / "tool.csv").read_text().splitlines()[0].split(",")
    assert (
        columns[:2] == ["frequency_hz", "x_h_force_amplitude_n"]
        and "y_h_glove_a_handle_amplitude_m_s2" in columns
    )
    data = json.loads((out / "tool.json").read_text())
    assert data["settings"]["A8_from"].startswith("handle a_hv")
    assert data["settings"]["force"]["axes"]["x_h"].endswith("(cos on x_h)")


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--rotation-axis", "y_h"], "--rotation-axis does not apply to --excitation pulse"),
        (
            ["--excitation", "unbalance", "--rotation-axis", "y_h", "--force-axis", "x_h"],
            "--force-axis does not apply with --rotation-axis",
        ),
        (["--hand-x", "dong2013-x", "--optimize", "mount"], "--optimize designs for one axis"),
        (["--hand", "dong2007-grip", "--hand-z", "thesis"], "both name the hand on z_h"),
        (["--glove-axes", "w_h"], "axes from x_h, y_h, z_h"),
        (
            ["--excitation", "unbalance", "--rotation-axis", "y_h", "--absorber", "nltva"],
            "a nonlinear absorber on a tool no hand holds",
        ),
    ],
)
def test_three_axis_option_errors(capsys, tmp_path, argv, message):
    out = tmp_path / "out"
    assert main(["tool", *argv, "--out", str(out)]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err.count("\n") == 1 and message in captured.err, captured.err
    assert not out.exists()


@pytest.mark.parametrize(
    "content, message",
    [
        (
            "frequency_hz,amplitude_n,amplitude_x_h_n\n50,1,1\n",
            "amplitude_n (one axis) beside a column per axis",
        ),
        ("frequency_hz\n50\n", "give amplitude_n or a column per axis"),
        ("frequency_hz,amplitude_x_h_n,amplitude_y_h_n\n50,0,0\n", "the force is 0 at every frequency"),
    ],
)
def test_a_force_spectrum_by_axis_that_cannot_be_read(capsys, tmp_path, content, message):
    path = tmp_path / "f.csv"
    path.write_text(content)
    assert main(["tool", "--excitation", "spectrum", "--force-spectrum", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err, err


def test_axes_given_twice_are_refused():
    f = RotatingUnbalance(2e-4, 140.0).harmonics()
    with pytest.raises(AvgloveError, match="give each axis once"):
        triaxial_tool_response([ToolAxis("x_h", f), ToolAxis("x_h", f)], GEL_GLOVE, ToolParameters(2.5, 0.3))
