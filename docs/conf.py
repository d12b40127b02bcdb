"""Sphinx configuration of the zmpq documentation."""

from __future__ import annotations

import os
import warnings

from sphinx.deprecation import RemovedInSphinx10Warning

# sphinx-autodoc-typehints still calls an API that Sphinx 10 removes.
warnings.filterwarnings("ignore", category=RemovedInSphinx10Warning)

os.environ.setdefault("MPLBACKEND", "Agg")

project = "zmpq"
author = "zmpq developers"
copyright = "2026, zmpq developers"
release = "0.1.0"

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "sphinx_autodoc_typehints",
    "myst_parser",
]
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
exclude_patterns = ["_build"]
templates_path = ["_templates"]

autosummary_generate = True
autodoc_member_order = "bysource"
# Document each object where it is defined, not where it is re-exported.
autodoc_default_options = {"members": True, "show-inheritance": True, "ignore-module-all": True}
napoleon_google_docstring = True
napoleon_numpy_docstring = False
typehints_fully_qualified = False
always_document_param_types = False
# Pinocchio, qpsolvers and numpy types are not cross-referenced.
nitpicky = False
suppress_warnings = ["myst.header"]

html_theme = "furo"
html_title = "zmpq"
