"""Where a result came from: the program's versions, the case's digest, the source's commit, the command.

Every summary.json carries this block (``provenance``), so that a file found
later says what made it and how to make it again.
"""

from __future__ import annotations

import functools
import hashlib
import json
import platform
import subprocess
from importlib.metadata import version
from pathlib import Path

__all__ = ["provenance", "case_sha256", "git_commit", "PACKAGES"]

#: the distributions whose versions a result depends on
PACKAGES = ("exu-synchro", "exudyn", "numpy", "scipy")
#: the package folder, whose git commit is recorded when it is a checkout
_PACKAGE_FOLDER = Path(__file__).resolve().parents[1]


def case_sha256(case) -> str:
    """SHA-256 of the validated case: its keys as in a case file (``model_dump``), JSON with sorted keys, compact.

    Two cases with the same digest run the same model, whatever files,
    ``extends`` chains or ``--set`` overrides they came from.
    """
    text = json.dumps(case.model_dump(mode="json"), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest()


@functools.cache
def git_commit() -> str | None:
    """The commit of the git checkout the package is imported from; None for an installed copy or without git.

    The package's ``__init__.py`` must be tracked by the checkout, so that a
    copy installed inside another repository (a virtual environment in a
    clone) does not report that repository's commit.
    """
    commands = (["git", "ls-files", "--error-unmatch", "__init__.py"], ["git", "rev-parse", "HEAD"])
    try:
        outputs = [
            subprocess.run(command, cwd=_PACKAGE_FOLDER, capture_output=True, text=True, timeout=10, check=True).stdout
            for command in commands
        ]
    except (OSError, subprocess.SubprocessError):  # no git, not a checkout, not tracked
        return None
    return outputs[-1].strip() or None


def provenance(case, command: str | None) -> dict:
    """The ``provenance`` block of summary.json (docs/summary.md): versions, case digest, commit, command.

    Parameters
    ----------
    case : CaseModel
        The validated case of the run.
    command : str or None
        The command that reproduces the run (None: none is known, e.g. a case
        built or changed in Python).
    """
    block = {
        "versions": {"python": platform.python_version(), **{package: version(package) for package in PACKAGES}},
        "case_sha256": case_sha256(case),
    }
    commit = git_commit()
    if commit is not None:
        block["git_commit"] = commit
    block["command"] = command
    return block
