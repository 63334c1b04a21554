#!/usr/bin/env python
"""Execute course notebooks in place, deterministically, with their widget state stored.

Usage (from the repository root)::

    .venv/bin/python scripts/execute_notebooks.py notebooks/01-manipulator-jacobian.ipynb
    .venv/bin/python scripts/execute_notebooks.py --build notebooks/0[1-3]*.ipynb   # rebuild from source first
    .venv/bin/python scripts/execute_notebooks.py --all --build                      # every notebook

``--build`` first regenerates a notebook from its source ``scripts/notebook_src/<stem>.py``, a
jupytext percent script: ``# %%`` starts a code cell, ``# %% [markdown]`` a markdown cell (its
lines commented with ``# ``), and ``# %% [markdown] box="erratum" heading="..."`` an erratum box
(``box="note"`` a note box). Cell ids are derived from the file, so building is deterministic.

What makes the stored outputs reproducible:

* the kernel runs with ``MPLBACKEND=Agg`` and ``PYTHONHASHSEED=0`` (set before it starts);
* the kernelspec metadata is set to ``python3`` (the name nbval's ``--nbval-current-env``
  and myst-nb expect) and cell timing metadata is not recorded;
* the working directory of the kernel is the notebook's folder;
* widget state is stored (``store_widget_state=True``) so the static HTML shows the widgets.

Notebooks must seed their own random numbers and end plot cells with ``;`` or ``plt.show()``.
Exits 1 if a notebook fails or takes longer than ``--budget`` seconds (default 30).
"""
from __future__ import annotations

import argparse
import json
import os
import re
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SRC = ROOT / "scripts" / "notebook_src"
KERNELSPEC = {"name": "python3", "display_name": "Python 3 (ipykernel)", "language": "python"}


def build(path: Path) -> bool:
    """Regenerate ``path`` from ``scripts/notebook_src/<stem>.py``; False if there is no source."""
    source = SRC / f"{path.stem}.py"
    if not source.exists():
        return False
    import nbformat

    nb = notebook_from_source(source)
    path.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, str(path))
    return True


#: inline styles that make a box stand out in JupyterLab (the HTML notes use their stylesheet)
BOX_STYLE = {
    "erratum": ("#b4002d", "#fff3f5"),
    "note": ("#0072b2", "#f0f6fb"),
}


def box_html(kind: str, title: str, body: str) -> str:
    """The markdown of an admonition box: ``kind`` "erratum" (titled "Erratum: <title>") or "note"."""
    if kind not in BOX_STYLE:
        raise ValueError(f"unknown box kind {kind!r}: use one of {sorted(BOX_STYLE)}")
    colour, background = BOX_STYLE[kind]
    heading = f"Erratum: {title}" if kind == "erratum" else title
    return (f'<div class="admonition {kind}" style="border-left: 6px solid {colour}; '
            f'background-color: {background}; padding: 0.2em 1em; margin: 0.5em 0">\n'
            f'<p class="admonition-title" style="color: {colour}; font-weight: bold">{heading}</p>\n\n'
            f"{body.strip()}\n\n</div>")


def notebook_from_source(source: Path):
    """The notebook of a jupytext percent script (``# %%`` code cells, ``# %% [markdown]`` cells).

    A markdown cell headed ``# %% [markdown] box="erratum" heading="..."`` (or ``box="note"``) is a
    styled box with that title. Cell ids are derived from the file name and the cell's position,
    and the notebook's title from its level-1 heading, so that building twice gives the same file.
    """
    import uuid

    import jupytext
    import nbformat

    nb = jupytext.read(str(source), fmt="py:percent")
    for i, cell in enumerate(nb.cells):
        kind = cell.metadata.pop("box", None)
        title = cell.metadata.pop("heading", None)
        if kind is not None:
            if cell.cell_type != "markdown" or not title:
                raise ValueError(f"{source.name}, cell {i}: a box must be a markdown cell with a title")
            cell.source = box_html(kind, title, cell.source)
        cell.id = uuid.uuid5(uuid.NAMESPACE_URL, f"robocourse/{source.stem}/cell/{i}").hex[:8]
    headings = [m.group(1) for c in nb.cells if c.cell_type == "markdown"
                for m in [re.match(r"#\s+(.+)", c.source)] if m]
    nb.metadata = {"kernelspec": dict(KERNELSPEC), "language_info": {"name": "python"}}
    if headings:
        nb.metadata["title"] = headings[0].strip()
    nb.nbformat, nb.nbformat_minor = 4, 5
    nbformat.validate(nb)
    return nb


def execute(path: Path, timeout: int) -> float:
    """Execute one notebook in place; return the wall time in seconds."""
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(str(path), as_version=4)
    nb.metadata["kernelspec"] = dict(KERNELSPEC)
    nb.metadata.setdefault("language_info", {"name": "python"})
    client = NotebookClient(
        nb,
        timeout=timeout,
        kernel_name="python3",
        resources={"metadata": {"path": str(path.parent)}},
        store_widget_state=True,
        record_timing=False,
        allow_errors=False,
    )
    t0 = time.perf_counter()
    client.execute()
    elapsed = time.perf_counter() - t0
    for i, cell in enumerate(nb.cells):  # e.g. a figure that fails to render after its cell ran
        errors = [o for o in cell.get("outputs", []) if o.get("output_type") == "error"]
        if errors and "NBVAL_RAISES_EXCEPTION" not in cell.source:
            raise RuntimeError(f"cell {i} stored an error output: {errors[0].get('ename')}: "
                               f"{errors[0].get('evalue', '').strip()[:300]}")
    for cell in nb.cells:  # nothing that varies between runs in metadata
        cell.metadata.pop("execution", None)
        if cell.cell_type == "code":
            cell.outputs = _merge_streams(cell.outputs)
    nb.metadata.get("language_info", {}).pop("version", None)
    nb = stable_widget_ids(nb, path.stem)
    nbformat.write(nb, str(path))
    return elapsed


def _merge_streams(outputs):
    """One output per run of stdout (stderr) text: how the kernel chunks a print varies by run."""
    merged = []
    for out in outputs:
        if (out.get("output_type") == "stream" and merged and merged[-1].get("output_type") == "stream"
                and merged[-1].get("name") == out.get("name")):
            merged[-1]["text"] = merged[-1]["text"] + out["text"]
        else:
            merged.append(out)
    return merged


def stable_widget_ids(nb, name):
    """Replace the random widget model ids by ids derived from the notebook's name and the order
    in which the models were stored, so that re-running an unchanged notebook gives the same file."""
    import re
    import uuid

    import nbformat

    state = nb.metadata.get("widgets", {}).get("application/vnd.jupyter.widget-state+json", {})
    models = state.get("state", {})
    if not models:
        return nb
    # a canonical order: the views shown by the outputs, cell by cell, then depth first through
    # the models each one references (IPY_MODEL_<id>), in the order of its state's keys
    order, seen = [], set()
    ref = re.compile(r"IPY_MODEL_([0-9a-f]{32})")

    def visit(mid):
        if mid in seen or mid not in models:
            return
        seen.add(mid)
        order.append(mid)
        for found in ref.findall(json.dumps(models[mid], sort_keys=True)):
            visit(found)

    for cell in nb.cells:
        for out in cell.get("outputs", []):
            view = out.get("data", {}).get("application/vnd.jupyter.widget-view+json")
            if view:
                visit(view.get("model_id"))
    def masked(mid):  # a model's content with the ids it references masked
        return ref.sub("IPY_MODEL_", json.dumps(models[mid], sort_keys=True))

    for mid in sorted((m for m in models if m not in seen), key=masked):
        visit(mid)
    mapping = {old: uuid.uuid5(uuid.NAMESPACE_URL, f"robocourse/{name}/{i}").hex for i, old in enumerate(order)}
    text = nbformat.writes(nb)
    text = re.sub("|".join(map(re.escape, mapping)), lambda m: mapping[m.group(0)], text)
    return nbformat.reads(text, as_version=4)


def _rel(path: Path) -> str:
    try:
        return str(path.relative_to(ROOT))
    except ValueError:  # a notebook outside the repository
        return str(path)


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("notebooks", nargs="*", type=Path, help="notebooks to execute in place")
    p.add_argument("--all", action="store_true", help="every notebook in notebooks/")
    p.add_argument("--build", action="store_true", help="regenerate from scripts/notebook_src/ first")
    p.add_argument("--timeout", type=int, default=120, help="per-cell timeout in seconds (default 120)")
    p.add_argument("--budget", type=float, default=30.0, help="max seconds per notebook (default 30)")
    p.add_argument("--times", type=Path, help="write {notebook: seconds} as JSON here")
    args = p.parse_args(argv)

    paths = list(args.notebooks)
    if args.all:
        paths += sorted((ROOT / "notebooks").glob("*.ipynb"))
    if args.build and not paths:
        paths = [ROOT / "notebooks" / f"{b.stem}.ipynb" for b in sorted(SRC.glob("[0-9]*.py"))]
    if not paths:
        p.error("no notebooks given (name them, or use --all)")

    saved_env = dict(os.environ)
    os.environ["MPLBACKEND"] = "Agg"          # the kernel inherits these
    os.environ["PYTHONHASHSEED"] = "0"
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    try:
        return _run(paths, args)
    finally:
        os.environ.clear()
        os.environ.update(saved_env)


def _run(paths, args) -> int:
    status, times = 0, {}
    for path in paths:
        path = path.resolve()
        if args.build and build(path):
            print(f"built    {_rel(path)}")
        try:
            t = execute(path, args.timeout)
        except Exception as exc:  # report and go on with the others
            print(f"FAILED   {_rel(path)}: {type(exc).__name__}: {exc}"[:2000], file=sys.stderr)
            status = 1
            continue
        times[path.name] = round(t, 2)
        flag = "" if t <= args.budget else f"  (over the {args.budget:g} s budget)"
        if flag:
            status = 1
        print(f"executed {_rel(path)} in {t:.1f} s{flag}")
    if args.times:
        args.times.write_text(json.dumps(times, indent=1) + "\n")
    return status


if __name__ == "__main__":
    sys.exit(main())
