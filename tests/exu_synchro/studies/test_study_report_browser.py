"""A study's report.html in headless chromium: no console error, every image decoded, no sideways scroll at 1000 px.

The pages are those of an optimisation of the generic synchronizer (the
widest tables: the Pareto front and the chosen designs) and of a grid with a
run the case schema refuses (the failed-run table with its long message), and
a one-at-a-time Ishigami study (several figures). The browser is the
``devtools`` fixture (tests/exu_synchro/conftest.py); the screenshots go to
``$EXU_SYNCHRO_TEST_ARTEFACTS/browser_study`` for CI to keep.
"""

import os
from pathlib import Path

import pytest

from exu_synchro.studies import load_study
from exu_synchro.studies.report import FIGURES_FOLDER, write_study_report

ROOT = Path(__file__).resolve().parents[3]
SYNCHRONIZER = ROOT / "cases" / "generic_synchronizer.toml"
ARTEFACTS = Path(os.environ.get("EXU_SYNCHRO_TEST_ARTEFACTS", ROOT / "out" / "test-artefacts")) / "browser_study"
#: the narrowest window the report is read in (a laptop with a side panel)
WIDTH_PX = 1000
STUDIES = {
    "pareto": f"""kind = "study"
name = "cone_angle_pareto_with_a_long_name_that_must_wrap_in_the_title_of_the_page"
description = "Cone half angle against synchronization time and peak shift force"
base_case = "{SYNCHRONIZER}"
outputs = ["synchronization_time", "peak_shift_force", "friction_work", "shift_time"]
[design]
method = "optimisation"
seed = 5
[[factor]]
key = "cone.half_angle_deg"
low = 6.0
high = 9.0
[[factor]]
key = "cone.mean_radius_m"
low = 0.03
high = 0.04
[optimisation]
population = 6
generations = 2
[[optimisation.objectives]]
output = "synchronization_time"
sense = "minimize"
[[optimisation.objectives]]
output = "peak_shift_force"
sense = "minimize"
""",
    "refused": f"""kind = "study"
name = "cone_angle_grid"
description = "Three cone half angles, the last outside the schema's range"
base_case = "{SYNCHRONIZER}"
outputs = ["synchronization_time"]
[design]
method = "grid"
[[factor]]
key = "cone.half_angle_deg"
values = [7.0, 8.0, 45.0]
""",
    "one_at_a_time": """kind = "study"
name = "ishigami_one_at_a_time"
description = "Ishigami function swept one factor at a time"
function = "ishigami"
outputs = ["y"]
[design]
method = "one_at_a_time"
"""
    + "".join(f'[[factor]]\nkey = "x{k}"\nlow = 0.5\nhigh = 3.0\nlevels = 5\n' for k in (1, 2, 3)),
}

pytestmark = pytest.mark.browser


@pytest.fixture(scope="module")
def pages(devtools, tmp_path_factory):
    """name -> (report.html, what chromium saw of it at 1000 px)."""
    folder = tmp_path_factory.mktemp("study-browser")
    opened = {}
    for name, text in STUDIES.items():
        path = folder / f"{name}.toml"
        path.write_text(text)
        result = load_study(path).run(folder / name, scheduler="serial", progress=False)
        page = write_study_report(result)
        shots = ARTEFACTS / name
        opened[name] = (page, devtools.inspect_page(page, folder / f"profile-{name}", shots, width=WIDTH_PX))
    return opened


@pytest.mark.parametrize("name", STUDIES)
def test_no_console_errors_and_nothing_fetched(pages, devtools, name):
    page, seen = pages[name]
    assert not devtools.page_problems(seen["events"])
    requested = devtools.requested_urls(seen["events"])
    assert page.as_uri() in requested
    assert [url for url in requested if url != page.as_uri() and not url.startswith("data:")] == []


@pytest.mark.parametrize("name", STUDIES)
def test_every_image_is_decoded(pages, name):
    page, seen = pages[name]
    expected = sorted(path.name for path in (page.parent / FIGURES_FOLDER).glob("*.png"))
    assert expected and sorted(image["file"] for image in seen["images"]) == expected
    for image in seen["images"]:
        assert image["dataUri"] and image["complete"] and image["decoded"], image["file"]
        assert image["naturalWidth"] > 0 and image["shownWidth"] > 100, image["file"]


@pytest.mark.parametrize("name", STUDIES)
def test_no_sideways_scroll_at_1000_px(pages, name):
    _, seen = pages[name]
    assert seen["innerWidth"] == WIDTH_PX
    assert seen["scrollWidth"] <= seen["innerWidth"]


def test_the_width_check_catches_a_wide_page(devtools, tmp_path):
    page = tmp_path / "wide.html"
    page.write_text(
        '<!DOCTYPE html><html><head><link rel="icon" href="data:,"></head><body>'
        '<table><tr><td style="white-space: nowrap">' + "wide " * 400 + "</td></tr></table></body></html>"
    )
    seen = devtools.inspect_page(page, tmp_path / "profile", width=WIDTH_PX)
    assert seen["scrollWidth"] > seen["innerWidth"] == WIDTH_PX
