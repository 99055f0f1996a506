#!/usr/bin/env bash
# `brhpo world check|list|show` end to end. Usage: cli_test.sh BRHPO ROOT
set -u
brhpo=${1:?usage: cli_test.sh BRHPO ROOT}
root=${2:?usage: cli_test.sh BRHPO ROOT}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Every shipped world passes `world check`: one ok line each, exit 0.
out=$("$brhpo" world check "$root"/worlds/*.yaml 2>"$tmp/err") || fail "check of shipped worlds: $(cat "$tmp/err")"
[ "$(grep -c ': ok: ' <<< "$out")" = 9 ] || fail "expected 9 ok lines, got: $out"
grep -q "^$root/worlds/AntMaze.yaml: ok: AntMaze: maze 5x5 cells of 8 m" <<< "$out" || fail "AntMaze line: $out"

# By name too.
"$brhpo" world check AntBigMaze > "$tmp/out" || fail "check by name"
grep -q "path to eval goals 56 m, 130 m" "$tmp/out" || fail "AntBigMaze summary: $(cat "$tmp/out")"

# A bad file: the located error on stderr, exit 1.
printf 'layout: |\n  #####\n  #S.x#\n  #####\n' > "$tmp/bad.yaml"
"$brhpo" world check "$tmp/bad.yaml" > "$tmp/out" 2> "$tmp/err"
rc=$?
[ $rc = 1 ] || fail "bad file: exit $rc"
[ ! -s "$tmp/out" ] || fail "bad file printed on stdout: $(cat "$tmp/out")"
grep -q "^$tmp/bad.yaml:3:6: error: layout: unknown cell character 'x'" "$tmp/err" || fail "bad file message: $(cat "$tmp/err")"

# A missing argument is a usage error (exit 2).
"$brhpo" world check > /dev/null 2>&1
rc=$?
[ $rc = 2 ] || fail "no files: exit $rc"

# list: a header and one line per shipped world.
out=$("$brhpo" world list) || fail "list"
[ "$(wc -l <<< "$out")" = 10 ] || fail "list lines: $out"
grep -q "^Reacher3D  *arm " <<< "$out" || fail "list Reacher3D: $out"

# show: the grid with the y of each row.
out=$("$brhpo" world show AntMaze) || fail "show"
grep -q "^y=      8  ###\.#$" <<< "$out" || fail "show grid: $out"
echo "cli_test: ok"
