#!/usr/bin/env bash
# Checks the module dependency direction of design.md by the #include lines of the sources:
#   - Bullet headers only in sim/ (and its tests, tests/sim/);
#   - OSMesa, OpenGL and OpenCV headers only in render/ (and tests/render/);
#   - agent/ and render/ never include sim/physics or sim/tasks (only sim/env.h, sim/scene.h);
#   - robots/ and worlds/ include nothing from sim/, agent/ or render/;
#   - experiments/ (sweeps, reports) reads the run-directory format: it includes nothing from
#     sim/, agent/, render/, robots/ or worlds/ (only common/), and nothing includes it but app/
#     and its tests.
# Usage: check_includes.sh ROOT. Prints each violation as file:line: text; exits 1 if any.
set -u
root=${1:?usage: check_includes.sh ROOT}
cd "$root" || exit 2
status=0
bullet='#[[:space:]]*include[[:space:]]*[<"](bullet/|btBulletDynamicsCommon|btBulletCollisionCommon|BulletDynamics/|BulletCollision/|LinearMath/|Bullet3)'
gl='#[[:space:]]*include[[:space:]]*[<"](GL/|opencv2/|opencv/|EGL/)'
ours_sim='#[[:space:]]*include[[:space:]]*"sim/(physics|tasks)/'
ours_up='#[[:space:]]*include[[:space:]]*"(sim|agent|render)/'
ours_below_experiments='#[[:space:]]*include[[:space:]]*"(sim|agent|render|robots|worlds)/'
ours_experiments='#[[:space:]]*include[[:space:]]*"experiments/'

sources() {  # all C/C++ sources under the given folders that exist
  local d
  for d in "$@"; do
    [ -d "$d" ] && find "$d" -type f \( -name '*.h' -o -name '*.hpp' -o -name '*.cc' -o -name '*.cpp' \)
  done
}

report() {  # report PATTERN MESSAGE FILE...
  local pattern=$1 message=$2
  shift 2
  local f hits
  for f in "$@"; do
    hits=$(grep -nE "$pattern" "$f") || continue
    while IFS= read -r line; do
      echo "$f:${line%%:*}: $message: ${line#*:}"
      status=1
    done <<< "$hits"
  done
}

mapfile -t not_sim < <(sources common robots worlds agent render experiments app bench tests/common \
  tests/robots tests/worlds tests/agent tests/render tests/experiments tests/app)
report "$bullet" "Bullet header outside sim/" "${not_sim[@]}"
mapfile -t not_render < <(sources common robots worlds sim agent experiments app bench tests/common \
  tests/robots tests/worlds tests/sim tests/agent tests/experiments tests/app)
report "$gl" "OSMesa/OpenGL/OpenCV header outside render/" "${not_render[@]}"
mapfile -t agent_render < <(sources agent render)
report "$ours_sim" "agent/ and render/ may use only sim/env.h and sim/scene.h" "${agent_render[@]}"
mapfile -t loaders < <(sources robots worlds)
report "$ours_up" "robots/ and worlds/ may not depend on sim/, agent/ or render/" "${loaders[@]}"
mapfile -t experiments < <(sources experiments)
report "$ours_below_experiments" "experiments/ may use only common/ (the run-directory format, not the agent)" "${experiments[@]}"
mapfile -t not_app < <(sources common robots worlds sim agent render bench)
report "$ours_experiments" "only app/ may include experiments/" "${not_app[@]}"
exit $status
