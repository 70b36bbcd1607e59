#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Cases I and IV of Thomas & Chaumette (RA-L 2023) run from Python, and the paper's figure drawn
from the rows in memory (no CSV is read): for each case, the minimal and the redundant array with
the classical and the new law, the noise-free task error e_true (cm) on top, the stability
criterion min{O_i - rho_i} of eq. (18) below (the layout of Fig. 4 and 7).

    /usr/bin/python3 examples/python/paper_figure.py                 # writes paper_figure.png
    /usr/bin/python3 examples/python/paper_figure.py -o fig.pdf --plant kinematic
    /usr/bin/python3 examples/python/paper_figure.py --no-plot       # the runs' summary only

Needs the module (PYTHONPATH=<build>/python in a build tree) and, for the figure, Debian's
python3-matplotlib.
"""
import argparse
import os
import sys
import tempfile

import visp_proximity as vp

CASES = (1, 4)
ARRAYS = ("minimal", "redundant")
LAWS = ("classical", "new")
ROMAN = {1: "I", 2: "II", 3: "III", 4: "IV"}


def run_all(config, plant):
    runs = {}
    for case in CASES:
        for array in ARRAYS:
            for law in LAWS:
                r = vp.runCase(case, array, law, config=config, plant=plant)
                runs[case, array, law] = r
                ttc = f"{r.timeToConverge:.2f} s" if r.timeToConverge is not None else "-"
                print(f"case {ROMAN[case]:>3} {array:9} {law:9}: {r.status:13} time to converge {ttc:>7}, "
                      f"min criterion {r.minCriterion:+.3f}, min Re eig {r.minMinReEig:+.3f}")
    return runs


def draw(runs, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2 * len(CASES), len(ARRAYS) * len(LAWS), figsize=(7.16, 2.4 * len(CASES) * 2 / 1.6),
                             sharex=True, squeeze=False)
    for ci, case in enumerate(CASES):
        for ai, array in enumerate(ARRAYS):
            for li, law in enumerate(LAWS):
                col = 2 * ai + li
                r = runs[case, array, law].rows
                top, bottom = axes[2 * ci][col], axes[2 * ci + 1][col]
                for i in (1, 2, 3):
                    top.plot(r["t"], 100.0 * r[f"e_true_{i}"], lw=0.9, label=f"$e_{i}$")
                top.axhline(0.0, color="0.6", lw=0.5)
                top.set_title(f"case {ROMAN[case]}, {array}, {law}", fontsize=7)
                bottom.plot(r["t"], r["criterion"], color="k", lw=0.9)
                bottom.axhline(0.0, color="r", lw=0.5, ls="--")
                if col == 0:
                    top.set_ylabel("$e$ (cm)", fontsize=7)
                    bottom.set_ylabel(r"$\min\{O_i-\rho_i\}$", fontsize=7)
                for ax in (top, bottom):
                    ax.tick_params(labelsize=6)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)", fontsize=7)
    axes[0][0].legend(fontsize=6, loc="upper right")
    fig.tight_layout()
    # Written atomically: a temporary in the same folder, then a rename.
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".paper_figure.", suffix=os.path.splitext(path)[1])
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=200)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise
    print(f"paper_figure: wrote {path}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--output", default="paper_figure.png", help="the figure (png, pdf, svg)")
    ap.add_argument("-c", "--config", default=None, help="configuration (default: the package's paper.yaml)")
    ap.add_argument("--plant", default="bullet", choices=("bullet", "kinematic"))
    ap.add_argument("--no-plot", action="store_true", help="run and print the summary only")
    args = ap.parse_args(argv)
    runs = run_all(args.config, args.plant)
    if args.no_plot:
        return 0
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("paper_figure: matplotlib is not installed (Debian: apt-get install python3-matplotlib); "
              "the runs above are done, no figure drawn", file=sys.stderr)
        return 3
    draw(runs, args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
