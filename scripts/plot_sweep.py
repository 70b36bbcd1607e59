#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Maps of a vpprox_sweep result folder (points.csv): outcome and time to converge over the axes.

    /usr/bin/python3 scripts/plot_sweep.py results/sweeps/theta
    /usr/bin/python3 scripts/plot_sweep.py results/sweeps/* --format png --dpi 200
    /usr/bin/python3 scripts/plot_sweep.py --help

Writes into <dir>/figures/ (PNG and PDF by default), one panel per array (rows) and law (columns):
  1 axis:   outcome_<axis>.<fmt>   the predicted criterion of eq. (18) at the initial and the desired
                                   pose (lines, with its zero line) and the simulated run's minimal
                                   criterion (dots) over the axis, the background coloured by the
                                   simulated outcome;
            time_<axis>.<fmt>      time to converge over the axis, markers coloured by the outcome,
                                   dashed where the predicted criterion crosses zero.
  2+ axes:  outcome_<x>_vs_<y>[_at_<others>].<fmt> and time_<x>_vs_<y>[...].<fmt>, for every pair of
            axes (the other axes fixed at each of their values when they have at most 4, else the
            pair is skipped): heat maps of the outcome (categorical) and of the time to converge
            (grey: never converged), with the zero line of the prediction, min(criterion at the
            initial pose, criterion at the desired pose) = 0: inside it (+) both are > 0, the
            Gershgorin test predicts a stable closed loop. A random design is drawn as scattered
            points, the zero line from a triangulation.

Axis labels are the configuration's own words: the description and unit of the swept key in the
schema tables of the configuration the sweep was made with (provenance.txt names it; its "# schema:...
begin/end" comments are generated from the schema and checked by the test suite), with the key below
it (the file is found by the content hash provenance.txt records, so an edited configuration is not
taken for it); titles name the sweep (its file), the case, the plant and the number of point-runs
(summary.md). A folder without them (an older sweep, a configuration moved or edited since) gets the
raw keys.

Exit status: 0 figures written; 2 bad arguments, or a folder without a readable, non-empty points.csv
(nothing is created for it).
"""
import argparse
import csv
import math
import os
import re
import sys

FORMATS = ("png", "pdf", "svg")
FIXED = ("point", "array", "law")
# The result columns after the axes: from status to message. These must be there; the later ones
# (the spectrum of M and the reduced plane dynamics' prediction) are read when present.
RESULT_COLUMNS = ("status", "time_to_converge_s", "final_error_true_m", "min_criterion", "min_lambda_min",
                  "predicted_criterion_initial", "predicted_criterion_desired", "t_end_s", "message")
OPTIONAL_NUMBERS = ("min_min_re_eig", "predicted_min_re_eig_initial", "predicted_min_re_eig_desired",
                    "predicted_time_to_converge_s")
# Outcomes in a fixed order and colour (Okabe-Ito where possible; refused light grey).
OUTCOMES = ("converged", "not-converged", "diverged", "target-lost", "joint-limit", "singular", "collision",
            "non-finite", "refused", "error")
OUTCOME_COLOURS = ("#009E73", "#E69F00", "#D55E00", "#CC79A7", "#0072B2", "#56B4E9", "#000000", "#F0E442",
                   "#DDDDDD", "#999999")
MAX_SLICE_VALUES = 4
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def fail(msg):
    print(f"plot_sweep: {msg}", file=sys.stderr)
    sys.exit(2)


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="plot_sweep.py",
        description="Heat maps (2+ axes) or curves (1 axis) of the outcome and time to converge of a vpprox_sweep "
                    "result folder, one panel per array and law, with the zero line of the predicted criterion "
                    "(eq. 18). Written into <dir>/figures/.",
        epilog="Exit status: 0 written; 2 bad arguments, a folder without a readable, non-empty points.csv, a "
               "ragged or non-finite row (the file and line named), a figures path that is a link or not a folder, "
               "or a figure that could not be written (each figure appears whole or not at all).")
    p.add_argument("dirs", nargs="+", help="result folders of vpprox_sweep -o (holding points.csv)")
    p.add_argument("--format", default="png,pdf", help="comma-separated among png, pdf, svg (default png,pdf)")
    p.add_argument("--dpi", type=int, default=200, help="resolution of raster formats (default 200)")
    args = p.parse_args(argv)
    args.formats = [f.strip() for f in args.format.split(",") if f.strip()]
    bad = [f for f in args.formats if f not in FORMATS]
    if bad or not args.formats:
        p.error(f"--format: {', '.join(bad) or 'empty'} not among {', '.join(FORMATS)}")
    if not 20 <= args.dpi <= 1200:
        p.error("--dpi: allowed 20 to 1200")
    return args


def number(s):
    if s is None or s == "":
        return math.nan
    try:
        return float(s)
    except ValueError:
        return math.nan


def read_points(folder):
    """(axes, rows) of <folder>/points.csv; exits with status 2 when missing, unreadable or empty."""
    path = os.path.join(folder, "points.csv")
    if not os.path.isdir(folder):
        fail(f"{folder}: no such folder (a vpprox_sweep -o folder is expected)")
    if not os.path.isfile(path):
        journal = os.path.join(folder, "points.journal.csv")
        hint = " (the sweep is not finished: rerun the same vpprox_sweep command)" if os.path.exists(journal) else ""
        fail(f"{path}: missing{hint}")
    try:
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader, None)
            rows = [r for r in reader if r]
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        fail(f"{path}: cannot read: {e}")
    if not header:
        fail(f"{path}: empty")
    first = header.index("status") if "status" in header else -1
    tail = header[first:] if first >= 0 else []
    if tuple(header[:3]) != FIXED or not tail or tail[-1] != "message" or \
            any(c not in tail for c in RESULT_COLUMNS) or len(set(header)) != len(header):
        fail(f"{path}: not a vpprox_sweep points.csv (header {','.join(header or [])[:120]})")
    if not rows:
        fail(f"{path}: no rows")
    axes = header[3:first]
    if not axes:
        fail(f"{path}: no axis column")
    out = []
    measured = ("time_to_converge_s", "final_error_true_m", "min_criterion", "min_lambda_min",
                "predicted_criterion_initial", "predicted_criterion_desired", "t_end_s") + \
        tuple(c for c in OPTIONAL_NUMBERS if c in tail)
    for i, r in enumerate(rows, start=2):
        if len(r) != len(header):
            fail(f"{path}:{i}: {len(r)} fields, the header has {len(header)}")
        row = dict(zip(header, r))
        for a in axes:  # a number (finite, as the sweep files allow: |x| <= 1e12) or a name
            x = number(row[a])
            if row[a].strip().lower().lstrip("+-.") in ("nan", "inf", "infinity") or \
                    (not math.isnan(x) and not (math.isfinite(x) and abs(x) <= 1e12)):
                fail(f"{path}:{i}: axis {a}: value '{row[a]}' is not a finite number in [-1e12, 1e12]")
        for c in measured:
            if row[c] != "" and not math.isfinite(number(row[c])):
                fail(f"{path}:{i}: {c}: '{row[c]}' is not a finite number (empty where nothing was measured)")
        out.append(row)
    return axes, out


# --------------------------------------------------------------------------------------------------
# What the axes and the sweep are: the configuration's schema comments, provenance.txt, summary.md
# --------------------------------------------------------------------------------------------------
def read_text(path, limit=4 << 20):
    try:
        with open(path, encoding="utf-8") as f:
            return f.read(limit)
    except (OSError, UnicodeDecodeError):
        return None


def provenance_inputs(folder):
    """{'config': (path, sha256), 'sweep': (path, sha256), ...} from <folder>/provenance.txt."""
    text = read_text(os.path.join(folder, "provenance.txt")) or ""
    out = {}
    for line in text.splitlines():
        m = re.match(r"input (\w+) (.+) sha256 ([0-9a-f]{64})$", line.strip())
        if m:
            out[m.group(1)] = (m.group(2), m.group(3))
    return out


def resolve_input(entry, folder):
    """The file of a provenance.txt input whose content has the recorded SHA-256: its path absolute or
    relative to the working folder, the repository or the result folder, or its name in the
    repository's config/ (provenance names a file outside the repository by its name); None if none."""
    import hashlib
    if not entry:
        return None
    path, digest = entry
    cands = [path] if os.path.isabs(path) else [path, os.path.join(REPO, path), os.path.join(folder, path),
                                                 os.path.join(REPO, "config", os.path.basename(path))]
    for c in cands:
        try:
            with open(c, "rb") as f:
                if hashlib.sha256(f.read(16 << 20)).hexdigest() == digest:
                    return c
        except OSError:
            continue
    return None


def schema_entries(config_text):
    """{(block, path): entry text} from the '# schema:<block> begin' ... '# schema:<block> end' comments."""
    entries, block, cur = {}, None, None
    for line in (config_text or "").splitlines():
        m = re.match(r"#\s*schema:(\w+) (begin|end)\s*$", line.strip())
        if m:
            block, cur = (m.group(1) if m.group(2) == "begin" else None), None
            continue
        if block is None or not line.startswith("#"):
            continue
        m = re.match(r"#   (\S+): (.*)$", line)
        if m and not line.startswith("#    "):
            cur = (block, m.group(1))
            entries[cur] = m.group(2).strip()
        elif cur is not None and line.startswith("#     "):
            entries[cur] += " " + line[1:].strip()
    return entries


def parse_entry(text):
    """(unit, description) of a schema entry 'type; [unit;] required|optional|default X. description'
    (the description may hold '; ' itself)."""
    parts = [p.strip() for p in text.split("; ")]
    for k, p in enumerate(parts):
        m = re.match(r"(required|optional|default .*?)\.(?: (.*))?$", p)
        if k > 0 and m:
            units = [u for u in parts[1:k] if re.fullmatch(r"[A-Za-z0-9/^*]{1,8}", u)]
            return (units[-1] if units else ""), "; ".join([m.group(2) or ""] + parts[k + 1:]).strip()
    return "", ""


def short_description(desc, path):
    """The description's first clause (up to a comma, a parenthesis, a semicolon or '...'), at most 56
    characters; the entry's name when the description is a continuation of its neighbour's."""
    d = re.sub(r"^(\.\.\.\s*)?(and\s+)?", "", desc.strip())
    d = re.split(r",\s| \(|;\s|\. |\s*\.\.\.", d, maxsplit=1)[0].strip()
    if len(d) < 4:
        d = re.sub(r"_(deg|m|s|rad)$", "", path.split(".")[-1]).replace("_", " ")
    return d if len(d) <= 56 else d[:53].rstrip() + "..."


def axis_label(key, schema):
    """'<description> (<unit>)\n<key>' for a swept key, or the key when the schema does not name it."""
    m = re.match(r"([a-z_]+)(?:\[[^\]]*\])?\.(.+)$", key)
    if not m or not schema:
        return key
    block, rest = m.group(1), m.group(2)
    index = re.search(r"\[(\d+)\]$", rest)
    forms = [rest, re.sub(r"\[\d+\]", "[i]", rest), re.sub(r"\[\d+\]$", "", rest)]
    for (b, path), text in schema.items():
        if b != block:
            continue
        pat = "^" + re.sub(r"<[^>]+>", r"[^.]+", re.escape(path).replace(r"\<", "<").replace(r"\>", ">")) + "$"
        if any(re.match(pat, f) for f in forms):
            unit, desc = parse_entry(text)
            head = short_description(desc, path)
            if index and "[i]" not in path:
                head += f" [{int(index.group(1)) + 1}]"
            return f"{head}" + (f" ({unit})" if unit else "") + f"\n{key}"
    return key


def sweep_context(folder):
    """(title, schema) of a result folder: 'Sweep <name>: case K, <plant> plant, N point-runs' from
    provenance.txt and summary.md, the schema entries of its configuration ({} when not found)."""
    inputs = provenance_inputs(folder)
    name = os.path.basename(os.path.normpath(folder))
    if inputs.get("sweep"):
        name = os.path.splitext(os.path.basename(inputs["sweep"][0]))[0]
    title = f"Sweep {name}"
    summary = read_text(os.path.join(folder, "summary.md"), 1 << 16) or ""
    m = re.search(r"case (\d+), plant (\w+), .*?= (\d+) point-runs", summary)
    if m:
        title += f": case {m.group(1)}, {m.group(2)} plant, {m.group(3)} point-runs"
    cfg = resolve_input(inputs.get("config"), folder)
    return title, schema_entries(read_text(cfg)) if cfg else {}


class AxisScale:
    """Positions of an axis's values: the numbers themselves, or indices for names."""

    def __init__(self, key, values, schema=None):
        self.key = key
        self.text = axis_label(key, schema or {})
        uniq = sorted(set(values), key=lambda v: (math.isnan(number(v)), number(v), v))
        self.numeric = all(not math.isnan(number(v)) for v in uniq)
        self.labels = uniq
        self.pos = {v: (number(v) if self.numeric else float(i)) for i, v in enumerate(uniq)}

    def __call__(self, v):
        return self.pos[v]

    def label(self):
        return self.text


def slug(s):
    return re.sub(r"[^A-Za-z0-9]+", "_", s).strip("_")[:60]


def panels(rows):
    arrays = list(dict.fromkeys(r["array"] for r in rows))
    laws = list(dict.fromkeys(r["law"] for r in rows))
    return arrays, laws


def outcome_index(status):
    return OUTCOMES.index(status) if status in OUTCOMES else OUTCOMES.index("error")


def predicted_min(r):
    a, b = number(r["predicted_criterion_initial"]), number(r["predicted_criterion_desired"])
    return math.nan if math.isnan(a) or math.isnan(b) else min(a, b)


def figures_folder(folder):
    """<folder>/figures, created if needed; a symbolic link or a file there is refused (exit 2)."""
    figdir = os.path.join(folder, "figures")
    if os.path.islink(figdir):
        fail(f"{figdir}: a symbolic link; allowed: a folder (or nothing: it is created); output never follows a link")
    if os.path.exists(figdir) and not os.path.isdir(figdir):
        fail(f"{figdir}: exists and is not a folder; allowed: a folder (or nothing: it is created)")
    try:
        os.makedirs(figdir, exist_ok=True)
    except OSError as e:
        fail(f"{figdir}: cannot create the folder: {e.strerror or e}")
    return figdir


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
            fig.savefig(f, format=os.path.splitext(path)[1][1:], **kw)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as e:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        fail(f"{path}: cannot write: {e.strerror or e}")


def save(fig, folder, name, args):
    figdir = figures_folder(folder)
    written = []
    for fmt in args.formats:
        path = os.path.join(figdir, f"{name}.{fmt}")
        save_atomic(fig, path, dpi=args.dpi, bbox_inches="tight")
        written.append(path)
    return written


def legend_outcomes(fig, present, mpatches):
    handles = [mpatches.Patch(color=OUTCOME_COLOURS[i], label=OUTCOMES[i]) for i in sorted(present)]
    fig.legend(handles=handles, loc="upper center", ncol=min(len(handles), 6), fontsize=7, frameon=False,
               bbox_to_anchor=(0.5, 0.0))


def plot_1d(folder, axis, rows, args, plt, mpatches):
    arrays, laws = panels(rows)
    title, schema = sweep_context(folder)
    scale = AxisScale(axis, [r[axis] for r in rows], schema)
    written = []
    present = {outcome_index(r["status"]) for r in rows}
    for kind in ("outcome", "time"):
        fig, axs = plt.subplots(len(arrays), len(laws), figsize=(3.3 * len(laws), 2.3 * len(arrays)), squeeze=False,
                                sharex=True, layout="constrained")
        for i, arr in enumerate(arrays):
            for j, law in enumerate(laws):
                ax = axs[i][j]
                sel = sorted((r for r in rows if r["array"] == arr and r["law"] == law), key=lambda r: scale(r[axis]))
                xs = [scale(r[axis]) for r in sel]
                if not sel:
                    continue
                # half-way boundaries between neighbouring values, for the background bands
                edges = [xs[0] - (xs[1] - xs[0]) / 2 if len(xs) > 1 else xs[0] - 0.5]
                edges += [(a + b) / 2 for a, b in zip(xs, xs[1:])]
                edges.append(xs[-1] + (xs[-1] - xs[-2]) / 2 if len(xs) > 1 else xs[0] + 0.5)
                pmin = [predicted_min(r) for r in sel]
                crossings = [(a + b) / 2 for a, b, pa, pb in zip(xs, xs[1:], pmin, pmin[1:])
                             if not math.isnan(pa) and not math.isnan(pb) and (pa > 0) != (pb > 0)]
                if kind == "outcome":
                    for k, r in enumerate(sel):
                        ax.axvspan(edges[k], edges[k + 1], color=OUTCOME_COLOURS[outcome_index(r["status"])],
                                   alpha=0.35, lw=0)
                    ax.plot(xs, [number(r["predicted_criterion_initial"]) for r in sel], "-", color="#0072B2",
                            lw=1.2, label="predicted, initial pose")
                    ax.plot(xs, [number(r["predicted_criterion_desired"]) for r in sel], "--", color="#D55E00",
                            lw=1.2, label="predicted, desired pose")
                    ax.plot(xs, [number(r["min_criterion"]) for r in sel], ".", color="k", ms=3,
                            label="simulated run: min over the run")
                    ax.axhline(0.0, color="k", lw=0.8)
                    ax.set_ylabel("criterion (eq. 18)", fontsize=7)
                    if i == 0 and j == 0:
                        ax.legend(fontsize=6, loc="lower center")
                else:
                    for r, x in zip(sel, xs):
                        t = number(r["time_to_converge_s"])
                        ax.plot([x], [t if not math.isnan(t) else 0.0], "o" if not math.isnan(t) else "x", ms=3,
                                color=OUTCOME_COLOURS[outcome_index(r["status"])])
                    for c in crossings:
                        ax.axvline(c, color="k", ls="--", lw=0.8)
                    ax.set_ylabel("time to converge (s)\n(x: never)", fontsize=7)
                ax.set_title(f"{arr}, {law}", fontsize=8)
                ax.tick_params(labelsize=7)
                if not scale.numeric:
                    ax.set_xticks(range(len(scale.labels)))
                    ax.set_xticklabels(scale.labels, rotation=30, fontsize=6)
                if i == len(arrays) - 1:
                    ax.set_xlabel(scale.label(), fontsize=7)
        legend_outcomes(fig, present, mpatches)
        fig.suptitle(f"{title}\n"
                     + ("outcome and criterion" if kind == "outcome" else "time to converge")
                     + (" (dashed: predicted criterion crosses 0)" if kind == "time" else ""), fontsize=9)
        written += save(fig, folder, f"{kind}_{slug(axis)}", args)
        plt.close(fig)
    return written


def plot_pair(folder, xa, ya, fixed, rows, args, plt, mpatches, mcolors, tri):
    import numpy as np
    arrays, laws = panels(rows)
    title, schema = sweep_context(folder)
    sx, sy = AxisScale(xa, [r[xa] for r in rows], schema), AxisScale(ya, [r[ya] for r in rows], schema)
    written = []
    present = {outcome_index(r["status"]) for r in rows}
    cmap = mcolors.ListedColormap(OUTCOME_COLOURS)
    norm = mcolors.BoundaryNorm(np.arange(-0.5, len(OUTCOMES) + 0.5), cmap.N)
    tmax = max([number(r["t_end_s"]) for r in rows if not math.isnan(number(r["t_end_s"]))] + [1.0])
    suffix = "".join(f"_at_{slug(k)}_{slug(v)}" for k, v in fixed)
    title_fixed = ", ".join(f"{k} = {v}" for k, v in fixed)
    for kind in ("outcome", "time"):
        fig, axs = plt.subplots(len(arrays), len(laws), figsize=(3.4 * len(laws), 2.9 * len(arrays)), squeeze=False,
                                layout="constrained")
        im = None
        for i, arr in enumerate(arrays):
            for j, law in enumerate(laws):
                ax = axs[i][j]
                sel = [r for r in rows if r["array"] == arr and r["law"] == law]
                if not sel:
                    continue
                xs, ys = sorted({sx(r[xa]) for r in sel}), sorted({sy(r[ya]) for r in sel})
                cells = {(sx(r[xa]), sy(r[ya])): r for r in sel}
                is_grid = len(cells) == len(sel) == len(xs) * len(ys) and len(xs) > 1 and len(ys) > 1
                val = (lambda r: float(outcome_index(r["status"]))) if kind == "outcome" else \
                    (lambda r: number(r["time_to_converge_s"]))
                if is_grid:
                    Z = np.array([[val(cells[(x, y)]) for x in xs] for y in ys])
                    P = np.array([[predicted_min(cells[(x, y)]) for x in xs] for y in ys])
                    if kind == "outcome":
                        im = ax.pcolormesh(xs, ys, Z, cmap=cmap, norm=norm, shading="nearest")
                    else:
                        ax.set_facecolor("#BBBBBB")
                        im = ax.pcolormesh(xs, ys, np.ma.masked_invalid(Z), cmap="viridis", vmin=0, vmax=tmax,
                                           shading="nearest")
                    if np.isfinite(P).sum() >= 4 and np.nanmin(P) < 0 < np.nanmax(P):
                        ax.contour(xs, ys, np.ma.masked_invalid(P), levels=[0.0], colors="k", linewidths=1.2)
                else:
                    X = np.array([sx(r[xa]) for r in sel])
                    Y = np.array([sy(r[ya]) for r in sel])
                    Z = np.array([val(r) for r in sel])
                    P = np.array([predicted_min(r) for r in sel])
                    if kind == "outcome":
                        im = ax.scatter(X, Y, c=Z, cmap=cmap, norm=norm, s=10)
                    else:
                        never = ~np.isfinite(Z)
                        ax.scatter(X[never], Y[never], c="#BBBBBB", s=10, marker="x")
                        im = ax.scatter(X[~never], Y[~never], c=Z[~never], cmap="viridis", vmin=0, vmax=tmax, s=10)
                    ok = np.isfinite(P)
                    if ok.sum() >= 4 and P[ok].min() < 0 < P[ok].max():
                        try:
                            ax.tricontour(tri.Triangulation(X[ok], Y[ok]), P[ok], levels=[0.0], colors="k",
                                          linewidths=1.2)
                        except (ValueError, RuntimeError):
                            pass
                ax.set_title(f"{arr}, {law}", fontsize=8)
                ax.tick_params(labelsize=7)
                ax.set_xlabel(sx.label(), fontsize=6)
                ax.set_ylabel(sy.label(), fontsize=6)
                for s, setter, tick in ((sx, ax.set_xticks, ax.set_xticklabels), (sy, ax.set_yticks, ax.set_yticklabels)):
                    if not s.numeric:
                        setter(range(len(s.labels)))
                        tick(s.labels, fontsize=6)
        if kind == "outcome":
            legend_outcomes(fig, present, mpatches)
        elif im is not None:
            cb = fig.colorbar(im, ax=axs, shrink=0.8)
            cb.set_label("time to converge (s); grey: never", fontsize=7)
        fig.suptitle(f"{title}: "
                     + ("outcome" if kind == "outcome" else "time to converge")
                     + (f" ({title_fixed})" if title_fixed else "")
                     + "\nblack line: predicted criterion = 0 (eq. 18, min over the initial and desired poses)",
                     fontsize=8)
        written += save(fig, folder, f"{kind}_{slug(xa)}_vs_{slug(ya)}{suffix}", args)
        plt.close(fig)
    return written


def plot_folder(folder, args, plt, mpatches, mcolors, tri):
    axes, rows = read_points(folder)
    if len(axes) == 1:
        return plot_1d(folder, axes[0], rows, args, plt, mpatches)
    written = []
    values = {a: list(dict.fromkeys(r[a] for r in rows)) for a in axes}
    for i in range(len(axes)):
        for j in range(i + 1, len(axes)):
            others = [a for a in axes if a not in (axes[i], axes[j])]
            if any(len(values[a]) > MAX_SLICE_VALUES for a in others):
                print(f"plot_sweep: {folder}: {axes[i]} vs {axes[j]} skipped (another axis has more than "
                      f"{MAX_SLICE_VALUES} values)", file=sys.stderr)
                continue
            slices = [[]]
            for a in others:
                slices = [s + [(a, v)] for s in slices for v in values[a]]
            for fixed in slices:
                sel = [r for r in rows if all(r[a] == v for a, v in fixed)]
                written += plot_pair(folder, axes[i], axes[j], fixed, sel, args, plt, mpatches, mcolors, tri)
    return written


def main(argv):
    try:
        return run(argv)
    except KeyboardInterrupt:
        print("plot_sweep: interrupted", file=sys.stderr)
        return 130
    except Exception as e:  # never a traceback: a message and exit 2
        print(f"plot_sweep: error: {type(e).__name__}: {e}", file=sys.stderr)
        return 2


def run(argv):
    args = parse_args(argv)
    for d in args.dirs:  # every folder checked before anything is drawn
        read_points(d)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.colors as mcolors
    import matplotlib.patches as mpatches
    import matplotlib.pyplot as plt
    import matplotlib.tri as tri
    for d in args.dirs:
        for path in plot_folder(d, args, plt, mpatches, mcolors, tri):
            print(f"plot_sweep: wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
