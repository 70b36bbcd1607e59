#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""The price of calibration (docs/calibration.md): for each array, number of poses K, reading
noise and pose noise, over seeds, a D-optimal plan from case III's model (vpprox_calibrate plan),
its run on the simulated Panda (vpprox_calibrate run), and case III rerun with the calibrated array
as its estimated model on the Bullet plant with both laws (vpprox_case). Writes <out>/price.csv (one
row per calibration and law) and <out>/price.md (medians over seeds), each atomically.

  scripts/calibration_study.py [--build build] [--out docs/calibration] [--seeds 3]
"""
import argparse
import csv
import io
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def atomic_write(path, text):
    d = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".tmp.", dir=d)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.rename(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("calibration_study: " + " ".join(cmd) + " exited " + str(r.returncode) + ":\n" + r.stderr)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "calibration"))
    ap.add_argument("--seeds", type=int, default=3)
    a = ap.parse_args()
    cal = os.path.join(a.build, "apps", "vpprox_calibrate")
    case = os.path.join(a.build, "apps", "vpprox_case")
    cfg = os.path.join(ROOT, "config", "paper.yaml")
    os.makedirs(a.out, exist_ok=True)
    grid = [(arr, K, noise, pose) for arr in ("minimal", "redundant") for K in (6, 12, 20, 40)
            for noise in (0.001, 0.005, 0.01) for pose in ((0.0, 0.0, 0.0),)]
    grid += [(arr, 40, 0.005, pose) for arr in ("minimal", "redundant") for pose in ((0.0005, 0.05, 0.0), (0.002, 0.2, 0.0))]
    # encoder noise: uniform on each joint angle before the kinematics (pose given as (0, 0, joint))
    grid += [(arr, 40, 0.005, (0.0, 0.0, j)) for arr in ("minimal", "redundant") for j in (0.0005, 0.002)]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for arr, K, noise, (pt, pr, pj) in grid:
            plan = os.path.join(tmp, "plan-%s-%d.yaml" % (arr, K))
            if not os.path.exists(plan):
                run([cal, "plan", "-c", cfg, "--case", "3", "--array", arr, "-k", str(K), "-o", plan])
            for seed in range(1, a.seeds + 1):
                p2 = os.path.join(tmp, "p.yaml")
                text = open(plan).read().replace("  seed: 1\n", "  seed: %d\n  pose_noise: {translation_m: %g, rotation_deg: %g, joint_rad: %g}\n" % (seed, pt, pr, pj))
                with open(p2, "w") as f:
                    f.write(text)
                o = os.path.join(tmp, "run-%s-%d-%g-%g-%g-%d" % (arr, K, noise, pt, pj, seed))
                sets = ["--set", "sensors.noise_amplitude_m=%g" % noise, "--set", "sensors.seed=%d" % seed]
                run([cal, "run", "-c", cfg, "-s", p2, "-o", o] + sets)
                s = next(csv.DictReader(open(os.path.join(o, "summary.csv"))))
                co = o + "-case"
                run([case, "-c", cfg, "--all", "--case", "3", "--array", arr, "-q", "-o", co, "--set",
                     "cases[id=3].estimated_array_file=" + os.path.join(o, "calibrated_array.yaml")])
                for c in csv.DictReader(open(os.path.join(co, "summary.csv"))):
                    rows.append(dict(array=arr, poses=K, noise_m=noise, pose_noise_m=pt, pose_noise_deg=pr, joint_noise_rad=pj, seed=seed,
                                     law=c["law"], max_alpha_error_deg=s["max_alpha_error_deg"],
                                     max_r_error_m=s["max_r_error_m"], max_d_error_m=s["max_d_error_m"],
                                     max_alpha_std_deg=s["max_alpha_std_deg"], residual_rms_m=s["residual_rms_m"],
                                     status=c["status"], time_to_converge_s=c["time_to_converge_s"],
                                     min_criterion=c["min_criterion"]))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(rows[0].keys()), lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    atomic_write(os.path.join(a.out, "price.csv"), buf.getvalue())
    md = ["| array | K | noise (mm) | pose noise (mm, deg, joint rad) | max alpha error (deg) | max r error (mm) | max d error (mm) "
          "| min criterion classical / new | converged | time to converge (s) |", "|---|---|---|---|---|---|---|---|---|---|"]
    keys = []
    for r in rows:
        k = (r["array"], r["poses"], r["noise_m"], r["pose_noise_m"], r["pose_noise_deg"], r["joint_noise_rad"])
        if k not in keys:
            keys.append(k)
    med = statistics.median
    for k in keys:
        sel = [r for r in rows if (r["array"], r["poses"], r["noise_m"], r["pose_noise_m"], r["pose_noise_deg"], r["joint_noise_rad"]) == k]
        crit = {law: med(float(r["min_criterion"]) for r in sel if r["law"] == law) for law in ("classical", "new")}
        conv = sum(r["status"] == "converged" for r in sel)
        times = [float(r["time_to_converge_s"]) for r in sel if r["time_to_converge_s"]]
        md.append("| %s | %d | %g | %g, %g, %g | %.3g | %.3g | %.3g | %.3f / %.3f | %d/%d | %s |" % (
            k[0], k[1], k[2] * 1e3, k[3] * 1e3, k[4], k[5], med(float(r["max_alpha_error_deg"]) for r in sel),
            med(float(r["max_r_error_m"]) for r in sel) * 1e3, med(float(r["max_d_error_m"]) for r in sel) * 1e3,
            crit["classical"], crit["new"], conv, len(sel), ("%.2f" % med(times)) if times else "-"))
    atomic_write(os.path.join(a.out, "price.md"),
                 "Medians over %d seeds (readings' noise U[-a, a], sensors.seed = 1..%d; pose noise uniform per axis, "
                 "calibration.seed = the same). Generated by scripts/calibration_study.py.\n\n" % (a.seeds, a.seeds)
                 + "\n".join(md) + "\n")


if __name__ == "__main__":
    main()
