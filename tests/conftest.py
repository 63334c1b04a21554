"""Shared test set-up: the instructor's answer key (hidden parts) is loaded, as the grader and
``robocourse exercises --check`` load it, so tests can score hidden parts directly."""
from course_lib.checks import load_key

load_key()
