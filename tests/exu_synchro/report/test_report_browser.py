"""report.html in headless chromium at 1000 px: no overflow, no console error, every figure decoded, no internal name.

The browser is the ``devtools`` fixture (tests/exu_synchro/conftest.py: the
DevTools Protocol over chromium's debugging pipe; the tests skip without
Debian's ``chromium`` package). The screenshots go to ``$EXU_SYNCHRO_TEST_ARTEFACTS``
(default ``out/test-artefacts/browser``, ignored by git) for CI to keep.
"""

import html
import os
import re
import shutil
from pathlib import Path

import pytest

from exu_synchro.comparison import compare_cases

ROOT = Path(__file__).resolve().parents[3]
CASES = ROOT / "cases"
ARTEFACTS = Path(os.environ.get("EXU_SYNCHRO_TEST_ARTEFACTS", ROOT / "out" / "test-artefacts")) / "browser"
DUTY_CYCLE = """kind = "duty_cycle"
name = "browser_test"
description = "one shift, so that the duty-cycle figures are in the page"
counts_basis = "per test"

[[shift]]
from_gear = 3
to_gear = 4
vehicle_speed_kmh = 45.0
count = 5
"""

pytestmark = pytest.mark.browser
#: a narrow laptop window: the page must not scroll sideways at this width (its tables scroll instead)
WIDTH = 1000


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    folder = tmp_path_factory.mktemp("browser")
    duty = folder / "duty.toml"
    duty.write_text(DUTY_CYCLE)
    cases = [CASES / "robotized_2to3_cycloidal.toml", CASES / "robotized_2to3_harmonic.toml"]
    comparison = compare_cases(cases, out_dir=folder / "out", duty_cycle=duty, jobs=2, progress=False)
    assert comparison.exit_status == 0
    return folder / "out" / "report.html"


@pytest.fixture(scope="module")
def loaded(devtools, report, tmp_path_factory):  # devtools first: no comparison without chromium
    """The report opened in headless chromium; the screenshots and the page are kept as artefacts."""
    inspected = devtools.inspect_page(report, tmp_path_factory.mktemp("chromium-profile"), ARTEFACTS, width=WIDTH)
    shutil.copy(report, ARTEFACTS / "report.html")
    return {**inspected, "report": report}


def test_no_console_errors_or_exceptions(loaded, devtools):
    problems = devtools.page_problems(loaded["events"])
    assert not problems, problems


def test_nothing_is_fetched_but_the_page_itself(loaded, devtools):
    requested = devtools.requested_urls(loaded["events"])
    outside = [url for url in requested if url != loaded["report"].as_uri() and not url.startswith("data:")]
    assert loaded["report"].as_uri() in requested
    assert not outside, outside


def test_every_figure_is_present_and_rendered(loaded):
    images = loaded["images"]
    expected = sorted(path.name for path in loaded["report"].parent.glob("*.png"))
    assert sorted(image["file"] for image in images) == expected
    assert len(expected) == 11
    for image in images:
        assert image["dataUri"], image["file"]
        assert image["complete"] and image["decoded"], image["file"]
        assert image["naturalWidth"] > 0 and image["naturalHeight"] > 0, image["file"]
        assert image["shownWidth"] > 100, image["file"]  # laid out at a readable size


def test_no_horizontal_overflow_at_1000_px(loaded):
    assert loaded["innerWidth"] == WIDTH
    assert loaded["scrollWidth"] <= loaded["innerWidth"], loaded["scrollWidth"]


def test_the_page_text_names_no_internal_reference(loaded):
    page = loaded["report"].read_text(encoding="utf-8")
    text = html.unescape(re.sub(r"<[^>]+>", " ", page.split("<body>", 1)[1]))  # what is shown, no attributes
    assert "Pennestrì" in text
    for internal in ("seed 00", "MODEL_NOTES", "shared/"):
        assert internal.lower() not in text.lower(), internal


def test_screenshots_are_kept_as_artefacts(loaded):
    assert set(loaded["screenshots"]) == {"report_top.png", "report_full_page.png"}
    for name, path in loaded["screenshots"].items():
        data = path.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n", name
        assert len(data) > 10_000, name  # a blank page compresses to far less


def test_the_checks_catch_a_broken_page(tmp_path, devtools):
    page = tmp_path / "broken.html"
    page.write_text(
        '<!DOCTYPE html><html><head><link rel="icon" href="data:,"></head><body>'
        '<img data-file="truncated.png" src="data:image/png;base64,iVBORw0KGgo=">'
        '<img data-file="remote.png" src="http://127.0.0.1:9/remote.png">'
        '<script>console.error("deliberate")</script></body></html>'
    )
    inspected = devtools.inspect_page(page, tmp_path / "profile")
    assert any("deliberate" in problem for problem in devtools.page_problems(inspected["events"]))
    assert "http://127.0.0.1:9/remote.png" in devtools.requested_urls(inspected["events"])
    images = {image["file"]: image for image in inspected["images"]}
    assert images["truncated.png"]["naturalWidth"] == 0 and not images["truncated.png"]["decoded"]
    assert not images["remote.png"]["dataUri"]
