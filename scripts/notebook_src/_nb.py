"""Helpers for notebook builders in this folder (import with ``from _nb import md, code, notebook``).

A builder ``NN-name.py`` defines ``build()`` returning the notebook; ``scripts/execute_notebooks.py
--build notebooks/NN-name.ipynb`` writes and executes it. Markdown is dedented, so cells can be
written as indented triple-quoted strings.
"""
from __future__ import annotations

import textwrap

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

KERNELSPEC = {"name": "python3", "display_name": "Python 3 (ipykernel)", "language": "python"}


def _clean(src: str) -> str:
    return textwrap.dedent(src).strip("\n")


def md(src: str, **metadata):
    """A markdown cell."""
    return new_markdown_cell(_clean(src), metadata=metadata)


def code(src: str, *, ignore_output=False, skip=False, tags=(), **metadata):
    """A code cell; ``ignore_output`` prepends ``# NBVAL_IGNORE_OUTPUT`` (widgets, Output cells)."""
    s = _clean(src)
    if ignore_output:
        s = "# NBVAL_IGNORE_OUTPUT\n" + s
    if skip:
        s = "# NBVAL_SKIP\n" + s
    if tags:
        metadata = dict(metadata, tags=list(tags))
    return new_code_cell(s, metadata=metadata)


def notebook(cells, title=None):
    nb = new_notebook(cells=list(cells))
    nb.metadata["kernelspec"] = dict(KERNELSPEC)
    nb.metadata["language_info"] = {"name": "python"}
    if title:
        nb.metadata["title"] = title
    nbformat.validate(nb)
    return nb


#: inline styles that make a box stand out in JupyterLab (the HTML notes use their stylesheet)
_BOX_STYLE = {
    "erratum": ("#b4002d", "#fff3f5"),
    "note": ("#0072b2", "#f0f6fb"),
}


def box(kind: str, title: str, body: str):
    """An admonition box (NOTES_CONVENTIONS.md section 3): ``kind`` "erratum" or "note"."""
    colour, background = _BOX_STYLE[kind]
    return new_markdown_cell(
        f'<div class="admonition {kind}" style="border-left: 6px solid {colour}; '
        f'background-color: {background}; padding: 0.2em 1em; margin: 0.5em 0">\n'
        f'<p class="admonition-title" style="color: {colour}; font-weight: bold">{title}</p>\n\n'
        f"{_clean(body)}\n\n</div>")


def erratum(title: str, body: str):
    """An erratum box: ``title`` follows "Erratum: " (name the place, e.g. "equation (3.14)");
    ``body`` is markdown saying what the chapter printed and what is right."""
    return box("erratum", f"Erratum: {title}", body)


def note(title: str, body: str):
    """A note box, same shape as :func:`erratum`."""
    return box("note", title, body)
