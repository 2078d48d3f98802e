"""Sphinx configuration of the avglove documentation.

Built with ``sphinx-build -W -b html docs docs/_build/html`` (warnings are errors). At build time it
writes the command-line reference from the parsers themselves (``reference/cli.md``) and runs
``avglove reproduce --quick`` once into ``_build/reproduce`` for the tables the guide embeds.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE / "_ext"))

import avglove  # noqa: E402

project = "avglove"
author = "the avglove developers"
copyright = "2026, the avglove developers"
release = version = avglove.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "matplotlib.sphinxext.plot_directive",
    "avglove_docs",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = [
    "_build",
    "auto_examples/*.ipynb",
    "auto_examples/*.py",
    "auto_examples/*.zip",
    "auto_examples/*.json",
    "auto_examples/*.md5",
]
templates_path = ["_templates"]
html_theme = "furo"
html_title = f"avglove {release}"
html_static_path: list[str] = []

autosummary_generate = True
autosummary_ignore_module_all = False
autodoc_default_options = {"members": False}
autodoc_typehints = "none"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

myst_heading_anchors = 3
myst_enable_extensions = ["colon_fence"]
suppress_warnings = ["myst.header"]

plot_include_source = True
plot_html_show_source_link = False
plot_html_show_formats = False
plot_formats = [("png", 100)]

sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "download_all_examples": False,
    "remove_config_comments": True,
    "min_reported_time": 0,
    "matplotlib_animations": False,
    "image_scrapers": ("matplotlib",),
    "show_memory": False,
    "show_signature": False,
    # The index in the examples' numbering; no "<matplotlib.legend.Legend object at 0x..>" outputs.
    "within_subsection_order": "sphinx_gallery.sorting.FileNameSortKey",
    "ignore_repr_types": r"matplotlib\.",
    # No execution-time pages: they load jQuery and DataTables from CDNs, and the docs work offline.
    "write_computation_times": False,
}
