"""A run recorded before a panel-only setting existed still resumes (study/runfolder.py)."""

from __future__ import annotations

import json

from treadopt.study.config import StudyConfig
from treadopt.study.runfolder import ADDED_LATER, RUN_CONFIG, resume_changes, write_run_record


def test_record_without_a_later_panel_setting_resumes_and_other_changes_still_count(tmp_path):
    # a run folder written before panel_wear_life existed: the key is missing from its
    # record; the panel is recomputed on every resume, so the record is the same run
    config = StudyConfig.quick()
    write_run_record(tmp_path, config)
    path = tmp_path / RUN_CONFIG
    record = json.loads(path.read_text())
    assert "panel_wear_life" in ADDED_LATER and "panel_wear_life" in record["config"]
    del record["config"]["panel_wear_life"]
    path.write_text(json.dumps(record))
    assert resume_changes(config, tmp_path) == []
    # a setting that changes a saved stage is still a different run
    record["config"]["objective_seeds"] = 99
    path.write_text(json.dumps(record))
    changes = resume_changes(config, tmp_path)
    assert len(changes) == 1 and changes[0].startswith("objective_seeds = 99 there")
