#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""Attributes the samples of `perf script` (DWARF call graphs of vpprox_bench BM_RunCase) inside
runCase: to Bullet's stepSimulation (the bare physics) or to the function directly under runCase
that they are in, with one more level for the largest. Prints each as a percentage of the
stepSimulation samples, i.e. of the Bullet step. Used by scripts/profile_runner.sh (issue 7).

    perf script -i perf.data | /usr/bin/python3 scripts/profile_breakdown.py
    /usr/bin/python3 scripts/profile_breakdown.py perf-script.txt
Exit status: 0 printed; 2 bad arguments, a missing or empty input, or no sample under runCase in
Bullet's stepSimulation."""
import argparse
import collections
import os
import re
import sys

FRAME = re.compile(r"^\s*[0-9a-f]+\s+(.*?)\s+\((.*)\)\s*$")


def frames(block):
    out = []
    for line in block.split("\n")[1:]:
        m = FRAME.match(line)
        if m:
            out.append(m.group(1).split("+0x")[0])
    return out


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="profile_breakdown.py",
        description="Attributes the samples of `perf script` (DWARF call graphs of vpprox_bench BM_RunCase) "
                    "inside runCase to Bullet's stepSimulation or to the function under runCase they are in, "
                    "as percentages of the Bullet step (scripts/profile_runner.sh).",
        epilog="Exit status: 0 printed; 2 bad arguments, a missing or empty input, or no sample in "
               "Bullet's stepSimulation under runCase.")
    p.add_argument("input", nargs="?", default="-",
                   help="output of `perf script` (default: -, the standard input)")
    a = p.parse_args(argv)
    if a.input == "-":
        if sys.stdin is None or sys.stdin.isatty():
            p.error("no input: pipe `perf script` into it, or give the file (see scripts/profile_runner.sh)")
        a.text = sys.stdin.read()
        name = "the standard input"
    else:
        if not os.path.isfile(a.input):
            p.error(f"input '{a.input}' does not exist or is not a file")
        try:
            with open(a.input, errors="replace") as f:
                a.text = f.read()
        except OSError as ex:
            p.error(f"input '{a.input}': {ex}")
        name = f"'{a.input}'"
    if not a.text.strip():
        p.error(f"{name} is empty: no `perf script` output (did perf record anything?)")
    a.parser = p
    return a


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    top, second = collections.Counter(), collections.Counter()
    bullet = inside = 0
    for block in args.text.split("\n\n"):
        f = frames(block)  # leaf first
        if "runCase" not in f:
            continue
        inside += 1
        i = f.index("runCase")
        if any("stepSimulation" in s for s in f[:i]):
            bullet += 1
            continue
        child = f[i - 1] if i > 0 else "runCase (itself)"
        top[child] += 1
        if i > 1:
            second[(child, f[i - 2])] += 1
    if bullet == 0:
        args.parser.exit(2, "profile_breakdown: no sample in Bullet's stepSimulation under runCase "
                            "(wrong binary or no DWARF?)\n")
    print(f"{inside} samples in runCase, {bullet} of them in Bullet's stepSimulation")
    print(f"everything else: {100.0 * (inside - bullet) / bullet:.2f} % of the Bullet step (set-up included)\n")
    print("% of Bullet step  function under runCase")
    for name, n in top.most_common(15):
        print(f"{100.0 * n / bullet:16.2f}  {name[:100]}")
    print("\n% of Bullet step  ... and under it")
    for (a, b), n in second.most_common(15):
        print(f"{100.0 * n / bullet:16.2f}  {a[:45]} > {b[:60]}")


if __name__ == "__main__":
    main()
