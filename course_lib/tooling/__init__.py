"""The course tooling, above the maths and the pictures: the course folder and the cell schema
(course), the exercise checks (checks), the grader (grading), the student versions and the
release (authoring, release), the HTML notes (notes), JupyterLab (lab) and the ``robocourse``
command line (cli)."""
