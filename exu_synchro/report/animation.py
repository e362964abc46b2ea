"""The animation of a robotized shift: an MP4 (or a GIF) drawn from a run folder.

:func:`write_animation` reads what ``exu-synchro run`` wrote (``summary.json``
and ``timeseries.csv``, through :func:`load_run`), draws every frame with
:class:`~exu_synchro.report.shift_scene.ShiftScene` and encodes it. The
frames are equally spaced in simulated time from the first to the last
sample; ``round(duration * fps)`` of them (at least two) are drawn, so the
film lasts ``duration`` seconds at ``fps`` frames per second (a slow motion:
a shift lasts about 0.1 s).

The MP4 is encoded by the ffmpeg binary that the ``imageio-ffmpeg`` wheel
ships (H.264, yuv420p, no system package needed); without it the film is a
GIF written by Pillow (which matplotlib brings). Frames are drawn on an Agg
canvas of their own: the user's matplotlib backend is never touched.
"""

from __future__ import annotations

import contextlib
import csv
import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..cases.base import CaseError
from .files import PARTIAL_SUFFIX

__all__ = [
    "RunRecord",
    "load_run",
    "frame_times",
    "frame_count",
    "write_animation",
    "mp4_encoder_available",
    "DEFAULT_FPS",
    "DEFAULT_DURATION",
    "DEFAULT_SIZE",
]

DEFAULT_FPS = 25
#: film length [s]: the 0.1 s of a shift at about 1/100 of its speed
DEFAULT_DURATION = 10.0
#: frame width and height [px]; multiples of 16, as the H.264 macroblocks (no rescaling by the encoder)
DEFAULT_SIZE = (1280, 720)
#: columns of timeseries.csv that hold text, not numbers
TEXT_COLUMNS = ("phase", "engine_phase")


@dataclass(frozen=True)
class RunRecord:
    """What a run folder holds: the sampled series and the summary.

    Attributes
    ----------
    source : Path
        The run folder.
    time : (N,) array [s]
    series : dict
        Column name (without its unit) -> (N,) array; the text columns
        (``phase``, ``engine_phase``) are arrays of str.
    units : dict
        Column name -> unit as written in the CSV header.
    summary : dict
        ``summary.json``.
    """

    source: Path
    time: np.ndarray
    series: dict
    units: dict
    summary: dict


def _split_header(cell: str) -> tuple[str, str]:
    name, _, unit = cell.partition(" [")
    return name, unit.rstrip("]")


def load_run(run_dir) -> RunRecord:
    """Read ``summary.json`` and ``timeseries.csv`` of a run folder.

    Raises
    ------
    CaseError
        When a file is missing or unreadable (one line naming the file).
    """
    run_dir = Path(run_dir)
    summary_path, csv_path = run_dir / "summary.json", run_dir / "timeseries.csv"
    for path in (summary_path, csv_path):
        if not path.is_file():
            raise CaseError(str(path), [("file", "missing: RUN_DIR must be a folder written by `exu-synchro run`")])
    try:
        summary = json.loads(summary_path.read_text())
    except (OSError, json.JSONDecodeError) as error:
        raise CaseError(str(summary_path), [("file", f"not readable JSON ({error})")]) from error
    with open(csv_path, newline="") as handle:
        rows = list(csv.reader(handle))
    if len(rows) < 3:
        raise CaseError(str(csv_path), [("file", "fewer than two samples")])
    header = [_split_header(cell) for cell in rows[0]]
    columns = list(zip(*rows[1:]))
    series, units = {}, {}
    for (name, unit), values in zip(header, columns):
        units[name] = unit
        series[name] = np.array(values, dtype=str if name in TEXT_COLUMNS else float)
    time = series.pop(header[0][0])
    return RunRecord(run_dir, time, series, units, summary)


def frame_count(duration: float, fps: float) -> int:
    """Frames of a film of ``duration`` seconds at ``fps``: ``round(duration * fps)``, at least 2."""
    return max(2, round(duration * fps))


def frame_times(time, duration: float, fps: float) -> np.ndarray:
    """Simulated time [s] of every frame: equally spaced from the first to the last sample."""
    return np.linspace(float(time[0]), float(time[-1]), frame_count(duration, fps))


def mp4_encoder_available() -> bool:
    """Whether the ffmpeg binary of ``imageio-ffmpeg`` is installed and found."""
    try:
        import imageio_ffmpeg

        return Path(imageio_ffmpeg.get_ffmpeg_exe()).is_file()
    except (ImportError, RuntimeError):
        return False


class _Mp4Writer:
    """H.264 frames to an MP4 through imageio-ffmpeg's binary (frames are RGBA arrays)."""

    def __init__(self, path: Path, fps: float, size: tuple[int, int]):
        import imageio_ffmpeg

        self._writer = imageio_ffmpeg.write_frames(
            str(path),
            size,
            pix_fmt_in="rgba",
            fps=fps,
            codec="libx264",
            pix_fmt_out="yuv420p",
            quality=7,
            macro_block_size=16,
            ffmpeg_log_level="error",
        )
        self._writer.send(None)

    def append(self, frame: np.ndarray):
        self._writer.send(np.ascontiguousarray(frame))

    def close(self):
        self._writer.close()


class _GifWriter:
    """Frames to a looping GIF through Pillow (an adaptive palette per frame)."""

    def __init__(self, path: Path, fps: float, size: tuple[int, int]):
        self._path, self._frames = path, []
        self._duration_ms = round(1000.0 / fps)

    def append(self, frame: np.ndarray):
        from PIL import Image

        self._frames.append(Image.fromarray(frame[:, :, :3]).quantize(colors=128, method=Image.Quantize.FASTOCTREE))

    def close(self):
        first, *rest = self._frames
        first.save(self._path, format="GIF", save_all=True, append_images=rest, duration=self._duration_ms, loop=0)


WRITERS = {".mp4": _Mp4Writer, ".gif": _GifWriter}


def _output_path(run_dir: Path, out) -> Path:
    if out is None:
        return run_dir / ("animation.mp4" if mp4_encoder_available() else "animation.gif")
    out = Path(out)
    if out.suffix.lower() not in WRITERS:
        raise CaseError(str(out), [("out", f"unknown film format {out.suffix!r}: write .mp4 or .gif")])
    if out.suffix.lower() == ".mp4" and not mp4_encoder_available():
        raise CaseError(str(out), [("out", "no MP4 encoder: pip install imageio-ffmpeg, or write a .gif")])
    return out


def write_animation(
    run_dir,
    out=None,
    fps: float = DEFAULT_FPS,
    duration: float = DEFAULT_DURATION,
    size: tuple[int, int] = DEFAULT_SIZE,
) -> Path:
    """Write the animation of the gearshift run in ``run_dir``; return the file written.

    Parameters
    ----------
    run_dir : str or Path
        A folder written by ``exu-synchro run`` (``summary.json``, ``timeseries.csv``).
    out : str or Path, optional
        The film: ``.mp4`` or ``.gif``. By default ``run_dir/animation.mp4``,
        or ``run_dir/animation.gif`` when no MP4 encoder is installed.
    fps : float
        Frames per second of the film.
    duration : float
        Length of the film [s]; ``round(duration * fps)`` frames (at least 2),
        equally spaced in simulated time.
    size : (int, int)
        Frame width and height [px] (even numbers; multiples of 16 are encoded unscaled).

    Returns
    -------
    Path
        The film, written atomically (a temporary file renamed once complete).

    Raises
    ------
    CaseError
        A run folder that is not readable, a synchronizer run (the schematic
        draws a cam-actuated shift), an unknown film format or bad settings.
    """
    from .shift_scene import ShiftScene

    if not (fps > 0 and duration > 0):
        raise CaseError("animation", [("fps, duration", f"must be positive, got {fps!r}, {duration!r}")])
    width, height = (int(value) for value in size)
    if width < 320 or height < 240 or width % 2 or height % 2:
        raise CaseError("animation", [("size", f"even width >= 320 and height >= 240 px, got {size!r}")])
    record = load_run(run_dir)
    path = _output_path(Path(run_dir), out)
    scene = ShiftScene(record, (width, height))
    partial = path.with_name(f".{path.stem}{PARTIAL_SUFFIX}{path.suffix}")
    writer = WRITERS[path.suffix.lower()](partial, fps, (width, height))
    try:
        try:
            for t in frame_times(record.time, duration, fps):
                writer.append(scene.frame(t))
        finally:
            writer.close()
        os.replace(partial, path)
    except BaseException:  # a signal too: no partial film stays behind
        with contextlib.suppress(FileNotFoundError):
            os.unlink(partial)
        raise
    return path
