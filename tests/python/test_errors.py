"""The exception classes of wsm-core's errors, by kind: a bad scenario, a campaign that
cannot be run as asked, a run directory that holds something else, and a failed write.
Each kind is a `ValueError` subclass except I/O, an `OSError`; none of these cases runs an
evaluation."""

from __future__ import annotations

import pytest

import wsm


def test_a_scenario_that_does_not_parse_raises_scenario_error():
    with pytest.raises(wsm.ScenarioError, match="line") as e:
        wsm.Scenario.from_toml_str("[conveyor\nfront_x = 0")
    assert isinstance(e.value, ValueError)
    assert not isinstance(e.value, (wsm.CampaignError, wsm.RunDirectoryError))


def test_a_budget_of_zero_raises_campaign_error(small_scenario):
    with pytest.raises(wsm.CampaignError, match="evaluations") as e:
        wsm.run_campaign(small_scenario, "mtme", 0, 1, progress=False)
    assert isinstance(e.value, ValueError)
    assert not isinstance(e.value, (wsm.ScenarioError, wsm.RunDirectoryError))


def test_a_directory_holding_a_campaign_raises_run_directory_error(small_scenario, tmp_path):
    # A checkpoint is there: a new campaign would overwrite another one's run directory.
    (tmp_path / "checkpoint.json").write_text("{}")
    with pytest.raises(wsm.RunDirectoryError, match="already holds a campaign") as e:
        wsm.run_campaign(small_scenario, "mtme", 4, 1, out_dir=tmp_path, progress=False)
    assert isinstance(e.value, ValueError)
    assert not isinstance(e.value, (wsm.ScenarioError, wsm.CampaignError))
    assert (tmp_path / "checkpoint.json").read_text() == "{}"


def test_a_run_directory_that_cannot_be_created_raises_os_error(small_scenario, tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a directory")
    with pytest.raises(OSError, match="a_file") as e:
        wsm.run_campaign(
            small_scenario, "mtme", 4, 1, out_dir=blocker / "run", progress=False
        )
    assert not isinstance(e.value, ValueError)
