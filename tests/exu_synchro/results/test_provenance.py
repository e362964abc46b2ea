"""Every summary.json says what made it: versions, the case's digest, the commit, the command that reproduces it."""

import json
import shlex
import shutil
import subprocess
import warnings
from importlib.metadata import version
from pathlib import Path

import pytest

from exu_synchro import simulate
from exu_synchro.cli import main
from exu_synchro.results import case_sha256
from exu_synchro.results.provenance import git_commit

ROOT = Path(__file__).resolve().parents[3]


def _provenance(result, tmp_path, **options):
    return json.loads(result.save_summary(tmp_path / "summary.json", **options).read_text())["provenance"]


def test_the_block_names_the_versions_and_the_case_digest(shipped_run, tmp_path):
    result = shipped_run("generic_synchronizer")
    block = _provenance(result, tmp_path)
    assert block["versions"]["exu-synchro"] == version("exu-synchro")
    assert block["versions"]["exudyn"] == version("exudyn")
    assert block["case_sha256"] == case_sha256(result.case) and len(block["case_sha256"]) == 64
    int(block["case_sha256"], 16)


def test_the_commit_is_the_checkouts_when_there_is_one(shipped_run, tmp_path):
    block = _provenance(shipped_run("generic_synchronizer"), tmp_path)
    git = shutil.which("git")
    head = git and subprocess.run([git, "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True).stdout.strip()
    if head:
        assert block["git_commit"] == head == git_commit()
    else:
        assert "git_commit" not in block  # silently absent


def test_the_recorded_command_reproduces_the_run(shipped_run, tmp_path):
    result = shipped_run("generic_synchronizer")
    command = _provenance(result, tmp_path)["command"]
    arguments = shlex.split(command)
    assert arguments[:2] == ["exu-synchro", "run"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main([*arguments[1:], "--out", str(tmp_path / "again"), "--no-figures"]) == 0
    again = json.loads((tmp_path / "again" / "summary.json").read_text())
    assert again["provenance"]["case_sha256"] == case_sha256(result.case)
    assert again["shift_time"] == result.metrics["shift_time"]


def test_a_progress_callback_keeps_the_command(shipped_run):
    """Watching a run does not change it: the command still reproduces it."""
    case = shipped_run("generic_synchronizer").case
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = simulate(case, progress=lambda t, end: None)
    assert result.command == shipped_run("generic_synchronizer").command is not None


def test_a_given_command_is_recorded(shipped_run, tmp_path):
    given = "exu-synchro run cases/generic_synchronizer.toml --set cam.speed_rpm=180"
    assert _provenance(shipped_run("generic_synchronizer"), tmp_path, command=given)["command"] == given


def test_no_command_for_a_case_changed_in_python_or_integrator_options(shipped_run, tmp_path):
    case = shipped_run("generic_synchronizer").case
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        changed = case.updated({"simulation.step_size_ms": 0.05})
        runs = [simulate(changed), simulate(case, "radau", rtol=1e-6)]
    for run in runs:
        assert run.command is None and _provenance(run, tmp_path)["command"] is None


@pytest.mark.parametrize("name", ["robotized_2to3_cycloidal", "robotized_2to3_constant_speed"])
def test_the_digest_is_of_the_validated_case(shipped_run, name):
    """A variant (``extends``) and the same values given in Python have one digest; a changed value another."""
    case = shipped_run(name).case
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert case_sha256(case.updated({})) == case_sha256(case)
        assert case_sha256(case.updated({"cam.speed_rpm": case.cam.speed_rpm + 1.0})) != case_sha256(case)
