#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Writes results/REPORT.md: per case, the paper's claim beside what our simulation measured.

Usage: /usr/bin/python3 scripts/make_report.py [results_dir]      (default: results; --help for the options)

Reads results/summary.csv and the per-run CSV files (README contract). Every verdict below is
computed from those files; nothing is typed in by hand except the paper's claims and the
explanations of known differences (docs/differences.md, included verbatim when present).
"""
import argparse
import csv
import math
import os
import sys

ARRAYS = ("minimal", "redundant")
NOISE_M = 0.005  # sensors.noise_amplitude_m of config/paper.yaml (Section IV)
LAWS = ("classical", "new")
CLAIMS = {
    1: ("Perfect model", "All four runs converge with a perfect exponential decrease of the task; closed-loop "
        "matrices equal identity (criterion 1 all along); only the end-effector velocities differ."),
    2: ("Errors on all parameters (Table II, theta = 10 deg)", "Stability conditions ensured (criterion > 0 all "
        "along) for all control schemes; all converge with similar performance."),
    3: ("Extrinsic errors only (Table III, theta = 0)", "Identical closed-loop matrices (eq. 39) for both laws, "
        "hence identical task evolution; criterion > 0 all along; all converge."),
    4: ("Surface-normal error only (theta = 27 deg)", "Classical law unstable with both arrays (criterion clearly "
        "negative, task fails); new law stable and successful."),
}


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {}
    for r in rows:
        for k, v in r.items():
            cols.setdefault(k, []).append(float(v) if v not in ("", None) else math.nan)
    return cols


def fmt(x, unit="", scale=1.0, digits=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    return f"{x * scale:.{digits}g}{unit}"


def norm3(d, prefix, k):
    return math.sqrt(sum(d[f"{prefix}{i}"][k] ** 2 for i in (1, 2, 3)))


READINGS = (
    ("rotated_true", "n^_T = R_z(theta) n_T from the true current normal at every step (the default)"),
    ("fixed_desired", "n^_T = R_z(theta) n*_T, constant in F_E (n*_T: true normal at the desired pose)"),
    ("fixed_in_base", "the true normal at the start turned by theta about z_E, held constant in the base"),
    ("fitted", "R_z(theta) times the plane fitted to the measured readings with the estimated extrinsics"),
)


def normal_readings_section(res):
    """The 16 runs under each reading of theta (scripts/normal_readings.sh), case IV's claims per reading."""
    base = os.path.join(res, "normal_estimate")
    if not os.path.isdir(base):
        return []
    out = ["## Where the estimated normal comes from: the 16 runs under four readings of theta", "",
           "`scripts/normal_readings.sh` runs the 16 cases with `cases[*].normal_estimate` set to each reading, "
           "everything else as `config/paper.yaml` (cases I and III have theta = 0, so only the origin of the "
           "normal differs there). 'normal error' is the range of `normal_error_deg` (the angle between n_T and "
           "n^_T) over the run.", ""]
    verdict_rows = []
    for reading, text in READINGS:
        path = os.path.join(base, reading, "summary.csv")
        if not os.path.exists(path):
            continue
        with open(path, newline="") as f:
            summary = {(int(r["case"]), r["array"], r["law"]): r for r in csv.DictReader(f)}
        out += [f"### `{reading}`: {text}", "",
                "| case | array | law | status | t_end | min criterion | min lambda_m | normal error (deg) |",
                "|---|---|---|---|---|---|---|---|"]
        for (case, arr, law), srow in sorted(summary.items()):
            d = os.path.join(base, reading, f"case{case}-{arr}-{law}.csv")
            err = "-"
            if os.path.exists(d):
                ne = read_csv(d).get("normal_error_deg", [])
                if ne:
                    err = f"{min(ne):.3g} - {max(ne):.3g}"
            out.append(f"| {case} | {arr} | {law} | {srow['status']} | {fmt(float(srow['t_end_s']), ' s')} | "
                       f"{fmt(float(srow['min_criterion'] or 'nan'))} | "
                       f"{fmt(float(srow['min_lambda_min'] or 'nan'))} | {err} |")
        out.append("")
        for arr in ARRAYS:
            c, n = summary.get((4, arr, "classical")), summary.get((4, arr, "new"))
            if not c or not n:
                continue
            cc, nc = float(c["min_criterion"] or "nan"), float(n["min_criterion"] or "nan")
            fails = c["status"] != "converged"
            how = c["status"] if c["status"] in ("converged", "not-converged") else \
                f"{c['status']} at t = {float(c['t_end_s']):.2f} s"
            # Unstable or slow: the noise-free |e| over the last 2 s of the classical run.
            trend = "-"
            dpath = os.path.join(base, reading, f"case4-{arr}-classical.csv")
            if os.path.exists(dpath):
                d = read_csv(dpath)
                k1 = len(d["t"]) - 1
                k0 = max(0, next((k for k, t in enumerate(d["t"]) if t >= d["t"][k1] - 2.0), 0))
                e0, e1 = norm3(d, "e_true_", k0), norm3(d, "e_true_", k1)
                trend = (f"{1e3 * e0:.3g} -> {1e3 * e1:.3g} mm, "
                         f"{'growing' if e1 > e0 else 'decreasing'}; min over the run "
                         f"{1e3 * min(norm3(d, 'e_true_', k) for k in range(k1 + 1)):.3g} mm")
            verdict_rows.append(f"| `{reading}` | {arr} | {'yes' if cc < 0 else 'no'} ({fmt(cc)}) | "
                                f"{'yes' if fails else 'no'} ({how}) | {trend} | "
                                f"{'yes' if nc > 0 and n['status'] == 'converged' else 'no'} "
                                f"({n['status']}, {fmt(nc)}) |")
    if verdict_rows:
        out += ["### Case IV's claims under each reading", "",
                "The paper: the classical law's criterion is clearly violated and the classical law fails (Fig. 7); "
                "the new law is stable and converges.", "",
                "| reading | array | classical: criterion < 0 (min) | classical does not converge in the run (status) | "
                "classical: noise-free \\|e\\| over the last 2 s | new: criterion > 0 and converges |",
                "|---|---|---|---|---|---|"] + verdict_rows + [""]
    return out


VARIANTS = (
    ("joint_velocities", "`control.command: joint_velocities`: the law outputs joint velocities (J = L_e eJe, "
     "vpServo's EYEINHAND_L_cVe_eJe), held for one control period"),
    ("joint_limits", "the same plus `control.secondary_task: joint_limits`: ViSP's joint-limit avoidance "
     "projected in the null space of J"),
    ("ik_max_margin", "`robot.ik_seed: max_margin`: the initial joints with the largest joint-limit margin among "
     "the inverse-kinematics solutions from q0 and 24 fixed seeds (twist command, as the paper)"),
)


def variants_section(res, summary):
    """The 16 runs under the choices the paper leaves open (scripts/joint_space.sh)."""
    base = os.path.join(res, "variants")
    if not os.path.isdir(base):
        return []
    got = {}
    for name, _ in VARIANTS:
        path = os.path.join(base, name, "summary.csv")
        if os.path.exists(path):
            with open(path, newline="") as f:
                got[name] = {(int(r["case"]), r["array"], r["law"]): r for r in csv.DictReader(f)}
    if not got:
        return []
    out = ["## Beyond the paper: joint-space command, joint-limit avoidance, the initial joints", "",
           "`scripts/joint_space.sh` runs the 16 cases under each choice below, everything else as "
           "`config/paper.yaml`. Each cell: status (min criterion). In joint space the criterion is that of "
           "M = L_e(true) W J^-1, W = eJe, J^-1 the law's inverse of J (the secondary task's term is not a function "
           "of e and is left out).", ""]
    out += [f"- `{name}`: {text}" for name, text in VARIANTS if name in got] + [""]
    names = [n for n, _ in VARIANTS if n in got]
    out += ["| case | array | law | paper (twist) | " + " | ".join(f"`{n}`" for n in names) + " |",
            "|---|---|---|---|" + "---|" * len(names)]

    def cell(r):
        if r is None:
            return "not run"
        return f"{r['status']} ({fmt(float(r['min_criterion'] or 'nan'))})"
    for key in sorted(set(summary) | set(k for g in got.values() for k in g)):
        out.append(f"| {key[0]} | {key[1]} | {key[2]} | {cell(summary.get(key))} | " +
                   " | ".join(cell(got[n].get(key)) for n in names) + " |")
    out.append("")
    if "ik_max_margin" in got:
        same = 0
        total = 0
        for key in summary:
            a = os.path.join(res, f"case{key[0]}-{key[1]}-{key[2]}.csv")
            b = os.path.join(base, "ik_max_margin", f"case{key[0]}-{key[1]}-{key[2]}.csv")
            if os.path.exists(a) and os.path.exists(b):
                total += 1
                with open(a, "rb") as fa, open(b, "rb") as fb:
                    same += fa.read() == fb.read()
        out += [f"`ik_max_margin`: {same} of {total} CSVs are byte-identical to the paper setting's "
                "(identical when q0's own solution already has the largest margin among those found).", ""]
    return out


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="make_report.py",
        description="Writes <results>/REPORT.md: per case, the paper's claim beside what the runs measured "
                    "(summary.csv, the per-run CSV files, stability_map.txt, normal_estimate/, and the "
                    "figures of scripts/plot_results.py when present).",
        epilog="Exit status: 0 written; 2 bad arguments, a missing folder, or no readable summary.csv "
               "(nothing written).")
    p.add_argument("results", nargs="?", default="results",
                   help="results folder of vpprox_case (default: results)")
    a = p.parse_args(argv)
    if not os.path.isdir(a.results):
        p.error(f"results folder '{a.results}' does not exist or is not a folder "
                "(run build/apps/vpprox_case --all -o <folder> first)")
    summary_path = os.path.join(a.results, "summary.csv")
    if not os.path.isfile(summary_path):
        p.error(f"{summary_path} not found: run the case-study executable first")
    try:
        with open(summary_path, newline="") as f:
            a.summary = {(int(r["case"]), r["array"], r["law"]): r for r in csv.DictReader(f)}
    except (OSError, csv.Error, KeyError, TypeError, ValueError) as ex:
        p.error(f"{summary_path}: not a summary of vpprox_case ({ex.__class__.__name__}: {ex})")
    if not a.summary:
        p.error(f"{summary_path} has no run")
    return a


def domains_section(res):
    """The convergence domains of vpprox_domain (results/domains/<name>/summary.md), when run."""
    base = os.path.join(res, "domains")
    if not os.path.isdir(base):
        return []
    out = ["## Convergence domains with a certificate (vpprox_domain)", ""]
    for name in sorted(os.listdir(base)):
        summ = os.path.join(base, name, "summary.md")
        if not os.path.isfile(summ):
            continue
        with open(summ) as f:
            text = f.read().replace("# Convergence domains", "### Convergence domains").replace("\n## ", "\n#### ")
        out += [text, ""]
        figs = sorted(g for g in os.listdir(os.path.join(base, name, "figures")) if g.endswith(".png")) \
            if os.path.isdir(os.path.join(base, name, "figures")) else []
        out += [f"![{g}](domains/{name}/figures/{g})" for g in figs] + [""]
    return out


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    res, summary = args.results, args.summary
    runs = {}
    for key in summary:
        p = os.path.join(res, f"case{key[0]}-{key[1]}-{key[2]}.csv")
        if os.path.exists(p):
            runs[key] = read_csv(p)

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    out = ["# Reproduction report", "",
           "Generated by `scripts/reproduce.sh` (`scripts/make_report.py`) from `results/summary.csv` and the",
           "per-run CSV files. 'criterion' is min(O_i - rho_i) (eq. 18) of the closed-loop matrix of the law in",
           "use, true L_e times the inverse the law used; 'lambda_m' the minimal eigenvalue of its symmetric part",
           "(eq. 16). Converged: see the README (noise-free task error below the threshold for the last second).",
           ""]
    for case in (1, 2, 3, 4):
        title, claim = CLAIMS[case]
        out += [f"## Case {['I', 'II', 'III', 'IV'][case - 1]}: {title}", "", f"**Paper:** {claim}", "",
                "| array | law | status | final noise-free \\|e\\| | time to converge | min criterion | "
                "min lambda_m | criterion > 0 all along |",
                "|---|---|---|---|---|---|---|---|"]
        verdicts = []
        for arr in ARRAYS:
            for law in LAWS:
                s = summary.get((case, arr, law))
                if s is None:
                    out.append(f"| {arr} | {law} | not run | | | | | |")
                    continue
                mc = float(s["min_criterion"]) if s["min_criterion"] else math.nan
                out.append(f"| {arr} | {law} | {s['status']} | {fmt(float(s['final_error_true_m']), ' mm', 1e3)} | "
                           f"{fmt(float(s['time_to_converge_s']) if s['time_to_converge_s'] else math.nan, ' s')} | "
                           f"{fmt(mc)} | {fmt(float(s['min_lambda_min']) if s['min_lambda_min'] else math.nan)} | "
                           f"{'yes' if mc > 0 else 'no'} |")
        out.append("")
        # Computed verdicts against the claim.
        sts = {(a, l): summary[(case, a, l)]["status"] for a in ARRAYS for l in LAWS if (case, a, l) in summary}
        crit = {(a, l): float(summary[(case, a, l)]["min_criterion"] or "nan") for a in ARRAYS for l in LAWS
                if (case, a, l) in summary}
        if case in (1, 2, 3):
            ok = all(v == "converged" for v in sts.values()) and len(sts) == 4
            verdicts.append(("all four runs converge", ok))
            okc = all(c > 0 for c in crit.values()) and len(crit) == 4
            verdicts.append(("criterion > 0 all along in all four runs", okc))
        if case == 1:
            worst = min(crit.values()) if crit else math.nan
            verdicts.append((f"closed loop M close to I: criterion >= 0.95 all along in all four runs (lowest "
                             f"{fmt(worst)}; not exactly 1 because the law uses the noisy readings)", worst >= 0.95))
            for arr in ARRAYS:
                for law in LAWS:
                    d = runs.get((case, arr, law))
                    if not d:
                        continue
                    lam = float(summary[(case, arr, law)].get("lambda", "0.8") or 0.8)
                    e0 = norm3(d, "e_true_", 0)
                    worst = 0.0
                    for k, t in enumerate(d["t"]):
                        model = e0 * math.exp(-lam * t)
                        if model < 0.02:  # until the task is within 2 cm: above the 5 mm noise floor
                            break
                        worst = max(worst, abs(norm3(d, "e_true_", k) - model) / e0)
                    verdicts.append((f"{arr}/{law}: |e(t)| follows |e(0)| exp(-lambda t) within 5% of |e(0)| "
                                     f"(measured max deviation {100 * worst:.2g}%)", worst < 0.05))
        if case == 3:
            for arr in ARRAYS:
                a, b = runs.get((case, arr, "classical")), runs.get((case, arr, "new"))
                if not a or not b:
                    continue
                n = min(len(a["t"]), len(b["t"]))
                diff = max(max(abs(a[f"e_true_{i}"][k] - b[f"e_true_{i}"][k]) for i in (1, 2, 3)) for k in range(n))
                e0 = max(abs(a[f"e_true_{i}"][0]) for i in (1, 2, 3))
                verdicts.append((f"{arr}: classical and new noise-free task errors identical up to noise while both "
                                 f"run (max difference {1e3 * diff:.3g} mm < the 5 mm noise amplitude; "
                                 f"|e(0)|_inf {1e3 * e0:.3g} mm)", diff < NOISE_M))
        if case == 4:
            for arr in ARRAYS:
                c, n = sts.get((arr, "classical")), sts.get((arr, "new"))
                cc = crit.get((arr, "classical"), math.nan)
                verdicts.append((f"{arr}: classical law, stability criterion violated (min criterion {fmt(cc)})",
                                 cc < 0))
                verdicts.append((f"{arr}: classical law does not converge within the run (status {c})",
                                 c is not None and c != "converged"))
                verdicts.append((f"{arr}: new law converges (status {n}, min criterion "
                                 f"{fmt(crit.get((arr, 'new')))})", n == "converged"))
        out.append("**Measured against the claim:**")
        out.append("")
        for text, ok in verdicts:
            out.append(f"- {'AGREES' if ok else 'DIFFERS'}: {text}")
        out.append("")
        figs = [f"figures/case{case}.png"] + [f"figures/case{case}-{a}-{l}-{w}.png" for a in ARRAYS for l in LAWS
                                               for w in ("initial", "final")]
        shown = [f for f in figs if os.path.exists(os.path.join(res, f))]
        for f in shown:
            out.append(f"![{os.path.basename(f)}]({f})")
        out.append("")
    smap = os.path.join(res, "stability_map.txt")
    if os.path.exists(smap):
        out += ["## Where the stability boundary lies (no simulation)", "",
                "`vpprox_stability_map` evaluates the criterion of the law in use at the desired pose and at the "
                "configured initial pose, noise-free, sweeping the normal error theta (exact extrinsics, the "
                "case IV family) and the alpha error (+a on ring 1, -a on ring 2, r^ = d^ = 1.2: the case II/III "
                "family). First error at which each quantity is <= 0:", "", "```"]
        with open(smap) as f:
            out += [line.rstrip() for line in f if not line.startswith("vpprox_stability_map:")]
        out += ["```", "", "![stability_map.png](figures/stability_map.png)", ""]
    out += normal_readings_section(res)
    out += variants_section(res, summary)
    out += domains_section(res)
    notes = os.path.join(root, "docs", "differences.md")
    if os.path.exists(notes):
        out += ["## Differences from the paper and their likely causes", ""]
        with open(notes) as f:
            out.append(f.read())
    with open(os.path.join(res, "REPORT.md"), "w") as f:
        f.write("\n".join(out) + "\n")
    print(f"make_report: wrote {os.path.join(res, 'REPORT.md')}")


if __name__ == "__main__":
    main()
