#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Benchmarks of issue 7: builds in Release, runs vpprox_bench (control step vs vpServo, the closed
# loop against a bare Bullet step, real-time factor), prints the real-time factor of case I (issue
# 20) and times the 16-run suite with 1 and 2 jobs.
#   scripts/bench.sh                     # everything, build in build-bench/, results in results/
#   BUILD_DIR=... REPS=5 scripts/bench.sh
#   BENCH_FILTER='BM_ControlStep' scripts/bench.sh   # only some benchmarks (suite timing still runs)
#   SKIP_SUITE=1 scripts/bench.sh        # no suite timing
#   SKIP_PEER=1 scripts/bench.sh         # no MuJoCo peer (issue 20; needs libmujoco-dev)
#   SKIP_DOMAIN=1 scripts/bench.sh       # no vpprox_domain timing (64^3 sampled domain + one certificate)
# Ratios are computed inside vpprox_bench from measurements of the same run (median of REPS
# repetitions, benchmarks interleaved at random), which is what counts on a shared machine.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
BUILD_DIR="${BUILD_DIR:-$root/build-bench}"
RESULTS="${RESULTS:-$root/results}"
REPS="${REPS:-5}"
JOBS="${JOBS:-$(nproc)}"
mkdir -p "$RESULTS"

cmake -S "$root" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DVPPROX_BUILD_BENCH=ON > "$BUILD_DIR.configure.log" 2>&1 ||
  { cat "$BUILD_DIR.configure.log"; exit 1; }
cmake --build "$BUILD_DIR" -j "$JOBS" --target vpprox_bench
have_case=0
if [ "${SKIP_SUITE:-0}" != 1 ]; then
  if cmake --build "$BUILD_DIR" -j "$JOBS" --target vpprox_case > "$BUILD_DIR.case-build.log" 2>&1; then
    have_case=1
  else
    echo "bench: vpprox_case does not build (see $BUILD_DIR.case-build.log); the suite timing is skipped"
  fi
fi

echo "== machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1), $(date -u +%Y-%m-%dT%H:%M:%SZ)"
echo "== load average: $(cut -d' ' -f1-3 /proc/loadavg)"
bench_args=(--benchmark_repetitions="$REPS" --benchmark_enable_random_interleaving=true
            --benchmark_report_aggregates_only=false --benchmark_out="$RESULTS/bench.json" --benchmark_out_format=json)
[ -n "${BENCH_FILTER:-}" ] && bench_args+=(--benchmark_filter="$BENCH_FILTER")
"$BUILD_DIR/bench/vpprox_bench" "${bench_args[@]}" --benchmark_color=false | tee "$RESULTS/bench.txt"

# Real-time factor of case I (issue 20): the real runner on config/paper.yaml case 1 (minimal array,
# classical law, 10 s simulated, CSV to /dev/null), one core: simulated s per wall-clock s, median of
# the repetitions of BM_RunCase/case:1 (measured again on its own when BENCH_FILTER left it out).
rtf_json="$RESULTS/bench.json"
if ! grep -q '"BM_RunCase/case:1/iterations:2"' "$rtf_json" 2> /dev/null; then
  rtf_json="$RESULTS/bench_rtf.json"
  "$BUILD_DIR/bench/vpprox_bench" --benchmark_filter='BM_RunCase/case:1/' --benchmark_repetitions="$REPS" \
    --benchmark_out="$rtf_json" --benchmark_out_format=json > /dev/null
fi
/usr/bin/python3 - "$rtf_json" <<'PY' | tee -a "$RESULTS/bench.txt"
import json, statistics, sys
runs = [b for b in json.load(open(sys.argv[1]))["benchmarks"]
        if b.get("run_name") == "BM_RunCase/case:1/iterations:2" and b.get("run_type") == "iteration"]
if not runs:
    print("real-time factor, case I: BM_RunCase/case:1 did not run")
    sys.exit(0)
scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
sim = runs[0]["simulated_s"]
wall = statistics.median(b["real_time"] * scale[b["time_unit"]] for b in runs)
cpu = statistics.median(b["cpu_time"] * scale[b["time_unit"]] for b in runs)
# The target is judged on CPU time, the work of one core; the wall clock equals it only when no
# other process shares the core (on this shared VM it often does).
print("real-time factor, case I (runCase, config/paper.yaml case 1, %.2f s simulated, one core, median of %d): "
      "%.1f (CPU time), %.1f (wall clock)  target >= 100 (CPU time): %s" % (sim, len(runs), sim / cpu, sim / wall,
                                                                          "met" if sim / cpu >= 100 else "MISSED"))
PY

if [ "${SKIP_SUITE:-0}" != 1 ]; then
  if [ "$have_case" = 1 ] && [ -x "$BUILD_DIR/apps/vpprox_case" ]; then
    declare -A wall cpu
    TIMEFORMAT='%R %U %S'
    for j in 1 2; do
      out="/tmp/bench_results_j$j"
      rm -rf "$out"
      t=$( { time "$BUILD_DIR/apps/vpprox_case" --all --quiet -j "$j" -o "$out" > /dev/null; } 2>&1 | tail -1 )
      read -r r u sy <<< "$t"
      wall[$j]=$r
      cpu[$j]=$(echo "$u + $sy" | bc -l)
      # simulated seconds: sum of t_end_s over the runs of summary.csv
      sim=$(awk -F, 'NR==1{for(i=1;i<=NF;i++) if($i=="t_end_s") c=i; next} {s+=$c} END{print s+0}' "$out/summary.csv")
      printf "suite (16 runs), -j %d: %.2f s wall, %.2f s CPU, %.1f s simulated: %.1f simulated s per wall s, %.1f per CPU s\n" \
        "$j" "${wall[$j]}" "${cpu[$j]}" "$sim" "$(echo "$sim / ${wall[$j]}" | bc -l)" "$(echo "$sim / ${cpu[$j]}" | bc -l)" |
        tee -a "$RESULTS/bench.txt"
    done
    printf "suite speedup -j 2 vs -j 1: %.2f (wall); load average now %s\n" "$(echo "${wall[1]} / ${wall[2]}" | bc -l)" \
      "$(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$RESULTS/bench.txt"
  else
    echo "suite: apps/vpprox_case is not built yet, skipped" | tee -a "$RESULTS/bench.txt"
  fi
fi
# Sweep throughput (issues 13, 18): point-runs per second (a point-run: one array, one law, the
# configuration's 10 s at 100 Hz) on the kinematic plant and on the Bullet Panda, with 1 and 2
# threads and with 1 and 2 MPI ranks; and tiny point-runs (0.02 s) under 2 ranks, where the per-point
# set-up and the coordinator dominate.
if [ "${SKIP_SWEEP:-0}" != 1 ] && cmake --build "$BUILD_DIR" -j "$JOBS" --target vpprox_sweep > "$BUILD_DIR.sweep-build.log" 2>&1; then
  sweep_exe="$BUILD_DIR/apps/vpprox_sweep"
  mpi=(mpirun --oversubscribe)
  [ "$(id -u)" = 0 ] && mpi+=(--allow-run-as-root)
  rate() {  # rate <label> <sweep file> <launcher...> -- <extra args...>: point-runs per wall s and per CPU s
    local label=$1 file=$2; shift 2
    local launcher=()
    while [ "$1" != "--" ]; do launcher+=("$1"); shift; done; shift
    local out; out=$(mktemp -d)
    local t; t=$( { TIMEFORMAT='%R %U %S'; time "${launcher[@]}" "$sweep_exe" -c "$root/config/paper.yaml" \
                    -s "$root/config/sweeps/$file" -o "$out" -q "$@" > /dev/null; } 2>&1 | tail -1 )
    local wall user sys; read -r wall user sys <<< "$t"
    local n; n=$(($(wc -l < "$out/points.csv") - 1))
    printf "sweep %-42s %5d point-runs in %6.2f s wall (%6.2f s CPU): %7.1f point-runs/s, %6.1f per CPU s\n" \
      "$label" "$n" "$wall" "$(echo "$user + $sys" | bc -l)" "$(echo "$n / $wall" | bc -l)" \
      "$(echo "$n / ($user + $sys)" | bc -l)" | tee -a "$RESULTS/bench.txt"
    rm -rf "$out"
  }
  rate "kinematic (scale.yaml), --jobs 1" scale.yaml env -- --jobs 1
  # The set-up share of a kinematic point-run: the same 1024 point-runs of scale.yaml on one
  # thread, with 0.02 s runs (3 control steps) and with the configuration's 10 s runs (1001 steps),
  # REPS times each, alternating; a short run is nearly all set-up (the point's configuration, the
  # arrays, the scene, the plant, the prediction and the reduced dynamics, the row), so the ratio
  # of the median wall times is the set-up's share of a 10 s point-run. Target: at most 10 %.
  setup_share() {
    local out; out=$(mktemp -d)
    local short=() long=() k t
    TIMEFORMAT='%R'
    for ((k = 0; k < REPS; ++k)); do
      t=$( { time "$sweep_exe" -c "$root/config/paper.yaml" -s "$root/config/sweeps/scale.yaml" -o "$out/short" -q --jobs 1 \
               --set stop.convergence_hold_s=0.01 --set control.duration_s=0.02 > /dev/null; } 2>&1 | tail -1 )
      short+=("$t")
      t=$( { time "$sweep_exe" -c "$root/config/paper.yaml" -s "$root/config/sweeps/scale.yaml" -o "$out/long" -q --jobs 1 \
               > /dev/null; } 2>&1 | tail -1 )
      long+=("$t")
    done
    local ms ml; ms=$(printf '%s\n' "${short[@]}" | sort -g | awk '{a[NR]=$1} END{print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}')
    ml=$(printf '%s\n' "${long[@]}" | sort -g | awk '{a[NR]=$1} END{print (NR%2 ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2)}')
    printf "set-up share of a kinematic point-run (scale.yaml, 1024 point-runs, --jobs 1, median of %d): 0.02 s runs %.3f s / 10 s runs %.3f s wall = %.1f %%  target <= 10 %%: %s\n" \
      "$REPS" "$ms" "$ml" "$(echo "100 * $ms / $ml" | bc -l)" "$( [ "$(echo "$ms <= 0.1 * $ml" | bc -l)" = 1 ] && echo met || echo MISSED)" |
      tee -a "$RESULTS/bench.txt"
    rm -rf "$out"
  }
  setup_share
  rate "kinematic (scale.yaml), --jobs 2" scale.yaml env -- --jobs 2
  rate "bullet (theta_bullet.yaml), --jobs 1" theta_bullet.yaml env -- --jobs 1
  rate "bullet (theta_bullet.yaml), --jobs 2" theta_bullet.yaml env -- --jobs 2
  if command -v mpirun > /dev/null; then
    rate "kinematic, mpirun -np 1 --jobs 1" scale.yaml "${mpi[@]}" -np 1 -- --jobs 1
    rate "kinematic, mpirun -np 2 --jobs 1" scale.yaml "${mpi[@]}" -np 2 -- --jobs 1
    rate "bullet, mpirun -np 2 --jobs 1" theta_bullet.yaml "${mpi[@]}" -np 2 -- --jobs 1
    rate "coordinator (0.02 s runs), -np 2 --jobs 1" extrinsics_vs_theta.yaml "${mpi[@]}" -np 2 -- --jobs 1 --set stop.convergence_hold_s=0.01 --set control.duration_s=0.02
  fi
else
  echo "sweep: vpprox_sweep does not build or SKIP_SWEEP=1, skipped" | tee -a "$RESULTS/bench.txt"
fi
# The peer (issue 20): Bullet (ours) against MuJoCo on the same work, in one run with the
# repetitions interleaved at random; ratios and real-time factors from the medians of the JSON
# (wall time and CPU time: on a loaded machine the CPU-time ratio is the steadier one). Built only
# when libmujoco-dev is installed (scripts/setup.sh installs it). The equality checks
# (test_bench_mujoco) run first and print the velocity-tracking errors of both engines.
if [ "${SKIP_PEER:-0}" != 1 ] && cmake --build "$BUILD_DIR" -j "$JOBS" --target vpprox_bench_peer test_bench_mujoco > "$BUILD_DIR.peer-build.log" 2>&1; then
  echo "== peer: MuJoCo $(dpkg-query -W -f='${Version}' libmujoco-dev 2>/dev/null), load average $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$RESULTS/bench.txt"
  "$BUILD_DIR/bench/test_bench_mujoco" --gtest_color=no > "$RESULTS/bench_peer_checks.txt" 2>&1 ||
    { cat "$RESULTS/bench_peer_checks.txt"; echo "peer: the equality checks fail, no timing"; exit 1; }
  grep -E "^(FK|rangefinders|case I|velocity tracking|MuJoCo constant)" "$RESULTS/bench_peer_checks.txt" | sed 's/^/peer check: /' | tee -a "$RESULTS/bench.txt"
  "$BUILD_DIR/bench/vpprox_bench_peer" --benchmark_repetitions="$REPS" --benchmark_enable_random_interleaving=true \
    --benchmark_report_aggregates_only=false --benchmark_out="$RESULTS/bench_peer.json" --benchmark_out_format=json \
    --benchmark_color=false | tee "$RESULTS/bench_peer.txt"
  /usr/bin/python3 - "$RESULTS/bench_peer.json" <<'PY' | tee -a "$RESULTS/bench.txt"
import json, statistics, sys
runs = {}
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    if b.get("run_type") != "iteration" or b.get("error_occurred"):
        continue
    name = b["run_name"].split("/")[0]
    scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
    r = runs.setdefault(name, {"real": [], "cpu": [], "sim": b.get("simulated_s", 0.0)})
    r["real"].append(b["real_time"] * scale)
    r["cpu"].append(b["cpu_time"] * scale)
med = {n: {k: statistics.median(v) for k, v in r.items() if k != "sim"} for n, r in runs.items()}
def ratio(label, ours, peer):
    if ours in med and peer in med:
        o, p = med[ours], med[peer]
        print("ratio %-44s Bullet/MuJoCo %5.2f wall, %5.2f CPU  (%.3g vs %.3g us wall, %.3g vs %.3g us CPU)"
              % (label, o["real"] / p["real"], o["cpu"] / p["cpu"], 1e6 * o["real"], 1e6 * p["real"], 1e6 * o["cpu"], 1e6 * p["cpu"]))
ratio("arm step (bare Bullet world)", "BM_ArmStep_BulletBare", "BM_ArmStep_MuJoCo")
ratio("arm step (vpRobotPandaSim)", "BM_ArmStep_BulletSim", "BM_ArmStep_MuJoCo")
ratio("step with the sensors read", "BM_SensorStep_BulletSim", "BM_SensorStep_MuJoCo")
ratio("case I run, 10 s (set-up included)", "BM_RunCaseI_Bullet", "BM_RunCaseI_MuJoCo")
ratio("case I set-up (20-step run)", "BM_RunCaseISetup_Bullet", "BM_RunCaseISetup_MuJoCo")
steps, setupSteps = 10010, 20
loop = {}
for e in ("Bullet", "MuJoCo"):
    run, setup = "BM_RunCaseI_" + e, "BM_RunCaseISetup_" + e
    if run in med and setup in med:
        loop[e] = {k: (med[run][k] - med[setup][k]) / (steps - setupSteps) for k in ("real", "cpu")}
if len(loop) == 2:
    b, m = loop["Bullet"], loop["MuJoCo"]
    print("ratio %-44s Bullet/MuJoCo %5.2f wall, %5.2f CPU  (%.3g vs %.3g us wall, %.3g vs %.3g us CPU)"
          % ("case I loop per physics step (run - set-up)", b["real"] / m["real"], b["cpu"] / m["cpu"],
             1e6 * b["real"], 1e6 * m["real"], 1e6 * b["cpu"], 1e6 * m["cpu"]))
for e in ("Bullet", "MuJoCo"):
    n = "BM_RunCaseI_" + e
    if n in med and runs[n]["sim"] > 0:
        print("real-time factor case I %-7s %6.1f (wall), %6.1f (CPU): %.1f simulated s in %.3f s wall, %.3f s CPU"
              % (e, runs[n]["sim"] / med[n]["real"], runs[n]["sim"] / med[n]["cpu"], runs[n]["sim"], med[n]["real"], med[n]["cpu"]))
PY
else
  echo "peer: vpprox_bench_peer does not build (no libmujoco-dev?) or SKIP_PEER=1, skipped" | tee -a "$RESULTS/bench.txt"
fi
# vpprox_domain's target: a 64^3 sampled domain and one certificate within 60 s (2 cores).
if [ "${SKIP_DOMAIN:-0}" != 1 ] && cmake --build "$BUILD_DIR" -j "$JOBS" --target vpprox_domain > "$BUILD_DIR.domain-build.log" 2>&1; then
  out="$(mktemp -d)"
  t=$( { TIMEFORMAT='%R %U %S'; time "$BUILD_DIR/apps/vpprox_domain" -c "$root/config/paper.yaml" \
         -s "$root/config/domains/bench64.yaml" -o "$out" -q -j "$JOBS" > /dev/null; } 2>&1 | tail -1 )
  read -r wall user sys <<< "$t"
  printf "domain: 64^3 sampled domain + one certificate (config/domains/bench64.yaml, %s jobs): %.1f s wall, %.1f s CPU  target <= 60 s wall: %s\n" \
    "$JOBS" "$wall" "$(echo "$user + $sys" | bc -l)" "$( [ "$(echo "$wall <= 60" | bc -l)" = 1 ] && echo met || echo MISSED)" | tee -a "$RESULTS/bench.txt"
  rm -rf "$out"
else
  echo "domain: vpprox_domain does not build or SKIP_DOMAIN=1, skipped" | tee -a "$RESULTS/bench.txt"
fi
echo "== summary"
grep -E "^ratio|^overhead|^same, set-up|^set-up share|^real-time|^suite|^sweep|^peer|^domain|MISSED|met$" "$RESULTS/bench.txt" || true
echo "== full output: $RESULTS/bench.txt, JSON: $RESULTS/bench.json"
