#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""scripts/plot_results.py on a small synthetic results folder (issue 19, item 4).

Plain unittest, run with Debian's /usr/bin/python3 (python3-matplotlib, python3-numpy):
    /usr/bin/python3 test/scripts/test_plot_results.py
Registered in ctest as scripts_plot_results (test/CMakeLists.txt).

The folder holds 2 cases x 2 arrays x 2 laws of 50 rows each, with the columns of the README's CSV
contract (the redundant array's runs as the kinematic plant writes them: no q_*), a summary.csv and a
small stability_map.csv. The script runs in a subprocess; the checks: exit status, the expected
files for each format, PNG pixels = dpi x the figure's size in inches (read from the PDF's MediaBox,
and the documented widths: 7.16 in per case, 3.5 in per run), files that are not blank (PNG: more
than one colour, variance above a floor; PDF: starts with %PDF, more than a few kB), --help, and
the refusals (missing folder, empty folder, bad --format) that exit non-zero with a message and
create nothing.
"""
import csv
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SCRIPT = os.path.join(ROOT, "scripts", "plot_results.py")
PYTHON = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

CASES = {1: 0.0, 4: 27.0}  # case id -> theta (deg), as config/paper.yaml
ARRAYS = {"minimal": 3, "redundant": 4}
LAWS = ("classical", "new")
ROWS = 50
DT = 0.01
WIDE_IN, COLUMN_IN = 7.16, 3.5  # the documented figure widths (IEEE double column, column)


def write_run(path, case, n_sensors, law, with_q, rng):
    theta = math.radians(CASES[case])
    header = (["t"] + [f"e_{i}" for i in (1, 2, 3)] + [f"e_true_{i}" for i in (1, 2, 3)] +
              [f"v_{a}" for a in "xyz"] + [f"w_{a}" for a in "xyz"] +
              [f"delta_{i}" for i in range(1, n_sensors + 1)] + [f"delta_true_{i}" for i in range(1, n_sensors + 1)] +
              [f"n_{a}" for a in "xyz"] + [f"nhat_{a}" for a in "xyz"] + ["normal_error_deg", "criterion", "lambda_min",
                                                                          "min_re_eig"] +
              ([f"q_{i}" for i in range(1, 8)] if with_q else []) + [f"p_{a}" for a in "xyz"] + [f"tu_{a}" for a in "xyz"])
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for k in range(ROWS):
            t = k * DT
            decay = math.exp(-0.8 * 20 * t)  # fast, so that 0.5 s shows the whole decrease
            e_true = [0.30 * decay, -0.15 * decay, 0.10 * decay]
            e = [x + rng.uniform(-0.005, 0.005) for x in e_true]
            v = [-0.8 * x for x in e] + [0.02 * math.sin(10 * t), -0.01 * decay, 0.05 * decay]
            dtrue = [0.2 + 0.3 * decay + 0.01 * i for i in range(n_sensors)]
            d = [x + rng.uniform(-0.005, 0.005) for x in dtrue]
            # n_T in F_E and n^_T = R_z(theta) n_T (the rotated_true reading)
            a = 0.3 * decay
            n = [math.sin(a), math.cos(a) * 0.98, math.sqrt(max(0.0, 1 - math.sin(a) ** 2 - (math.cos(a) * 0.98) ** 2))]
            nhat = [math.cos(theta) * n[0] - math.sin(theta) * n[1], math.sin(theta) * n[0] + math.cos(theta) * n[1], n[2]]
            dot = max(-1.0, min(1.0, sum(x * y for x, y in zip(n, nhat))))
            crit = (0.9 - 1.5 * t) if (case == 4 and law == "classical") else (1.0 - 0.1 * t)
            row = [t] + e + e_true + v + d + dtrue + n + nhat + [math.degrees(math.acos(dot)), crit, crit + 0.05, crit + 0.1]
            if with_q:
                row += [0.1 * i + 0.01 * t for i in range(7)]
            row += [0.5, 0.0, 0.4 + 0.1 * decay, 0.0, 1.5, 0.0]
            w.writerow([repr(float(x)) for x in row])


def make_results(folder):
    rng = random.Random(7)
    os.makedirs(folder)
    with open(os.path.join(folder, "summary.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["case", "array", "law", "status", "final_error_true_m", "time_to_converge_s", "min_criterion",
                    "min_lambda_min", "min_min_re_eig", "initial_error_true_m", "t_end_s", "steps", "message"])
        for case in CASES:
            for arr, n in ARRAYS.items():
                for law in LAWS:
                    write_run(os.path.join(folder, f"case{case}-{arr}-{law}.csv"), case, n, law, arr == "minimal", rng)
                    bad = case == 4 and law == "classical"
                    w.writerow([case, arr, law, "not-converged" if bad else "converged", 0.001, "" if bad else 0.3,
                                -0.6 if bad else 0.95, -0.55 if bad else 0.96, -0.5 if bad else 0.97, 0.35, ROWS * DT - DT, ROWS, "synthetic"])
    with open(os.path.join(folder, "stability_map.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["sweep", "error_deg", "array", "law", "pose", "criterion", "lambda_min"])
        for sweep, top in (("theta", 60), ("alpha", 40)):
            for arr in ARRAYS:
                for law in LAWS:
                    for pose in ("desired", "initial"):
                        for k in range(0, 2 * top + 1, 5):
                            x = k / 2.0
                            c = 1.0 - (0.04 if law == "classical" else 0.01) * x
                            w.writerow([sweep, x, arr, law, pose, c, c + 0.02])


def run(*args):
    return subprocess.run([PYTHON, SCRIPT, *args], capture_output=True, text=True, timeout=600)


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", path
    return int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")


def pdf_size_in(path):
    with open(path, "rb") as f:
        data = f.read()
    m = re.search(rb"/MediaBox\s*\[\s*([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)\s+([-\d.]+)\s*\]", data)
    assert m, f"{path}: no MediaBox"
    x0, y0, x1, y1 = (float(v) for v in m.groups())
    return (x1 - x0) / 72.0, (y1 - y0) / 72.0


def expected_stems():
    stems = [f"case{c}" for c in CASES]
    stems += [f"case{c}-{a}-{l}" for c in CASES for a in ARRAYS for l in LAWS]
    return stems + ["stability_map"]


class PlotResultsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="test_plot_results-")
        cls.results = os.path.join(cls.tmp, "results")
        make_results(cls.results)
        # Default dpi (300), two formats as a comma list.
        cls.proc = run(cls.results, "--format", "png,pdf", "--quiet")
        cls.figdir = os.path.join(cls.results, "figures")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_exit_status_and_files(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        self.assertIn("wrote", self.proc.stdout)
        for stem in expected_stems():
            for fmt in ("png", "pdf"):
                self.assertTrue(os.path.isfile(os.path.join(self.figdir, f"{stem}.{fmt}")), f"{stem}.{fmt}")
        self.assertEqual(sorted(os.listdir(self.figdir)),
                         sorted(f"{s}.{f}" for s in expected_stems() for f in ("png", "pdf")))

    def test_png_pixels_are_dpi_times_figure_size(self):
        for stem in expected_stems():
            w_in, h_in = pdf_size_in(os.path.join(self.figdir, f"{stem}.pdf"))
            w_px, h_px = png_size(os.path.join(self.figdir, f"{stem}.png"))
            self.assertAlmostEqual(w_px, w_in * 300, delta=1.5, msg=stem)
            self.assertAlmostEqual(h_px, h_in * 300, delta=1.5, msg=stem)
            want_w = COLUMN_IN if stem.count("-") == 2 else WIDE_IN
            self.assertAlmostEqual(w_in, want_w, delta=0.01, msg=stem)
            self.assertGreater(h_in, 2.0, stem)

    def test_files_are_not_blank(self):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.image as mpimg
        import numpy as np
        for stem in expected_stems():
            img = mpimg.imread(os.path.join(self.figdir, f"{stem}.png"))
            rgb = img[..., :3].reshape(-1, 3)
            self.assertGreater(float(np.var(rgb)), 1e-3, stem)
            self.assertGreater(len(np.unique((rgb[::97] * 255).astype(np.uint8), axis=0)), 8, stem)
            # Not mostly white either: curves, text and axes cover some of it.
            self.assertGreater(float(np.mean(rgb < 0.9)), 0.01, stem)
            pdf = os.path.join(self.figdir, f"{stem}.pdf")
            with open(pdf, "rb") as f:
                self.assertEqual(f.read(4), b"%PDF", stem)
            self.assertGreater(os.path.getsize(pdf), 5000, stem)

    def test_repeated_format_and_dpi(self):
        other = os.path.join(self.tmp, "other")
        shutil.copytree(self.results, other, ignore=shutil.ignore_patterns("figures"))
        p = run(other, "--format", "svg", "--format", "png", "--dpi", "50", "--no-per-run", "-q")
        self.assertEqual(p.returncode, 0, p.stderr)
        figs = sorted(os.listdir(os.path.join(other, "figures")))
        stems = [f"case{c}" for c in CASES] + ["stability_map"]
        self.assertEqual(figs, sorted(f"{s}.{f}" for s in stems for f in ("png", "svg")))
        w_px, _ = png_size(os.path.join(other, "figures", "case1.png"))
        self.assertAlmostEqual(w_px, WIDE_IN * 50, delta=1.5)
        with open(os.path.join(other, "figures", "case4.svg")) as f:
            self.assertIn("<svg", f.read(2000))

    def test_help(self):
        p = run("--help")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("usage", p.stdout.lower())
        self.assertIn("--format", p.stdout)
        self.assertIn("--dpi", p.stdout)
        self.assertFalse(os.path.exists("--help"))

    def test_missing_folder(self):
        missing = os.path.join(self.tmp, "does-not-exist")
        p = run(missing)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("does-not-exist", p.stderr)
        self.assertIn("does not exist", p.stderr)
        self.assertFalse(os.path.exists(missing))

    def test_folder_without_case_csv(self):
        empty = os.path.join(self.tmp, "empty")
        os.makedirs(empty)
        with open(os.path.join(empty, "notes.txt"), "w") as f:
            f.write("no results here\n")
        p = run(empty)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("no case CSV", p.stderr)
        self.assertEqual(os.listdir(empty), ["notes.txt"])

    def test_unreadable_case_csv_only(self):
        broken = os.path.join(self.tmp, "broken")
        os.makedirs(broken)
        with open(os.path.join(broken, "case1-minimal-new.csv"), "w") as f:
            f.write("t,e_1\n0,0.1\n")  # lacks the contract's columns
        p = run(broken)
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("missing column", p.stderr)
        self.assertEqual(os.listdir(broken), ["case1-minimal-new.csv"])

    def test_bad_format(self):
        p = run(self.results, "--format", "jpg")
        self.assertNotEqual(p.returncode, 0)
        self.assertIn("jpg", p.stderr)


    # A small folder of one run (no per-run figures: fast), for the refusals below.
    def one_run(self, name):
        folder = os.path.join(self.tmp, name)
        os.makedirs(folder)
        write_run(os.path.join(folder, "case1-minimal-new.csv"), 1, 3, "new", True, random.Random(1))
        return folder

    def assertRefused(self, p, *texts):
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertNotIn("Traceback", p.stderr)
        for t in texts:
            self.assertIn(t, p.stderr)

    def test_figures_is_a_file(self):
        folder = self.one_run("figures-file")
        with open(os.path.join(folder, "figures"), "w") as f:
            f.write("not a folder\n")
        self.assertRefused(run(folder, "--no-per-run", "-q"), "figures: exists and is not a folder")

    def test_figure_name_is_a_link(self):
        folder = self.one_run("figure-link")
        os.makedirs(os.path.join(folder, "figures"))
        target = os.path.join(self.tmp, "elsewhere.png")
        os.symlink(target, os.path.join(folder, "figures", "case1.png"))
        self.assertRefused(run(folder, "--no-per-run", "-q"), "case1.png: a symbolic link")
        self.assertFalse(os.path.exists(target), "written through the link")
        self.assertEqual([n for n in os.listdir(os.path.join(folder, "figures")) if ".tmp." in n], [])

    def test_figures_folder_is_a_link(self):
        folder = self.one_run("figures-link")
        os.makedirs(os.path.join(self.tmp, "other-figures"))
        os.symlink(os.path.join(self.tmp, "other-figures"), os.path.join(folder, "figures"))
        self.assertRefused(run(folder, "--no-per-run", "-q"), "figures: a symbolic link")
        self.assertEqual(os.listdir(os.path.join(self.tmp, "other-figures")), [])

    def test_ragged_row_is_refused_with_its_line(self):
        folder = self.one_run("ragged")
        path = os.path.join(folder, "case1-minimal-new.csv")
        with open(path) as f:
            lines = f.read().splitlines()
        lines[5] = ",".join(lines[5].split(",")[:-2])
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        self.assertRefused(run(folder, "--no-per-run", "-q"), "case1-minimal-new.csv:6:", "fields")

    def test_non_finite_value_is_refused_with_its_line(self):
        folder = self.one_run("non-finite")
        path = os.path.join(folder, "case1-minimal-new.csv")
        with open(path) as f:
            lines = f.read().splitlines()
        fields = lines[3].split(",")
        fields[1] = "nan"
        lines[3] = ",".join(fields)
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        self.assertRefused(run(folder, "--no-per-run", "-q"), "case1-minimal-new.csv:4:", "not a finite number")

    def test_huge_case_number_does_not_hang(self):
        folder = os.path.join(self.tmp, "huge-case")
        os.makedirs(folder)
        write_run(os.path.join(folder, "case99999999999999999999-minimal-new.csv"), 1, 3, "new", True, random.Random(1))
        p = subprocess.run([PYTHON, SCRIPT, folder, "--no-per-run", "-q"], capture_output=True, text=True, timeout=120)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertTrue(os.path.exists(os.path.join(folder, "figures", "case99999999999999999999.png")))

    def test_log_error_draws_magnitudes_in_mm_on_a_log_axis(self):
        # --log-error: the error row is |e_i| in mm (floored at 1 um) on a log axis; the default is
        # e_i in cm on a linear axis. Checked on the drawn data of one panel, then end to end.
        import importlib.util
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
        spec = importlib.util.spec_from_file_location("plot_results", SCRIPT)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        t = np.array([0.0, 0.01, 0.02])
        d = {"t": t}
        for i in range(3):
            d[f"e_true_{i + 1}"] = np.array([-0.0052, 0.00065, 0.0]) * (i + 1)
            d[f"e_{i + 1}"] = d[f"e_true_{i + 1}"] + 0.001
        for log_error in (False, True):
            fig, ax = plt.subplots()
            mod.draw_row(ax, d, "e", log_error=log_error)
            self.assertEqual(ax.get_yscale(), "log" if log_error else "linear")
            true_line = [ln for ln in ax.get_lines() if ln.get_label() in ("$|e_1|$", "$e_1$")][0]
            want = np.maximum(np.abs(1000.0 * d["e_true_1"]), 1e-3) if log_error else 100.0 * d["e_true_1"]
            np.testing.assert_allclose(true_line.get_ydata(), want, rtol=0, atol=1e-12)
            measured = [ln for ln in ax.get_lines() if ln.get_label().startswith("_") and len(ln.get_xdata()) == 3]
            self.assertEqual(len(measured), 3)  # one measured curve per component, drawn visibly
            self.assertGreaterEqual(min(ln.get_alpha() for ln in measured), 0.4)
            plt.close(fig)
        p = run(self.results, "--log-error", "--no-per-run", "-q", "--format", "png")
        self.assertEqual(p.returncode, 0, p.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
