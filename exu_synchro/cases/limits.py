"""The limits of a case file: the physical range of every value with its reason, and the size limits.

Every number of a case is an :func:`bounded` type: finite (the schemas refuse
NaN and inf), of the TOML type it must have (no ``true`` for a density, no
string for a number; an integer is a number), and within a range wide enough
for the gearboxes of cars to heavy trucks and narrow enough to stop a unit
mistake or a mutation: a Young's modulus of 210 kPa, an engaged length of
9 km. The reason is part of the type and of the message::

    pin.young_modulus_GPa: must be within [1, 500] GPa: E of gearbox steels, bronzes and polymers (got 0.00021)

A test walks every schema and fails on a number without a range.
The ranges are in the key's unit (the suffix); the schemas convert to SI only
after they hold. Text fields (:data:`CaseName`, :data:`Description`,
:data:`Label`) are limited in length and characters, because they are printed
on one line and the name becomes a folder name.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

from pydantic import AfterValidator, Field

__all__ = [
    "Range",
    "bounded",
    "limits_of",
    "MAX_FILE_BYTES",
    "MAX_TABLE_POINTS",
    "MAX_SCHEDULE_LINES",
    "MAX_STEPS",
    "CaseName",
    "Description",
    "Label",
    "MAX_END_TIME_MS",
    "SynchronizerRadiusM",
    "ChamferAngleDeg",
    "LubricatedFriction",
    "TravelMm",
    "ClearanceMm",
    "RingMassKg",
    "SleeveMassKg",
    "InertiaKgm2",
    "SplashNms",
    "SlidingForceN",
    "ShaftSpeedRpm",
    "DurationMs",
    "ShiftForceN",
    "GearNumber",
    "VehicleSpeedKmh",
]

#: a case file is read only up to this size; the shipped ones are under 10 kB
MAX_FILE_BYTES = 1_000_000
#: points of a force table: a piecewise-linear actuator law needs tens, not millions
MAX_TABLE_POINTS = 1000
#: lines of a duty-cycle schedule (each is a simulation)
MAX_SCHEDULE_LINES = 1000
#: Estimated steps ``end_time / step_size`` of a run. Every accepted step is recorded: 1e6 steps of a
#: 45-coordinate gearshift are 0.7 GB of positions and velocities and about 90 s of wall time at the
#: shipped rate (8000 steps in 0.7 s), a hundred times the shipped runs (8000-10000 steps).
MAX_STEPS = 1_000_000
#: the longest simulated time [ms]: a gear shift lasts 0.1-1 s, a minute is far beyond any
MAX_END_TIME_MS = 60_000.0
#: longest case name: a label printed in tables and the output folder's name
MAX_NAME_LENGTH = 120
#: longest description (a paragraph)
MAX_DESCRIPTION_LENGTH = 2000


@dataclass(frozen=True)
class Range:
    """A physical range of a case value, in the unit of its key, and why it is that range.

    ``low_open``/``high_open`` exclude an end (a Poisson ratio below 0.5, an offset below one pitch).
    """

    low: float
    high: float
    unit: str
    reason: str
    low_open: bool = False
    high_open: bool = False

    def __str__(self) -> str:
        text = f"{'(' if self.low_open else '['}{self.low:g}, {self.high:g}{')' if self.high_open else ']'}"
        return f"{text} {self.unit}".rstrip()

    def contains(self, value: float) -> bool:
        above_low = value > self.low if self.low_open else value >= self.low
        below_high = value < self.high if self.high_open else value <= self.high
        return above_low and below_high

    def __call__(self, value):
        """The pydantic after-validator: ``value`` if within the range, else ValueError with the reason."""
        if not self.contains(value):
            raise ValueError(f"must be within {self}: {self.reason}")
        return value


def bounded(low, high, unit, reason, *, low_open=False, high_open=False, integer=False):
    """A strict, finite number type limited to a physical range.

    Parameters
    ----------
    low, high : float
        The range in the key's unit.
    unit : str
        The unit as printed (``"GPa"``, ``"mm"``; ``""`` for a ratio).
    reason : str
        Why the range is what it is (printed with every refusal; keep it short).
    low_open, high_open : bool
        Exclude an end of the range.
    integer : bool
        A count (TOML integer) instead of a number (TOML float or integer).
    """
    limits = Range(low, high, unit, reason, low_open, high_open)
    return Annotated[int if integer else float, AfterValidator(limits), limits]


def limits_of(quantity) -> Range | None:
    """The :class:`Range` of a :func:`bounded` type (``None`` for a type without one)."""
    return next((item for item in getattr(quantity, "__metadata__", ()) if isinstance(item, Range)), None)


def _printable(what: str, allowed: str = ""):
    def check(text: str) -> str:
        if any(not char.isprintable() and char not in allowed for char in text):
            raise ValueError(f"{what} must not hold control characters (tabs, line breaks, escapes)")
        return text

    return check


def _folder_safe(name: str) -> str:
    if not name.strip():
        raise ValueError("must not be empty: it labels the run and names its output folder")
    if "/" in name or "\\" in name or ".." in name or name.strip() == ".":
        raise ValueError("must not hold '/', '\\' or '..': the name is a label and becomes the output folder's name")
    return name


#: A case name: printable, no path separator or '..', at most 120 characters (a label; the output folder).
CaseName = Annotated[
    str,
    Field(max_length=MAX_NAME_LENGTH),
    AfterValidator(_printable("a name")),
    AfterValidator(_folder_safe),
]
#: A description: at most 2000 characters; line breaks and tabs allowed, other control characters not.
Description = Annotated[
    str, Field(max_length=MAX_DESCRIPTION_LENGTH), AfterValidator(_printable("a description", "\n\t"))
]
#: A short printable label (a duty cycle's counts basis).
Label = Annotated[str, Field(max_length=MAX_NAME_LENGTH), AfterValidator(_printable("a label"))]


# -- quantities shared by several sections (the others are stated where their field is) ----------------------

#: mean radius of a cone, a blocker chamfer or the engaging teeth [m]
SynchronizerRadiusM = bounded(0.005, 0.5, "m", "synchronizers of cars to heavy trucks have radii of 20-150 mm")
#: blocker and engaging-teeth chamfer angle beta [deg]
ChamferAngleDeg = bounded(10.0, 85.0, "deg", "chamfers have 50-70 deg; outside 10-85 deg the index lever degenerates")
#: friction coefficient of a lubricated sliding contact (chamfers, detent, groove)
LubricatedFriction = bounded(0.0, 0.5, "", "lubricated steel/brass contacts run at 0.05-0.15")
#: axial travels of the synchronizer and the dog teeth [mm]
TravelMm = bounded(0.01, 30.0, "mm", "synchronizer and dog-teeth travels of cars to trucks are 0.2-15 mm")
#: axial clearances read as oil-film thicknesses [mm]
ClearanceMm = bounded(1e-4, 20.0, "mm", "synchronizer clearances: films of microns to gaps of a few mm")
#: mass of a synchronizer ring [kg]
RingMassKg = bounded(1e-3, 10.0, "kg", "synchronizer rings weigh 20 g (cars) to about 2 kg (heavy trucks)")
#: mass of a sleeve (+ fork) [kg]
SleeveMassKg = bounded(0.05, 50.0, "kg", "sleeve + fork: 0.3-2 kg in cars, up to about 20 kg in heavy trucks")
#: polar inertia of a ring, a sleeve, a gear or a motor [kg m^2]
InertiaKgm2 = bounded(1e-7, 10.0, "kg m^2", "rings, sleeves, gears, shift motors of cars to trucks: 1e-6 to 1 kg m^2")
#: splash (churning) drag coefficient [N m s/rad]
SplashNms = bounded(0.0, 0.1, "N m s/rad", "churning drag is a few N m at most at shaft speeds (0.1 gives 30 N m)")
#: axial Coulomb sliding friction force [N]
SlidingForceN = bounded(0.0, 1000.0, "N", "axial sliding friction of sleeves and rings: up to tens of N")
#: shaft speed [rpm], either direction
ShaftSpeedRpm = bounded(-20000.0, 20000.0, "rpm", "gearbox shafts turn below 10000 rpm")
#: a duration [ms]
DurationMs = bounded(0.01, MAX_END_TIME_MS, "ms", "a gear shift lasts 0.1-1 s; a minute is beyond any shift")
#: shift (actuator) force [N]
ShiftForceN = bounded(0.0, 50000.0, "N", "shift forces: 50-1500 N in cars, up to about 10 kN with truck servos")
#: gear number of the seed-003 gearbox
GearNumber = bounded(1, 6, "", "the seed-003 gearbox has gears 1 to 6", integer=True)
#: vehicle speed [km/h]
VehicleSpeedKmh = bounded(0.5, 300.0, "km/h", "road vehicles shift between a crawl and 300 km/h")
