#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Regenerates every text made from the input files' schemas, after a key, range or doc changed:
# the README's three reference tables (config, panda, sweep), test/fuzz/config.dict and the key
# comment blocks of config/paper.yaml. test_input_schema fails until this has been run.
#   scripts/update_schema_docs.sh [build-dir] [source-dir]    # defaults: build, the repository
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
src="${2:-$root}"
exe="$build/apps/vpprox_case"
[ -x "$exe" ] || { echo "update_schema_docs: $exe not found (build first: scripts/test.sh)" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# README.md: the text between <!-- schema:W begin --> and <!-- schema:W end --> for each table.
cp "$src/README.md" "$tmp/README.md"
for w in config panda sweep; do
  "$exe" --print-schema "$w" > "$tmp/$w.md"
  begin="<!-- schema:$w begin -->"
  end="<!-- schema:$w end -->"
  grep -qxF "$begin" "$tmp/README.md" && grep -qxF "$end" "$tmp/README.md" \
    || { echo "update_schema_docs: README.md has no markers $begin ... $end" >&2; exit 1; }
  awk -v b="$begin" -v e="$end" -v table="$tmp/$w.md" '
    $0 == b { print; while ((getline line < table) > 0) print line; skip = 1; next }
    $0 == e { skip = 0 }
    !skip { print }' "$tmp/README.md" > "$tmp/README.new"
  mv "$tmp/README.new" "$tmp/README.md"
done
"$exe" --print-schema dict > "$tmp/config.dict"
"$exe" --print-schema yaml -c "$src/config/paper.yaml" > "$tmp/paper.yaml"

# Every file written whole first, then moved into place.
mv "$tmp/README.md" "$src/README.md"
mv "$tmp/config.dict" "$src/test/fuzz/config.dict"
mv "$tmp/paper.yaml" "$src/config/paper.yaml"
echo "update_schema_docs: README.md, test/fuzz/config.dict and config/paper.yaml regenerated in $src"
