"""The sample inputs shipped with the package, the commands that read them, and the parameter listing."""

from __future__ import annotations

import json

import numpy as np
import pytest

from avglove.cli import main
from avglove.core.parameters import PARAMETER_NAMES
from avglove.studies.samples import SAMPLES, sample_path, write_samples


def test_the_shipped_samples_are_what_the_model_makes(tmp_path):
    """Same columns, same numbers to 1e-12 (the last digit may move with the numpy and LAPACK builds)."""
    from avglove.io import read_csv_columns

    for made in write_samples(tmp_path):
        shipped = sample_path(made.stem)
        assert made.read_text().splitlines()[0] == shipped.read_text().splitlines()[0], made.name
        names = made.read_text().splitlines()[0].split(",")
        ours, theirs = read_csv_columns(made, names), read_csv_columns(shipped, names)
        for name in names:
            np.testing.assert_allclose(
                ours[name],
                theirs[name],
                rtol=1e-12,
                atol=0,
                err_msg=f"{made.name} {name} differs from its generator",
            )


@pytest.mark.parametrize(
    "argv",
    [
        ["fit", "--measured", "{fit}", "--starts", "2", "--candidates", "256", "--out", "{out}"],
        ["compare", "--measured", "{compare}"],
        ["exposure", "--spectrum", "{exposure}"],
    ],
    ids=lambda a: a[0],
)
def test_each_command_runs_on_its_sample(capsys, tmp_path, argv):
    paths = {name: str(sample_path(name)) for name in SAMPLES} | {"out": str(tmp_path / "out")}
    assert main([a.format(**paths) for a in argv] + ["--json"]) == 0
    assert json.loads(capsys.readouterr().out)


def test_sample_prints_the_path_and_refuses_other_names(capsys):
    assert main(["sample", "fit"]) == 0
    assert capsys.readouterr().out.strip() == str(sample_path("fit"))
    assert main(["sample", "nope"]) == 2
    err = capsys.readouterr().err
    assert "'nope' is not allowed" in err and err.count("\n") == 1, err


def test_params_lists_every_parameter_with_unit_and_bounds(capsys):
    assert main(["params", "--set", "k_6=2e5", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)["parameters"]
    assert list(data) == list(PARAMETER_NAMES)
    assert (
        data["k_6"]["value"] == 2e5
        and data["k_6"]["unit"] == "N/m"
        and data["k_6"]["design_bounds"] == [1e5, 1e6]
    )
    assert (
        data["m_0"]["design_bounds"] is None
        and sum(v["design_bounds"] is not None for v in data.values()) == 9
    )


def test_params_says_which_values_table_4_1_lists_and_which_are_its_ties(capsys, thesis):
    """The Table 4.1 column: the table's value where it lists the parameter, the tie where it does not (Sec. 4.1);
    the names left-aligned under their header."""
    assert main(["params"]) == 0
    lines = capsys.readouterr().out.splitlines()
    header, rows = lines[0], {line.split()[0]: line for line in lines[1 : 1 + len(PARAMETER_NAMES)]}
    ties = thesis["table_4_1_ties"]
    assert set(rows) == set(PARAMETER_NAMES) and header.startswith("name ")
    for name, line in rows.items():
        assert line.startswith(name + " "), line
        if name in ties:
            assert f"= {ties[name]} (tie)" in line, line
        else:
            assert "(tie)" not in line and name in thesis["table_4_1_gel_glove"], name
    assert main(["params", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)["parameters"]
    assert {name: v["tied_to"] for name, v in data.items() if "tied_to" in v} == ties


def test_an_unknown_parameter_names_the_valid_ones(capsys):
    assert main(["weighted", "--set", "x=1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "avglove params" in err
    assert all(name in err for name in PARAMETER_NAMES)


def test_fit_and_compare_read_each_other_s_column_names(tmp_path, capsys):
    """One quantity, two names: fit reads compare's palm_relative/finger_relative, compare reads T_p/T_f."""
    from avglove.studies.fit import Measurement
    from avglove.studies.measured import read_measured

    ours = tmp_path / "compare_named.csv"
    ours.write_text("frequency_hz,palm_relative,finger_relative\n25,0.98,1.02\n50,0.95,1.05\n100,0.9,1.1\n")
    fit_named = tmp_path / "fit_named.csv"
    fit_named.write_text("frequency_hz,T_p,T_f\n25,0.98,1.02\n50,0.95,1.05\n100,0.9,1.1\n")
    m = Measurement.from_csv(ours)
    np.testing.assert_array_equal(m.T_p, [0.98, 0.95, 0.9])
    np.testing.assert_array_equal(m.T_f, [1.02, 1.05, 1.1])
    f, columns = read_measured(fit_named)
    assert sorted(columns) == ["finger_relative", "palm_relative"]
    np.testing.assert_array_equal(columns["palm_relative"], m.T_p)
    both = tmp_path / "both.csv"
    both.write_text("frequency_hz,T_p,palm_relative\n25,0.98,0.98\n")
    assert main(["compare", "--measured", str(both)]) == 2
    assert "columns T_p and palm_relative are the same quantity; give one of them" in capsys.readouterr().err
