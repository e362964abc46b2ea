"""report.html: provenance read from the case files, self-contained page, every figure embedded."""

import base64
import html
import json
import math
import re
import struct
from pathlib import Path

import pytest
from markupsafe import escape

from exu_synchro.cases.provenance import read_provenance
from exu_synchro.comparison import compare_cases
from exu_synchro.comparison.verdicts import DUTY_CYCLE_METRICS, VERDICT_METRICS
from exu_synchro.report.html_blocks import cite
from exu_synchro.report.settings import ReportSettings
from exu_synchro.report.text import short_labels, verdict_sentence

ROOT = Path(__file__).resolve().parents[3]
CASES = ROOT / "cases"
PAIR = [CASES / "robotized_2to3_cycloidal.toml", CASES / "robotized_2to3_constant_speed.toml"]
ONE_SHIFT_DUTY_CYCLE = """kind = "duty_cycle"
name = "one_shift"
description = "test schedule"
counts_basis = "per test"   # what the counts count

[[shift]]
from_gear = 3                # upshift
to_gear = 4
vehicle_speed_kmh = 45.0     # town exit
count = 7
"""
GEARSHIFT_FIGURES = {
    "mechanism",
    "phase_timeline",
    "slip_force_meshing_gearshift",
    "cam_kinematics",
    "overlays_gearshift",
    "pin_load_heat_map",
    "pin_wear_vs_node",
    "groove_wear_vs_angle",
    "metrics_relative",
    "duty_cycle_wear",
    "duty_cycle_shares",
}
SECTIONS = {
    "summary",
    "mechanism",
    "cases",
    "timeline",
    "overlays",
    "cam-laws",
    "engineering",
    "heat-map",
    "wear",
    "duty-cycle",
    "verdict",
    "definitions",
}


def test_read_provenance_inline_above_header_and_arrays(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text(
        '# first header line\n# second # with a hash\nkind = "gearshift"\n'
        'title = "a # inside a string"   # the comment\n\n'
        "[cam]\n# block above\n# on two lines\nlift_mm = 9.0\nradius_mm = 35.0  # 70 mm barrel\n"
        "plain = 1\n\n"
        "[[shift]]\ncount = 3  # first\n[[shift]]\ncount = 4  # second\n"
        "[pin]\nmesh = [1, 2]  # elements\nflag = true\n"
    )
    header, lines = read_provenance(path)
    assert header == ["first header line", "second # with a hash"]
    found = {line.key: (line.value, line.provenance) for line in lines}
    assert found["kind"] == ("gearshift", "")
    assert found["title"] == ("a # inside a string", "the comment")
    assert found["cam.lift_mm"] == (9.0, "block above on two lines")
    assert found["cam.radius_mm"] == (35.0, "70 mm barrel")
    assert found["cam.plain"] == (1, "")  # the block above belongs to lift_mm only
    assert found["shift[0].count"] == (3, "first")
    assert found["shift[1].count"] == (4, "second")
    assert found["pin.mesh"] == ([1, 2], "elements")
    assert found["pin.flag"] == (True, "")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    folder = tmp_path_factory.mktemp("report")
    duty = folder / "duty.toml"
    duty.write_text(ONE_SHIFT_DUTY_CYCLE)
    comparison = compare_cases(PAIR, out_dir=folder / "out", duty_cycle=duty, jobs=2, progress=False)
    out = folder / "out"
    return {
        "comparison": comparison,
        "out": out,
        "html": (out / "report.html").read_text(encoding="utf-8"),
        "duty": duty,
    }


def _png_size(data: bytes):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def test_report_is_self_contained(report):
    page = report["html"]
    assert "<script" not in page.lower()
    links = re.findall(r'(?:src|href)\s*=\s*"([^"]*)"', page)
    assert links, "no links at all: the page lost its images"
    outside = [link for link in links if not (link.startswith("data:") or link.startswith("#"))]
    assert not outside, f"external resources: {outside[:3]}"
    assert "url(" not in page  # no CSS resource either


def test_every_figure_is_written_beside_the_report_and_embedded(report):
    out, page = report["out"], report["html"]
    pngs = {path.stem: path for path in out.glob("*.png")}
    assert set(pngs) == GEARSHIFT_FIGURES
    assert page.count("<img ") == len(pngs)
    for name, path in pngs.items():
        data = path.read_bytes()
        width, height = _png_size(data)
        assert width > 300 and height > 200, name
        assert f'src="data:image/png;base64,{base64.b64encode(data).decode("ascii")}"' in page, name
        assert f'data-file="{path.name}"' in page


def test_report_sections_and_provenance(report):
    page = report["html"]
    assert SECTIONS <= set(re.findall(r'<section id="([^"]+)"', page))
    assert 'id="failed"' not in page  # nothing failed
    for path in PAIR:
        _, lines = read_provenance(path)
        for line in lines:
            if line.provenance:
                assert str(escape(cite(line.provenance))) in page, line.key  # as the template escapes
    differing, folded = page.split("<details>", 1)[0], page.split("<details>", 1)[1]
    motion_law = re.search(r'<tr class="differs"><td><code>cam\.motion_law</code>', differing)
    assert motion_law, "the differing parameter is not shown above the fold"
    assert "<code>cam.lift_mm</code>" not in differing and "<code>cam.lift_mm</code>" in folded
    assert html.escape("assumed: only when nearly stopped") not in page  # the test schedule, not the shipped one
    assert "upshift" in page and "town exit" in page  # provenance of the duty-cycle lines


def test_verdict_table_in_the_report_matches_comparison_json(report):
    data = json.loads((report["out"] / "comparison.json").read_text())
    page = report["html"]
    labels = short_labels(list(data["cases"]))
    for row in data["verdict"]:
        assert html.escape(verdict_sentence(row, labels)) in page, row["metric"]
    assert len(data["verdict"]) == len(VERDICT_METRICS) + len(DUTY_CYCLE_METRICS)


def test_shipped_pair_reproduces_the_seed_conclusion(report):
    # regression, 2026-12-13 (exudyn integrator, shipped 2->3 pair): peak groove wear +18.9 %, mean +8.2 %,
    # total +1.1 % for the cycloidal groove, which has no velocity step (constant speed: omega H / beta)
    data = report["comparison"].data
    seed = data["seed_003"]
    assert seed["cycloidal_smoother"] and seed["cycloidal_wears_groove_more"] and seed["reproduced"]
    step = (140.0 * 2.0 * math.pi / 60.0) * 9e-3 / math.radians(100.0)  # 0.0756 m/s
    assert data["cases"][seed["constant_speed"]]["groove_velocity_step"] == pytest.approx(step, rel=1e-12)
    assert data["cases"][seed["cycloidal"]]["groove_velocity_step"] == 0.0
    change = seed["cycloidal_minus_constant_speed_percent"]
    assert 10.0 < change["wear_groove_peak"] < 30.0
    assert 0.0 < change["wear_groove_mean"] < change["wear_groove_peak"]
    assert 'Reproduced: <b class="ok">yes</b>' in report["html"]
    assert "The conclusion of Pennestrì et al. (2004)" in report["html"]


def _page_text(page: str) -> str:
    """What a reader sees: the page without its tags, attributes and figure data."""
    return html.unescape(re.sub(r"<[^>]+>", " ", page.split("<body>", 1)[1]))


def test_the_page_cites_sources_and_names_no_internal_file(report):
    text = _page_text(report["html"])
    for internal in ("seed 00", "Seed 00", "MODEL_NOTES", "shared/"):
        assert internal not in text
    assert "Pennestrì, R. Stefanelli, P. P. Valentini, L. Vita" in text and "Carslaw" in text


def test_summary_recommends_with_a_trade_off_and_numbers_read_as_engineering(report):
    page = report["html"]
    summary = page.split('<section id="summary">', 1)[1].split("</section>", 1)[0]
    assert "Recommendation: " in summary and "Trade-off:" in summary and "worse in" in summary
    assert "100000000.0" not in page and "1e+08" not in page and "100e6" in page  # the dog-tooth contact stiffness
    assert page.count("<table>") == page.count('<div class="scroll"><table>')  # every table scrolls


def test_engineering_section_and_targets(report, tmp_path):
    from exu_synchro.report.html import write_report

    page = report["html"]
    section = page.split('<section id="engineering">', 1)[1].split("</section>", 1)[0]
    for label in ("peak cam torque", "cone specific friction work", "flash temperature rise", "cone wear depth"):
        assert label in section, label
    assert "J/mm^2" in section and "W/mm^2" in section and "um" in section
    data = report["comparison"].data
    names = list(data["cases"])
    torque = {name: data["cases"][name]["peak_cam_torque"] for name in names}
    limit = sum(torque.values()) / 2  # between the two cases: one passes, one fails
    settings = ReportSettings(targets={"peak_cam_torque": limit}, weights={"shift_time": 1.0})
    files = write_report(report["comparison"], tmp_path, figures=False, settings=settings)
    targeted = files["report"].read_text(encoding="utf-8")
    assert targeted.count('num pass">') >= 1 and targeted.count('num fail">') >= 1
    passing = min(torque, key=torque.get)
    labels = short_labels(names)
    assert f"Recommendation: {labels[passing]}" in html.unescape(targeted)
    assert "Missing a target:" in targeted


def test_duty_cycle_section_reports_the_schedule(report):
    data = report["comparison"].data["duty_cycle"]
    for case in data["cases"].values():
        assert case["per_shift"][0]["count"] == 7
        assert case["by_engaged_gear"]["4"]["engagements"] == 7
        assert case["wear_total"] == pytest.approx(7 * case["per_shift"][0]["wear_per_shift"])
    assert "per test" in report["html"]


def test_synchronizer_cases_compare_without_wear_sections(tmp_path):
    cases = [CASES / "generic_synchronizer.toml", CASES / "generic_synchronizer_force_control.toml"]
    with pytest.warns(UserWarning) as caught:  # the runs' warnings are passed on, naming the file
        comparison = compare_cases(cases, out_dir=tmp_path, jobs=1, progress=False)
    wedging = [str(w.message) for w in caught if "cone.friction_coefficient" in str(w.message)]
    assert len(wedging) == 2 and all("wedges" in message for message in wedging)
    assert {message.split(":")[0] for message in wedging} == {str(path) for path in cases}
    assert comparison.exit_status == 0
    assert {path.stem for path in tmp_path.glob("*.png")} == {
        "phase_timeline",
        "overlays_synchronizer",
        "slip_force_meshing_synchronizer",
        "metrics_relative",
    }
    page = (tmp_path / "report.html").read_text()
    assert 'id="wear"' not in page and 'id="heat-map"' not in page
    rows = {row["metric"]: row for row in comparison.data["verdict"]}
    assert {"shift_time", "synchronization_time", "peak_shift_force", "friction_work"} <= set(rows)
    assert "wear_total" not in rows
