import csv
import re

import pytest

from avglove.cli import main
from avglove.reproduce import FIGURES
from avglove.thesis import thesis_values


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    assert main(["reproduce", "--quick", "--quiet", "--out", str(out)]) == 0
    return out


def test_every_figure_and_its_data_exist(quick):
    for name in FIGURES:
        png = quick / "figures" / f"{name}.png"
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name
        assert (quick / "data" / f"{name}.csv").stat().st_size > 0, name


def test_comparison_has_every_table_objective(quick):
    with open(quick / "comparison.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert list(rows[0]) == ["quantity", "thesis", "avglove", "rel_diff"]
    quantities = {r["quantity"]: r for r in rows}
    tables = thesis_values()["tables_5_1_to_5_3"]
    for number, name in (("5.1", "low"), ("5.2", "medium"), ("5.3", "high")):
        for set_name in ("set1", "set2", "set3"):
            for j, objective in ((9, "T_pw"), (10, "T_fw")):
                row = quantities[f"Table {number} {set_name} {objective} (avglove at tabulated parameters)"]
                assert float(row["thesis"]) == tables[name][set_name][j]
                assert abs(float(row["rel_diff"])) < 5e-3
                assert f"Table {number} {set_name} {objective} (avglove front, its {set_name})" in quantities
    assert abs(float(quantities["zone boundary finger (Hz)"]["rel_diff"])) < 1e-3
    assert sum("Table A.2" in q for q in quantities) == 24


def test_report_is_self_contained_and_shows_every_row(quick):
    html = (quick / "report.html").read_text()
    sources = re.findall(r"src='([^']*)'", html)
    assert len(sources) == len(FIGURES) and all(s.startswith("data:image/png;base64,") for s in sources)
    assert "http://" not in html and "https://" not in html
    markdown = (quick / "report.md").read_text()
    for name in FIGURES:
        assert f"figures/{name}.png" in markdown
    with open(quick / "comparison.csv", newline="") as handle:
        for row in csv.DictReader(handle):
            assert row["quantity"] in markdown
    assert markdown.count("gain of the absorber beyond the optimized glove") == 3  # one row per range
    for number in ("3.2", "4.1", "4.2", "4.3", "4.4", "4.5", "4.6", "4.7", "5.2", "5.3", "5.4", "5.5", "5.6", "5.7", "5.8"):
        assert f"Fig. {number}" in markdown, number


def test_reproduce_rejects_an_unwritable_folder(capsys, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["reproduce", "--quick", "--out", str(blocker / "out")]) == 2
    err = capsys.readouterr().err
    assert "is not a folder" in err and err.count("\n") == 1
