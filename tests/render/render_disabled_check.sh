#!/bin/sh
# Run by ctest in a build configured with BRHPO_WITH_RENDER=OFF: every render command must fail
# and say that rendering was not built. $1 = the brhpo binary.
for args in "render x" "plot x" "world preview PointMaze"; do
  # shellcheck disable=SC2086
  if out=$("$1" $args 2>&1); then
    echo "brhpo $args: exit 0, expected a failure"
    exit 1
  fi
  case "$out" in
    *"built without rendering"*) ;;
    *) echo "brhpo $args: $out"; exit 1 ;;
  esac
done
echo "render commands refuse with the reason"
