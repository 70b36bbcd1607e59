#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vpprox_domain end to end on config/domains/smoke.yaml (every section of a domain file: sampled
# domain, certificates of two shapes, a robust error box, a budget), then its maps; and the
# refusals a user meets first (a bad key, an empty -o), each exit 2 with nothing written.
#   test_domain_smoke.sh <vpprox_domain> <source dir>
set -euo pipefail
app="$1"
src="$2"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$app" -c "$src/config/paper.yaml" -s "$src/config/domains/smoke.yaml" -o "$out/d" -q
for f in domain.csv certificate.yaml summary.md; do
  [ -s "$out/d/$f" ] || { echo "missing $f"; exit 1; }
done
grep -q "outcome: certified" "$out/d/certificate.yaml" || { echo "no certificate"; cat "$out/d/certificate.yaml"; exit 1; }
[ "$(wc -l < "$out/d/domain.csv")" -eq 81 ] || { echo "domain.csv has $(wc -l < "$out/d/domain.csv") lines, expected 81"; exit 1; }
# no certified point may fail to converge (column 9 certified, column 6 status)
if awk -F, 'NR > 1 && $9 == 1 && $6 != "converged" { bad = 1 } END { exit !bad }' "$out/d/domain.csv"; then
  echo "a certified point does not converge"; exit 1
fi
/usr/bin/python3 "$src/scripts/plot_domain.py" "$out/d"
[ -s "$out/d/figures/minimal-new.png" ] && [ -s "$out/d/figures/minimal-new.pdf" ]
printf 'domain:\n  case: 4\n  bogus: 1\n' > "$out/bad.yaml"
set +e
"$app" -c "$src/config/paper.yaml" -s "$out/bad.yaml" -o "$out/e" -q 2> "$out/err.txt"
rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "bogus" "$out/err.txt" && [ ! -e "$out/e" ] || { echo "bad key: rc $rc"; cat "$out/err.txt"; exit 1; }
set +e
"$app" -c "$src/config/paper.yaml" -s "$src/config/domains/smoke.yaml" -o "" -q 2> /dev/null
rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "empty -o: rc $rc"; exit 1; }
echo "domain smoke: ok"
