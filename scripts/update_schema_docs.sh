#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Regenerates every text made from the input files' schemas, after a key, range or doc changed:
# the three reference tables of docs/configuration.md (config, panda, sweep), test/fuzz/config.dict and the key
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

# docs/configuration.md: the text between <!-- schema:W begin --> and <!-- schema:W end --> for each table.
doc=docs/configuration.md
cp "$src/$doc" "$tmp/doc.md"
for w in config panda sweep; do
  "$exe" --print-schema "$w" > "$tmp/$w.md"
  begin="<!-- schema:$w begin -->"
  end="<!-- schema:$w end -->"
  grep -qxF "$begin" "$tmp/doc.md" && grep -qxF "$end" "$tmp/doc.md" \
    || { echo "update_schema_docs: $doc has no markers $begin ... $end" >&2; exit 1; }
  awk -v b="$begin" -v e="$end" -v table="$tmp/$w.md" '
    $0 == b { print; while ((getline line < table) > 0) print line; skip = 1; next }
    $0 == e { skip = 0 }
    !skip { print }' "$tmp/doc.md" > "$tmp/doc.new"
  mv "$tmp/doc.new" "$tmp/doc.md"
done
"$exe" --print-schema dict > "$tmp/config.dict"
"$exe" --print-schema yaml -c "$src/config/paper.yaml" > "$tmp/paper.yaml"

# Every file written whole first, then moved into place.
mv "$tmp/doc.md" "$src/$doc"
mv "$tmp/config.dict" "$src/test/fuzz/config.dict"
mv "$tmp/paper.yaml" "$src/config/paper.yaml"
echo "update_schema_docs: $doc, test/fuzz/config.dict and config/paper.yaml regenerated in $src"
