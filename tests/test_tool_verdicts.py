"""What ``avglove tool`` says a user needs: each treatment's change per site, a mount that sags too far, and
inputs that drive nothing (issue 43's tool findings)."""

from __future__ import annotations

import json

import pytest

from avglove.cli import main
from avglove.core.tool import ToolParameters
from avglove.studies.tool import PERCUSSIVE_TOOL, ROTARY_TOOL, mount_sag


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_each_treatment_is_compared_with_the_bare_hand_site_by_site(capsys):
    code, out, err = run(
        capsys, "tool", "--blow-hz", "25", "--peak-force-n", "1500", "--hours", "2", "--json"
    )
    assert code == 0, err
    data = json.loads(out)
    bare, glove = data["configurations"]["bare"], data["configurations"]["glove"]
    for site in ("handle", "palm", "fingers"):
        expected = glove[f"a_hw_{site}"] / bare[f"a_hw_{site}"] - 1
        assert data["versus_bare"]["glove"][site] == pytest.approx(expected, rel=1e-12), site
    # the breaker of the issue: the glove lowers the handle's a_hw (and A(8)) but raises the fingers'
    assert data["versus_bare"]["glove"]["handle"] < 0 < data["versus_bare"]["glove"]["fingers"]
    code, text, _ = run(capsys, "tool", "--blow-hz", "25", "--peak-force-n", "1500", "--hours", "2")
    lines = text.splitlines()
    assert lines[1].startswith("versus the bare hand")
    glove_line = next(line for line in lines if line.strip().startswith("glove:"))
    assert "lowers the handle's" in glove_line and "raises" in glove_line and "the fingers'" in glove_line
    assert f"fingers {data['versus_bare']['glove']['fingers']:+.1%}" in glove_line


def test_a_mount_that_sags_beyond_the_bound_is_warned_about(capsys):
    code, out, err = run(capsys, "tool", "--mount-stiffness", "1e4", "--json")
    assert code == 0
    sag = json.loads(out)["settings"]["mount_sag"]
    assert sag["sag_mm"] == pytest.approx(10.0) and sag["admissible"] is False
    assert len(err.strip().splitlines()) == 1 and "sink 10 mm under a 100 N feed force" in err
    code, out, err = run(capsys, "tool", "--mount-stiffness", "3e4", "--json")
    assert code == 0 and err == "" and json.loads(out)["settings"]["mount_sag"]["admissible"] is True


def test_the_example_tools_mounts_carry_the_feed_force():
    for example in (PERCUSSIVE_TOOL, ROTARY_TOOL):
        assert mount_sag(example.tool)["admissible"], example.name
    assert mount_sag(ToolParameters(5.0, 0.4)) is None


def test_a_force_that_drives_nothing_is_refused_and_no_power_is_no_share(tmp_path, capsys):
    zero = tmp_path / "zero.csv"
    zero.write_text("frequency_hz,amplitude_n\n40,0\n80,0\n")
    code, _, err = run(capsys, "tool", "--excitation", "spectrum", "--force-spectrum", str(zero))
    assert code == 2 and "the force is 0 at every frequency" in err and str(zero) in err
    undamped = ["--set", "c_0=0", "c_w=0", "c_1=0", "c_2=0", "c_3=0", "--glove", "none", "--json"]
    code, out, err = run(capsys, "tool", *undamped)
    assert code == 0, err
    shares = json.loads(out)["configurations"]["bare"]["power_share"]
    assert shares and all(v is None for v in shares.values())


def test_an_impossible_feed_force_names_its_options(capsys):
    code, _, err = run(
        capsys, "tool", "--optimize", "mount", "--feed-force-n", "1000", "--max-deflection-mm", "1"
    )
    assert code == 2 and err.startswith("avglove tool: error: --feed-force-n 1000 with --max-deflection-mm 1")
