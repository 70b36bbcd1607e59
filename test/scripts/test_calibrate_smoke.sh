#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vpprox_calibrate end to end: a plan written and accepted, the shipped plan run on the simulated
# Panda, its calibrated array run by vpprox_case as case III's model, solve on the shipped logs (both
# CSV forms) giving the run's array, and the refusals a user meets first (exit 2, nothing written).
#   test_calibrate_smoke.sh <vpprox_calibrate> <vpprox_case> <source dir>
set -euo pipefail
app="$1"
case_app="$2"
src="$3"
cfg="$src/config/paper.yaml"
plan="$src/config/calibration/case3_redundant.yaml"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$app" plan -c "$cfg" --case 3 --array minimal -k 8 --candidates 60 -o "$out/p.yaml"
grep -q "^  array: minimal" "$out/p.yaml"
[ "$(grep -c q_rad "$out/p.yaml")" -eq 8 ] || { echo "plan: not 8 poses"; exit 1; }
"$app" run -c "$cfg" -s "$plan" -o "$out/run"
for f in calibrated_array.yaml report.md samples.csv; do
  [ -s "$out/run/$f" ] || { echo "missing $f"; exit 1; }
done
"$case_app" -c "$cfg" --case 3 --array redundant --law new --plant kinematic -q -o "$out/case" \
  --set "cases[id=3].estimated_array_file=$out/run/calibrated_array.yaml"
grep -q "^3,redundant,new,converged," "$out/case/summary.csv" || { cat "$out/case/summary.csv"; exit 1; }
"$app" solve -c "$cfg" -s "$plan" -l "$src/data/calibration_log_redundant.csv" -o "$out/s1"
cmp "$out/s1/calibrated_array.yaml" "$out/run/calibrated_array.yaml"
"$app" solve -c "$cfg" -s "$plan" -l "$src/data/calibration_log_joints.csv" -o "$out/s2"
expect2() {  # expect2 <what> <pattern> <args...>: exit 2, the message matches, no output folder
  local what="$1" pat="$2"
  shift 2
  set +e
  "$app" "$@" 2> "$out/err.txt"
  local rc=$?
  set -e
  [ "$rc" -eq 2 ] && grep -q -- "$pat" "$out/err.txt" && [ ! -e "$out/e" ] || { echo "$what: rc $rc"; cat "$out/err.txt"; exit 1; }
}
sed 's/^  seed: 1/  seed: 1\n  bogus: 1/' "$plan" > "$out/bad.yaml"
expect2 "bad key" "bogus" run -c "$cfg" -s "$out/bad.yaml" -o "$out/e"
sed 's/^  range_offsets: false/  range_offsets: true/' "$plan" > "$out/offsets.yaml"
expect2 "r against b" "b_" run -c "$cfg" -s "$out/offsets.yaml" -o "$out/e"
sed '5s/,[^,]*$/,nan/' "$src/data/calibration_log_redundant.csv" > "$out/nan.csv"
expect2 "missing reading" "line 5" solve -c "$cfg" -s "$plan" -l "$out/nan.csv" -o "$out/e"
expect2 "no subcommand" "subcommand" -c "$cfg"
echo "calibrate smoke: ok"
