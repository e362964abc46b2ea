"""What the reader of a comparison report sets: the recommendation rule, targets, and the design data of the estimates.

An optional ``[report]`` table of a TOML file (``exu-synchro compare ...
--report-settings FILE``; :func:`load_report_settings`)::

    [report]
    cone_face_width_mm = 8.0               # friction face width b of the cone (slant length)
    cone_wear_coefficient_mm3_J = 2e-5     # worn volume per friction work of the cone lining
    cone_wear_limit_um = 60.0              # wear depth the lining may lose (the ring's wear reserve)
    heat_fraction = 1.0                    # share of the friction heat that enters the cone
    cone_conductivity_W_mK = 45.0          # thermal properties of the cone (steel)
    cone_density_kg_m3 = 7850.0
    cone_specific_heat_J_kgK = 460.0

    [report.weights]                       # recommendation: lowest weighted shortfall wins
    shift_time = 2.0
    wear_groove_peak = 1.0

    [report.targets]                       # pass/fail, in the unit the report shows the metric in
    shift_time = 110.0                     # ms, at most (lower is better: a maximum)
    cone_life_shifts = 1e5                 # higher is better: a minimum

A key of ``weights`` or ``targets`` is a verdict metric (``shift_time``,
``peak_pin_force``, ...) or an engineering quantity of the report
(:data:`exu_synchro.report.engineering.QUANTITIES`). Every value that is not
given is the default below, and the report says which values were assumed.
"""

from __future__ import annotations

import difflib
import math
import tomllib
from dataclasses import dataclass, field, fields
from pathlib import Path

from ..cases import CaseError

__all__ = ["ReportSettings", "load_report_settings", "DEFAULT_WEIGHTS"]

#: the recommendation rule without ``[report.weights]``: one weight per headline of a design review
DEFAULT_WEIGHTS = {
    "shift_time": 1.0,
    "peak_shift_force": 1.0,
    "groove_velocity_step": 1.0,
    "max_impact_speed": 1.0,
    "wear_groove_peak": 1.0,
}


@dataclass(frozen=True)
class ReportSettings:
    """The report's inputs (see the module docstring); the defaults are assumptions, named in the page.

    Attributes
    ----------
    cone_face_width_mm : float
        Friction face width of the cone; a synchronizer case's own ``cone.contact_length_mm`` is used instead.
    cone_wear_coefficient_mm3_J : float
        Energy wear coefficient of the cone lining (worn volume per friction work).
    cone_wear_limit_um : float
        Wear depth the lining may lose before the ring has no wear reserve left.
    heat_fraction : float
        Share of the friction heat that flows into the cone (1: all of it, an upper bound).
    cone_conductivity_W_mK, cone_density_kg_m3, cone_specific_heat_J_kgK : float
        Thermal properties of the cone for the flash temperature estimate.
    weights : dict of metric -> float
        The recommendation rule (:data:`DEFAULT_WEIGHTS` when not given).
    targets : dict of metric -> float
        Limits in display units: a maximum where lower is better, a minimum where higher is better.
    given : tuple of str
        The keys the file set (the others are assumed defaults).
    """

    cone_face_width_mm: float = 8.0
    cone_wear_coefficient_mm3_J: float = 2e-5
    cone_wear_limit_um: float = 60.0
    heat_fraction: float = 1.0
    cone_conductivity_W_mK: float = 45.0
    cone_density_kg_m3: float = 7850.0
    cone_specific_heat_J_kgK: float = 460.0
    weights: dict[str, float] = field(default_factory=lambda: dict(DEFAULT_WEIGHTS))
    targets: dict[str, float] = field(default_factory=dict)
    given: tuple[str, ...] = ()


#: why each default is what it is (shown in the report beside an assumed value)
ASSUMPTIONS = {
    "cone_face_width_mm": "a car synchronizer cone is 6-10 mm wide",
    "cone_wear_coefficient_mm3_J": "order of a brass ring in gear oil: about 1e5 shifts on a 60 um reserve "
    "at 0.02 J/mm^2",
    "cone_wear_limit_um": "wear reserve of a car synchronizer ring (0.5 mm axial at a 7 deg cone)",
    "heat_fraction": "all of the heat into the cone: an upper bound",
    "cone_conductivity_W_mK": "steel",
    "cone_density_kg_m3": "steel",
    "cone_specific_heat_J_kgK": "steel",
}
#: (smallest, largest) accepted value of each number
_RANGES = {
    "cone_face_width_mm": (0.5, 100.0),
    "cone_wear_coefficient_mm3_J": (1e-12, 1.0),
    "cone_wear_limit_um": (0.1, 1e4),
    "heat_fraction": (0.0, 1.0),
    "cone_conductivity_W_mK": (0.01, 1000.0),
    "cone_density_kg_m3": (100.0, 30000.0),
    "cone_specific_heat_J_kgK": (10.0, 10000.0),
}


def load_report_settings(path, known_metrics) -> ReportSettings:
    """The ``[report]`` table of a TOML file (a file without one gives the defaults).

    Parameters
    ----------
    path : str or Path
    known_metrics : iterable of str
        The keys ``weights`` and ``targets`` may name (verdict metrics and engineering quantities).

    Raises
    ------
    CaseError
        Unreadable or malformed file, an unknown key (with the close matches), a value that is no
        number or out of range.
    """
    source = str(path)
    try:
        data = tomllib.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as error:
        raise CaseError(source, [("report", f"cannot read the report settings: {error}")]) from None
    table = data.get("report", {})
    if not isinstance(table, dict):
        raise CaseError(source, [("report", "must be a table")])
    return report_settings(table, known_metrics, source)


def report_settings(table: dict, known_metrics, source: str = "<report settings>") -> ReportSettings:
    """:class:`ReportSettings` from the content of a ``[report]`` table (checked as in :func:`load_report_settings`)."""
    known = set(known_metrics)
    numbers = {f.name for f in fields(ReportSettings)} - {"weights", "targets", "given"}
    problems: list[tuple[str, str]] = []
    values: dict[str, object] = {}
    for key, value in table.items():
        if key in ("weights", "targets"):
            values[key] = _metric_table(f"report.{key}", value, known, problems, positive=(key == "weights"))
        elif key in numbers:
            low, high = _RANGES[key]
            if _number(value) and low <= value <= high:
                values[key] = float(value)
            else:
                problems.append((f"report.{key}", f"must be a number in [{low:g}, {high:g}], got {value!r}"))
        else:
            problems.append((f"report.{key}", _unknown(key, numbers | {"weights", "targets"})))
    if problems:
        raise CaseError(source, problems)
    return ReportSettings(**values, given=tuple(key for key in table if key in numbers))


def _metric_table(where: str, value, known: set[str], problems: list, positive: bool) -> dict[str, float]:
    if not isinstance(value, dict):
        problems.append((where, "must be a table of metric = number"))
        return {}
    out = {}
    for key, number in value.items():
        if key not in known:
            problems.append((f"{where}.{key}", _unknown(key, known)))
        elif not _number(number) or (positive and number < 0.0):
            kind = "non-negative number" if positive else "number"
            problems.append((f"{where}.{key}", f"must be a {kind}, got {number!r}"))
        else:
            out[key] = float(number)
    return out


def _number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _unknown(key: str, known) -> str:
    close = difflib.get_close_matches(key, sorted(known), n=3)
    return "unknown key" + (f"; did you mean {' or '.join(close)}?" if close else "")
