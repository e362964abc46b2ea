"""The shift animation: decoded frame count and size, frames that change where the mechanism moves, refusals."""

import json
import math
import shutil

import imageio.v3 as iio
import matplotlib
import numpy as np
import pytest

from exu_synchro.cases import CaseError
from exu_synchro.report import animation
from exu_synchro.report.animation import (
    RunRecord,
    frame_count,
    frame_times,
    load_run,
    write_animation,
)
from exu_synchro.report.shift_scene import GEOMETRY_KEYS, ShiftGeometry, ShiftScene, _Pin

FPS, DURATION, SIZE = 10, 3.3, (640, 368)
#: the shipped case's sizes [m, rad] (cases/robotized_2to3_cycloidal.toml)
FREE_TRAVEL, GAP_TO_TEETH = 3.0e-3, 1.0e-3
SHIPPED_GEOMETRY = {
    "cam_radius": 0.035,
    "pin_radius": 0.0045,
    "pin_backlash": 2e-5,
    "pin_free_length": 0.003,
    "pin_engaged_length": 0.009,
    "tooth_pitch": 2 * math.pi * 0.04 / 30,
    "tooth_backlash": 0.002,
    "tip_angle": math.pi / 2,
    "impact_radius": 0.04,
    "tooth_offset_at_meshing": 1e-4 * 2 * math.pi * 0.04 / 30,
}


@pytest.fixture(scope="module")
def shipped_run(tmp_path_factory, case_data, run_case):
    """The run folder of the shipped 2->3 cycloidal shift, as ``exu-synchro run --no-figures`` writes it."""
    folder = tmp_path_factory.mktemp("robotized_2to3_cycloidal")
    run_case(case_data("robotized_2to3_cycloidal")).save(folder, figures=False)
    return folder


@pytest.fixture(scope="module")
def film(shipped_run, tmp_path_factory):
    out = tmp_path_factory.mktemp("film") / "shift.mp4"
    path = write_animation(shipped_run, out, fps=FPS, duration=DURATION, size=SIZE)
    return path, iio.imread(path, plugin="FFMPEG")


def _with_summary(run_dir, target, **changes):
    """A copy of a run folder whose summary.json has ``changes`` (a value None removes the key)."""
    shutil.copytree(run_dir, target)
    summary = json.loads((target / "summary.json").read_text())
    for key, value in changes.items():
        if value is None:
            summary.pop(key, None)
        else:
            summary[key] = value
    (target / "summary.json").write_text(json.dumps(summary))
    return target


def _box(axes, size):
    """Pixel rows and columns of an axes' area in a frame (rows counted from the top)."""
    box = axes.get_position()
    width, height = size
    rows = slice(round((1 - box.y1) * height) + 2, round((1 - box.y0) * height) - 2)
    columns = slice(round(box.x0 * width) + 2, round(box.x1 * width) - 2)
    return rows, columns


def test_frame_count_is_duration_times_fps_rounded_half_to_even():
    assert frame_count(10.0, 25) == 250
    assert frame_count(3.3, 10) == 33
    assert frame_count(1.26, 25) == 32  # 31.5 rounds to the even 32
    assert frame_count(1.3, 25) == 32  # 32.5 rounds to the even 32
    assert frame_count(0.01, 25) == 2  # a film has a first and a last frame
    times = frame_times(np.array([0.0, 0.1]), 1.0, 11)
    assert times.size == 11 and times[0] == 0.0 and times[-1] == 0.1 and np.allclose(np.diff(times), 0.01)


def test_the_shipped_run_decodes_to_duration_times_fps_frames_of_the_stated_size(film):
    path, frames = film
    assert path.name == "shift.mp4" and not list(path.parent.glob(".shift*"))  # no partial file left
    assert frames.shape == (frame_count(DURATION, FPS), SIZE[1], SIZE[0], 3)
    meta = iio.immeta(path, plugin="FFMPEG")
    assert meta["codec"] == "h264" and meta["fps"] == FPS


def test_frames_differ_where_the_mechanism_moves_and_not_elsewhere(film, shipped_run):
    _, frames = film
    scene = ShiftScene(load_run(shipped_run), SIZE)
    frames = frames.astype(float)
    step = np.abs(np.diff(frames, axis=0))  # change from each frame to the next
    for axes in (scene.cam_axes, scene.side_axes, scene.teeth_axes):
        rows, columns = _box(axes, SIZE)
        # the groove slides, the pin and sleeve travel, the gear teeth spin past the sleeve's: every view moves
        moving = step[:, rows, columns].mean(axis=(1, 2))
        assert np.median(moving) > 1.0, axes.get_title()
    title_rows = slice(0, round(0.06 * SIZE[1]))
    title_columns = slice(0, round(0.5 * SIZE[0]))  # the case name: the same on every frame
    assert step[:, title_rows, title_columns].mean() < 0.2
    # the first and the last frame: the sleeve has travelled to the engaged position
    rows, columns = _box(scene.side_axes, SIZE)
    assert np.abs(frames[-1, rows, columns] - frames[0, rows, columns]).mean() > 5.0


def test_without_an_mp4_encoder_the_film_is_a_gif_of_the_same_frames(shipped_run, tmp_path, monkeypatch):
    assert animation.mp4_encoder_available()  # imageio-ffmpeg's binary is installed with the package
    monkeypatch.setattr(animation, "mp4_encoder_available", lambda: False)
    folder = shutil.copytree(shipped_run, tmp_path / "run")
    path = write_animation(folder, fps=FPS, duration=1.0, size=SIZE)
    assert path == folder / "animation.gif"
    frames = iio.imread(path, index=None)
    assert frames.shape[:3] == (frame_count(1.0, FPS), SIZE[1], SIZE[0])
    with pytest.raises(CaseError, match="no MP4 encoder: pip install imageio-ffmpeg"):
        write_animation(folder, folder / "shift.mp4")


def test_the_user_backend_is_left_alone(shipped_run):
    backend = matplotlib.get_backend()
    ShiftScene(load_run(shipped_run), SIZE).frame(0.05)
    assert matplotlib.get_backend() == backend


def test_meshing_geometry_is_derived_from_the_history(shipped_run, tmp_path):
    for name, geometry in (("given", SHIPPED_GEOMETRY), ("missing", None)):
        folder = _with_summary(shipped_run, tmp_path / name, geometry=geometry)
        derived = ShiftGeometry.of_run(load_run(folder))
        assert derived.ring_contact_position == pytest.approx(FREE_TRAVEL, abs=1e-9)  # the end of phase I
        # the tips meet one gap after synchronization (the first strike starts with no penetration)
        assert derived.tip_plane_position == pytest.approx(FREE_TRAVEL + GAP_TO_TEETH, abs=2e-6)
        # without the sizes, the tips are drawn to meet at the first strike: the tip plane is then schematic
        assert set(derived.schematic) == (set() if geometry else {*GEOMETRY_KEYS, "tip_plane_position"})


def test_the_tooth_offset_follows_the_gear_slip(shipped_run, tmp_path):
    folder = _with_summary(shipped_run, tmp_path / "given", geometry=SHIPPED_GEOMETRY)
    record = load_run(folder)
    geometry = ShiftGeometry.of_run(record)
    meshing = next(p["start"] for p in record.summary["phases"] if p["name"] == "III")
    at_meshing = np.interp(meshing, record.time, geometry.tooth_offset)
    assert at_meshing == pytest.approx(SHIPPED_GEOMETRY["tooth_offset_at_meshing"], abs=1e-9)
    # before synchronization the gear turns relative to the sleeve: the offset sweeps many pitches
    swept = geometry.tooth_offset[0] - at_meshing
    assert swept / geometry.tooth_pitch > 10


def test_recorded_pin_nodes_are_drawn_bent_with_a_stated_magnification(shipped_run):
    record = load_run(shipped_run)
    summary = {**record.summary, "geometry": SHIPPED_GEOMETRY}
    without_nodes = {name: values for name, values in record.series.items() if not name.startswith("pin_w_")}
    n_nodes = len(summary["pin_node_positions"]) + 2  # two shank nodes, the fork end first
    lag = np.linspace(0.0, 10e-6, record.time.size)  # the fork end lags the groove entrance by up to 10 um
    nodes = {f"pin_w_{node}": record.series["groove_lift"] - max(2 - node, 0) / 2 * lag for node in range(n_nodes)}
    bent = RunRecord(record.source, record.time, {**without_nodes, **nodes}, record.units, summary)
    pin = _Pin(bent, ShiftGeometry.of_run(bent))
    assert pin.recorded and pin.entrance == 2
    assert pin.scale == 200  # 0.8 x 4.5 mm / 10 um = 360: the 1-2-5 number below it
    assert np.allclose(pin.stations[:2], [-0.003, -0.0015])
    assert np.allclose(pin.drawn_root, record.series["groove_lift"] - 200 * lag)
    rigid = RunRecord(record.source, record.time, without_nodes, record.units, summary)
    pin = _Pin(rigid, ShiftGeometry.of_run(rigid))  # without the node columns: drawn rigid, unmagnified
    assert not pin.recorded and pin.scale == 1.0


def test_a_synchronizer_run_is_refused_with_the_reason(shipped_run, tmp_path):
    folder = _with_summary(shipped_run, tmp_path / "synchronizer", kind="synchronizer")
    with pytest.raises(CaseError, match="kind: the animation draws a cam-actuated gear shift"):
        write_animation(folder)
    assert not list(folder.glob("*.mp4")) and not list(folder.glob("*.gif"))


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"out": "film.avi"}, "out: unknown film format '.avi'"),
        ({"fps": 0}, "must be positive"),
        ({"size": (641, 368)}, "size: even width"),
    ],
)
def test_bad_settings_are_refused(shipped_run, options, message):
    with pytest.raises(CaseError, match=message):
        write_animation(shipped_run, **options)


def test_a_folder_without_a_run_is_refused(tmp_path):
    with pytest.raises(CaseError, match="summary.json: file: missing"):
        write_animation(tmp_path)
