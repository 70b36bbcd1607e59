#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# scripts/update_schema_docs.sh on a copy of the generated files: the committed files are already
# the generated ones (test_input_schema), so the script must leave them byte-identical; and it
# must rewrite a stale table and a stale comment block back to them.
set -euo pipefail
root="$1"
build="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/config" "$tmp/test/fuzz" "$tmp/docs"
cp "$root/docs/configuration.md" "$tmp/docs/"
cp "$root/config/paper.yaml" "$tmp/config/"
cp "$root/test/fuzz/config.dict" "$tmp/test/fuzz/"
"$root/scripts/update_schema_docs.sh" "$build" "$tmp" > /dev/null
cmp "$tmp/docs/configuration.md" "$root/docs/configuration.md"
cmp "$tmp/config/paper.yaml" "$root/config/paper.yaml"
cmp "$tmp/test/fuzz/config.dict" "$root/test/fuzz/config.dict"
# Stale: a range in docs/configuration.md's sweep table and one in paper.yaml's control block.
sed -i 's/| `sweep.case` | integer | an integer in \[1, 1000\]/| `sweep.case` | integer | an integer in [1, 9]/' "$tmp/docs/configuration.md"
sed -i 's/^#   lambda: number, in (0, 1000\]/#   lambda: number, in (0, 10]/' "$tmp/config/paper.yaml"
if cmp -s "$tmp/docs/configuration.md" "$root/docs/configuration.md" || cmp -s "$tmp/config/paper.yaml" "$root/config/paper.yaml"; then
  echo "test setup: the stale edits did not apply" >&2
  exit 1
fi
"$root/scripts/update_schema_docs.sh" "$build" "$tmp" > /dev/null
cmp "$tmp/docs/configuration.md" "$root/docs/configuration.md"
cmp "$tmp/config/paper.yaml" "$root/config/paper.yaml"
echo "update_schema_docs: ok"
