"""Sphinx configuration of the granwall documentation (``make docs``).

Sphinx rather than MkDocs: the package's docstrings are numpydoc, which Sphinx renders natively
(numpydoc is Sphinx's extension); MyST-NB executes the tutorials as MyST-markdown notebooks at every
build, so they cannot rot; and this is the stack of numpy, scipy, xarray and pandas, whose
readers will find their way here. The pages that must not drift (config fields, summary keys,
netCDF variables, the gallery) are generated at build time by ``_ext/granwall_docs.py``.
"""
from __future__ import annotations

import os
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

import granwall  # noqa: E402

project = "granwall"
author = "the granwall developers"
copyright = "2026, the granwall developers"
release = granwall.__version__
version = ".".join(release.split(".")[:2])

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx.ext.intersphinx",
    "numpydoc",
    "myst_nb",
    "granwall_docs",
]

source_suffix = {".rst": "restructuredtext", ".md": "myst-nb"}
root_doc = "index"
exclude_patterns = ["_build", "jupyter_execute", "**.ipynb_checkpoints", "generated"]  # generated/: included fragments

# ---- MyST and notebooks
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
nb_execution_mode = "force"          # every build runs the tutorials: they cannot rot
nb_execution_timeout = 300
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_merge_streams = True
nb_render_markdown_format = "myst"    # Markdown output of a cell (the tables of the outputs page)
os.environ.setdefault("NUMBA_NUM_THREADS", "1")

# ---- API reference
# scipy's cKDTree, imported by some modules, is a compiled class autodoc cannot introspect
autodoc_default_options = {"members": True, "show-inheritance": False,
                           "exclude-members": "cKDTree"}
autodoc_member_order = "bysource"
autodoc_typehints = "none"            # numpydoc's Parameters sections say the types
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
# the generated fragments start at H2/H3 on purpose: they are included under a page's H1
suppress_warnings = ["myst.header"]

intersphinx_mapping = {}              # the build needs no network

# ---- HTML
html_theme = "pydata_sphinx_theme"
html_title = f"granwall {release}"
html_static_path = []
html_theme_options = {
    "navigation_depth": 3,
    "show_toc_level": 2,
    "navbar_align": "left",
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_show_sourcelink = False
