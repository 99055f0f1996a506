#!/usr/bin/env bash
# The include checker must fail on a tree that breaks each rule, and pass on a clean one.
set -u
checker=${1:?usage: check_includes_selftest.sh CHECKER}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp"/{agent,render,sim/physics,robots,experiments,app}
echo '#include "sim/env.h"' > "$tmp/agent/ok.h"
echo '#include <btBulletDynamicsCommon.h>' > "$tmp/sim/physics/ok.cc"
echo '#include <GL/osmesa.h>' > "$tmp/render/ok.cc"
echo '#include "common/csv.h"' > "$tmp/experiments/ok.cc"
echo '#include "experiments/report.h"' > "$tmp/app/ok.cc"
bash "$checker" "$tmp" || { echo "clean tree rejected"; exit 1; }
fail_on() {  # fail_on FILE LINE: the checker must reject the tree with that line added
  echo "$2" > "$tmp/$1"
  if bash "$checker" "$tmp" > /dev/null; then echo "not caught: $1: $2"; exit 1; fi
  rm "$tmp/$1"
}
fail_on agent/bad.cc '#include <BulletDynamics/Featherstone/btMultiBody.h>'
fail_on render/bad.cc '#include "LinearMath/btVector3.h"'
fail_on agent/bad.cc '#include <opencv2/core.hpp>'
fail_on sim/bad.cc '#include <GL/gl.h>'
fail_on agent/bad.cc '#include "sim/physics/world.h"'
fail_on robots/bad.cc '#include "sim/env.h"'
fail_on experiments/bad.cc '#include "agent/brhpo/run_directory.h"'
fail_on experiments/bad.cc '#include "render/plot.h"'
fail_on experiments/bad.cc '#include <btBulletDynamicsCommon.h>'
fail_on render/bad.cc '#include "experiments/stats.h"'
echo "include checker self-test passed"
