"""Finished runs kept on disk, so that a comparison run again (after a kill, say) does not simulate them again.

A run's folder holds, written in this order and each atomically:
``timeseries.csv``, ``result.pickle`` (the result object the report is drawn
from, with the warnings of the run), ``fingerprint.json`` and last
``summary.json``. A run counts as finished when its summary.json is there and
its fingerprint equals that of the run asked for: the SHA-256 of the case data,
the integrator, the versions of exu_synchro, Exudyn, NumPy and SciPy and the
source of ``exu_synchro`` and ``cam_fem``, so a changed case, integrator or
program is simulated again. The pickle is read back only from a folder the
comparison itself wrote; like any pickle it must not come from elsewhere.
"""

from __future__ import annotations

import functools
import hashlib
import json
import pickle
from dataclasses import dataclass
from importlib.metadata import version
from pathlib import Path

import cam_fem

from ..report.files import atomic_write

__all__ = [
    "RunStore",
    "fingerprint",
    "program_versions",
    "SUMMARY_FILE",
    "TIMESERIES_FILE",
    "RESULT_FILE",
    "FINGERPRINT_FILE",
]

SUMMARY_FILE = "summary.json"
TIMESERIES_FILE = "timeseries.csv"
RESULT_FILE = "result.pickle"
FINGERPRINT_FILE = "fingerprint.json"
PACKAGES = ("exu-synchro", "exudyn", "numpy", "scipy")


@functools.cache
def program_versions() -> dict[str, str]:
    """Versions of the program and of what computes with it, and a digest of the source."""
    digest = hashlib.sha256()
    for root in (Path(__file__).resolve().parents[1], Path(cam_fem.__file__).resolve().parent):
        for path in sorted(root.rglob("*.py")):
            digest.update(f"{root.name}/{path.relative_to(root).as_posix()}\0".encode())
            digest.update(path.read_bytes())
    return {**{package: version(package) for package in PACKAGES}, "source_sha256": digest.hexdigest()}


def fingerprint(case_data: dict, integrator: str) -> str:
    """SHA-256 of what a run's outcome depends on: the case data, the integrator, the program."""
    content = {"case": case_data, "integrator": integrator, "program": program_versions()}
    text = json.dumps(content, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest()


@dataclass(frozen=True)
class RunStore:
    """Where one run is kept, and the fingerprint of the run asked for.

    Attributes
    ----------
    folder : Path
    fingerprint : str
    """

    folder: Path
    fingerprint: str

    @property
    def files(self) -> dict[str, Path]:
        """The run's summary.json and timeseries.csv (the files a comparison lists)."""
        return {"summary": self.folder / SUMMARY_FILE, "timeseries": self.folder / TIMESERIES_FILE}

    def load(self):
        """The stored result and its warnings when this run finished earlier, else None."""
        try:
            if not (self.folder / SUMMARY_FILE).is_file() or not (self.folder / TIMESERIES_FILE).is_file():
                return None
            stored = json.loads((self.folder / FINGERPRINT_FILE).read_text())
            if stored.get("fingerprint") != self.fingerprint:
                return None
            with (self.folder / RESULT_FILE).open("rb") as handle:
                kept = pickle.load(handle)
            return kept["result"], kept["warnings"]
        except Exception:  # unreadable, from an older program, or not ours: simulate again
            return None

    def save(self, result, warnings: list[str]) -> dict[str, Path]:
        """Write the run's files; summary.json last, so its presence means the rest is complete."""
        self.folder.mkdir(parents=True, exist_ok=True)
        for name in (SUMMARY_FILE, FINGERPRINT_FILE):  # a half-replaced folder must not look finished
            (self.folder / name).unlink(missing_ok=True)
        result.to_csv(self.folder / TIMESERIES_FILE)
        with atomic_write(self.folder / RESULT_FILE, "wb") as handle:
            pickle.dump({"result": result, "warnings": list(warnings)}, handle, protocol=pickle.HIGHEST_PROTOCOL)
        with atomic_write(self.folder / FINGERPRINT_FILE, "w") as handle:
            handle.write(json.dumps({"fingerprint": self.fingerprint, **program_versions()}, indent=2) + "\n")
        result.save_summary(self.folder / SUMMARY_FILE)
        return self.files
