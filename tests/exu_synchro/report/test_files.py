"""Safe outputs: folder names made from hostile case names, atomic files, output-folder checks, the lock,
and user text in figures and in the page."""

import os
import subprocess
import sys

import pytest

from exu_synchro.report.files import (
    LOCK_FILE,
    MAX_FOLDER_NAME,
    OutputError,
    atomic_write,
    check_output_folder,
    distinct_folder_names,
    locked_output_folder,
    safe_folder_name,
)
from exu_synchro.report.run_figures import plain_text

HOSTILE_NAMES = [
    "../../x",
    "..",
    ".",
    "",
    "/etc/passwd",
    "C:\\Windows\\system32",
    "a/b",
    "a\\b",
    ".hidden",
    "-rf",
    "CON",
    "nul.txt",
    "Com1",
    "trailing.",
    "tab\there",
    "new\nline",
    "nul\x00byte",
    "escape\x1b[31m",
    "a$^$b",
    "<script>alert(1)</script>",
    "Schaltgetriebe_ä",
    "x" * 300,
    "é" * 200,
]


@pytest.mark.parametrize("name", HOSTILE_NAMES, ids=range(len(HOSTILE_NAMES)))
def test_a_safe_folder_name_is_one_plain_name_inside_its_folder(name, tmp_path):
    folder = safe_folder_name(name)
    assert folder and len(folder) <= MAX_FOLDER_NAME
    assert all(c.isascii() and (c.isalnum() or c in "_.+-") for c in folder), folder
    assert not folder.startswith((".", "-")) and not folder.endswith(".")
    assert folder.split(".")[0].upper() not in {"CON", "PRN", "AUX", "NUL", "COM1", "LPT1"}
    assert (tmp_path / folder).resolve().parent == tmp_path.resolve()
    (tmp_path / folder).mkdir()  # the file system takes it


def test_plain_names_are_kept_and_changed_names_stay_distinct():
    for name in ("robotized_2to3_cycloidal", "generic_synchronizer", "a.b+c-d_1", "x" * MAX_FOLDER_NAME):
        assert safe_folder_name(name) == name
    folders = [safe_folder_name(name) for name in HOSTILE_NAMES + ["a_b", "a?b", "a*b"]]
    assert len(set(folders)) == len(folders)  # a/b, a\b, a?b, a*b all clean to a_b: the hash keeps them apart
    assert safe_folder_name("a/b") == safe_folder_name("a/b")  # deterministic: a rerun finds its folder


def test_names_differing_in_case_get_distinct_folders():
    folders = distinct_folder_names(["Cycloidal", "cycloidal", "harmonic"])
    assert folders["harmonic"] == "harmonic"
    assert folders["Cycloidal"].casefold() != folders["cycloidal"].casefold()


def test_an_atomic_write_leaves_the_old_file_or_the_new_one(tmp_path):
    path = tmp_path / "summary.json"
    path.write_text("old\n")
    with pytest.raises(RuntimeError), atomic_write(path) as handle:
        handle.write("half")
        raise RuntimeError("killed here")
    assert path.read_text() == "old\n"
    with atomic_write(path) as handle:
        handle.write("new\n")
    assert path.read_text() == "new\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["summary.json"]  # no temporary file left
    assert path.stat().st_mode & 0o777 == 0o666 & ~_umask()  # as a plainly written file


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_output_folder_checks_name_the_reason(tmp_path):
    a_file = tmp_path / "a_file"
    a_file.write_text("")
    assert check_output_folder(tmp_path / "new" / "deeper") == tmp_path / "new" / "deeper"
    assert not (tmp_path / "new").exists()  # checking creates nothing
    cases = {
        a_file: "is a file, not a folder",
        a_file / "sub": f"{a_file} is a file, not a folder",
        tmp_path / ("x" * 300): "a folder name is too long (300 bytes, at most 255",
        tmp_path / "/".join(["y" * 200] * 25): "the path is too long",
        tmp_path / "nul\x00": "NUL character",
    }
    for path, reason in cases.items():
        with pytest.raises(OutputError) as caught:
            check_output_folder(path)
        assert reason in caught.value.reason


def test_a_locked_folder_refuses_a_second_writer_and_leftovers_are_removed(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    leftover = out / ".summary.json.abc123.partial"  # what a killed writer leaves
    leftover.write_text("half")
    holder = subprocess.Popen(
        [sys.executable, "-c", _HOLD_LOCK, str(out / LOCK_FILE)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert holder.stdout.readline().strip() == "locked"
        with pytest.raises(OutputError) as caught, locked_output_folder(out):
            pass
        assert "another exu-synchro process is writing into it" in caught.value.reason
        assert leftover.exists()  # the holder's files are not touched
    finally:
        holder.kill()
        holder.wait()
    with locked_output_folder(out) as folder:  # the lock died with its holder
        assert folder == out and not leftover.exists()


_HOLD_LOCK = """
import sys, time
from filelock import FileLock
lock = FileLock(sys.argv[1])
lock.acquire()
print("locked", flush=True)
time.sleep(60)
"""


def test_user_text_in_figures_is_never_mathtext(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots()
    for name in ("a$^$b", "$\\frac{$", "_hidden", "cost $5 and $6"):
        axes.plot([0, 1], [0, 1], label=plain_text(name))
    axes.set_title(plain_text("a$^$b"))
    axes.legend()
    figure.savefig(tmp_path / "f.png")  # a$^$b as mathtext raises ValueError here
    assert [text.get_text() for text in axes.get_legend().get_texts()][2] == " _hidden"  # kept in the legend
    plt.close(figure)
