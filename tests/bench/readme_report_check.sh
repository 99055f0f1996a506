#!/usr/bin/env bash
# The suite results block of bench/README.md is `brhpo report bench/results/learning` output
# (between its report:begin and report:end markers): `bench/learning.sh readme --check` passes
# on it, and fails, naming the command that fixes it, on a copy with one number changed.
# Usage: readme_report_check.sh BRHPO ROOT
set -u
brhpo=${1:?usage: readme_report_check.sh BRHPO ROOT}
root=${2:?usage: readme_report_check.sh BRHPO ROOT}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$root" || exit 1

# ---- the committed README
BRHPO=$brhpo bash bench/learning.sh readme --check || exit 1

# ---- a copy with one cell of the block changed is caught
awk '/^<!-- report:begin / { inside = 1 }
     inside && !done && /^\| PointMaze \| brhpo \| 5 \| 5 \|/ { sub(/\| 5 \| 5 \|/, "| 5 | 4 |"); done = 1 }
     { print }' bench/README.md > "$tmp/README.md"
cmp -s bench/README.md "$tmp/README.md" && { echo "FAIL: the self-check found no PointMaze row to change"; exit 1; }
out=$(README=$tmp/README.md BRHPO=$brhpo bash bench/learning.sh readme --check 2>&1)
[ $? = 1 ] || { echo "FAIL: a changed block passed the check: $out"; exit 1; }
grep -q "differs from \`brhpo report bench/results/learning --no-picture\`; run \`bench/learning.sh readme\` to regenerate it" <<< "$out" ||
  { echo "FAIL: the message does not say how to fix it: $out"; exit 1; }
# ---- and `readme` rewrites it back to the committed text
README=$tmp/README.md BRHPO=$brhpo bash bench/learning.sh readme > /dev/null || exit 1
cmp bench/README.md "$tmp/README.md" || { echo "FAIL: readme did not restore the block"; exit 1; }
echo "readme_report_check: ok"
