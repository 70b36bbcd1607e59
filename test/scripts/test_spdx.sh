#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Every source file of the project carries the SPDX line of the LICENSE (GPL-2.0-or-later) in its
# first three lines: C++ sources and headers, CMake files, scripts. Lists the files that do not.
#   test_spdx.sh <source dir>
set -euo pipefail
src="${1:?usage: test_spdx.sh <source dir>}"
cd "$src"
if git rev-parse --is-inside-work-tree > /dev/null 2>&1; then
  list() { git ls-files; }
else  # a source tree without git (an unpacked archive)
  list() { find . -path ./build\* -prune -o -type f -print | sed 's|^\./||'; }
fi
missing=0
checked=0
while IFS= read -r f; do
  case "$f" in
    test/fuzz/corpus/*|results/*) continue ;;
    *.cpp|*.h|*.h.in|*.py|*.sh|*.cmake|*.cmake.in|*.sbatch|*/Doxyfile.in|CMakeLists.txt|*/CMakeLists.txt|.ci/run) ;;
    *) continue ;;
  esac
  checked=$((checked + 1))
  if ! head -n 3 "$f" | grep -q "SPDX-License-Identifier: GPL-2.0-or-later"; then
    echo "test_spdx: no SPDX line in the first 3 lines of $f"
    missing=$((missing + 1))
  fi
done < <(list)
echo "test_spdx: $checked files checked, $missing without the SPDX line"
[ "$checked" -gt 100 ] || { echo "test_spdx: too few files found ($checked): wrong source dir?"; exit 1; }
[ "$missing" -eq 0 ]
