"""Build the documentation site as CI does (Sphinx, warnings as errors) and check what it must hold.

The site (``docs/conf.py``) is the user guide (``docs/*.md``), the gallery of ``examples/`` (each
script run, its printed output shown) and the API reference of the public names of ``exu_synchro``
and ``cam_fem``. The build is the README's command, ``sphinx-build -W --keep-going -b html docs
OUT``, with a fresh environment (``-E``) and the site and its doctrees in a temporary folder.
The public names and the examples are discovered, so a name added to ``__all__`` or a new
example that the site does not show fails here.
"""

import inspect
import re
import subprocess
import sys
from pathlib import Path

import pytest

import cam_fem
import exu_synchro

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))
#: generous against the ~15 s the build takes on 2 cores; only a hang should reach it
TIMEOUT_S = 300


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """Build the site once; return the folder of its HTML pages."""
    out = tmp_path_factory.mktemp("docs")
    command = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-E", "-b", "html"]
    command += ["-d", str(out / "doctrees"), "docs", str(out / "html")]
    completed = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=TIMEOUT_S)
    assert completed.returncode == 0, (
        f"the docs build failed (warnings are errors), exit {completed.returncode}:\n{completed.stderr[-6000:]}"
    )
    return out / "html"


def test_every_user_guide_page_is_built(site):
    missing = [page.name for page in sorted((ROOT / "docs").glob("*.md")) if not (site / f"{page.stem}.html").is_file()]
    assert not missing, f"docs pages without an HTML page: {missing}"


@pytest.mark.parametrize("script", EXAMPLES, ids=[path.name for path in EXAMPLES])
def test_every_example_is_run_in_the_gallery(site, script):
    page = site / "gallery" / f"{script.stem}.html"
    assert page.is_file(), f"no gallery page for {script.name}"
    # each example prints its relative error (tests/test_examples.py): shown only if the gallery ran it
    assert "relative error" in page.read_text(encoding="utf-8"), f"the gallery page of {script.name} shows no output"


@pytest.mark.parametrize("name", exu_synchro.__all__)
def test_every_public_name_of_exu_synchro_has_its_page(site, name):
    page = site / "api" / "generated" / f"exu_synchro.{name}.html"
    assert page.is_file(), f"no API page for exu_synchro.{name}"
    assert f'id="exu_synchro.{name}"' in page.read_text(encoding="utf-8")


def test_every_public_name_of_cam_fem_is_documented(site):
    submodules = [name for name in cam_fem.__all__ if inspect.ismodule(getattr(cam_fem, name))]
    pages = {name: site / "api" / "generated" / f"cam_fem.{name}.html" for name in submodules}
    assert not [name for name, page in pages.items() if not page.is_file()], "cam_fem submodules without a page"
    text = "".join(page.read_text(encoding="utf-8") for page in pages.values())
    undocumented = [
        name
        for name in cam_fem.__all__
        if name not in submodules and not re.search(rf'id="cam_fem\.\w+\.{name}"', text)
    ]
    assert not undocumented, f"public names of cam_fem missing from the API reference: {undocumented}"
