#!/usr/bin/env bash
# Regenerates the pictures and videos of media/ shown in the README's Gallery section.
#   bash scripts/make-media.sh [BRHPO_BINARY [PART...]]   (default: build/app/brhpo, every part)
# Parts: previews (world previews, no physics); ant (an ant in AntMaze: a 1000-step run, random
# actions throughout since start_steps is 5000, evaluated and filmed by the follow camera);
# pointmaze (draws the PointMaze runs of `bench/learning.sh suite PointMaze`, PM_RUNS, default
# runs/learning/PointMaze-brhpo-s*: seed 1's final checkpoint's evaluation episode up to the
# first success as a still, the paper's state-subgoal picture, and a video; the curves over the
# seeds); antmazesmall (draws the AntMazeSmall runs of `bench/learning.sh AntMazeSmall`, which
# take about an hour each, so they are not retrained here: AMS_RUNS, default
# runs/learning/AntMazeSmall-{brhpo,sac}-s1; the best evaluated BrHPO checkpoint's episode as a
# still and a video, and both runs' curves). Runs go to runs/media/ (not committed); media/ stays
# a few hundred KB.
set -euo pipefail
cd "$(dirname "$0")/.."
brhpo=${1:-build/app/brhpo}
shift || true
parts=${*:-previews ant pointmaze}
[[ -x "$brhpo" ]] || { echo "make-media: no brhpo binary at $brhpo (build first)" >&2; exit 1; }
mkdir -p media runs/media

for part in $parts; do
  case "$part" in
    previews)
      "$brhpo" world preview PointMaze -o media/pointmaze-preview.png --size 480x480
      "$brhpo" world preview AntBigMaze -o media/antbigmaze-preview.png --size 800x400
      "$brhpo" world preview AntFall -o media/antfall-preview.png --size 400x560
      ;;
    ant)
      rm -rf runs/media/antmaze
      "$brhpo" train --world AntMaze --steps 1000 --seed 1 --out runs/media/antmaze
      "$brhpo" render runs/media/antmaze --camera follow --still-camera follow --size 480x360 \
        --first 150 --fps 20 -o media/antmaze-ant.mp4
      ;;
    pointmaze)
      # The PointMaze runs of `bench/learning.sh suite PointMaze` (five seeds, 200,000 steps each,
      # about 25 minutes a run on one core; not retrained here): seed 1's final checkpoint's
      # evaluation episode up to its first success, and the curves over the seeds.
      runs=${PM_RUNS:-$(ls -d runs/learning/PointMaze-brhpo-s* 2> /dev/null | tr '\n' ' ')}
      read -r -a dirs <<< "$runs"
      [[ ${#dirs[@]} -gt 0 ]] || { echo "make-media: no PointMaze runs (bench/learning.sh suite PointMaze)" >&2; exit 1; }
      "$brhpo" render "${dirs[0]}" --size 480x480 --until-success --fps 15 \
        -o media/pointmaze-trajectory.mp4
      "$brhpo" plot "${dirs[@]}" -o media/pointmaze-curves.png --size 900x360 \
        --title "BrHPO on PointMaze (${#dirs[@]} seeds, mean +- s.e.)"
      ;;
    antmazesmall)
      runs=${AMS_RUNS:-runs/learning/AntMazeSmall-brhpo-s1 runs/learning/AntMazeSmall-sac-s1}
      read -r -a dirs <<< "$runs"
      "$brhpo" render "${dirs[0]}" --checkpoint best --camera top --size 480x480 --until-success \
        --fps 25 -o media/antmazesmall-trajectory.mp4
      "$brhpo" plot "${dirs[@]}" -o media/antmazesmall-curves.png --size 900x360 --right final_distance \
        --title "AntMazeSmall, seed 1: BrHPO and flat SAC"
      ;;
    *)
      echo "make-media: unknown part '$part' (previews, ant, pointmaze, antmazesmall)" >&2
      exit 1
      ;;
  esac
done
du -ch media/* | tail -1
