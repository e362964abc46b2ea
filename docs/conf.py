"""Sphinx configuration: the user guide (docs/*.md), the example gallery and the API reference.

Build from the repository root with warnings as errors (``tests/test_docs_build.py`` runs the same)::

    .venv/bin/sphinx-build -W --keep-going -b html docs docs/_build/html

Generated, not committed: ``docs/_build`` (the site), ``docs/gallery`` (sphinx-gallery's pages of
``examples/``) and ``docs/api/generated`` (autosummary's stubs).
"""

import exu_synchro

project = "exu_synchro"
author = "exu_synchro contributors"
copyright = author
release = exu_synchro.__version__
version = release

extensions = [
    "myst_parser",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx_gallery.gen_gallery",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
templates_path = ["_templates"]
exclude_patterns = ["_build", "**/.ipynb_checkpoints"]

# --- user guide (MyST): headings get GitHub-style anchors, so that links such as
# comparison.md#definitions resolve on the site as they do on GitHub
myst_heading_anchors = 4

# --- API reference: one page per public name (autosummary), numpydoc sections
autosummary_generate = True
autodoc_default_options = {"members": True, "show-inheritance": True}
autodoc_typehints = "none"  # numpydoc's Parameters/Returns sections carry the types
numpydoc_show_class_members = False  # the class template lists members through autodoc instead
numpydoc_class_members_toctree = False

# --- example gallery: every script of examples/ is run (under 1 s in all once the package is
# imported) and shown with its printed output; a script that fails its own closed-form check
# fails the build
sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "gallery",
    "filename_pattern": r"\.py$",
    "within_subsection_order": "FileNameSortKey",
    "abort_on_example_error": True,
    "download_all_examples": False,
    "remove_config_comments": True,
    "write_computation_times": False,  # each page shows its own running time
}

html_theme = "alabaster"
html_title = f"exu_synchro {release}"
