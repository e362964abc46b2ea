"""Writing outputs safely: atomic files, folder names made from case names, output-folder checks, the lock.

Every output file is written to a temporary file in its own folder and then
renamed over the target (``os.replace``), so a killed run leaves each file
either absent, as it was, or complete; never half written. The temporary files
are hidden (``.summary.json.<random>.partial``) and a process that holds the
folder's lock removes those a killed writer left behind.

A case name is a label, never a path: :func:`safe_folder_name` turns it into
one plain folder name (no separator, no ``..``, no control character, no
reserved device name, at most :data:`MAX_FOLDER_NAME` characters), and a name
that had to be changed gets a hash of the original, so distinct names stay
distinct.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import re
import tempfile
from collections.abc import Iterable
from pathlib import Path

__all__ = [
    "OutputError",
    "atomic_write",
    "save_figure",
    "safe_folder_name",
    "distinct_folder_names",
    "check_output_folder",
    "locked_output_folder",
    "LOCK_FILE",
    "MAX_FOLDER_NAME",
]

#: suffix of the temporary files (hidden: their names start with a dot)
PARTIAL_SUFFIX = ".partial"
#: the lock file a comparison holds in its output folder
LOCK_FILE = ".exu_synchro.lock"
#: longest folder name made from a case name (far below every file system's limit of 255 bytes)
MAX_FOLDER_NAME = 64
#: room kept below the system's path limit for what is written inside an output folder
#: (cases/<name>/duty_cycle/<shift>/.timeseries.csv.<random>.partial)
INNER_PATH_LENGTH = 2 * MAX_FOLDER_NAME + 80
HASH_LENGTH = 10

_UNSAFE = re.compile(r"[^A-Za-z0-9_.+-]+")
#: device names Windows reserves in every folder (also with an extension: ``CON.txt``)
_RESERVED = {"CON", "PRN", "AUX", "NUL", *(f"COM{i}" for i in range(10)), *(f"LPT{i}" for i in range(10))}


class OutputError(Exception):
    """An output folder that cannot be used, with the reason (command line: exit 2, before any run).

    Attributes
    ----------
    path : Path
    reason : str
    """

    def __init__(self, path, reason: str):
        self.path, self.reason = Path(path), reason
        super().__init__(f"{path}: {reason}")


@contextlib.contextmanager
def atomic_write(path, mode: str = "w", **open_arguments):
    """Open a temporary file beside ``path`` for writing; on success it replaces ``path``, on error it is removed.

    Parameters
    ----------
    path : str or Path
    mode : {"w", "wb"}
    **open_arguments
        Passed to the file (``encoding``, ``newline``).
    """
    path = Path(path)
    handle = tempfile.NamedTemporaryFile(
        mode, dir=path.parent, prefix=f".{path.name}.", suffix=PARTIAL_SUFFIX, delete=False, **open_arguments
    )
    try:
        with handle:
            yield handle
        os.chmod(handle.name, 0o666 & ~_umask())  # as any new file, not the temporary file's 0600
        os.replace(handle.name, path)
    except BaseException:  # a signal too: no temporary file stays behind
        with contextlib.suppress(FileNotFoundError):
            os.unlink(handle.name)
        raise


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


#: zlib level of a PNG: 3 encodes a figure in about 60 % of the time of Pillow's default 6, in about 10 % more bytes
PNG_COMPRESS_LEVEL = 3


def save_figure(figure, path, dpi: int) -> Path:
    """Save a matplotlib figure atomically; the format is the suffix of ``path`` (PNG without one)."""
    path = Path(path)
    file_format = path.suffix[1:].lower() or "png"
    options = {"pil_kwargs": {"compress_level": PNG_COMPRESS_LEVEL}} if file_format == "png" else {}
    with atomic_write(path, "wb") as handle:
        figure.savefig(handle, format=file_format, dpi=dpi, **options)
    return path


def _hash(name: str) -> str:
    return hashlib.sha256(name.encode("utf-8", "surrogatepass")).hexdigest()[:HASH_LENGTH]


def safe_folder_name(name: str) -> str:
    """A plain folder name for a case name: the name itself when it is one, else a cleaned name plus its hash.

    Kept as is: ASCII letters, digits and ``_ . + -``, not starting with a dot
    or a dash, not ending with a dot, not a reserved device name, at most
    :data:`MAX_FOLDER_NAME` characters. Anything else (separators, ``..``,
    absolute paths, spaces, control or non-ASCII characters, an empty name) is
    cleaned and ``-`` plus the first characters of the name's SHA-256 are
    appended, so two names never share a folder unless their hashes collide.
    """
    cleaned = _UNSAFE.sub("_", name).lstrip(".-").rstrip(".")
    if cleaned.split(".")[0].upper() in _RESERVED:
        cleaned = f"_{cleaned}"
    if name and cleaned == name and len(name) <= MAX_FOLDER_NAME:
        return name
    stem = cleaned[: MAX_FOLDER_NAME - HASH_LENGTH - 1].rstrip(".") or "case"
    return f"{stem}-{_hash(name)}"


def distinct_folder_names(names: Iterable[str]) -> dict[str, str]:
    """Safe folder names of several case names, distinct even on a case-insensitive file system.

    Names whose safe names coincide when case is ignored (``Cycloidal`` and
    ``cycloidal``) all get their hash appended.
    """
    names = list(dict.fromkeys(names))
    folders = {name: safe_folder_name(name) for name in names}
    groups: dict[str, list[str]] = {}
    for name, folder in folders.items():
        groups.setdefault(folder.casefold(), []).append(name)
    for group in groups.values():
        if len(group) > 1:
            for name in group:
                folders[name] = f"{folders[name][: MAX_FOLDER_NAME - HASH_LENGTH - 1]}-{_hash(name)}"
    return folders


def check_output_folder(path) -> Path:
    """Check, without creating anything, that ``path`` can be made an output folder.

    Raises
    ------
    OutputError
        With the reason: a NUL character, a name or path too long for the
        file system, the path (or a folder on the way) is a file, or the
        nearest existing folder is not writable.
    """
    path = Path(path)
    if "\x00" in str(path):
        raise OutputError(path, "the path contains a NUL character")
    absolute = Path(os.path.abspath(path))
    existing = absolute
    while not os.path.lexists(existing):
        existing = existing.parent
    name_max = _limit(existing, "PC_NAME_MAX", 255)
    for part in absolute.parts:
        size = len(os.fsencode(part))
        if size > name_max:
            raise OutputError(path, f"a folder name is too long ({size} bytes, at most {name_max}: {part[:24]}...)")
    path_max = _limit(existing, "PC_PATH_MAX", 4096)
    size = len(os.fsencode(str(absolute)))
    if size + INNER_PATH_LENGTH > path_max:
        raise OutputError(
            path, f"the path is too long ({size} bytes; the files inside need it below {path_max - INNER_PATH_LENGTH})"
        )
    if not existing.is_dir():
        where = "it" if existing == absolute else str(existing)
        raise OutputError(path, f"{where} is a file, not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise OutputError(path, f"{existing} is not writable")
    return path


def _limit(folder: Path, name: str, default: int) -> int:
    try:
        return os.pathconf(folder, name)
    except (OSError, ValueError):
        return default


@contextlib.contextmanager
def locked_output_folder(path):
    """Create the output folder and hold its lock while the caller writes into it.

    The lock (:data:`LOCK_FILE`, an advisory ``filelock`` lock the system
    releases when the process ends, however it ends) keeps a second process
    out; temporary files a killed writer left are removed once it is held.

    Raises
    ------
    OutputError
        When the folder cannot be used (:func:`check_output_folder`) or another
        process holds its lock.
    """
    from filelock import FileLock, Timeout

    path = check_output_folder(path)
    path.mkdir(parents=True, exist_ok=True)
    lock = FileLock(path / LOCK_FILE)
    try:
        lock.acquire(timeout=0)
    except Timeout:
        busy = f"another exu-synchro process is writing into it (it holds {LOCK_FILE}); wait, or write elsewhere"
        raise OutputError(path, busy) from None
    try:
        for leftover in path.rglob(f".*{PARTIAL_SUFFIX}"):
            leftover.unlink(missing_ok=True)
        yield path
    finally:
        lock.release()
