#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Maps of a vpprox_domain output folder: for each array and law, two slices of the sampled domain
(distance x rx at the rz closest to 0, distance x rz at the rx closest to 0), coloured by the
reduced dynamics' outcome and time to converge, with the certified points (V < c) outlined.

    /usr/bin/python3 scripts/plot_domain.py results/domains/case4     # -> <dir>/figures/*.png, *.pdf

Exit codes: 0 written; 2 bad input (the message names the file and the line)."""
import csv
import math
import os
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

COLUMNS = ["array", "law", "distance_m", "rx_deg", "rz_deg", "status", "time_to_converge_s", "V", "certified"]


def fail(msg):
    print("plot_domain.py: " + msg, file=sys.stderr)
    sys.exit(2)


def read(path):
    rows = []
    try:
        with open(path, newline="") as f:
            r = csv.reader(f)
            head = next(r, None)
            if head != COLUMNS:
                fail(f"{path}: line 1: header {head}; expected {','.join(COLUMNS)}")
            for i, row in enumerate(r, start=2):
                if len(row) != len(COLUMNS):
                    fail(f"{path}: line {i}: {len(row)} fields, expected {len(COLUMNS)}")
                try:
                    d, rx, rz = float(row[2]), float(row[3]), float(row[4])
                    t = float(row[6]) if row[6] else None
                except ValueError:
                    fail(f"{path}: line {i}: a number is not a number")
                if not all(math.isfinite(x) for x in (d, rx, rz)) or (t is not None and not math.isfinite(t)):
                    fail(f"{path}: line {i}: a non-finite value")
                rows.append((row[0], row[1], d, rx, rz, row[5], t, row[8] == "1"))
    except OSError as e:
        fail(f"{path}: {e.strerror}")
    return rows


def save(fig, path):
    """Writes the figure to a temporary in the same folder, then renames it (never through a link)."""
    folder = os.path.dirname(path)
    if os.path.islink(path) or (os.path.exists(path) and not os.path.isfile(path)):
        fail(f"{path}: exists and is not a regular file")
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".tmp.", dir=folder)
    os.close(fd)
    try:
        fig.savefig(tmp, format=path.rsplit(".", 1)[1], dpi=110)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def main():
    if len(sys.argv) != 2:
        fail("usage: plot_domain.py <vpprox_domain output folder>")
    root = sys.argv[1]
    rows = read(os.path.join(root, "domain.csv"))
    if not rows:
        fail(f"{root}/domain.csv: no point")
    out = os.path.join(root, "figures")
    if os.path.islink(out) or (os.path.exists(out) and not os.path.isdir(out)):
        fail(f"{out}: exists and is not a folder")
    os.makedirs(out, exist_ok=True)
    groups = {}
    for r in rows:
        groups.setdefault((r[0], r[1]), []).append(r)
    cmap = ListedColormap(["#d62728", "#ff7f0e"])
    for (array, law), pts in groups.items():
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
        for ax, (fixed, free, label) in zip(axes, ((4, 3, "rx (deg)"), (3, 4, "rz (deg)"))):
            f0 = min({p[fixed] for p in pts}, key=abs)
            sl = [p for p in pts if p[fixed] == f0]
            conv = [p for p in sl if p[5] == "converged"]
            other = [p for p in sl if p[5] != "converged"]
            if conv:
                sc = ax.scatter([p[free] for p in conv], [p[2] for p in conv], c=[p[6] for p in conv], cmap="viridis",
                                marker="s", s=40)
                fig.colorbar(sc, ax=ax, label="time to converge (s)")
            if other:
                ax.scatter([p[free] for p in other], [p[2] for p in other],
                           c=[0 if p[5] != "not-converged" else 1 for p in other], cmap=cmap, vmin=0, vmax=1, marker="x",
                           s=30, label="not converged (orange) / lost, diverged (red)")
            cert = [p for p in sl if p[7]]
            if cert:
                ax.scatter([p[free] for p in cert], [p[2] for p in cert], facecolors="none", edgecolors="black", s=70,
                           label="certified (V < c)")
            ax.set_xlabel(label)
            ax.set_ylabel("initial distance (m)")
            other_name = "rz" if fixed == 4 else "rx"
            ax.set_title(f"{other_name} = {f0:g} deg")
            if ax.get_legend_handles_labels()[0]:
                ax.legend(loc="upper right", fontsize=7)
        fig.suptitle(f"{os.path.basename(os.path.normpath(root))}: {array} array, {law} law "
                     "(reduced dynamics; circles: certified domain)")
        fig.tight_layout()
        for ext in ("png", "pdf"):
            save(fig, os.path.join(out, f"{array}-{law}.{ext}"))
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
