#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Mutation testing of the case-study runner, the simulated sensors, the kinematic plant, the CSV
# writer, the renderer and the sweeps' provenance, integrity and sweep-file checks. Not in CI: it rebuilds and reruns test binaries once
# per mutant (~1-3 min each on 2 cores).
#
#   scripts/mutants.sh                 # every mutant
#   scripts/mutants.sh 'noise|latency' # only the mutants whose name matches this extended regex
#   MUTANTS_DIR=/tmp/m JOBS=2 scripts/mutants.sh
#
# The working tree (with its uncommitted changes) is copied to a temporary directory (a fresh
# copy and build directory at every invocation) and built there once; each mutant is one sed expression on one source file, applied to the copy alone,
# then the test binaries that cover that file are rebuilt and run whole. A mutant is killed when
# a test that passes on the unmutated copy fails (or a binary crashes, times out or does not
# build); it survives otherwise. The tree under test is never modified.
set -euo pipefail
# The whole script is one { ... } group, read by bash before it runs: editing this file during a
# run (an hour for the whole list) cannot change the running one.
{

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="${MUTANTS_DIR:-$(mktemp -d /tmp/vpprox-mutants.XXXXXX)}"
jobs="${JOBS:-2}"
only="${1:-}"
src="$work/src"
build="$work/build"
logs="$work/logs"
# A fresh copy and build every time: cp -a keeps the sources' times, which can be older than the
# objects of a previous run, and make would then reuse stale objects.
rm -rf "$src" "$build" "$logs"
mkdir -p "$src" "$logs"

# ---- the mutants: name, file, test targets, sed expression ----------------------------------------
names=() files=() targets=() exprs=()
mutant() { names+=("$1"); files+=("$2"); targets+=("$3"); exprs+=("$4"); }

CS="test_casestudy_runner test_casestudy_runner_values test_casestudy_closed_loop"
LOOP=src/casestudy/vpClosedLoop.cpp
SENS=src/sim/vpSimProximitySensors.cpp
KIN=src/sim/vpSimKinematicEndEffector.cpp

# Convergence rule and time to converge (issue 14 "A bug" and "No test produces converged").
mutant start-converged-ttc   $LOOP "$CS" 's/lastAbove = t - cfg\.control\.period_s;/lastAbove = -1.0;/'
mutant rule-last-sample-only $LOOP "$CS" 's/const bool held = res\.steps > 0 \&\& I\.heldBelow(res\.tEnd);/const bool held = res.steps > 0 \&\& I.lastAbove < res.tEnd;/'
mutant ttc-last-above        $LOOP "$CS" 's/res\.timeToConverge = I\.lastAbove + I\.cfg\.control\.period_s;/res.timeToConverge = I.lastAbove;/'
mutant end-on-conv-no-hold   $LOOP "$CS" 's/if (cfg\.stop\.end_on_convergence \&\& heldBelow(t)) return false;/if (cfg.stop.end_on_convergence \&\& t - lastAbove >= 1e-9) return false;/'
mutant hold-one-period-short $LOOP "$CS" 's/return t - lastAbove >= cfg\.stop\.convergence_hold_s + cfg\.control\.period_s - 1e-9;/return t - lastAbove >= cfg.stop.convergence_hold_s - 1e-9;/'
# The logged criterion (issue 14: "computed from the estimated model ... case IV's 0.0124 becomes 1").
mutant criterion-estimated   $LOOP "$CS" 's/vpProximityStability::evaluate(trueArray, deltaTrue, nT, task, stab)/vpProximityStability::evaluate(estArray, delta, nHat, task, stab)/'
mutant criterion-measured    $LOOP "$CS" 's/vpProximityStability::evaluate(trueArray, deltaTrue, nT, task, stab)/vpProximityStability::evaluate(trueArray, delta, nT, task, stab)/'
mutant criterion-est-normal  $LOOP "$CS" 's/vpProximityStability::evaluate(trueArray, deltaTrue, nT, task, stab)/vpProximityStability::evaluate(trueArray, deltaTrue, nHat, task, stab)/'
mutant lambda-0.79           $LOOP "$CS" 's/I\.task\.setLambda(cfg\.control\.lambda);/I.task.setLambda(cfg.control.lambda * 0.9875);/'
# Pose columns (p_*, tu_* against the forward kinematics of q_*).
mutant pose-columns          $LOOP "$CS" 's/row\[c++\] = fMe\[i\]\[3\];/row[c++] = fMe[3][i];/'
mutant tu-stale              $LOOP "$CS" 's/^\(\s*\)tu\.buildFrom(fMe);/\1if (k == 0) tu.buildFrom(fMe);/'
# Printed numbers (shortest exact form).
mutant csv-9-digits          src/casestudy/vpCsvLog.cpp "$CS" 's/std::to_chars(p, m_line\.data() + m_line\.size() - 1, x)/std::to_chars(p, m_line.data() + m_line.size() - 1, x, std::chars_format::general, 9)/'
# Latency and sampling in the loop.
mutant latency-e0-row-zero   $LOOP "$CS" 's/if (res\.steps == 1) {/if (k == 0) {/'
mutant latency-truth-delayed $LOOP "$CS" 's/const bool scanIsNow = std::fabs(scan->sampleTime - plant->time()) < 1e-9;/const bool scanIsNow = true;/'
mutant latency-grid-strict   $SENS "test_sim_sensors $CS" 's/m_queue\.front()\.sampleTime <= t - m_params\.latency + kTimeEps/m_queue.front().sampleTime < t - m_params.latency - kTimeEps/'
mutant latency-ignored       $SENS "test_sim_sensors $CS" 's/m_queue\.front()\.sampleTime <= t - m_params\.latency + kTimeEps/m_queue.front().sampleTime <= t + kTimeEps/'
mutant sampling-grid-late    $SENS "test_sim_sensors $CS" 's/due = !m_lastSample || t >= m_nextDue - kTimeEps;/due = !m_lastSample || t > m_nextDue + kTimeEps;/'
# (Commanding the held twist v instead of a stop during the latency hold is an equivalent mutant:
# v is still zero then.) The hold one physics step short: the plant's clock drifts from t = k T.
mutant latency-hold-short    $LOOP "$CS" 's/plant->run(nullptr, physicsPerControl, false);/plant->run(nullptr, physicsPerControl - 1, false);/'
# Noise model.
mutant noise-shared-draw     $SENS "test_sim_sensors $CS" 's/const double draw = (rng && a > 0\.0) ? noise(\*rng) : 0\.0;/static thread_local double shared = 0.0; if (i == 0) shared = (rng \&\& a > 0.0) ? noise(*rng) : 0.0; const double draw = shared;/'
mutant noise-gaussian        $SENS "test_sim_sensors $CS" 's/std::uniform_real_distribution<double> noise(-a, a);/std::normal_distribution<double> noise(0.0, a \/ 1.7320508075688772);/'
mutant noise-triangular      $SENS "test_sim_sensors $CS" 's/const double draw = (rng && a > 0\.0) ? noise(\*rng) : 0\.0;/const double draw = (rng \&\& a > 0.0) ? 0.5 * (noise(*rng) + noise(*rng)) : 0.0;/'
# Stop paths.
mutant not-facing-singular   $LOOP "$CS" 's/code == vpProximityException::sensorNotFacing  ? vpRunStatus::TargetLost/code == vpProximityException::sensorNotFacing  ? vpRunStatus::Singular/'
mutant out-of-range-ignored  $SENS "test_sim_sensors $CS" 's/} else if (\*s > m_params\.maxRange) {/} else if (*s > 10.0 * m_params.maxRange) {/'
mutant nonfinite-as-singular $LOOP "$CS" 's/^\(\s*\): vpRunStatus::NonFinite;$/\1: vpRunStatus::Singular;/'
mutant kin-pose-check-off    src/casestudy/vpCasePlant.cpp "$CS" 's/if (checkFaults \&\& !finitePose())/if (false \&\& !finitePose())/'
# (Removing the check that a logged row is finite is an equivalent mutant: every column is checked
# before it is logged; docs/mutants.md says where.)
mutant divergence-no-floor   $LOOP "$CS" 's/std::max(res\.initialErrorTrue, 1e-3)/res.initialErrorTrue/'
mutant divergence-floor-1cm  $LOOP "$CS" 's/std::max(res\.initialErrorTrue, 1e-3)/std::max(res.initialErrorTrue, 1e-2)/'
mutant interaction-ignored   $LOOP "$CS" 's/cfg\.control\.interaction == vpCaseInteraction::desired ? vpServoProximity::DESIRED/false ? vpServoProximity::DESIRED/'
# The kinematic plant.
mutant kin-euler-step        $KIN "test_sim_kinematic $CS" 's/m_stepM = vpExponentialMap::direct(v, m_dt);/m_stepM.eye(); m_stepM[0][1] = -v[5] * m_dt; m_stepM[0][2] = v[4] * m_dt; m_stepM[1][0] = v[5] * m_dt; m_stepM[1][2] = -v[3] * m_dt; m_stepM[2][0] = -v[4] * m_dt; m_stepM[2][1] = v[3] * m_dt; for (int r = 0; r < 3; ++r) m_stepM[r][3] = v[r] * m_dt;/'
mutant kin-twist-in-base     $KIN "test_sim_kinematic $CS" 's/x += m_fMe\[r\]\[k\] \* m_stepM\[k\]\[c\];/x += m_stepM[r][k] * m_fMe[k][c];/'
mutant kin-board-axes-swap   $KIN "test_sim_kinematic $CS" 's/std::fabs(x) > 0\.5 \* m_w || std::fabs(y) > 0\.5 \* m_h/std::fabs(x) > 0.5 * m_h || std::fabs(y) > 0.5 * m_w/'
mutant kin-behind-origin     $KIN "test_sim_kinematic $CS" 's/if (!(s >= 0\.0 \&\& s <= length))/if (!(s <= length))/'
mutant kin-body-mount        $KIN "test_sim_kinematic $CS" 's/{ m_eMfl = flMe\.inverse(); }/{ m_eMfl = flMe; }/'
# The final snapshot (test_app): the initial scene kept, only the time stamp updated.
mutant snapshot-final-stale  $LOOP "test_casestudy_app" '/I\.plant->sensors()\.output(I\.plant->time());/{n;s/I\.snapshot();/I.snap.time = I.plant->time();/}'
# The renderer: capsules drawn too thick at one end; everything drawn 6 px right of its projection.
mutant render-radius         src/sim/vpSceneRenderer.cpp "test_renderer" 's/pr\.ra = m_focal \* c\.radius \/ cA\[2\];/pr.ra = 1.5 * m_focal * c.radius \/ cA[2];/'
mutant render-shift          src/sim/vpSceneRenderer.cpp "test_renderer" 's/return cv::Point2d(0\.5 \* vp\.width + m_focal \* c\[0\] \/ c\[2\],/return cv::Point2d(6.0 + 0.5 * vp.width + m_focal * c[0] \/ c[2],/'
# A symbolic link at a PNG's or a video's name (planted before, or while the video is written)
# followed instead of refused (test_renderer).
mutant png-link-followed     src/sim/vpSceneRenderer.cpp "test_renderer" '/bool vpSceneRenderer::writePng/,/^}/s/const std::string refused = refusedTarget(path);/const std::string refused;/'
mutant video-link-planted-followed src/sim/vpSceneRenderer.cpp "test_renderer" '/bool vpSceneVideoWriter::finish/,/^}/s/const std::string refused = refusedTarget(path);/const std::string refused;/'
# The servo law (test_proximity_servo's OutputIsTheLawOrTheRightException): the classical law's
# velocity through the generalized inverse (not minimum-norm).
mutant classical-uses-lminus src/proximity/vpServoProximity.cpp "test_proximity_servo" 's/m_usedPlus = m_law == CLASSICAL_PSEUDO_INVERSE;/m_usedPlus = false;/'
# The configuration loader (test_casestudy_config): an override applied even when refused.
# Sweeps you can trust (test_sweep, which rebuilds vpprox_sweep; test_input_schema for the shared
# YAML reader). The survivors of the last mutation run first, then the checks they motivated.
SWF=src/casestudy/vpSweepFile.cpp
SWR=src/casestudy/vpSweepRows.cpp
SW=src/casestudy/vpSweep.cpp
SWA=apps/vpprox_sweep.cpp
mutant sweep-key-linked-to-itself $SWF "test_sweep" 's/std::string owner = std::count(keys\.begin(), keys\.end(), keys\[k\]) > 1 ? w\.path : "";/std::string owner;/'
mutant sweep-torn-line-kept       $SW  "test_sweep" 's/if (I\.exists \&\& (fresh || js\.complete < js\.size)) {/if (I.exists \&\& fresh) {/'
mutant sweep-merge-order-unchecked $SWR "test_sweep" 's/^    if (run != expect)$/    if (false)/'
mutant sweep-predicted-either-pose $SW "test_sweep" 's/((\*pi > 0 \&\& \*pd > 0) ? 0 : 1)/((*pi > 0 || *pd > 0) ? 0 : 1)/'
mutant sweep-shard-merged-twice   $SWA "test_sweep" 's/if (!seen\[info\.k - 1\]\.empty())/if (false)/'
mutant sweep-checksum-unchecked   $SWR "test_sweep" 's/if (rowCheck(fingerprint, row) != check)/if (false)/'
mutant sweep-duplicate-run-kept   $SWR "test_sweep" 's/if (lineOf\[run\])/if (false)/'
mutant sweep-robot-not-hashed     $SW  "test_sweep" 's/hash = sha256Hex(readTextFile(vpPackagePath(f)));/hash = sha256Hex(f);/'
mutant sweep-fingerprint-no-sets  $SW  "test_sweep" 's/for (const auto \&kv : p\.sets) all += /for (const auto \&kv : std::vector<std::pair<std::string, std::string>>{}) all += /'
mutant sweep-ends-only-checked    $SWF "test_sweep" 's/check(axis\.values\[i\], ar\.quoted\[i\], ar\.nodes\[i\], indexPath(ar\.path + "\.values", i));/if (i == 0 || i + 1 == axis.values.size()) check(axis.values[i], ar.quoted[i], ar.nodes[i], indexPath(ar.path + ".values", i));/'
mutant sweep-quoted-as-number     $SWF "test_sweep" 's/check(axis\.values\[i\], ar\.quoted\[i\],/check(axis.values[i], false,/'
mutant sweep-set-on-axis-ok       $SWF "test_sweep" 's/      if (kv\.first == k)$/      if (false)/'
# (The sweep's own "time to converge only if converged" is equivalent once the loop's holds.)
mutant ttc-not-converged          $LOOP "test_casestudy_app" 's/if (res\.status == vpRunStatus::Converged \&\& res\.steps > 0 \&\& I\.lastAbove < res\.tEnd)/if (res.steps > 0 \&\& I.lastAbove < res.tEnd)/'
mutant sweep-shard-n-unbounded    $SWR "test_sweep" 's/if (!ok || k < 1 || k > n || n > kMaxShards)/if (!ok || k < 1 || k > n)/'
mutant sweep-shard-csv-any-file   $SWA "test_sweep" 's/if (!fs::is_regular_file(st))$/if (false)/'
# A result's fsync or close left unchecked (test_output_safety's LD_PRELOAD shim returns EIO).
mutant result-close-unchecked     src/casestudy/vpOutputFile.cpp "test_output_safety" 's/^    if (::close(fd) != 0) fail("close", errno);$/    (void)::close(fd);/'
mutant result-fsync-unchecked     src/casestudy/vpOutputFile.cpp "test_output_safety" 's/if (::fsync(m_fd) != 0) fail("fsync", errno);/(void)::fsync(m_fd);/'
mutant yaml-second-document-ok    src/common/vpYamlSchema.h "test_input_schema test_sweep" 's/^  if (second > 0)$/  if (false)/'
mutant yaml-str-tag-a-number      src/common/vpYamlSchema.h "test_input_schema test_sweep" 's/(n\.Tag() == "!" || n\.Tag() == "tag:yaml\.org,2002:str")/n.Tag() == "!"/'
mutant yaml-fifo-waited-on        src/common/vpYamlSchema.h "test_input_schema test_sweep" 's/if (S_ISFIFO(st\.st_mode) || S_ISSOCK(st\.st_mode))/if (false)/'

# The predicted criterion (vpPredictCase: test_casestudy_prediction, against the paper's equations
# written out in the test) and the redundant plane fit (test_proximity_plane_estimator, against the
# total-least-squares plane computed in the test).
PRED=src/casestudy/vpCasePrediction.cpp
mutant pred-truth-estimated  $PRED "test_casestudy_prediction" 's/const vpProximityModel truth{trueArray, delta, n};/const vpProximityModel truth{estArray, delta, n};/'
mutant pred-initial-R-n      $PRED "test_casestudy_prediction" 's/const vpColVector n0 = R\.t() \* vpColVector/const vpColVector n0 = R * vpColVector/'
mutant pred-desired-at-initial $PRED "test_casestudy_prediction" 's/const vpPlane plane = vpCasePosePlane(cfg, pose);/const vpPlane plane = vpCasePosePlane(cfg, vpCasePose::initial);/'
mutant pred-interaction-ignored $PRED "test_casestudy_prediction" 's/cfg\.control\.interaction == vpCaseInteraction::desired ? \&deltaStar : nullptr/nullptr/'
mutant fit-first-three-hits  src/proximity/vpProximityPlaneEstimator.cpp "test_proximity_plane_estimator" 's/^\(\s*\)n = tlsNormal(Q);/\1n = (Q.col(1) - Q.col(0)).cross(Q.col(2) - Q.col(0)).normalized();/'
# The joint-space command (test_casestudy_joint_space: the logged twist and criterion recomputed from
# the paper's model): the criterion of the twist law's inverse L^+ instead of the joint-space law's
# W J^+; the logged twist eJe q_dot without its angular part.
mutant joint-criterion-twist-inverse $LOOP "test_casestudy_joint_space" 's/jointSpace ? vpProximityStability::evaluate(trueArray, deltaTrue, nT, task\.getCartesianInverse(), stab)/false ? vpProximityStability::evaluate(trueArray, deltaTrue, nT, task.getCartesianInverse(), stab)/'
mutant joint-twist-no-angular      $LOOP "test_casestudy_joint_space" 's/for (unsigned int r = 0; r < 6; ++r) {/for (unsigned int r = 0; r < 3; ++r) {/'

# ---- the copy and its baseline --------------------------------------------------------------
echo "mutants: copying $root to $src"
for entry in "$root"/* "$root"/.[!.]*; do
  base="$(basename "$entry")"
  case "$base" in build* | .git | results* | .library) continue ;; esac
  [ -e "$entry" ] || continue
  cp -a "$entry" "$src/"
done

# Only the selected mutants' test targets are built and run for the baseline.
selected=()
for i in "${!names[@]}"; do
  if [ -z "$only" ] || [[ "${names[$i]}" =~ $only ]]; then selected+=("$i"); fi
done
[ ${#selected[@]} -gt 0 ] || { echo "mutants: no mutant name matches '$only'" >&2; exit 2; }
all_targets=$(for i in "${selected[@]}"; do echo "${targets[$i]}"; done | tr ' ' '\n' | sed '/^$/d' | sort -u | tr '\n' ' ')
echo "mutants: configuring and building the baseline ($all_targets)"
cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DVPPROX_BUILD_BENCH=OFF > "$logs/configure.log" 2>&1
# shellcheck disable=SC2086
cmake --build "$build" -j "$jobs" --target $all_targets > "$logs/baseline-build.log" 2>&1

binary() { find "$build/test" -type f -name "$1" -perm -u+x | head -n 1; }

# Runs target $1, writes the names of its failed tests to $2; returns the binary's exit code.
run_target() {
  local bin
  bin="$(binary "$1")"
  [ -n "$bin" ] || { echo "no binary for $1" >&2; return 99; }
  local out="$2.out" rc=0
  (cd "$build" && timeout 900 "$bin" > "$out" 2>&1) || rc=$?
  grep -E '^\[  FAILED  \] [A-Za-z0-9_/]+\.[A-Za-z0-9_/]+' "$out" | sed -E 's/^\[  FAILED  \] ([^ ,]+).*/\1/' | sort -u > "$2" || true
  return $rc
}

declare -A base_rc
for t in $all_targets; do
  rc=0
  run_target "$t" "$logs/baseline-$t.failed" || rc=$?
  base_rc[$t]=$rc
  if [ -s "$logs/baseline-$t.failed" ]; then
    echo "mutants: baseline $t fails (kept as known failures): $(tr '\n' ' ' < "$logs/baseline-$t.failed")"
  fi
done

# ---- one mutant at a time -------------------------------------------------------------------
killed=() survived=() notapplied=()
for i in "${selected[@]}"; do
  name="${names[$i]}" file="${files[$i]}" expr="${exprs[$i]}"
  orig="$logs/$name.orig"
  cp "$src/$file" "$orig"
  sed -i -e "$expr" "$src/$file"
  if cmp -s "$orig" "$src/$file"; then
    echo "mutant $name: NOT APPLIED (the pattern is not in $file)"
    notapplied+=("$name")
    continue
  fi
  diff -u "$orig" "$src/$file" > "$logs/$name.diff" || true
  verdict="survived" why=""
  # shellcheck disable=SC2086
  if ! cmake --build "$build" -j "$jobs" --target ${targets[$i]} > "$logs/$name-build.log" 2>&1; then
    verdict="killed" why="does not build"
  else
    for t in ${targets[$i]}; do
      rc=0
      run_target "$t" "$logs/$name-$t.failed" || rc=$?
      new="$(comm -13 "$logs/baseline-$t.failed" "$logs/$name-$t.failed" | tr '\n' ' ')"
      if [ -n "$new" ]; then
        verdict="killed" why="$why $t: $new"
      elif [ "$rc" -ne 0 ] && [ ! -s "$logs/$name-$t.failed" ]; then
        verdict="killed" why="$why $t: exit $rc (crash or timeout)"
      fi
    done
  fi
  cp "$orig" "$src/$file"
  touch "$src/$file"
  echo "mutant $name: $verdict${why:+ by$why}"
  if [ "$verdict" = killed ]; then killed+=("$name"); else survived+=("$name"); fi
done

# Rebuild the unmutated copy (leaves $work consistent for a rerun).
# shellcheck disable=SC2086
cmake --build "$build" -j "$jobs" --target $all_targets > "$logs/final-build.log" 2>&1 || true

echo
echo "mutants: ${#killed[@]} killed, ${#survived[@]} survived, ${#notapplied[@]} not applied (logs in $logs)"
[ ${#survived[@]} -eq 0 ] || echo "survivors: ${survived[*]}"
# A sed expression that no longer changes its file (the code moved on) is an error, not a pass.
[ ${#notapplied[@]} -eq 0 ] || { echo "not applied: ${notapplied[*]}"; exit 1; }
exit 0
}
