"""pytest plugin of robocourse (registered through the ``pytest11`` entry point).

Filled in by the grading work: it makes exercise check cells report as pass/fail test items
when a notebook is run under ``pytest --nbval`` / ``--nbval-lax``.
"""
