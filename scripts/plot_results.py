#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Figures in the layout of the paper's Fig. 4-7 from the case-study CSV files (README, "CSV output").

    /usr/bin/python3 scripts/plot_results.py results                  # PNG, 300 dpi
    /usr/bin/python3 scripts/plot_results.py results --format png,pdf --dpi 600
    /usr/bin/python3 scripts/plot_results.py --help

Writes into <results>/figures/:
  case<K>.<fmt>               one figure per case, as the paper's Fig. 4-7: minimal array left, redundant
                              right, each with the classical and the new law side by side; task error (cm)
                              on top, linear (cm/s) and angular (deg/s) velocity below, and the stability
                              criterion min{O_i - rho_i} at the bottom for the cases with model errors
                              (the paper's Fig. 4, case I, has none); 7.16 in wide (IEEE double column)
  case<K>-<array>-<law>.<fmt> one figure per run, the same panels in one column (3.5 in, IEEE column),
                              the criterion and lambda_m for every case (the report's case-I claim)
  stability_map*.<fmt>        from stability_map*.csv (vpprox_stability_map): the criterion versus theta
                              and versus the alpha error, at the desired and initial poses
The noise-free task error e_true is drawn solid, the measured e that the law used thinner, in the
same colour, behind it. With --log-error the task-error row shows |e_i| in mm on a logarithmic axis
(the final errors of a few tenths of a mm and of several mm, invisible on the linear cm axis, then
differ by a decade).
Titles name the case and its errors, read from the configuration (--config, default the repository's
config/paper.yaml) and checked against the runs' CSV (n_T, n^_T): when they disagree (a run made with
--set), the numbers of the CSV win and the title says so. Only the CSV contract of the README is used.

Exit status: 0 figures written; 2 bad arguments, or no readable case CSV in the folder (nothing is
created then).
"""
import argparse
import csv
import math
import os
import re
import sys

FORMATS = ("png", "pdf", "svg")
LAWS = ("classical", "new")
KNOWN_ARRAYS = ("minimal", "redundant")
RUN_FILE = re.compile(r"^case(\d+)-(.+)-(classical|new)\.csv$")
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_CONFIG = os.path.join(REPO, "config", "paper.yaml")

# Figure geometry (inches) and fonts (points): IEEE double column 7.16 in, single column 3.5 in.
WIDE_IN = 7.16
COLUMN_IN = 3.5
COMPONENT_COLOURS = ("#0072B2", "#D55E00", "#009E73")  # colour-blind safe (Okabe-Ito)


def warn(msg):
    print(f"plot_results: warning: {msg}", file=sys.stderr)


def fail(msg):
    print(f"plot_results: {msg}", file=sys.stderr)
    sys.exit(2)


# --------------------------------------------------------------------------------------------------
# Arguments
# --------------------------------------------------------------------------------------------------
def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="plot_results.py",
        description="Figures in the paper's Fig. 4-7 layout (and per run, and the stability map) from the "
                    "case-study CSV files of a results folder; written into <results>/figures/.",
        epilog="Exit status: 0 written; 2 bad arguments, no readable case CSV (nothing created), a ragged or "
               "non-finite row (the file and line named), a figures path that is a link or not a folder, or a "
               "figure that could not be written (each figure appears whole or not at all).")
    p.add_argument("results", nargs="?", default="results",
                   help="results folder holding case<K>-<array>-<law>.csv (and summary.csv, stability_map.csv), "
                        "as written by vpprox_case -o (default: results)")
    p.add_argument("--format", "-f", action="append", metavar="FMT",
                   help="png, pdf or svg; repeatable or a comma list (default: png)")
    p.add_argument("--dpi", type=float, default=300.0,
                   help="resolution of PNG files and of any raster part of PDF/SVG (default: 300)")
    p.add_argument("--config", "-c", default=None,
                   help="configuration the runs were made with, for the titles; checked against the CSV's "
                        f"normals (default: {DEFAULT_CONFIG})")
    p.add_argument("--no-per-run", action="store_true", help="only the per-case figures and the stability map")
    p.add_argument("--log-error", action="store_true",
                   help="task error row as |e_i| (mm) on a logarithmic axis instead of e_i (cm) on a linear one")
    p.add_argument("--quiet", "-q", action="store_true", help="print only the final line")
    a = p.parse_args(argv)
    fmts = []
    for item in a.format or ["png"]:
        for f in item.split(","):
            f = f.strip().lower().lstrip(".")
            if not f:
                continue
            if f not in FORMATS:
                p.error(f"--format: '{f}' is not one of {', '.join(FORMATS)}")
            if f not in fmts:
                fmts.append(f)
    if not fmts:
        p.error("--format: no format given")
    a.formats = fmts
    if not (math.isfinite(a.dpi) and 10 <= a.dpi <= 2400):
        p.error(f"--dpi: {a.dpi:g} is out of range; allowed: 10 to 2400")
    if not os.path.isdir(a.results):
        p.error(f"results folder '{a.results}' does not exist or is not a folder "
                "(run build/apps/vpprox_case --all -o <folder> first)")
    if a.config is not None and not os.path.isfile(a.config):
        p.error(f"--config: '{a.config}' not found")
    return a, p


# --------------------------------------------------------------------------------------------------
# Reading: CSV contract, summary.csv, the cases block of the configuration
# --------------------------------------------------------------------------------------------------
def read_run(path):
    """Columns of one run as numpy arrays; a last row cut short (a run still writing) is dropped.
    None (with a warning) if the file is unreadable, empty or lacks a column the figures need."""
    import numpy as np
    try:
        with open(path, newline="") as f:
            text = f.read()
        reader = csv.reader(text.splitlines())
        header = next(reader, None)
        rows = []
        lines = text.splitlines()
        for i, r in enumerate(reader, start=2):
            if len(r) != len(header or []):
                if i == len(lines) and not text.endswith("\n"):
                    warn(f"{path}:{i}: last line cut short (no line end); dropped")
                    continue
                fail(f"{path}:{i}: {len(r)} fields, the header has {len(header or [])}; allowed: complete rows "
                     "(README CSV contract)")
            rows.append(r)
    except (OSError, UnicodeDecodeError, csv.Error) as ex:
        warn(f"{path}: unreadable ({ex}); skipped")
        return None
    if not header or not rows:
        warn(f"{path}: no data row; skipped")
        return None
    need = ["t", "criterion"] + [f"e_true_{i}" for i in (1, 2, 3)] + [f"e_{i}" for i in (1, 2, 3)] + \
           [f"{k}_{a}" for k in ("v", "w") for a in "xyz"]
    missing = [c for c in need if c not in header]
    if missing:
        warn(f"{path}: missing column(s) {', '.join(missing)} (README CSV contract); skipped")
        return None
    cols = {}
    for j, name in enumerate(header):
        vals = []
        for i, r in enumerate(rows, start=2):
            try:
                x = float(r[j])
            except ValueError:
                x = math.nan
            if not math.isfinite(x):
                fail(f"{path}:{i}: column {name}: '{r[j]}' is not a finite number; allowed: the finite numbers "
                     "vpprox_case writes")
            vals.append(x)
        cols[name] = np.asarray(vals)
    cols["_n_sensors"] = sum(1 for h in header if re.fullmatch(r"delta_true_\d+", h))
    return cols


def read_summary(results):
    path = os.path.join(results, "summary.csv")
    out = {}
    if not os.path.exists(path):
        return out
    try:
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                try:
                    out[(int(r["case"]), r["array"], r["law"])] = r
                except (KeyError, TypeError, ValueError):
                    continue
    except (OSError, csv.Error) as ex:
        warn(f"{path}: unreadable ({ex}); titles without statuses")
    return out


def _strip_comment(line):
    quote = None
    for i, ch in enumerate(line):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (i == 0 or line[i - 1] in " \t"):
            return line[:i]
    return line


def _scalar(text):
    t = text.strip()
    if len(t) >= 2 and t[0] == t[-1] and t[0] in "'\"":
        return t[1:-1]
    if t in ("true", "false"):
        return t == "true"
    try:
        return int(t)
    except ValueError:
        pass
    try:
        return float(t)
    except ValueError:
        return t


def _flow(text, i=0):
    """Parses a YAML flow value ([..], {..} or a scalar) from text[i:]; returns (value, next index)."""
    while i < len(text) and text[i] == " ":
        i += 1
    if i < len(text) and text[i] in "[{":
        close = "]" if text[i] == "[" else "}"
        is_map = text[i] == "{"
        out = {} if is_map else []
        i += 1
        while True:
            while i < len(text) and text[i] in " ,":
                i += 1
            if i >= len(text):
                raise ValueError("unterminated flow collection")
            if text[i] == close:
                return out, i + 1
            if is_map:
                j = text.index(":", i)
                key = _scalar(text[i:j])
                val, i = _flow(text, j + 1)
                out[key] = val
            else:
                val, i = _flow(text, i)
                out.append(val)
    j, quote = i, None
    while j < len(text):
        ch = text[j]
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch in ",]}":
            break
        j += 1
    return _scalar(text[i:j]), j


def _block(lines, i, indent):
    """Block mapping or sequence at this indentation (the subset config/paper.yaml uses)."""
    if lines[i][1].startswith("- ") or lines[i][1] == "-":
        out = []
        while i < len(lines) and lines[i][0] == indent and (lines[i][1].startswith("- ") or lines[i][1] == "-"):
            rest = lines[i][1][1:].strip()
            if not rest:
                val, i = _block(lines, i + 1, lines[i + 1][0])
            elif re.match(r"^[A-Za-z_][\w.]*\s*:(\s|$)", rest):
                lines[i] = (indent + 2, rest)
                val, i = _block(lines, i, indent + 2)
            else:
                val, i = _flow(rest)[0], i + 1
            out.append(val)
        return out, i
    out = {}
    while i < len(lines) and lines[i][0] == indent and not lines[i][1].startswith("- "):
        key, sep, rest = lines[i][1].partition(":")
        if not sep:
            raise ValueError(f"expected 'key: value', got '{lines[i][1]}'")
        rest = rest.strip()
        if rest:
            out[key.strip()] = _flow(rest)[0]
            i += 1
        elif i + 1 < len(lines) and (lines[i + 1][0] > indent or
                                     (lines[i + 1][0] == indent and lines[i + 1][1].startswith("- "))):
            out[key.strip()], i = _block(lines, i + 1, lines[i + 1][0])
        else:
            out[key.strip()] = None
            i += 1
    return out, i


def read_config_cases(path):
    """The cases block of the configuration, {id: {...}}, by a small parser of the YAML subset it uses
    (block maps and lists, flow [..] and {..}); {} with a warning if it cannot be read."""
    try:
        with open(path) as f:
            text = f.read().splitlines()
    except OSError as ex:
        warn(f"{path}: {ex}; titles from the CSV only")
        return {}
    try:
        start = next(k for k, l in enumerate(text) if re.match(r"^cases\s*:\s*(#.*)?$", l))
        lines = []
        for l in text[start + 1:]:
            s = _strip_comment(l).rstrip()
            if not s.strip():
                continue
            if not l[0].isspace() and not l.startswith("-"):
                break  # next top-level key
            lines.append((len(s) - len(s.lstrip()), s.strip()))
        cases, _ = _block(lines, 0, lines[0][0])
        return {int(c["id"]): c for c in cases}
    except (StopIteration, ValueError, KeyError, TypeError, IndexError) as ex:
        warn(f"{path}: cannot read the cases block ({ex}); titles from the CSV only")
        return {}


# --------------------------------------------------------------------------------------------------
# Titles
# --------------------------------------------------------------------------------------------------
def roman(n):
    if not 1 <= n <= 3999:  # beyond the numerals (and no loop over a huge number): the digits
        return str(n)
    out = ""
    for v, s in ((1000, "M"), (900, "CM"), (500, "D"), (400, "CD"), (100, "C"), (90, "XC"), (50, "L"), (40, "XL"),
                 (10, "X"), (9, "IX"), (5, "V"), (4, "IV"), (1, "I")):
        while n >= v:
            out += s
            n -= v
    return out


def num(x):
    return f"{x:.3g}"


def csv_normal_error(runs):
    """What the runs' CSV says of the normal error: (theta, constant, lo, hi). theta: the median signed
    rotation about z_E from n_T to n^_T (exact, and constant, under the rotated_true reading); lo, hi: the
    range of the angle between them (normal_error_deg)."""
    import numpy as np
    angles, errs, zdiff = [], [], 0.0
    for d in runs.values():
        if all(k in d for k in ("n_x", "n_y", "n_z", "nhat_x", "nhat_y", "nhat_z")):
            nx, ny, hx, hy = d["n_x"], d["n_y"], d["nhat_x"], d["nhat_y"]
            ok = np.hypot(nx, ny) > 1e-3
            a = np.degrees(np.arctan2(nx * hy - ny * hx, nx * hx + ny * hy))[ok]
            angles.append(a[np.isfinite(a)])
            zdiff = max(zdiff, float(np.nanmax(np.abs(d["nhat_z"] - d["n_z"]))))
        if "normal_error_deg" in d:
            errs.append(d["normal_error_deg"][np.isfinite(d["normal_error_deg"])])
    a = np.concatenate(angles) if angles else np.array([])
    e = np.concatenate(errs) if errs else np.array([])
    if a.size == 0:
        return None
    theta = float(np.median(a))
    constant = float(a.max() - a.min()) < 0.05 and zdiff < 1e-6
    lo, hi = (float(e.min()), float(e.max())) if e.size else (math.nan, math.nan)
    return theta, constant, lo, hi


def extrinsic_text(cfg_case, arrays):
    """'$\\hat\\alpha_i = \\alpha_i \\pm 10^\\circ$, $\\hat r_i = 1.2\\,r_i$, ...' from model_errors; None if
    the arrays' errors differ in kind (then the column headers carry them)."""
    me = (cfg_case or {}).get("model_errors") or {}
    texts = []
    for arr in arrays:
        m = me.get(arr) or {}
        offs = m.get("alpha_offset_deg", m.get("ring_alpha_offset_deg", [0])) or [0]
        offs = [float(o) for o in (offs if isinstance(offs, list) else [offs])]
        rs, ds = float(m.get("r_scale", 1) or 1), float(m.get("d_scale", 1) or 1)
        parts = []
        mags = sorted({abs(o) for o in offs if o != 0})
        if len(mags) == 1:
            sign = r"\pm" if any(o < 0 for o in offs) and any(o > 0 for o in offs) else ("+" if offs[0] > 0 else "-")
            parts.append(rf"$\hat\alpha_i = \alpha_i {sign} {num(mags[0])}^\circ$")
        elif mags:
            parts.append(r"$\hat\alpha_i - \alpha_i$ = (" + ", ".join(num(o) for o in offs) + r")$^\circ$")
        if rs != 1 and rs == ds:
            parts.append(rf"$\hat r_i, \hat d_i = {num(rs)}\,r_i, {num(ds)}\,d_i$")
        else:
            if rs != 1:
                parts.append(rf"$\hat r_i = {num(rs)}\,r_i$")
            if ds != 1:
                parts.append(rf"$\hat d_i = {num(ds)}\,d_i$")
        texts.append(", ".join(parts) if parts else "exact extrinsics")
    if len(set(texts)) == 1:
        return texts[0]
    return "; ".join(f"{arr}: {t}" for arr, t in zip(arrays, texts))


def case_titles(case, cfg_case, runs):
    """(first line, second line) of a case's title: its name, then its errors with their numbers."""
    label = f"Case {roman(case)}"
    desc = str((cfg_case or {}).get("description") or "")
    m = re.match(r"^\s*Case\s+[IVXLCDM]+\s*(?:\(([^)]*)\))?\s*:\s*(.*?)\.?\s*$", desc)
    if m:
        short, paren = m.group(2), m.group(1) or ""
        table = re.search(r"Table\s+[IVX]+", paren)
        line1 = f"{label}: {short}" + (f" ({table.group(0)})" if table else "")
    elif desc:
        line1 = f"{label}: {desc.rstrip('.')}"
    elif cfg_case and cfg_case.get("name"):
        line1 = f"{label}: {str(cfg_case['name']).replace('_', ' ')}"
    else:
        line1 = label
    parts = []
    if cfg_case:
        parts.append(extrinsic_text(cfg_case, sorted({a for a, _ in runs}, key=array_key)))
    meas = csv_normal_error(runs)
    theta_cfg = cfg_case.get("normal_error_deg") if cfg_case else None
    estimate = (cfg_case or {}).get("normal_estimate") or "rotated_true"
    has_cfg = isinstance(theta_cfg, (int, float)) and not isinstance(theta_cfg, bool)
    if meas and meas[1]:  # the CSV's n^_T is n_T turned by a constant theta about z_E: that theta
        th = meas[0]
        if has_cfg and abs(th - theta_cfg) > 0.05:
            warn(f"case {case}: the configuration says theta = {theta_cfg:g} deg, the CSV {th:.3g} deg "
                 "(runs made with --set?): the CSV's is used")
        parts.append(theta_text(th, "rotated_true"))
    elif meas:  # n^_T is not a constant rotation of n_T (another normal_estimate reading)
        agree = has_cfg and abs(meas[0] - theta_cfg) <= 2.0
        if agree and estimate != "rotated_true":
            parts.append(theta_text(theta_cfg, estimate))
        elif agree:
            parts.append(rf"$\theta = {num(theta_cfg)}^\circ$")
        else:
            if has_cfg:
                warn(f"case {case}: the configuration says theta = {theta_cfg:g} deg, the CSV's median rotation "
                     f"of n^_T about z_E is {meas[0]:.3g} deg (runs made with --set?): the CSV's is used")
            parts.append(rf"$\theta \approx {num(meas[0])}^\circ$ (CSV median)")
        if math.isfinite(meas[2]):
            parts.append(f"law's normal error {meas[2]:.3g}-{meas[3]:.3g}$^\\circ$ (CSV)")
    elif has_cfg:
        parts.append(theta_text(theta_cfg, estimate))
    # A part the first line already says ("exact extrinsics") is not repeated.
    return line1, ", ".join(p for p in parts if p and p not in line1)


def theta_text(theta, estimate):
    """The normal error: theta and, when non-zero, how n^_T is made (config normal_estimate)."""
    if abs(theta) < 1e-9:
        return r"$\theta = 0^\circ$ (exact normal)"
    how = {"rotated_true": r"$\hat{\mathbf{n}}_T = R_z(\theta)\,\mathbf{n}_T$",
           "fixed_desired": r"$\hat{\mathbf{n}}_T = R_z(\theta)\,\mathbf{n}^*_T$",
           "fixed_in_base": r"$\hat{\mathbf{n}}_T$ fixed in the base",
           "fitted": r"$\hat{\mathbf{n}}_T = R_z(\theta)\,\mathbf{n}_{\mathrm{fit}}$"}.get(estimate, estimate)
    return f"{how}, " + rf"$\theta = {num(round(theta, 2))}^\circ$"


def status_text(s):
    if not s:
        return ""
    st = s.get("status", "")
    try:
        tc = float(s.get("time_to_converge_s") or "nan")
        te = float(s.get("t_end_s") or "nan")
    except ValueError:
        tc = te = math.nan
    if st == "converged":
        return f"converged at {tc:.1f} s" if math.isfinite(tc) else "converged"
    if st == "not-converged":
        return "not converged" + (f" in {te:.3g} s" if math.isfinite(te) else "")
    return f"{st.replace('-', ' ')} at {te:.2f} s" if math.isfinite(te) else st.replace("-", " ")


def array_key(a):
    return (KNOWN_ARRAYS.index(a) if a in KNOWN_ARRAYS else len(KNOWN_ARRAYS), a)


# --------------------------------------------------------------------------------------------------
# Drawing
# --------------------------------------------------------------------------------------------------
def style():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({
        "font.family": "serif", "font.serif": ["STIXGeneral", "DejaVu Serif"], "mathtext.fontset": "stix",
        "font.size": 8, "axes.titlesize": 8, "axes.labelsize": 8, "xtick.labelsize": 7, "ytick.labelsize": 7,
        "legend.fontsize": 7, "lines.linewidth": 1.0, "axes.linewidth": 0.6, "grid.linewidth": 0.3,
        "grid.alpha": 0.6, "xtick.major.width": 0.6, "ytick.major.width": 0.6, "xtick.major.size": 2.5,
        "ytick.major.size": 2.5, "legend.frameon": False, "legend.handlelength": 1.6, "axes.grid": True,
        "savefig.facecolor": "white", "figure.facecolor": "white", "pdf.fonttype": 42, "svg.fonttype": "none",
    })
    return plt


ROW_LABELS = {"e": "task error (cm)", "v": "linear velocity\n(cm/s)", "w": "angular velocity\n(deg/s)",
              "c": r"$\min\{O_i - \rho_i\}$"}


LOG_ERROR_LABEL = "|task error| (mm)"
LOG_ERROR_FLOOR_MM = 1e-3  # |e_i| below 1 um is drawn at this floor on the log axis (an exact zero has no log)


def draw_row(ax, d, row, with_lambda=False, log_error=False):
    """One panel of a run: row 'e' task error, 'v' linear, 'w' angular velocity, 'c' criterion.
    log_error: the task error as |e_i| in mm on a log axis."""
    t = d["t"]
    handles = []
    if row == "e":
        import numpy as np
        scale = 1000.0 if log_error else 100.0

        def shown(x):
            return np.maximum(np.abs(scale * x), LOG_ERROR_FLOOR_MM) if log_error else scale * x
        for i, c in enumerate(COMPONENT_COLOURS):
            # the measured error: the same colour, thinner and half transparent, visible behind the true one
            ax.plot(t, shown(d[f"e_{i + 1}"]), color=c, lw=0.45, alpha=0.5, zorder=1)
            h, = ax.plot(t, shown(d[f"e_true_{i + 1}"]), color=c, lw=1.1, zorder=2,
                         label=f"$|e_{i + 1}|$" if log_error else f"$e_{i + 1}$")
            handles.append(h)
        h, = ax.plot([], [], color="0.35", lw=0.45, alpha=0.5, label="measured\n(thin, noisy)")
        handles.append(h)
        if log_error:
            ax.set_yscale("log")
    elif row in ("v", "w"):
        scale = 100.0 if row == "v" else 180.0 / math.pi
        sym = "v" if row == "v" else r"\omega"
        for a, c in zip("xyz", COMPONENT_COLOURS):
            h, = ax.plot(t, scale * d[f"{row}_{a}"], color=c, lw=0.8, label=f"${sym}_{a}$")
            handles.append(h)
    else:
        ax.axhline(0.0, color="0.2", lw=0.7, zorder=1)
        h, = ax.plot(t, d["criterion"], color="k", lw=1.0, zorder=3, label=r"$\min\{O_i - \rho_i\}$")
        handles.append(h)
        if with_lambda and "lambda_min" in d:
            h, = ax.plot(t, d["lambda_min"], color="#CC79A7", lw=0.9, ls="--", zorder=2, label=r"$\lambda_m$")
            handles.append(h)
    return handles


def criterion_limits(runs, with_lambda=False):
    import numpy as np
    vals = []
    for d in runs:
        vals.append(d["criterion"])
        if with_lambda and "lambda_min" in d:
            vals.append(d["lambda_min"])
    v = np.concatenate(vals)
    v = v[np.isfinite(v)]
    lo, hi = (float(v.min()), float(v.max())) if v.size else (0.0, 1.0)
    span = max(hi - lo, 0.2)
    lo, hi = min(lo, 0.0) - 0.12 * span, max(hi, 0.0) + 0.12 * span
    return lo, hi


def time_axis(ax, t_max):
    from matplotlib.ticker import FormatStrFormatter, MaxNLocator
    ax.set_xlim(0.0, t_max)
    ax.xaxis.set_major_locator(MaxNLocator(nbins=5, steps=[1, 2, 5, 10]))
    ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))


def mark_end(ax, d, t_max):
    """A run that stopped before the others: a dotted line where it stopped."""
    te = float(d["t"][-1])
    if te < 0.98 * t_max:
        ax.axvline(te, color="#CC0000", lw=0.8, ls=":", zorder=4)


def save_atomic(fig, path, **kw):
    """fig written to a temporary in the same folder, then renamed onto path: whole or not at all. A
    symbolic link or a folder at path is refused, never followed (exit 2)."""
    if os.path.islink(path) or (os.path.exists(path) and not os.path.isfile(path)):
        fail(f"{path}: a symbolic link or not a regular file; allowed: a regular file or nothing (never followed)")
    d, base = os.path.split(path)
    tmp = os.path.join(d, f".{base}.tmp.{os.getpid()}")
    try:
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0), 0o666)
        with os.fdopen(fd, "wb") as f:
            fig.savefig(f, **kw)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as e:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        fail(f"{path}: cannot write: {e.strerror or e}")


def save(fig, figdir, stem, args, written):
    for fmt in args.formats:
        out = os.path.join(figdir, f"{stem}.{fmt}")
        save_atomic(fig, out, dpi=args.dpi, format=fmt)
        written.append(out)
        if not args.quiet:
            print(f"plot_results: {out}")


def plot_case(plt, case, runs, summary, cfg_case, figdir, args, written):
    """Fig. 4-7 layout: minimal left, redundant right; per array, classical and new side by side."""
    from matplotlib.gridspec import GridSpec
    arrays = sorted({a for a, _ in runs}, key=array_key)
    rows = ["e", "v", "w"] + (["c"] if case != 1 else [])  # Fig. 4 (case I) has no criterion
    ncol = 2 * len(arrays)
    row_h, top_in, bottom_in = 1.12, 0.98, 0.38
    left_in, right_in, gap_in = 0.62, 0.86, 0.42
    height = top_in + bottom_in + row_h * len(rows)
    width = WIDE_IN if len(arrays) <= 2 else WIDE_IN * len(arrays) / 2
    fig = plt.figure(figsize=(width, height))
    group_w = (width - left_in - right_in - gap_in * (len(arrays) - 1)) / len(arrays)
    axes = [[None] * ncol for _ in rows]
    t_max = max(float(d["t"][-1]) for d in runs.values())
    for g, arr in enumerate(arrays):
        x0 = left_in + g * (group_w + gap_in)
        gs = GridSpec(len(rows), 2, figure=fig, left=x0 / width, right=(x0 + group_w) / width,
                      top=1 - top_in / height, bottom=bottom_in / height, wspace=0.14, hspace=0.2)
        for r in range(len(rows)):
            for j in range(2):
                kw = {}
                if r > 0 or g > 0 or j > 0:
                    kw["sharex"] = axes[0][0]
                if j > 0:
                    kw["sharey"] = axes[r][2 * g]
                elif g > 0 and rows[r] != "e":  # task error: C scales it per array
                    kw["sharey"] = axes[r][0]
                axes[r][2 * g + j] = fig.add_subplot(gs[r, j], **kw)
        pos0, pos1 = axes[0][2 * g].get_position(), axes[0][2 * g + 1].get_position()
        n_sens = next((d["_n_sensors"] for (a, _), d in runs.items() if a == arr and d["_n_sensors"]), 0)
        head = f"{arr} array" + (f" ({n_sens} sensors)" if n_sens else "")
        fig.text((pos0.x0 + pos1.x1) / 2, 1 - (top_in - 0.30) / height, head, ha="center", va="bottom",
                 fontsize=8, fontweight="bold")
        fig.add_artist(plt.Line2D([pos0.x0, pos1.x1], [1 - (top_in - 0.28) / height] * 2, color="0.3", lw=0.6))
    crit_runs = list(runs.values())
    for r, row in enumerate(rows):
        row_handles = None
        for g, arr in enumerate(arrays):
            for j, law in enumerate(LAWS):
                ax = axes[r][2 * g + j]
                d = runs.get((arr, law))
                if d is None:
                    ax.text(0.5, 0.5, "not run", ha="center", va="center", transform=ax.transAxes, color="0.4")
                    continue
                h = draw_row(ax, d, row, log_error=args.log_error)
                row_handles = row_handles or h
                mark_end(ax, d, t_max)
                if r == 0:
                    st = status_text(summary.get((case, arr, law)))
                    ax.set_title(f"{law} law" + (f"\n{st}" if st else ""), fontsize=7.5, pad=3,
                                 color="#CC0000" if st and not st.startswith("converged") else "k")
        for c in range(ncol):
            ax = axes[r][c]
            if c % 2 == 1:
                plt.setp(ax.get_yticklabels(), visible=False)
            if r < len(rows) - 1:
                plt.setp(ax.get_xticklabels(), visible=False)
            else:
                ax.set_xlabel("t (s)")
        axes[r][0].set_ylabel(LOG_ERROR_LABEL if row == "e" and args.log_error else ROW_LABELS[row])
        if row == "c":
            axes[r][0].set_ylim(*criterion_limits(crit_runs))
        if row_handles:
            axes[r][-1].legend(handles=row_handles, loc="center left", bbox_to_anchor=(1.04, 0.5),
                               borderaxespad=0.0, handlelength=1.4, labelspacing=0.35)
    time_axis(axes[0][0], t_max)
    fig.align_ylabels([axes[r][0] for r in range(len(rows))])
    line1, line2 = case_titles(case, cfg_case, runs)
    fig.text(0.5, 1 - 0.08 / height, line1, ha="center", va="top", fontsize=9.5, fontweight="bold")
    if line2:
        fig.text(0.5, 1 - 0.30 / height, line2, ha="center", va="top", fontsize=8)
    save(fig, figdir, f"case{case}", args, written)
    plt.close(fig)


def plot_run(plt, case, arr, law, d, summary, cfg_case, figdir, args, written):
    """One run in one column (IEEE column width): the case figure's panels, with the criterion and
    lambda_m for every case."""
    rows = ["e", "v", "w", "c"]
    row_h, top_in, bottom_in, left_in, right_in = 1.0, 0.62, 0.36, 0.62, 0.86
    height = top_in + bottom_in + row_h * len(rows)
    fig, axes = plt.subplots(len(rows), 1, figsize=(COLUMN_IN, height), sharex=True)
    fig.subplots_adjust(left=left_in / COLUMN_IN, right=1 - right_in / COLUMN_IN, top=1 - top_in / height,
                        bottom=bottom_in / height, hspace=0.2)
    for ax, row in zip(axes, rows):
        h = draw_row(ax, d, row, with_lambda=True, log_error=args.log_error)
        label = LOG_ERROR_LABEL if row == "e" and args.log_error else ROW_LABELS[row]
        ax.set_ylabel(label if row != "c" else label + ",  " + r"$\lambda_m$")
        ax.legend(handles=h, loc="center left", bbox_to_anchor=(1.04, 0.5), borderaxespad=0.0,
                  handlelength=1.4, labelspacing=0.35)
    axes[-1].set_ylim(*criterion_limits([d], with_lambda=True))
    axes[-1].set_xlabel("t (s)")
    time_axis(axes[0], max(float(d["t"][-1]), 1e-9))
    fig.align_ylabels(axes)
    line1, line2 = case_titles(case, cfg_case, {(arr, law): d})
    st = status_text(summary.get((case, arr, law)))
    fig.text(0.5, 1 - 0.06 / height, line1, ha="center", va="top", fontsize=8.5, fontweight="bold")
    sub = f"{arr} array, {law} law" + (f": {st}" if st else "")
    fig.text(0.5, 1 - 0.25 / height, sub, ha="center", va="top", fontsize=8)
    if line2:
        fig.text(0.5, 1 - 0.42 / height, line2, ha="center", va="top", fontsize=7)
    save(fig, figdir, f"case{case}-{arr}-{law}", args, written)
    plt.close(fig)


def plot_stability_map(plt, path, cases_cfg, figdir, args, written):
    """stability_map[_axis_x].csv (vpprox_stability_map) -> the criterion versus the errors."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        for r in rows:
            r["error_deg"], r["criterion"] = float(r["error_deg"]), float(r["criterion"])
    except (OSError, csv.Error, KeyError, TypeError, ValueError) as ex:
        warn(f"{path}: unreadable ({ex}); no stability map")
        return
    if not rows:
        warn(f"{path}: no data row; no stability map")
        return
    stem = os.path.splitext(os.path.basename(path))[0]
    axis = "x" if stem.endswith("_axis_x") else "z"
    arrays = sorted({r["array"] for r in rows}, key=array_key)
    poses = [p for p in ("desired", "initial") if any(r["pose"] == p for r in rows)]
    sweeps = [s for s in ("theta", "alpha") if any(r["sweep"] == s for r in rows)]
    if not poses or not sweeps:
        warn(f"{path}: no known sweep/pose; no stability map")
        return
    width, row_h, top_in, bottom_in, left_in, right_in = WIDE_IN, 1.75, 0.42, 0.5, 0.55, 1.25
    height = top_in + bottom_in + row_h * len(sweeps) + 0.35 * (len(sweeps) - 1)
    fig, axes = plt.subplots(len(sweeps), len(poses), figsize=(width, height), sharey="row", squeeze=False)
    fig.subplots_adjust(left=left_in / width, right=1 - right_in / width, top=1 - top_in / height,
                        bottom=bottom_in / height, hspace=0.55, wspace=0.08)
    law_colour = {"classical": "#0072B2", "new": "#D55E00"}
    dashes = ["-", "--", "-.", ":"]
    # The configured cases that lie on a sweep: exact extrinsics (theta sweep), or theta = 0 with
    # alpha offsets +-a and r^, d^ = 1.2 (alpha sweep).
    marks = {"theta": [], "alpha": []}
    for cid, c in sorted(cases_cfg.items()):
        me = c.get("model_errors") or {}
        th = c.get("normal_error_deg", 0) or 0
        offs, scales = set(), set()
        for m in me.values():
            m = m or {}
            o = m.get("alpha_offset_deg", m.get("ring_alpha_offset_deg", [0])) or [0]
            offs |= {abs(float(x)) for x in (o if isinstance(o, list) else [o])}
            scales |= {float(m.get("r_scale", 1) or 1), float(m.get("d_scale", 1) or 1)}
        offs.discard(0.0)
        if th and not offs and scales <= {1.0}:
            marks["theta"].append((abs(float(th)), f"case {roman(cid)}"))
        if not th and len(offs) == 1 and scales == {1.2}:
            marks["alpha"].append((offs.pop(), f"case {roman(cid)}"))
    handles = {}
    for i, sweep in enumerate(sweeps):
        for j, pose in enumerate(poses):
            ax = axes[i][j]
            ax.axhline(0.0, color="0.2", lw=0.7, zorder=1)
            for k, arr in enumerate(arrays):
                for law in LAWS:
                    pts = sorted((r["error_deg"], r["criterion"]) for r in rows
                                 if r["sweep"] == sweep and r["pose"] == pose and r["array"] == arr and r["law"] == law)
                    if pts:
                        # Drawn wide under the new law's thin line: with an exact normal both are the
                        # same (eq. 39) and one curve would hide the other.
                        wide = law == "classical"
                        h, = ax.plot([p[0] for p in pts], [p[1] for p in pts], color=law_colour[law],
                                     ls=dashes[k % len(dashes)], lw=2.0 if wide else 1.0,
                                     alpha=0.55 if wide else 1.0, zorder=2 if wide else 3, label=f"{arr}, {law}")
                        handles[(k, law)] = h
            for x, label in marks[sweep] if axis == "z" else []:
                ax.axvline(x, color="0.5", lw=0.6, ls=":", zorder=0)
                ax.annotate(label, (x, 1.0), xycoords=("data", "axes fraction"), xytext=(2, -2),
                            textcoords="offset points", ha="left", va="top", fontsize=7, color="0.35")
            family = ("exact extrinsics" if sweep == "theta" else
                      r"exact normal: both laws equal (eq. 39)")
            ax.set_title(f"{pose} pose, {family}", fontsize=8, pad=3)
            if sweep == "theta":
                ax.set_xlabel(r"normal error $\theta$ (deg), about $z_E$" if axis == "z" else
                              r"normal error $\theta$ (deg), about $x_E$ (what-if)")
            else:
                ax.set_xlabel(r"alpha error $a$ (deg): $\hat\alpha_i = \alpha_i \pm a$, "
                              r"$\hat r_i, \hat d_i = 1.2\,r_i, 1.2\,d_i$")
            if j == 0:
                ax.set_ylabel(r"$\min\{O_i - \rho_i\}$")
            xs = [r["error_deg"] for r in rows if r["sweep"] == sweep]
            ax.set_xlim(0.0, max(xs) if xs and max(xs) > 0 else 1.0)
    order = [handles[k] for k in sorted(handles)]
    axes[0][-1].legend(handles=order, loc="upper left", bbox_to_anchor=(1.04, 1.0), borderaxespad=0.0,
                       handlelength=2.2, title="array, law", title_fontsize=7)
    fig.text(0.5, 1 - 0.08 / height, r"Stability criterion $\min\{O_i - \rho_i\}$ (eq. 18) versus the model "
             r"errors, noise-free, no simulation", ha="center", va="top", fontsize=9, fontweight="bold")
    save(fig, figdir, stem, args, written)
    plt.close(fig)


# --------------------------------------------------------------------------------------------------
def main(argv=None):
    args, parser = parse_args(sys.argv[1:] if argv is None else argv)
    names = sorted(os.listdir(args.results))
    found = {}
    for n in names:
        m = RUN_FILE.match(n)
        if m and os.path.isfile(os.path.join(args.results, n)):
            found.setdefault(int(m.group(1)), {})[(m.group(2), m.group(3))] = os.path.join(args.results, n)
    maps = [os.path.join(args.results, n) for n in names if re.fullmatch(r"stability_map(_axis_[a-z])?\.csv", n)]
    if not found and not maps:
        parser.error(f"no case CSV (case<K>-<array>-<law>.csv) nor stability_map.csv in '{args.results}'")
    data = {}
    for case, files in sorted(found.items()):
        runs = {k: d for k, d in ((k, read_run(p)) for k, p in files.items()) if d is not None}
        if runs:
            data[case] = runs
    if not data and not maps:
        parser.error(f"no readable case CSV in '{args.results}' (see the warnings above)")
    plt = style()
    summary = read_summary(args.results)
    cfg_path = args.config or DEFAULT_CONFIG
    cases_cfg = read_config_cases(cfg_path) if os.path.exists(cfg_path) else {}
    if not cases_cfg and args.config is None:
        warn(f"no configuration at {cfg_path}: titles from the CSV only")
    figdir = os.path.join(args.results, "figures")
    if os.path.islink(figdir):
        fail(f"{figdir}: a symbolic link; allowed: a folder (or nothing: it is created); output never follows a link")
    if os.path.exists(figdir) and not os.path.isdir(figdir):
        fail(f"{figdir}: exists and is not a folder; allowed: a folder (or nothing: it is created)")
    try:
        os.makedirs(figdir, exist_ok=True)
    except OSError as e:
        fail(f"{figdir}: cannot create the folder: {e.strerror or e}")
    written = []
    for case, runs in data.items():
        cfg_case = cases_cfg.get(case)
        plot_case(plt, case, runs, summary, cfg_case, figdir, args, written)
        if not args.no_per_run:
            for (arr, law), d in sorted(runs.items(), key=lambda kv: (array_key(kv[0][0]), kv[0][1])):
                plot_run(plt, case, arr, law, d, summary, cfg_case, figdir, args, written)
    for path in maps:
        plot_stability_map(plt, path, cases_cfg, figdir, args, written)
    print(f"plot_results: wrote {len(written)} files in {figdir}")
    return 0


def guarded_main(argv=None):
    try:
        return main(argv)
    except KeyboardInterrupt:
        print("plot_results: interrupted", file=sys.stderr)
        return 130
    except Exception as e:  # never a traceback: a message and exit 2
        print(f"plot_results: error: {type(e).__name__}: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(guarded_main())
