"""pinnpc.trials: the campaign engine from Python gives `pinnpc trials`' files (trials.csv bytes,
metrics.json but its timings), runs its runs through the build's CLI, resumes, and refuses bad
configs with the CLI's line."""
import json

import pytest

import pinnpc
from conftest import DATA, run_cli
from test_run import csv_without_timing, strip_timing

CONFIG = DATA / "trials-tiny.yaml"


def test_trials_equal_the_cli(tmp_path):
    metrics = pinnpc.trials(CONFIG, tmp_path / "py", jobs=2, progress=False)
    run_cli("trials", "--config", CONFIG, "--out", tmp_path / "cli", "--jobs", "2", "--no-progress")
    assert (tmp_path / "py" / "trials.csv").read_bytes() == (tmp_path / "cli" / "trials.csv").read_bytes()
    cli_metrics = json.loads((tmp_path / "cli" / "metrics.json").read_text())
    assert strip_timing(metrics) == strip_timing(cli_metrics)
    assert metrics["controllers"]["acql"]["trials"] == 2
    assert metrics["runs_ran"] == 2 and metrics["runs_kept"] == 0
    again = pinnpc.trials(CONFIG, tmp_path / "py", jobs=2, progress=False)   # resumes: nothing to run
    assert again["runs_ran"] == 0 and again["runs_kept"] == 2
    assert (tmp_path / "py" / "trials.csv").read_bytes() == (tmp_path / "cli" / "trials.csv").read_bytes()


def test_bad_trials_config_raises_the_cli_line(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text(CONFIG.read_text().replace("trials: 2", "trials: 0"))
    code, _, err = run_cli("trials", "--config", bad, "--out", tmp_path / "cli", check=False)
    assert code == 2
    with pytest.raises(pinnpc.InputError) as e:
        pinnpc.trials(bad, tmp_path / "py", progress=False)
    assert err.strip() == "error: " + str(e.value)
    assert not (tmp_path / "py").exists()


def test_reproduce_equals_the_cli(tmp_path):
    config = DATA / "reproduce-tiny.yaml"
    metrics = pinnpc.reproduce(tmp_path / "py", config=config, jobs=2, progress=False)
    run_cli("reproduce", "--config", config, "--out", tmp_path / "cli", "--jobs", "2", "--no-progress")
    cli_metrics = json.loads((tmp_path / "cli" / "metrics.json").read_text())
    assert metrics["complete"] and metrics["claims"]
    assert strip_timing(metrics) == strip_timing(cli_metrics)
    for run in ("acql", "opi-pinnpc"):
        py_log = tmp_path / "py" / "runs" / run / "m40" / "log.csv"
        cli_log = tmp_path / "cli" / "runs" / run / "m40" / "log.csv"
        assert csv_without_timing(py_log) == csv_without_timing(cli_log)
    assert (tmp_path / "py" / "report.md").exists()
