"""Sphinx configuration of the auvopt documentation site.

One site from ``docs/``: the Markdown guides (MyST), the gallery of ``examples/``
(sphinx-gallery, every script run at build time), the command line (from the argparse
parser) and the API reference (autodoc + numpydoc). Build (needs the ``docs`` extra; no
network, nothing is fetched at build or view time)::

    sphinx-build -n -W --keep-going -b html docs docs/_build/html

The build-time hooks (public-API table, one index entry per object, MathJax served with
the site, gallery figures) are in ``docs/_ext/auvopt_docs.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import auvopt

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))

project = "auvopt"
author = "auvopt developers"
copyright = "auvopt developers"
release = version = auvopt.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    "sphinxarg.ext",
    "auvopt_docs",
]

# Nothing is fetched at build time: no intersphinx, no remote images.
root_doc = "index"
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build", "_ext", "figures", "auto_examples/*.ipynb",
                    "auto_examples/*.py", "auto_examples/*.zip"]
nitpicky = True
# "--origin" stays two hyphens (flags in the CLI page and the guides): no smart dashes
smartquotes_action = "qe"

# --- the Markdown guides (MyST) -------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 4  # GitHub-style anchors: models.md#conventions

# --- maths: MathJax 3 served with the site (auvopt_docs.copy_mathjax), no CDN ----------
mathjax_path = "mathjax/tex-chtml.js"

# --- API reference (autodoc + numpydoc) ------------------------------------------------
autosummary_generate = False
autodoc_member_order = "bysource"
autodoc_typehints = "none"
autodoc_default_options = {"members": True, "show-inheritance": True}
numpydoc_show_class_members = False
numpydoc_xref_param_type = True
numpydoc_xref_ignore = "all"  # only auvopt's classes are linked (auvopt_docs.xref_config)
numpydoc_validation_checks: set[str] = set()

# Targets that no page of this site documents (there is no intersphinx: the standard
# library's and numpy's objects have no entry here).
nitpick_ignore = [
    ("py:class", "enum.Enum"),
    ("py:mod", "argparse"),
    ("py:mod", "xml.etree.ElementTree"),
    ("py:class", "casadi.casadi.Callback"),
    # private bases and type variables that show-inheritance names
    ("py:class", "auvopt.environment._base.Keyed"),
    ("py:obj", "auvopt.studies.engines.R_co"),
    ("py:obj", "auvopt.verify.kinds.P"),
    # a private constant named in auvopt/environment/netcdf.py
    ("py:data", "NOT_NETCDF"),
]

# --- gallery (sphinx-gallery): examples/plot_*.py, each run at build time -------------
sphinx_gallery_conf = {
    "examples_dirs": str(DOCS.parent / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "image_scrapers": ("auvopt_docs.figure_scraper", "matplotlib"),
    "capture_repr": (),
    "download_all_examples": False,
    "remove_config_comments": True,
    "show_memory": False,
    "abort_on_example_error": True,
    # its page loads DataTables from a CDN: the site must work offline
    "write_computation_times": False,
}

# --- HTML ------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"auvopt {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 7,
}
html_show_sourcelink = False
