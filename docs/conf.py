"""Sphinx configuration for the skchain documentation.

Built with warnings as errors, every cross-reference checked, in CI:
``python -m sphinx -W -n -b html docs docs/_build/html``, then
``python docs/check_html.py docs/_build/html``. The gallery runs every
``examples/plot_*.py`` in the paper's order (``_ext/gallery.py``); the two
tutorials on Hopkins 155 data run only where that data is (below).
"""

import os
import re
import sys
from pathlib import Path

import skchain

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))

project = "skchain"
author = "The skchain developers"
copyright = "the skchain developers"
release = version = skchain.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.intersphinx",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "sphinx_design",
    "matplotlib.sphinxext.plot_directive",
]

templates_path = ["_templates"]
exclude_patterns = ["_build", "auto_examples/*.ipynb", "benchmarks/generated/*"]
nitpicky = True
# A reference in docstrings outside the docs' reach, rendered as a plain
# name: ArticulatedMotionClustering's short name for
# skchain.LocalSubspaceClustering.
nitpick_ignore = [
    ("py:class", "LocalSubspaceClustering"),
]

# API reference: one page per class or function (templates in
# _templates/autosummary), each method rendered on its class's page with
# numpydoc's table of methods linking to it.
autosummary_generate = True
autodoc_typehints = "none"
numpydoc_show_class_members = True
numpydoc_show_inherited_class_members = True
numpydoc_class_members_toctree = False
numpydoc_attributes_as_param_list = True

# The user guide's figures are drawn by the code beside them when the docs
# are built (matplotlib's plot directive).
plot_include_source = False
plot_html_show_source_link = False
plot_html_show_formats = False
plot_formats = [("png", 110)]

# Hopkins 155 is never part of the project: the tutorials that read it
# (dancing, the benchmark) are built where an extracted copy is, named by
# $SKCHAIN_HOPKINS155 or beside the checkout as ../shared/data/hopkins155,
# and left out of the gallery elsewhere. The tag lets pages link to them
# only when they exist.
_hopkins = Path(os.environ.get("SKCHAIN_HOPKINS155") or DOCS.parent.parent / "shared" / "data" / "hopkins155")
HAS_HOPKINS155 = _hopkins.is_dir()
if HAS_HOPKINS155:
    os.environ["SKCHAIN_HOPKINS155"] = str(_hopkins.resolve())
    tags.add("hopkins155")  # noqa: F821 - Sphinx provides ``tags`` to conf.py

sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "auto_examples",
    "within_subsection_order": "gallery.PaperOrder",
    "ignore_pattern": r"__init__\.py"
    if HAS_HOPKINS155
    else r"__init__\.py|plot_dancing\.py|plot_hopkins155\.py",
    # "Examples using ..." on every API page (templates), and links from
    # the code in the examples to the API reference.
    "doc_module": ("skchain",),
    "backreferences_dir": "generated/backreferences",
    "reference_url": {"skchain": None},
    # A fresh matplotlib and short warnings (no build-machine path) for
    # each example; no repr of a matplotlib object a cell ends on.
    "reset_modules": ("matplotlib", "gallery.reset_warnings"),
    "ignore_repr_types": r"matplotlib\.",
    "remove_config_comments": True,
    "show_memory": False,
}

# Links into the other projects' documentation. The build machine is
# offline, so the inventories are shipped in _inventories/ (only the
# objects these pages name; _inventories/make_inventories.py writes them).
intersphinx_mapping = {
    name: (url, f"_inventories/{name}.inv")
    for name, url in {
        "python": "https://docs.python.org/3",
        "numpy": "https://numpy.org/doc/stable",
        "scipy": "https://docs.scipy.org/doc/scipy",
        "sklearn": "https://scikit-learn.org/stable",
        "networkx": "https://networkx.org/documentation/stable",
        "matplotlib": "https://matplotlib.org/stable",
        "joblib": "https://joblib.readthedocs.io/en/stable",
    }.items()
}

html_theme = "pydata_sphinx_theme"
html_title = f"skchain {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 6,
}
html_static_path = ["_static"]
html_css_files = ["skchain.css"]
# Pages with no section of their own to navigate, and the tutorials (whose
# code and figures need the width), have no left sidebar.
html_sidebars = {"index": [], "benchmarks": [], "auto_examples/*": []}

# The user guide keeps a place in its table of contents for the page on
# reading your own tracks (docs/tracks.rst), which is written apart from
# the rest: the entry is there when the page is, so that the build passes
# before it.
OPTIONAL_PAGES = {"user_guide": ["tracks"]}
_OPTIONAL_ENTRY = re.compile(r"^(\s+)/(\w+)  \.\. optional$", re.M)


def _optional_toctree_entries(app, docname, source):
    if docname not in OPTIONAL_PAGES:
        return

    def entry(match):
        indent, page = match.groups()
        return f"{indent}/{page}" if (DOCS / f"{page}.rst").is_file() else ""

    source[0] = _OPTIONAL_ENTRY.sub(entry, source[0])


# A bare name ending in "_" in a docstring's shape, such as
# "(n_samples, n_features_in_)", reads to reST as a link to a target of that
# name; shown as code instead.
_TRAILING_UNDERSCORE = re.compile(r"(?<![`\w])(n_\w+_)(?=[,)\s])")


def _shapes_as_code(app, what, name, obj, options, lines):
    lines[:] = [_TRAILING_UNDERSCORE.sub(r"``\1``", line) if "shape (" in line else line for line in lines]


# Some estimators list the attribute every scikit-learn estimator has
# without a word on it; the page says what it is.
_N_FEATURES_IN = "Number of features (columns of ``X``: twice the frames) seen during :meth:`fit`."


def _describe_n_features_in(app, what, name, obj, options, lines):
    for k in range(len(lines) - 1, -1, -1):
        line = lines[k]
        if line.strip() != "n_features_in_ : int":
            continue
        indent = len(line) - len(line.lstrip())
        following = lines[k + 1] if k + 1 < len(lines) else ""
        if len(following) - len(following.lstrip()) <= indent or not following.strip():
            lines.insert(k + 1, " " * (indent + 4) + _N_FEATURES_IN)


def setup(app):
    app.connect("source-read", _optional_toctree_entries)
    app.connect("autodoc-process-docstring", _shapes_as_code)
    app.connect("autodoc-process-docstring", _describe_n_features_in)
