"""What a comparison writes: the report and its figures, then comparison.json, into a locked output folder.

The case folders (``cases/<folder>/summary.json``, ``timeseries.csv``) are
written by the runs as they finish (:mod:`exu_synchro.comparison.store`);
comparison.json comes last, so its presence means that everything it lists is
complete.
"""

from __future__ import annotations

import contextlib
import json
from pathlib import Path

from .files import atomic_write, locked_output_folder
from .html import write_report

__all__ = ["write_outputs", "comparison_folder", "COMPARISON_FILE", "REPORT_FILE"]

COMPARISON_FILE = "comparison.json"
REPORT_FILE = "report.html"


@contextlib.contextmanager
def comparison_folder(out_dir):
    """Create and lock the output folder of a comparison for the time of a ``with`` block.

    The previous comparison.json and report.html are removed first: they
    described an earlier comparison, and a run killed before the end must not
    leave one that looks complete.

    Raises
    ------
    OutputError
        When the folder cannot be used or another process holds its lock.
    """
    with locked_output_folder(out_dir) as out:
        for name in (COMPARISON_FILE, REPORT_FILE):
            (out / name).unlink(missing_ok=True)
        yield out


def write_outputs(
    comparison, out_dir, schedule=None, report: bool = True, figures: bool = True, settings=None
) -> dict[str, Path]:
    """Write the report (optionally, with or without its figures) and then comparison.json; list every file.

    ``settings`` (:class:`~exu_synchro.report.settings.ReportSettings`, optional) is passed to the report.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files = {}
    for run in comparison.good:
        files.update({f"{run.label}/{key}": path for key, path in run.files.items()})
    if report and comparison.good:
        files.update(write_report(comparison, out, schedule, figures, settings))
    files["comparison"] = out / COMPARISON_FILE
    with atomic_write(files["comparison"], "w") as handle:
        handle.write(json.dumps(comparison.data, indent=2) + "\n")
    return files
