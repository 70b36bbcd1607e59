# SPDX-License-Identifier: GPL-2.0-or-later
"""The case-study runner from Python against the CLI: the same bytes and the same numbers as the
CSV vpprox_case writes for the same configuration, the same summary row, the same points.csv as
vpprox_sweep for a small sweep."""
import csv
import os
import subprocess

import numpy as np
import pytest

import visp_proximity as vp
from conftest import CONFIG, exe

SWEEP = """# SPDX-License-Identifier: GPL-2.0-or-later
sweep:
  case: 4
  arrays: [minimal]
  laws: [classical, new]
  plant: kinematic
  design: grid
  seed: 1
  axes:
    - key: cases[id=4].normal_error_deg
      range: {start: -20, stop: 20, count: 3}
"""


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in r] for r in rows[1:]])


@pytest.mark.parametrize("case, array, law, plant", [
    (1, "minimal", "classical", "bullet"),
    (4, "redundant", "new", "bullet"),
    (2, "minimal", "new", "kinematic"),
])
def test_run_equals_cli(tmp_path, case, array, law, plant):
    out = tmp_path / "cli"
    subprocess.run([exe("VPPROX_CASE_EXE"), "-c", CONFIG, "--case", str(case), "--array", array, "--law", law,
                    "--plant", plant, "-o", str(out)], check=True, capture_output=True)
    cli_csv = out / f"case{case}-{array}-{law}.csv"
    run = vp.runCase(case, array, law, config=CONFIG, plant=plant, csv=tmp_path / "py.csv")
    # the bytes
    assert (tmp_path / "py.csv").read_bytes() == cli_csv.read_bytes()
    # the numbers in memory, to the last bit
    header, values = read_csv(cli_csv)
    assert run.columns == header
    rows = run.rows
    for k, name in enumerate(header):
        np.testing.assert_array_equal(rows[name], values[:, k], err_msg=name)
    # the summary row
    vp.writeSummary(str(tmp_path / "summary.csv"), [run])
    assert (tmp_path / "summary.csv").read_bytes() == (out / "summary.csv").read_bytes()
    assert run.status in (out / "summary.csv").read_text()
    # without a CSV path: the same rows, no file left
    run2 = vp.runCase(case, array, law, config=CONFIG, plant=plant)
    assert run2.csvPath is None
    for name in header:
        np.testing.assert_array_equal(run2.rows[name], rows[name])
    st = vp.rowsToStructured(run2)
    np.testing.assert_array_equal(st["t"], rows["t"])
    assert st.dtype.names == tuple(header)


def test_overrides_as_cli(tmp_path):
    out = tmp_path / "cli"
    subprocess.run([exe("VPPROX_CASE_EXE"), "-c", CONFIG, "--case", "3", "--array", "minimal", "--law", "classical",
                    "--plant", "kinematic", "--set", "control.lambda=0.5", "--set", "sensors.seed=7", "-o", str(out)],
                   check=True, capture_output=True)
    vp.runCase(3, "minimal", "classical", config=CONFIG, plant="kinematic",
               overrides=["control.lambda=0.5", "sensors.seed=7"], csv=tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_bytes() == (out / "case3-minimal-classical.csv").read_bytes()


def test_config_as_a_dict(tmp_path):
    yaml = pytest.importorskip("yaml")
    with open(CONFIG) as f:
        cfg = yaml.safe_load(f)
    cfg["control"]["lambda"] = 0.5
    vp.runCase(3, "redundant", "new", config=cfg, plant="kinematic", csv=tmp_path / "dict.csv")
    vp.runCase(3, "redundant", "new", config=CONFIG, plant="kinematic", overrides=["control.lambda=0.5"],
               csv=tmp_path / "file.csv")
    assert (tmp_path / "dict.csv").read_bytes() == (tmp_path / "file.csv").read_bytes()
    cfg["control"]["lambda"] = -1.0
    with pytest.raises(vp.ConfigError, match="configuration dict.*control.lambda"):
        vp.runCase(3, "redundant", "new", config=cfg, plant="kinematic")


def test_default_config_is_the_package_one():
    assert os.path.samefile(vp.defaultConfigFile(), CONFIG)


def test_sweep_equals_cli(tmp_path):
    sweep = tmp_path / "small.yaml"
    sweep.write_text(SWEEP)
    subprocess.run([exe("VPPROX_SWEEP_EXE"), "-c", CONFIG, "-s", str(sweep), "-o", str(tmp_path / "cli"), "-j", "2",
                    "--quiet"], check=True, capture_output=True)
    points = vp.runSweep(sweep, tmp_path / "py", config=CONFIG, jobs=2)
    assert (tmp_path / "py" / "points.csv").read_bytes() == (tmp_path / "cli" / "points.csv").read_bytes()
    assert len(points["status"]) == 6
    assert set(points["status"]) <= {"converged", "not-converged", "diverged", "target-lost"}
    assert points["point"].dtype == np.float64
