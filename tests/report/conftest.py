"""Fixtures of the report tests: synthetic run folders (see report_synthetic_run.py)."""

from __future__ import annotations

import pytest
from report_synthetic_run import write_run


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory):
    return write_run(tmp_path_factory.mktemp("run"))


@pytest.fixture(scope="session")
def built_report(tmp_path_factory):
    """A report built once from a full synthetic run folder (path to report.html)."""
    from treadopt.report.paper_report import build_report

    return build_report(write_run(tmp_path_factory.mktemp("built")))
