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


def test_robust_preset_design_resolution_is_in_mm_at_the_config_boundary():
    # [mpga] resolution_mm in TOML and run records, MPGAConfig.resolution in m inside
    import pytest

    from treadopt.errors import ConfigError, InputError

    robust = StudyConfig.robust()
    assert robust.mpga.resolution == 1e-5 and StudyConfig().mpga.resolution is None
    d = robust.to_dict()
    assert d["mpga"]["resolution_mm"] == pytest.approx(0.01) and "resolution" not in d["mpga"]
    assert StudyConfig.from_dict(d, StudyConfig()).mpga == robust.mpga
    assert StudyConfig.from_dict({"mpga": {"resolution_mm": 0}}, robust).mpga.resolution is None
    assert StudyConfig.from_dict({"mpga": {"resolution_mm": 0.1}}).mpga.resolution == 1e-4
    with pytest.raises(ConfigError, match="resolution_mm"):
        StudyConfig.from_dict({"mpga": {"resolution": 1e-5}})
    with pytest.raises(InputError, match="resolution_mm"):
        StudyConfig.from_dict({"mpga": {"resolution_mm": -1}})
