# Sphinx configuration of `make docs` (docs/build_docs.py assembles the sources into
# build/docs/src and builds build/docs/html with this file via `-c docs`).
project = "granular-shock"
author = "the granular-shock authors"
copyright = "2026, the granular-shock authors (MIT)"
try:
    from importlib.metadata import version as _version

    release = _version("granular-shock")
except Exception:  # an uninstalled checkout still builds
    release = ""

extensions = ["myst_parser", "sphinx.ext.autodoc", "sphinx.ext.mathjax"]
source_suffix = {".md": "markdown"}
root_doc = "index"
myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3          # the pages link to their sections by GitHub-style anchors
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": False}
exclude_patterns = []
html_theme = "alabaster"
html_title = "granular-shock"
# the research notes hold long tables and links to files outside the pages (CSV data,
# scripts): those are not documents, and are not errors of the build
suppress_warnings = ["myst.xref_missing", "myst.header", "misc.highlighting_failure"]


def _plain_docstring(app, what, name, obj, options, lines):
    # the docstrings are plain text (units, conventions, formulas in ``...``), not
    # reStructuredText: shown as written, in a literal block, they read as in help()
    if lines:
        lines[:] = ["::", ""] + ["   " + line for line in lines] + [""]


def setup(app):
    app.connect("autodoc-process-docstring", _plain_docstring)
