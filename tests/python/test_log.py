"""dexmpc.load_log: every CSV file of a log directory, column by column, equals the file read
with the csv module; summary.json parsed; the format's rules (docs/log-format.md)."""

import csv
import json
import os
import subprocess

import numpy as np
import pytest

import dexmpc
from conftest import LIFT_TASK


def read_with_csv(path):
    with open(path, newline="", encoding="utf-8-sig") as f:
        rows = [[x.strip() for x in r] for r in csv.reader(f, skipinitialspace=True) if r]
    return rows[0], rows[1:]


def assert_loaded_equals_csv(loaded, path):
    header, rows = read_with_csv(path)
    assert list(loaded) == header
    for i, name in enumerate(header):
        cells = [row[i] for row in rows]
        try:
            numbers = np.array([float(x) for x in cells])
        except ValueError:
            assert loaded[name] == cells, name
            continue
        assert loaded[name].dtype == np.float64
        assert np.array_equal(loaded[name], numbers, equal_nan=True), name


def test_a_command_line_log_equals_its_csv_files(tmp_path, dexmpc_binary):
    log_dir = tmp_path / "log"
    subprocess.run([dexmpc_binary, "run", LIFT_TASK, "--duration", "0.5", "--hidden-errors", "none",
                    "--log", str(log_dir)], check=True, capture_output=True)
    log = dexmpc.load_log(str(log_dir))
    files = sorted(f[:-4] for f in os.listdir(log_dir) if f.endswith(".csv"))
    assert sorted(k for k in log if k != "summary") == files
    assert {"run", "plans", "planner"} <= set(files)
    for name in files:
        assert_loaded_equals_csv(log[name], log_dir / (name + ".csv"))
    assert len(log["run"]["time"]) == 50
    assert np.isnan(log["run"]["est_object_mass"]).any()
    assert log["summary"] is None  # `dexmpc run` writes none


def test_the_formats_rules(tmp_path):
    (tmp_path / "run.csv").write_text(
        "\ufefftime, object_z ,label\n"
        "0, 0.1, plain\n"
        "\n"
        "0.01,nan,\"with, comma and \"\"quote\"\"\"\n"
        "  0.02 ,  -inf  ,  spaced  \n")
    (tmp_path / "events.csv").write_text('time,event\n0.5,"push object, 1 N"\n')
    (tmp_path / "planner.csv").write_text("update,cost\n")
    summary = {"experiment": "made up", "hold_rms_mm": 1.25, "never_dropped": True, "settle_s": None}
    (tmp_path / "summary.json").write_text(json.dumps(summary))
    log = dexmpc.load_log(tmp_path)  # a pathlib.Path
    run = log["run"]
    assert list(run) == ["time", "object_z", "label"]
    assert np.array_equal(run["time"], [0, 0.01, 0.02])
    assert run["object_z"][0] == 0.1 and np.isnan(run["object_z"][1]) and run["object_z"][2] == -np.inf
    assert run["label"] == ["plain", 'with, comma and "quote"', "spaced"]
    assert log["events"]["event"] == ["push object, 1 N"]
    assert log["planner"]["cost"].shape == (0,)
    assert log["summary"] == summary
    for name in ("run", "events"):
        assert_loaded_equals_csv(log[name], tmp_path / (name + ".csv"))


def test_a_number_cut_short_is_refused_not_read_as_text(tmp_path):
    (tmp_path / "run.csv").write_text("time,object_z\n0,0.1\n0.01,0.1e\n")
    with pytest.raises(dexmpc.InputError, match=r"run.csv: row 2, column object_z: '0.1e' is not a number"):
        dexmpc.load_log(tmp_path)
    # alone in its column too, and with a cut exponent's sign
    (tmp_path / "run.csv").write_text("time,object_z\n0,2e-\n")
    with pytest.raises(dexmpc.InputError, match=r"row 1, column object_z: '2e-' is not a number"):
        dexmpc.load_log(tmp_path)
    # a column of numbers with a word among them
    (tmp_path / "run.csv").write_text("time,object_z\n0,0.1\n0.01,oops\n")
    with pytest.raises(dexmpc.InputError, match=r"row 2, column object_z: 'oops' is not a number"):
        dexmpc.load_log(tmp_path)


def test_a_row_of_the_wrong_width_is_named(tmp_path):
    (tmp_path / "run.csv").write_text("time,object_z\n0,0.1\n0.01\n")
    with pytest.raises(dexmpc.InputError, match=r"run.csv: line 3: 1 fields, but the header has 2"):
        dexmpc.load_log(str(tmp_path))
