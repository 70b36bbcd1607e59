#!/usr/bin/python3
"""Figures in the layout of the paper's Fig. 4-7 from the case-study CSV files.

Usage: /usr/bin/python3 scripts/plot_results.py [results_dir]

For each run results/case<K>-<array>-<law>.csv it writes results/figures/case<K>-<array>-<law>.png
(one column: task error in cm, linear velocity in cm/s, angular velocity in deg/s, stability
criterion), and for each case results/figures/case<K>.png with the four runs side by side
(minimal classical, minimal new, redundant classical, redundant new), like the paper's figures.
Only the CSV contract of the README is used.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ARRAYS = ("minimal", "redundant")
LAWS = ("classical", "new")


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return None
    cols = {k: [] for k in rows[0].keys()}
    for r in rows:
        for k, v in r.items():
            try:
                cols[k].append(float(v))
            except (TypeError, ValueError):
                cols[k].append(math.nan)
    return cols


def draw_run(axes, d, title):
    t = d["t"]
    ax = axes[0]
    for i, c in enumerate(("C0", "C1", "C2")):
        ax.plot(t, [100.0 * x for x in d[f"e_{i + 1}"]], c, lw=1, label=f"$e_{i + 1}$")
    ax.set_title(title, fontsize=9)
    ax.set_ylabel("task error (cm)")
    ax.legend(fontsize=7, loc="upper right")
    ax = axes[1]
    for k, c in zip(("v_x", "v_y", "v_z"), ("C0", "C1", "C2")):
        ax.plot(t, [100.0 * x for x in d[k]], c, lw=1, label=k)
    ax.set_ylabel("v (cm/s)")
    ax.legend(fontsize=7, loc="upper right")
    ax = axes[2]
    for k, c in zip(("w_x", "w_y", "w_z"), ("C0", "C1", "C2")):
        ax.plot(t, [math.degrees(x) for x in d[k]], c, lw=1, label=k)
    ax.set_ylabel("$\\omega$ (deg/s)")
    ax.legend(fontsize=7, loc="upper right")
    ax = axes[3]
    ax.plot(t, d["criterion"], "k", lw=1, label="min$(O_i-\\rho_i)$")
    ax.plot(t, d["lambda_min"], "C3--", lw=1, label="$\\lambda_m$")
    ax.axhline(0.0, color="gray", lw=0.5)
    ax.set_ylabel("stability")
    ax.set_xlabel("t (s)")
    ax.legend(fontsize=7, loc="lower right")
    for a in axes:
        a.grid(True, lw=0.3)


def main():
    results = sys.argv[1] if len(sys.argv) > 1 else "results"
    figdir = os.path.join(results, "figures")
    os.makedirs(figdir, exist_ok=True)
    written = []
    for case in (1, 2, 3, 4):
        runs = []
        for arr in ARRAYS:
            for law in LAWS:
                name = f"case{case}-{arr}-{law}"
                path = os.path.join(results, name + ".csv")
                if os.path.exists(path):
                    d = read_csv(path)
                    if d is not None:
                        runs.append((name, arr, law, d))
        if not runs:
            continue
        for name, arr, law, d in runs:
            fig, axes = plt.subplots(4, 1, figsize=(5, 9), sharex=True)
            draw_run(axes, d, f"case {case}, {arr}, {law}")
            fig.tight_layout()
            out = os.path.join(figdir, name + ".png")
            fig.savefig(out, dpi=90)
            plt.close(fig)
            written.append(out)
        fig, axes = plt.subplots(4, len(runs), figsize=(4 * len(runs), 9), sharex=True, squeeze=False)
        for j, (name, arr, law, d) in enumerate(runs):
            draw_run(axes[:, j], d, f"{arr}, {law}")
        fig.suptitle(f"Case {case}", fontsize=11)
        fig.tight_layout()
        out = os.path.join(figdir, f"case{case}.png")
        fig.savefig(out, dpi=80)
        plt.close(fig)
        written.append(out)
    out = plot_stability_map(results, figdir)
    if out:
        written.append(out)
    print(f"plot_results: wrote {len(written)} figures in {figdir}")


def plot_stability_map(results, figdir):
    """results/stability_map.csv (vpprox_stability_map) -> figures/stability_map.png."""
    path = os.path.join(results, "stability_map.csv")
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharey="row")
    styles = {("minimal", "classical"): "C0-", ("minimal", "new"): "C1-",
              ("redundant", "classical"): "C0--", ("redundant", "new"): "C1--"}
    for r_i, sweep in enumerate(("theta", "alpha")):
        for c_i, pose in enumerate(("desired", "initial")):
            ax = axes[r_i][c_i]
            for (arr, law), st in styles.items():
                pts = [(float(r["error_deg"]), float(r["criterion"])) for r in rows
                       if r["sweep"] == sweep and r["pose"] == pose and r["array"] == arr and r["law"] == law]
                if pts:
                    ax.plot([p[0] for p in pts], [p[1] for p in pts], st, lw=1.2, label=f"{arr}, {law}")
            ax.axhline(0.0, color="gray", lw=0.6)
            ax.set_title(f"{pose} pose", fontsize=9)
            ax.set_xlabel("normal error theta (deg), exact extrinsics" if sweep == "theta"
                          else "alpha error (deg), r^ = d^ = 1.2 r, d, exact normal")
            ax.set_ylabel("min(O_i - rho_i)")
            ax.grid(True, lw=0.3)
            ax.legend(fontsize=7)
    fig.suptitle("Stability criterion (eq. 18) versus the model errors (no simulation)", fontsize=10)
    fig.tight_layout()
    out = os.path.join(figdir, "stability_map.png")
    fig.savefig(out, dpi=80)
    plt.close(fig)
    return out


if __name__ == "__main__":
    main()
