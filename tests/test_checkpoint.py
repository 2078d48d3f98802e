"""Checkpoints are data: a pickle is refused unexecuted, every defect is one line, resuming is exact."""

from __future__ import annotations

import io
import json
import pickle
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import numpy as np
import pytest

import avglove.optimize.checkpoint as checkpoint_module
from avglove.cli import main
from avglove.errors import AvgloveError
from avglove.optimize.nsga2 import run_nsga2
from avglove.optimize.problem import GloveProblem
from avglove.optimize.settings import OptimizationSettings

SETTINGS = OptimizationSettings(pop_size=8, n_generations=10, seed=4, checkpoint_every=2)


class _Trap:
    """Unpickling this object creates the file ``path``: what a hostile checkpoint would do."""

    def __init__(self, path: str) -> None:
        self.path = path

    def __reduce__(self):
        return (Path.write_text, (Path(self.path), "pwned"))


def _cli(*argv):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main([str(a) for a in argv])
    return code, out.getvalue(), err.getvalue()


@pytest.mark.parametrize(
    "argv, names",
    [
        (["optimize", "--range", "low"], ["low/checkpoint.npz", "low/checkpoint.pkl"]),
        (
            ["robust", "optimize", "--range", "low", "--subjects", "3", "--in-process"],
            [
                "low/nominal/checkpoint.npz",
                "low/checkpoint.npz",
                "low/checkpoint.pkl",
                "low/nominal/checkpoint.pkl",
            ],
        ),
    ],
    ids=["optimize", "robust optimize"],
)
def test_a_pickle_under_any_checkpoint_name_is_refused_and_never_run(tmp_path, argv, names):
    for name in names:
        out = tmp_path / name.replace("/", "_")
        target = out / name
        target.parent.mkdir(parents=True)
        marker = tmp_path / f"pwned-{target.name}"
        target.write_bytes(pickle.dumps(_Trap(str(marker))))
        code, stdout, err = _cli(
            *argv, "--pop", "4", "--generations", "3", "--quiet", "--out", out, "--resume"
        )
        assert code == 2 and stdout == "" and err.count("\n") == 1, (name, err)
        assert "checkpoint" in err and not marker.exists(), (name, err)


@pytest.fixture
def interrupted(tmp_path, interrupt_at):
    """A valid checkpoint of a run interrupted at generation 7."""
    path = tmp_path / "checkpoint.npz"
    interrupt_at(GloveProblem("high"), SETTINGS, path, 7)
    return path


def _rewrite(path: Path, change) -> None:
    with np.load(path, allow_pickle=False) as data:
        contents = {k: data[k] for k in data.files}
    meta = json.loads(str(contents["meta"]))
    change(contents, meta)
    contents["meta"] = np.array(json.dumps(meta))
    np.savez(path, **contents)  # the name ends in .npz: written in place


def test_a_checkpoint_is_arrays_and_plain_json(interrupted):
    with np.load(interrupted, allow_pickle=False) as data:
        assert set(data.files) == {"meta", *checkpoint_module._ARRAYS}
        assert all(data[k].dtype != object for k in data.files)
        meta = json.loads(str(data["meta"]))
    assert meta["format"] == "avglove-nsga2-checkpoint" and meta["format_version"] == 2
    assert meta["rng"]["bit_generator"] == "PCG64" and meta["generation"] == 7
    assert meta["settings_sha256"] == checkpoint_module.settings_sha256(meta["fingerprint"])
    source = Path(checkpoint_module.__file__).read_text()
    assert "import pickle" not in source and "pickle.load" not in source


def test_resume_from_the_data_checkpoint_is_exact(interrupted):
    whole = run_nsga2(GloveProblem("high"), SETTINGS)
    resumed = run_nsga2(GloveProblem("high"), SETTINGS, checkpoint=interrupted, resume=True)
    np.testing.assert_array_equal(resumed.X, whole.X)
    np.testing.assert_array_equal(resumed.F, whole.F)
    assert resumed.n_evaluations == whole.n_evaluations


def _truncate(path):
    path.write_bytes(path.read_bytes()[:200])


def _shape(contents, meta):
    contents["pop_X"] = contents["pop_X"][:, :3]


def _nan(contents, meta):
    contents["pop_F"][0, 1] = np.nan


def _bounds(contents, meta):
    contents["pop_X"][0, 0] = 10.0


def _version(contents, meta):
    meta["pymoo_version"] = "0.0.1"


def _format_version(contents, meta):
    meta["format_version"] = 99


def _hash(contents, meta):
    meta["fingerprint"]["seed"] = 5


def _progress(contents, meta):
    contents["hypervolume"] = contents["hypervolume"][:-1]


def _dtype(contents, meta):
    contents["pop_rank"] = contents["pop_rank"].astype(float)


@pytest.mark.parametrize(
    "damage, message",
    [
        (_truncate, "is not an avglove checkpoint"),
        (_shape, "has pop_X of shape (8, 3)"),
        (_nan, "has pop_F values that are not finite"),
        (_bounds, "has pop_X outside the variables' bounds"),
        (_version, "was written by pymoo '0.0.1'"),
        (_format_version, "has format version 99"),
        (_hash, "has settings that do not match their hash"),
        (_dtype, "has pop_rank of shape (8,) and dtype float64"),
        (_progress, "has 5 hypervolume values; expected one per generation done (6)"),
    ],
)
def test_each_defect_is_one_line_naming_it(interrupted, damage, message):
    if damage is _truncate:
        damage(interrupted)
    else:
        _rewrite(interrupted, damage)
    with pytest.raises(AvgloveError, match="checkpoint") as info:
        run_nsga2(GloveProblem("high"), SETTINGS, checkpoint=interrupted, resume=True)
    text = str(info.value)
    assert message in text and "\n" not in text, text


def test_other_settings_are_named(interrupted):
    other = OptimizationSettings(pop_size=8, n_generations=12, seed=4, checkpoint_every=2)
    with pytest.raises(AvgloveError, match=r"was written with other settings \(n_generations\)"):
        run_nsga2(GloveProblem("high"), other, checkpoint=interrupted, resume=True)
