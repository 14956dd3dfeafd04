"""Adds ``_static/figures-loaded.js`` to every page: it writes how many of the page's figures
loaded (and how many formulas MathJax rendered) on ``<body>`` for the site's browser test."""

from __future__ import annotations


def setup(app):
    app.add_js_file("figures-loaded.js")
    return {"parallel_read_safe": True, "parallel_write_safe": True}
