"""Sphinx configuration of rotordrop's documentation site (``make docs`` → ``out/docs/``).

The pages are the Markdown files of ``docs/`` (MyST), the command reference is generated from
the command line itself at every build (``_ext/cli_pages.py``), the API reference from the
docstrings, and the gallery runs ``examples/gallery/plot_*.py`` during the build
(sphinx-gallery). Everything it needs is installed with the ``docs`` extra; the build reads
nothing from the network (MathJax is served from the site itself).
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

from rotordrop import __version__  # noqa: E402

project = "rotordrop"
author = "rotordrop developers"
copyright = "2026, rotordrop developers"
version = release = __version__

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
    "sphinx_gallery.gen_gallery",
    "sphinx-mathjax-offline",  # MathJax 3 copied into the site: the pages render offline
    "cli_pages",
    "figures_loaded",
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
root_doc = "index"
exclude_patterns = ["_build", "gallery/*.ipynb", "gallery/*.py", "gallery/*.zip", "**/*.codeobj.json"]

# The Markdown pages read on GitHub and here alike: $$ … $$ blocks are display maths, `#`
# headings get anchors (model.md's § links), and a link to a page of docs/ stays a link.
myst_enable_extensions = ["dollarmath", "amsmath", "deflist", "colon_fence"]
myst_heading_anchors = 3
myst_dmath_double_inline = True
suppress_warnings = ["myst.header"]  # pages start at "#", subsections skip levels on purpose

autodoc_typehints = "description"
autodoc_member_order = "bysource"
autodoc_default_options = {"undoc-members": False, "show-inheritance": False}

# A cross-reference that finds no target is a warning, hence an error under -W; the names
# ignored are outside this package (numpy, pandas, xarray, pydantic, matplotlib, the standard
# library), whose documentation this offline build does not link to.
nitpicky = True
nitpick_ignore_regex = [
    # pydantic's field constraints, as autodoc spells a field's annotation (gt=0.0, ...)
    ("py:class", r"(annotated_types|types)\..*|(gt|ge|lt|le|required|discriminator|annotation)=.*|FieldInfo"),
    # the case's sections: documented key by key in case-files.md and by `rotordrop params show`
    ("py:class", r"rotordrop\.config\..*"),
    ("py:.*", r"(numpy|np|pandas|pd|xarray|xr|pydantic|matplotlib|plt|scipy|typing|pathlib|collections"
              r"|os|datetime|concurrent|distributed|dask|ross)(\..*)?"),
    ("py:.*", r"(int|float|str|bool|bytes|dict|list|tuple|set|object|None|Any|Callable|Sequence|Mapping"
              r"|Iterable|Iterator|Path|ndarray|DataFrame|Dataset|Axes|Figure|BaseModel|Literal|Self"
              r"|optional|array-like|callable)"),
]

html_theme = "furo"
html_title = f"rotordrop {__version__}"
html_static_path = ["_static"]
html_show_sourcelink = False
html_copy_source = False  # the pages' Markdown is in the repository, not in the site

# A gallery example that fails fails the build; each runs in the folder of its script.
sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples" / "gallery"),
    "gallery_dirs": "gallery",
    "filename_pattern": r"/plot_",
    "within_subsection_order": "FileNameSortKey",
    "abort_on_example_error": True,
    # Every build runs every example, even one whose source is unchanged: the examples are the
    # test that the library still does what the pages say.
    "run_stale_examples": True,
    # No page of computation times: sphinx-gallery's loads its table scripts from CDNs, and
    # the site must read offline.
    "write_computation_times": False,
    "download_all_examples": False,
    "show_memory": False,
    "remove_config_comments": True,
    "matplotlib_animations": False,
    "image_scrapers": ("matplotlib",),
    "reset_modules": ("matplotlib",),
    # The plot functions return their Axes: a cell's last value is not shown as text.
    "capture_repr": (),
}
