#!/usr/bin/env bash
# Fails if any of our C++ sources differs from .clang-format (clang-format --dry-run -Werror).
set -u
root=${1:?usage: check_format.sh ROOT}
cd "$root" || exit 2
fmt=$(command -v clang-format || command -v clang-format-14) || { echo "clang-format not found"; exit 1; }
mapfile -t files < <(git ls-files --cached --others --exclude-standard -- '*.h' '*.cc')
[ ${#files[@]} -gt 0 ] || { echo "no sources found"; exit 1; }
"$fmt" --dry-run -Werror "${files[@]}"
