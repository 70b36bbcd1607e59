#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Bounded libFuzzer run on the loaders of the input files: config/paper.yaml, --set lines and
# data/panda.yaml and the sweep files (issue 5.3, issue 15 item 1).
#   scripts/fuzz.sh                    # 90 s, build in build-fuzz/
#   FUZZ_SECONDS=600 scripts/fuzz.sh   # longer
#   FUZZ_BUILD_DIR=... scripts/fuzz.sh
# Configures a separate clang build with -DVPPROX_BUILD_FUZZ=ON, builds only the fuzz target
# (the loader's sources + yaml-cpp + Eigen, with -fsanitize=fuzzer,address,undefined), seeds the
# corpus with config/*.yaml and the kept inputs of test/fuzz/corpus/, and runs for FUZZ_SECONDS.
# Exits non-zero on a crash, leak or sanitizer report; the input is kept as crash-* in the
# artifacts folder (make it a regression test in test/casestudy/test_config_fuzz.cpp).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FUZZ_SECONDS="${FUZZ_SECONDS:-90}"
BUILD_DIR="${FUZZ_BUILD_DIR:-$root/build-fuzz}"
JOBS="${JOBS:-$(nproc)}"
command -v clang++ >/dev/null || { echo "fuzz: clang++ not found (scripts/setup.sh installs it)" >&2; exit 2; }

mkdir -p "$BUILD_DIR"
CC=clang CXX=clang++ cmake -S "$root" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DVPPROX_BUILD_FUZZ=ON -DVPPROX_BUILD_TESTS=ON -DVPPROX_BUILD_BENCH=OFF > "$BUILD_DIR/configure.log" 2>&1 \
  || { cat "$BUILD_DIR/configure.log" >&2; exit 1; }
cmake --build "$BUILD_DIR" --target fuzz_config -j "$JOBS"
bin="$BUILD_DIR/test/fuzz/fuzz_config"

corpus="$BUILD_DIR/fuzz-corpus"
artifacts="$BUILD_DIR/fuzz-artifacts"
mkdir -p "$corpus" "$artifacts"
cp "$root"/config/*.yaml "$corpus"/
{ printf '%%'; cat "$root/data/panda.yaml"; } > "$corpus/panda.yaml.seed"  # '%': the data file's mode
for f in "$root"/config/sweeps/*.yaml; do  # '@': the sweep files' mode
  { printf '@'; cat "$f"; } > "$corpus/sweep-$(basename "$f").seed"
done
if compgen -G "$root/test/fuzz/corpus/*" >/dev/null; then
  cp "$root"/test/fuzz/corpus/* "$corpus"/
fi

echo "fuzz: running $bin for ${FUZZ_SECONDS} s"
set +e
ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
  "$bin" -max_total_time="$FUZZ_SECONDS" -max_len=16384 -timeout=10 -rss_limit_mb=2048 \
  -dict="$root/test/fuzz/config.dict" -artifact_prefix="$artifacts/" -print_final_stats=1 "$corpus" \
  > "$BUILD_DIR/fuzz.log" 2>&1
rc=$?
set -e
tail -n 25 "$BUILD_DIR/fuzz.log"
if [ $rc -ne 0 ]; then
  echo "fuzz: FAILED (exit $rc); inputs kept in $artifacts:" >&2
  ls -l "$artifacts" >&2 || true
  exit 1
fi
echo "fuzz: no crash in ${FUZZ_SECONDS} s"
