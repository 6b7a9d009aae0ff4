"""Sphinx configuration of quatnav's documentation (``make docs``).

The pages are the repository's own markdown (docs/*.md, README.md, ARCHITECTURE.md,
CHANGELOG.md, read by MyST as they are), the numpydoc docstrings, and pages made from
the code by the local extension in _ext/ (API groups from the README's tables, the
command line from its parser, examples run during the build).
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent / "_ext"))

import quatnav

project = "quatnav"
author = "the quatnav authors"
copyright = "the quatnav authors"
version = release = quatnav.__version__

extensions = [
    "myst_parser",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "matplotlib.sphinxext.plot_directive",
    "quatnav_docs",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "_ext"]
# `name` in a docstring links to that object where it exists (as numpy's documentation)
default_role = "autolink"

# quotes and ellipses typographic, but "--port" stays two hyphens
smartquotes_action = "qe"

# MyST: GitHub's anchors for the headings, so the markdown's own links (#14-sentences-...)
# work on the site as on GitHub
myst_heading_anchors = 4

# numpydoc renders the sections; the pages list class members themselves (autodoc)
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
autosummary_generate = False
autodoc_typehints = "none"
autodoc_member_order = "bysource"

# figures: run in the repository's root, so the paths are those of the README
plot_working_directory = str(Path(__file__).resolve().parent.parent)
plot_include_source = True
plot_html_show_source_link = False
plot_html_show_formats = False
plot_formats = [("png", 90)]

html_theme = "pydata_sphinx_theme"
html_title = f"quatnav {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 7,
}
# pages without subpages need no left sidebar: their tables get its width
html_sidebars = {
    page: [] for page in ("CONVENTIONS", "VECTORNAV_PROTOCOL", "cli", "architecture", "changelog")
}
html_static_path = ["_static"]
html_css_files = ["quatnav.css"]
html_show_sourcelink = False
