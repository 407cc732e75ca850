"""Sphinx configuration for the skchain documentation.

Built with warnings as errors in CI: ``python -m sphinx -W -b html docs
docs/_build/html``. The gallery runs every ``examples/plot_*.py``; the
Hopkins 155 tutorials read ``SKCHAIN_HOPKINS155`` and say so without it.
"""

import os
import socket

import skchain

project = "skchain"
author = "The skchain developers"
release = version = skchain.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.intersphinx",
    "sphinx.ext.mathjax",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
]

autosummary_generate = True
numpydoc_show_class_members = False
exclude_patterns = ["_build", "auto_examples/*.ipynb"]

sphinx_gallery_conf = {
    "examples_dirs": "../examples",
    "gallery_dirs": "auto_examples",
    "doc_module": ("skchain",),
    "backreferences_dir": "generated/backreferences",
    "reference_url": {"skchain": None},
}



def _online(host="docs.python.org", port=443, timeout=2.0):
    """Whether the other projects' inventories can be fetched."""
    if os.environ.get("SKCHAIN_DOCS_OFFLINE"):
        return False
    try:
        socket.create_connection((host, port), timeout=timeout).close()
    except OSError:
        return False
    return True


# Links into the other projects' documentation, when it is reachable; an
# offline build (CI has no network beyond the package index) renders those
# references as plain text instead of failing on the fetch.
intersphinx_mapping = {
    "python": ("https://docs.python.org/3", None),
    "numpy": ("https://numpy.org/doc/stable", None),
    "scipy": ("https://docs.scipy.org/doc/scipy", None),
    "sklearn": ("https://scikit-learn.org/stable", None),
    "networkx": ("https://networkx.org/documentation/stable", None),
} if _online() else {}

html_theme = "pydata_sphinx_theme"
html_theme_options = {"navigation_with_keys": False}
html_static_path = []
