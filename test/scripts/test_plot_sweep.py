#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""scripts/plot_sweep.py on what vpprox_sweep writes today: a small real sweep (theta, 5 points, one
array and law, 1 s runs on the kinematic plant) is run by the built tool, then plotted. Checks: exit
0 and the figures; points.csv's header is the tool's (every result column, whatever was added after
the axes); the axis label is the configuration's schema description and unit with the key; the title
names the sweep, case, plant and point-runs.

    /usr/bin/python3 test/scripts/test_plot_sweep.py <path of vpprox_sweep>
"""
import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCRIPT = os.path.join(ROOT, "scripts", "plot_sweep.py")
PYTHON = "/usr/bin/python3"
SWEEP_TOOL = None

SWEEP = """sweep:
  case: 4
  arrays: [minimal]
  laws: [new]
  plant: kinematic
  design: grid
  seed: 1
  axes:
    - key: cases[id=4].normal_error_deg
      range: {start: -40, stop: 40, count: 5}
"""


def load_module():
    spec = importlib.util.spec_from_file_location("plot_sweep", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


class PlotSweepOnARealSweep(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="test_plot_sweep-")
        cls.sweep_file = os.path.join(cls.tmp, "tiny_theta.yaml")
        with open(cls.sweep_file, "w") as f:
            f.write(SWEEP)
        cls.out = os.path.join(cls.tmp, "out")
        p = subprocess.run([SWEEP_TOOL, "-c", os.path.join(ROOT, "config", "paper.yaml"), "-s", cls.sweep_file,
                            "-o", cls.out, "-q", "--set", "control.duration_s=1"],
                           capture_output=True, text=True, timeout=600, cwd=ROOT)
        if p.returncode != 0:
            raise RuntimeError(f"vpprox_sweep exit {p.returncode}: {p.stderr}")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_plots_the_tools_points_csv(self):
        p = subprocess.run([PYTHON, SCRIPT, self.out, "--format", "png"], capture_output=True, text=True, timeout=600)
        self.assertEqual(p.returncode, 0, p.stderr)
        figs = sorted(os.listdir(os.path.join(self.out, "figures")))
        self.assertEqual(figs, ["outcome_cases_id_4_normal_error_deg.png", "time_cases_id_4_normal_error_deg.png"])

    def test_axis_label_and_title_come_from_the_schema_and_the_sweep(self):
        mod = load_module()
        axes, rows = mod.read_points(self.out)
        self.assertEqual(axes, ["cases[id=4].normal_error_deg"])
        self.assertEqual(len(rows), 5)
        title, schema = mod.sweep_context(self.out)
        self.assertEqual(title, "Sweep tiny_theta: case 4, kinematic plant, 5 point-runs")
        self.assertEqual(mod.axis_label(axes[0], schema), "theta: the error on n^_T (deg)\ncases[id=4].normal_error_deg")
        # no schema (an older sweep, a moved configuration): the raw key
        self.assertEqual(mod.axis_label(axes[0], {}), "cases[id=4].normal_error_deg")

    def test_summary_tables_print_numbers_to_four_significant_digits(self):
        # points.csv keeps every digit; the summary's tables of disagreements print 4 significant ones.
        # With 1 s runs nothing converges: every point predicted stable is listed.
        import csv
        import re
        with open(os.path.join(self.out, "summary.md")) as f:
            text = f.read()
        table = text[text.index("## Points where prediction and simulation disagree"):]
        rows = [r for r in table.splitlines() if re.match(r"\| \d+ \|", r)]
        self.assertGreater(len(rows), 0, table)
        for r in rows:
            for cell in r.strip("|").split("|")[-2:]:  # the two predicted criteria
                digits = re.sub(r"[^0-9]", "", cell.strip().split("e")[0]).lstrip("0")
                self.assertLessEqual(len(digits), 4, r)
        with open(os.path.join(self.out, "points.csv")) as f:
            full = [row["predicted_criterion_initial"] for row in csv.DictReader(f)]
        self.assertTrue(any(len(re.sub(r"[^0-9]", "", v).lstrip("0")) > 4 for v in full))  # there, every digit

    def test_schema_entries_parse_every_block_of_the_shipped_configuration(self):
        mod = load_module()
        with open(os.path.join(ROOT, "config", "paper.yaml")) as f:
            schema = mod.schema_entries(f.read())
        unit, desc = mod.parse_entry(schema[("control", "lambda")])
        self.assertEqual(unit, "1/s")
        self.assertTrue(desc.startswith("gain"), desc)
        unit, _ = mod.parse_entry(schema[("initial", "distance_m")])
        self.assertEqual(unit, "m")
        self.assertIn(("arrays", "<name>.sensors[i].alpha_deg"), schema)
        self.assertEqual(mod.axis_label("arrays.minimal.sensors[1].alpha_deg", schema).split("\n")[0],
                         "sensor angle about z_E from x_E (deg)")


if __name__ == "__main__":
    if len(sys.argv) < 2 or not os.access(sys.argv[1], os.X_OK):
        print("usage: test_plot_sweep.py <path of vpprox_sweep>", file=sys.stderr)
        sys.exit(2)
    SWEEP_TOOL = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
