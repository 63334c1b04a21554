"""The names modules had before the package was split into layers, kept as aliases.

The maths sits at the top of ``course_lib``; the pictures live in ``course_lib.pictures`` and
the course tooling in ``course_lib.tooling``. Notebooks, exercises and instructors' scripts
written earlier import the old names (every exercise's check cell says ``from course_lib.checks
import check``), so each old name, and every module under it, resolves to the very same module
object as its new name: ``course_lib.checks.exercises is course_lib.tooling.checks.exercises``.
Nothing is loaded twice and no old file is kept; the finder answers only for the names below.
"""
from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import sys

#: old module name (under course_lib) -> its home now
MOVED = {
    "plotting": "pictures.plotting", "widgets": "pictures.widgets",
    "authoring": "tooling.authoring", "checks": "tooling.checks", "cli": "tooling.cli",
    "course": "tooling.course", "grading": "tooling.grading", "lab": "tooling.lab",
    "notes": "tooling.notes", "pytest_plugin": "tooling.pytest_plugin", "release": "tooling.release",
}


def new_name(name: str) -> str | None:
    """The current name of ``course_lib.<old>[.sub]``, or None if ``name`` did not move."""
    pkg, _, rest = name.partition(".")
    if pkg != "course_lib" or not rest:
        return None
    head, _, tail = rest.partition(".")
    if head not in MOVED:
        return None
    return f"course_lib.{MOVED[head]}" + (f".{tail}" if tail else "")


class _AliasFinder(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Imports an old name as the module under its new name (the same object)."""

    def __init__(self):
        self._specs = {}

    def find_spec(self, fullname, path=None, target=None):
        target_name = new_name(fullname)
        if target_name is None:
            return None
        real = importlib.util.find_spec(target_name)
        if real is None:
            return None
        return importlib.util.spec_from_loader(
            fullname, self, is_package=real.submodule_search_locations is not None)

    def create_module(self, spec):
        module = importlib.import_module(new_name(spec.name))
        self._specs[spec.name] = module.__spec__
        return module

    def exec_module(self, module):
        # the import system stamped the alias's spec on the module: give it back its own
        module.__spec__ = self._specs.pop(module.__spec__.name)


def install() -> None:
    if not any(isinstance(f, _AliasFinder) for f in sys.meta_path):
        sys.meta_path.insert(0, _AliasFinder())   # before the path finders, which would load a
        # second copy of a submodule from the package folder the old name points at
