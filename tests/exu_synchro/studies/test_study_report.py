"""report.html of a study: every method's section, its figures and numbers, the failed runs, no machine paths.

Every study runs in this process (``scheduler="serial"``): the Ishigami test
function for the designs without a case (instant), the generic synchronizer
for the optimisation and for a grid with a run the case schema refuses.
"""

import html
import re
from pathlib import Path

import pytest

from exu_synchro.report.text import format_value
from exu_synchro.studies import load_study
from exu_synchro.studies.figures import study_figures
from exu_synchro.studies.report import FIGURES_FOLDER, write_study_report

ROOT = Path(__file__).resolve().parents[3]
SYNCHRONIZER = ROOT / "cases" / "generic_synchronizer.toml"
PI = "3.141592653589793"
ISHIGAMI = """kind = "study"
name = "ishigami_{method}"
description = "Ishigami function, {method} design"
function = "ishigami"
outputs = ["y"]

[design]
{design}
"""
RANGE = f"low = -{PI}\nhigh = {PI}\n"
#: a range where the Ishigami terms have one sign (its middle level is not a zero of sin x1)
POSITIVE = "low = 0.5\nhigh = 3.0\n"

#: method -> (design table, factor tables)
ISHIGAMI_STUDIES = {
    "grid_two": (
        'method = "grid"',
        f'[[factor]]\nkey = "x1"\n{POSITIVE}levels = 5\n[[factor]]\nkey = "x2"\n{POSITIVE}levels = 4\n'
        '[[factor]]\nkey = "x3"\nvalues = [1.0]\n',
    ),
    "grid_one": (
        'method = "grid"\nseed = 3\nreplicates = 4',
        f'[[factor]]\nkey = "x1"\n{RANGE}levels = 4\n[[factor]]\nkey = "x2"\nvalues = [1.0]\n'
        f'[[noise]]\nkey = "x3"\n{RANGE}',
    ),
    "grid_three": (
        'method = "grid"',
        "".join(f'[[factor]]\nkey = "x{k}"\n{POSITIVE}levels = 3\n' for k in (1, 2, 3)),
    ),
    "one_at_a_time": (
        'method = "one_at_a_time"',
        "".join(f'[[factor]]\nkey = "x{k}"\n{POSITIVE}levels = 4\n' for k in (1, 2, 3)),
    ),
    "sobol": (
        'method = "sobol"\nsamples = 64\nseed = 7',
        "".join(f'[[factor]]\nkey = "x{k}"\n{RANGE}' for k in (1, 2, 3)),
    ),
    "morris": (
        'method = "morris"\nsamples = 8\nlevels = 4\nseed = 7',
        "".join(f'[[factor]]\nkey = "x{k}"\n{RANGE}' for k in (1, 2, 3)),
    ),
    "monte_carlo": (
        'method = "monte_carlo"\nsamples = 60\nseed = 7',
        f'[[factor]]\nkey = "x1"\n{RANGE}[[factor]]\nkey = "x2"\n{RANGE}'
        '[[factor]]\nkey = "x3"\ndistribution = "normal"\nmean = 0.0\nstd = 1.0\n',
    ),
    "latin_hypercube": (
        'method = "latin_hypercube"\nsamples = 30\nseed = 7',
        "".join(f'[[factor]]\nkey = "x{k}"\n{RANGE}' for k in (1, 2, 3)),
    ),
}
OPTIMISATION = f"""kind = "study"
name = "cone_angle_pareto"
description = "Cone half angle against synchronization time and peak shift force"
base_case = "{SYNCHRONIZER}"
outputs = ["synchronization_time", "peak_shift_force"]

[design]
method = "optimisation"
seed = 11

[[factor]]
key = "cone.half_angle_deg"
low = 6.0
high = 9.0

[optimisation]
population = 6
generations = 2

[[optimisation.objectives]]
output = "synchronization_time"
sense = "minimize"

[[optimisation.objectives]]
output = "peak_shift_force"
sense = "minimize"

[[optimisation.constraints]]
output = "synchronization_time"
max = 1.02
relative_to_base = true
"""
REFUSED_RUN = f"""kind = "study"
name = "cone_angle_grid"
description = "Two cone half angles, the second outside the schema's range"
base_case = "{SYNCHRONIZER}"
outputs = ["synchronization_time", "peak_shift_force"]

[design]
method = "grid"

[[factor]]
key = "cone.half_angle_deg"
label = "cone half angle"
values = [7.0, 8.0, 45.0]
"""
#: figures per study: one per output, two per output for one-at-a-time (tornado and sweeps)
FIGURE_COUNT = {"one_at_a_time": 2, "cone_angle_pareto": 1, "cone_angle_grid": 2}


def _run(folder: Path, name: str, text: str):
    path = folder / f"{name}.toml"
    path.write_text(text)
    return load_study(path).run(folder / name, scheduler="serial", progress=False)


@pytest.fixture(scope="module")
def studies(tmp_path_factory):
    """Every study of this module, run once, with its report written: name -> (result, page text)."""
    folder = tmp_path_factory.mktemp("studies")
    texts = {
        name: ISHIGAMI.format(method=name, design=design) + factors
        for name, (design, factors) in ISHIGAMI_STUDIES.items()
    }
    texts |= {"cone_angle_pareto": OPTIMISATION, "cone_angle_grid": REFUSED_RUN}
    done = {}
    for name, text in texts.items():
        result = _run(folder, name, text)
        done[name] = (result, write_study_report(result).read_text())
    return done


@pytest.mark.parametrize("name", [*ISHIGAMI_STUDIES, "cone_angle_pareto", "cone_angle_grid"])
def test_every_method_has_its_sections_and_figures(studies, name):
    result, page = studies[name]
    for anchor in ("factors", "design", "runs", "results", "statistics", "provenance"):
        assert f'<section id="{anchor}">' in page, anchor
    figures = sorted((result.folder / FIGURES_FOLDER).glob("*.png"))
    assert len(figures) == FIGURE_COUNT.get(name, 1)
    assert page.count('<img src="data:image/png;base64,') == len(figures)
    assert page.count('<div class="scroll"><table>') == page.count("<table>")
    mean = result.analysis["statistics"][result.study.spec.outputs[0]]["mean"]
    scale = 1e3 if result.study.spec.outputs[0] == "synchronization_time" else 1.0
    assert html.escape(format_value(mean * scale)) in page


def test_the_page_names_no_path_of_the_machine(studies):
    for name, (result, page) in studies.items():
        assert str(ROOT) not in page, name
        assert str(Path(result.study.source).parent) + "/" not in page.replace(str(result.folder), ""), name


def test_sobol_numbers_and_error_bars_are_the_analysis(studies):
    result, page = studies["sobol"]
    indices = result.analysis["sobol"]["indices"]["y"]
    for name in ("S1", "S1_conf", "ST", "ST_conf"):
        for value in indices[name]:
            assert f">{html.escape(format_value(value))}<" in page, name
    [figure] = study_figures(result)
    [axes] = figure.figure.axes
    heights = [bar.get_height() for bar in axes.patches]
    assert heights == pytest.approx(indices["S1"] + indices["ST"], rel=1e-12)  # S1 bars first, then ST


def test_tornado_puts_the_largest_swing_on_top(studies):
    result, page = studies["one_at_a_time"]
    sweeps = result.analysis["one_at_a_time"]["sweeps"]
    swing = {
        key: abs(entry["outputs"]["y"]["at_high"] - entry["outputs"]["y"]["at_low"]) for key, entry in sweeps.items()
    }
    tornado = next(figure for figure in study_figures(result) if figure.key == "tornado_y")
    labels = [label.get_text() for label in tornado.figure.axes[0].get_yticklabels()]
    assert labels == sorted(swing, key=swing.get)  # bottom to top: the largest swing is the top bar
    slopes = [entry["outputs"]["y"]["log_log_slope"] for entry in sweeps.values()]
    assert all(f">{html.escape(format_value(slope))}<" in page for slope in slopes)


def test_grid_of_two_factors_is_a_contour_with_its_points(studies):
    result, _ = studies["grid_two"]
    [figure] = study_figures(result)
    axes, colour_bar = figure.figure.axes
    assert (axes.get_xlabel(), axes.get_ylabel()) == ("x1", "x2")
    assert colour_bar.get_ylabel() == "y"
    [points] = [line for line in axes.get_lines() if line.get_marker() == "."]
    assert len(points.get_xdata()) == 5 * 4


def test_grid_of_three_factors_draws_every_pair(studies):
    result, _ = studies["grid_three"]
    [figure] = study_figures(result)
    panels = [axes for axes in figure.figure.axes if axes.get_xlabel() in ("x1", "x2", "x3")]
    assert sorted((a.get_xlabel(), a.get_ylabel()) for a in panels) == [("x1", "x2"), ("x1", "x3"), ("x2", "x3")]


def test_grid_with_replicates_has_standard_error_bars(studies):
    result, page = studies["grid_one"]
    points = result.analysis["grid"]["points"]
    assert all(point["replicates"] == 4 for point in points)
    [figure] = study_figures(result)
    [axes] = figure.figure.axes
    [bars] = axes.collections  # the error bars
    lengths = [segment[1, 1] - segment[0, 1] for segment in bars.get_segments()]
    assert lengths == pytest.approx([2 * point["y"]["standard_error"] for point in points], rel=1e-12)
    assert "standard error</th>" in page


def test_optimisation_marks_the_front_and_lists_the_chosen_designs(studies):
    result, page = studies["cone_angle_pareto"]
    pareto = result.analysis["pareto"]
    assert len(result.table) == 12 and pareto["front"]
    [figure] = study_figures(result)
    axes = figure.figure.axes[0]
    assert axes.get_xlabel() == "synchronization time [ms]"
    assert axes.get_ylabel() == "peak shift (fork) force [N]"
    [front] = [line for line in axes.get_lines() if line.get_label() == "Pareto front"]
    assert len(front.get_xdata()) == len(pareto["front"])
    assert {text.get_text() for text in axes.texts} == set(pareto["chosen"])
    limit = 1.02 * result.base_outputs["synchronization_time"]  # the study's constraint
    violating = result.table[result.table["synchronization_time"] > limit]
    [crosses] = [line for line in axes.get_lines() if line.get_label() == "violates a constraint"]
    assert 0 < len(violating) == len(crosses.get_xdata()) == len(result.table) - pareto["feasible"]
    assert sorted(crosses.get_xdata()) == pytest.approx(sorted(violating["synchronization_time"] * 1e3), rel=1e-12)
    chosen = re.search(r"<h3>Chosen designs</h3>(.*?)</table>", page).group(1)
    for name in pareto["chosen"]:
        assert f"<td>{html.escape(name)}</td>" in chosen
    compromise = result.table.set_index("index").loc[pareto["chosen"]["compromise"]]
    assert html.escape(format_value(compromise["cone.half_angle_deg"])) in chosen


def test_failed_runs_are_listed_with_their_inputs_and_reason(studies):
    result, page = studies["cone_angle_grid"]
    assert len(result.failed) == 1
    failed = page[page.index('<section id="failed">') :]
    assert "cone.half_angle_deg = 45" in failed
    assert "generic_synchronizer.toml" in failed and "half_angle" in failed
    assert "cone half angle [deg]" in page  # the factor's label with the unit of its key
    grid = next(figure for figure in study_figures(result) if figure.key == "grid_synchronization_time")
    [axes] = grid.figure.axes
    assert axes.get_xlabel() == "cone half angle [deg]"
    crosses = [line for line in axes.get_lines() if line.get_marker() == "x"]
    assert [list(line.get_xdata()) for line in crosses] == [[45.0]]


def test_without_figures_the_page_says_so_and_old_figures_go(studies, tmp_path):
    result, _ = studies["sobol"]
    write_study_report(result, tmp_path)
    assert list((tmp_path / FIGURES_FOLDER).glob("*.png"))
    page = write_study_report(result, tmp_path, figures=False).read_text()
    assert not list((tmp_path / FIGURES_FOLDER).glob("*.png"))
    assert "Figures skipped" in page and "<img" not in page
