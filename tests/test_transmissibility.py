import numpy as np
import pytest

from avglove import (
    GEL_GLOVE,
    GLOVED,
    UNGLOVED,
    harmonic_response,
    transmissibility,
    weighted_ratio,
    weighted_transmissibility,
)
from avglove.thesis import table_set

SETS = [(r, s) for r in ("low", "medium", "high") for s in ("set1", "set2", "set3")]


@pytest.mark.parametrize("range_name, set_name", SETS)
def test_tables_5_1_to_5_3_reproduced(range_name, set_name):
    """All 18 tabulated T_pw, T_fw within 0.5% (the printed parameters are rounded)."""
    params, objectives = table_set(range_name, set_name)
    w = weighted_transmissibility(GEL_GLOVE.replace(**params), range_name)
    for name, value in (("T_pw", w.T_pw), ("T_fw", w.T_fw)):
        assert value == pytest.approx(objectives[name], rel=5e-3), f"{range_name} {set_name} {name}"


def test_table_values_discriminate_between_models():
    """The 0.5% tolerance is tight: the gel glove, or the sets of another range, fail it."""
    params, objectives = table_set("high", "set2")
    assert weighted_transmissibility(GEL_GLOVE, "high").T_pw > 1.5 * objectives["T_pw"]
    other, _ = table_set("low", "set2")
    w = weighted_transmissibility(GEL_GLOVE.replace(**other), "high")
    assert abs(w.T_fw / objectives["T_fw"] - 1) > 5e-3
    tied = weighted_transmissibility(GEL_GLOVE.replace_tied(**params), "high")  # m_g4 tied to m_g3: wrong
    assert abs(tied.T_pw / objectives["T_pw"] - 1) > 5e-3


def test_unweighted_and_relative_definitions():
    f = np.geomspace(1, 1000, 50)
    r = transmissibility(GEL_GLOVE, f)
    u = harmonic_response(UNGLOVED.assemble(GEL_GLOVE), f, Z_0=2.0)
    g = harmonic_response(GLOVED.assemble(GEL_GLOVE), f, Z_0=2.0)
    np.testing.assert_allclose(r.palm.ungloved, np.abs(u.dof("z_p")) / 2.0, rtol=1e-14)
    np.testing.assert_allclose(r.finger.gloved, np.abs(g.dof("z_f")) / 2.0, rtol=1e-14)
    np.testing.assert_allclose(r.finger.relative, r.finger.gloved / r.finger.ungloved, rtol=1e-15)


def test_a_glove_that_is_not_there_transmits_like_no_glove():
    """Vanishing glove masses and a rigid glove give the ungloved response."""
    rigid = GEL_GLOVE.replace(
        m_g1=1e-12,
        m_g2=1e-12,
        m_g3=1e-12,
        m_g4=1e-12,
        m_g5=1e-12,
        m_g6=1e-12,
        k_4=0.0,
        c_4=0.0,
        k_5=0.0,
        c_5=0.0,
        k_6=1e13,
        k_7=1e13,
        c_6=0.0,
        c_7=0.0,
    )
    r = transmissibility(rigid, np.geomspace(1, 1000, 40))
    np.testing.assert_allclose(r.palm.relative, 1.0, rtol=1e-5)
    np.testing.assert_allclose(r.finger.relative, 1.0, rtol=1e-5)


def test_weighted_ratio_against_explicit_sums():
    rng = np.random.default_rng(3)
    f = np.array([25.0, 31.6, 40.0, 50.0])
    t = rng.uniform(0.1, 2.0, (5, 4))
    from avglove import wh_weighting

    a = (2 * np.pi * f) ** 2 * wh_weighting(f)
    expected = [np.sqrt(sum((ti * ai) ** 2 for ti, ai in zip(row, a)) / sum(ai**2 for ai in a)) for row in t]
    np.testing.assert_allclose(weighted_ratio(t, f), expected, rtol=1e-14)
    np.testing.assert_allclose(weighted_ratio(t.T, f, axis=0), expected, rtol=1e-14)


def test_weighted_batch_equals_single_designs():
    k6 = np.array([1e5, 5e5, 1e6])
    batch = weighted_transmissibility(GEL_GLOVE.replace(k_6=k6), "medium")
    assert batch.T_pw.shape == (3,)
    for i, k in enumerate(k6):
        one = weighted_transmissibility(GEL_GLOVE.replace(k_6=k), "medium")
        assert batch.T_pw[i] == pytest.approx(one.T_pw, rel=1e-14)
        assert batch.T_fw[i] == pytest.approx(one.T_fw, rel=1e-14)


def test_custom_band_range_and_result_objects(tmp_path):
    w = weighted_transmissibility(GEL_GLOVE, (20, 22))
    assert w.bands.tolist() == [20, 21, 22] and w.bands_name is None
    d = w.to_dict()
    assert set(d) >= {"bands", "T_pw", "T_fw"} and d["T_pw"] == w.T_pw
    r = transmissibility(GEL_GLOVE, [10.0, 20.0])
    assert list(r.to_dict()) == ["frequency_hz", "palm", "finger"]
    assert list(r.to_dict()["palm"]) == ["ungloved", "gloved", "relative"]
    text = r.to_csv(tmp_path / "t.csv").read_text().splitlines()
    assert text[0] == (
        "frequency_hz,palm_ungloved,palm_gloved,palm_relative,finger_ungloved,finger_gloved,finger_relative"
    )
    assert float(text[1].split(",")[3]) == r.palm.relative[0]


def test_plot_returns_figure():
    fig = transmissibility(GEL_GLOVE.replace(k_6=[1e5, 1e6]), np.linspace(1, 500, 100)).plot(logy=True)
    assert len(fig.axes) == 2 and len(fig.axes[0].lines) == 2
    assert fig.axes[0].get_xlabel() == "frequency f (Hz)"


def test_one_solve_gives_every_range_and_the_screening_to_the_last_bit():
    """The designer's single solve: curves, the three ranges and the screening, as the separate calls give."""
    from avglove import RANGES, screening_estimate
    from avglove.metrics.weighting import band_centre_hz

    designs = GEL_GLOVE.replace(k_4=np.array([1500.0, 2417.0, 6000.0]), c_6=np.array([20.0, 106.0, 300.0]))
    curve = np.geomspace(1.0, 1250.0, 50)
    both = transmissibility(designs, np.concatenate([curve, band_centre_hz(np.arange(6, 32))]))
    alone = transmissibility(designs, curve)
    np.testing.assert_array_equal(both.at(curve).palm.relative, alone.palm.relative)
    np.testing.assert_array_equal(both.at(curve[::-1]).finger.gloved, alone.finger.gloved[:, ::-1])
    for name in RANGES:
        w, direct = both.weighted(name), weighted_transmissibility(designs, name)
        np.testing.assert_array_equal(w.T_pw, direct.T_pw, err_msg=name)
        np.testing.assert_array_equal(w.T_fw, direct.T_fw, err_msg=name)
        assert w.bands.tolist() == direct.bands.tolist() and w.bands_name == name
    shared = screening_estimate(designs, response=both).to_dict()
    assert shared == screening_estimate(designs).to_dict()


def test_a_result_refuses_frequencies_it_was_not_solved_at():
    from avglove.errors import AvgloveError

    r = transmissibility(GEL_GLOVE, [10.0, 100.0])
    with pytest.raises(AvgloveError, match=r"not solved at \[50.0\] Hz"):
        r.at([10.0, 50.0])
    with pytest.raises(AvgloveError, match="not solved at"):
        r.weighted("high")  # its band centres were not solved
