#!/usr/bin/env bash
# Regenerates the pictures and videos of media/ shown in the README's Gallery section.
#   bash scripts/make-media.sh [BRHPO_BINARY [PART...]]   (default: build/app/brhpo, every part)
# Parts: previews (world previews, no physics); quality (the render README's side-by-side of the
# old 4x MSAA video frame and the new default, from the PointMaze run below, needs ffmpeg); ant (an ant in AntMaze: a 1000-step run, random
# actions throughout since start_steps is 5000, evaluated and filmed by the follow camera);
# pointmaze (draws the PointMaze runs of `bench/learning.sh suite PointMaze`, PM_RUNS, default
# runs/learning/PointMaze-brhpo-s*: seed 1's final checkpoint's evaluation episode up to the
# first success as a still, the paper's state-subgoal picture, and a video; the curves over the
# seeds); antmazesmall (draws the AntMazeSmall runs of `bench/learning.sh AntMazeSmall`, which
# take about an hour each, so they are not retrained here: AMS_RUNS, default
# runs/learning/AntMazeSmall-{brhpo,sac}-s1; the best evaluated BrHPO checkpoint's episode as a
# still and a video, and both runs' curves); antmaze (draws the AntMaze BrHPO runs of
# `bench/learning.sh suite AntMaze`, 2M steps each, about 80 minutes a run: AM_RUNS, default
# runs/learning/AntMaze-brhpo-s*; seed 1's final checkpoint's whole evaluation episode, all 500
# steps as success_final counts it, as a still and a video, and the curves over the seeds);
# antpush (the AntPush BrHPO run of `bench/learning.sh paper AntPush`, AP_RUN, default
# runs/learning/AntPush-brhpo-s1: its best evaluated checkpoint's first evaluation episode as a
# video and still, and its second episode's still, media/antpush-trap.png; the gallery's
# pictures of it come from the undamped world's run, bench/results/trials/antpush-undamped-s1);
# antpush-damped (the same run in today's world, whose block is damped: its best checkpoint's
# ten evaluation episodes, the first that succeeds as media/antpush-damped.png, the first that
# fails as media/antpush-damped-fail.png); antfall (an AntFall BrHPO run, AF_RUN, default
# runs/learning/AntFall-brhpo-s1: the checkpoint AF_CHECKPOINT, default best, its first
# evaluation episode from above as media/antfall-trained.mp4 and .png); antbigmaze (the
# AntBigMaze run ABM_RUN, default runs/learning/AntBigMaze-brhpo-s1, at ABM_CHECKPOINT, default
# its latest: the first evaluation episode that succeeds as media/antbigmaze-near.png and the
# first that fails as media/antbigmaze-far.png, from above); antbigmaze-both (the same
# episodes as media/antbigmaze-trained.mp4, with media/antbigmaze-far-reached.png when a far-goal
# episode succeeds); paper-curves (issue 12's rows from the committed
# small files of bench/results/learning, no training: media/pusher-curves.png, BrHPO against
# flat SAC; media/antpush-curves.png, the same on AntPush; media/antfall-curves.png, AntFall's
# row against its old defaults' run (bench/results/trials/antfall-olddefaults-s1);
# media/ablations-curves.png, BrHPO,
# NoReg, NoBonus and Vanilla on AntMazeSmall, each over the seeds committed; k-curves.png,
# released-curves.png and released-reacher-curves.png, antbigmaze-curves.png and
# humanoidmaze-curves.png, the other rows). Runs
# go to runs/media/ (not committed); media/ stays about a megabyte.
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
      "$brhpo" world preview AntBigMaze -o media/antbigmaze-preview.png --size 800x400 --grid-labels
      "$brhpo" world preview AntFall -o media/antfall-preview.png --size 400x560
      "$brhpo" world preview AntPush -o media/antpush-preview.png --size 480x480
      ;;
    quality)
      # One PointMaze evaluation episode (seed 1's final checkpoint, as in the pointmaze part) as
      # a 640x480 video with the old default (4x MSAA) and the new one (1 sample, analytic
      # smoothing of the overlay); the last frame of each, as the viewer sees it after H.264, its
      # middle 320x240 enlarged 2x without smoothing: left 4x MSAA, right the default.
      runs=${PM_RUNS:-$(ls -d runs/learning/PointMaze-brhpo-s* 2> /dev/null | tr '\n' ' ')}
      read -r -a dirs <<< "$runs"
      [[ ${#dirs[@]} -gt 0 ]] || { echo "make-media: no PointMaze runs (bench/learning.sh suite PointMaze)" >&2; exit 1; }
      "$brhpo" render "${dirs[0]}" --until-success --msaa 4 -o runs/media/quality-msaa4.mp4
      "$brhpo" render "${dirs[0]}" --until-success -o runs/media/quality-default.mp4
      for v in msaa4 default; do
        ffmpeg -loglevel error -y -sseof -0.5 -i runs/media/quality-$v.mp4 -update 1 \
          runs/media/quality-$v-last.png
      done
      ffmpeg -loglevel error -y -i runs/media/quality-msaa4-last.png -i runs/media/quality-default-last.png \
        -filter_complex "[0]crop=320:240:160:120,scale=640:480:flags=neighbor[a];[1]crop=320:240:160:120,scale=640:480:flags=neighbor[b];[a][b]hstack=inputs=2" \
        -frames:v 1 media/render-quality.png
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
      # Default: the suite's seed-1 runs that exist (BrHPO first; flat SAC when it has run).
      default_runs=runs/learning/AntMazeSmall-brhpo-s1
      [[ -d runs/learning/AntMazeSmall-sac-s1 ]] && default_runs+=" runs/learning/AntMazeSmall-sac-s1"
      runs=${AMS_RUNS:-$default_runs}
      read -r -a dirs <<< "$runs"
      "$brhpo" render "${dirs[0]}" --checkpoint best --camera top --size 480x480 --until-success \
        --fps 25 -o media/antmazesmall-trajectory.mp4
      "$brhpo" plot "${dirs[@]}" -o media/antmazesmall-curves.png --size 900x360 --right final_distance \
        --title "AntMazeSmall, seed 1"
      ;;
    antmaze)
      runs=${AM_RUNS:-$(ls -d runs/learning/AntMaze-brhpo-s* 2> /dev/null | tr '\n' ' ')}
      read -r -a dirs <<< "$runs"
      [[ ${#dirs[@]} -gt 0 ]] || { echo "make-media: no AntMaze runs (bench/learning.sh suite AntMaze)" >&2; exit 1; }
      "$brhpo" render "${dirs[0]}" --camera top --size 480x480 --fps 25 \
        -o media/antmaze-trained.mp4
      "$brhpo" plot "${dirs[@]}" -o media/antmaze-curves.png --size 900x360 \
        --title "BrHPO on AntMaze, S = 8 (${#dirs[@]} seeds, mean +- s.e.)"
      ;;
    antpush)
      run=${AP_RUN:-runs/learning/AntPush-brhpo-s1}
      [[ -d "$run" ]] || { echo "make-media: no AntPush run at $run (bench/learning.sh paper AntPush)" >&2; exit 1; }
      "$brhpo" render "$run" --checkpoint best --episodes 1 --camera top --size 480x480 \
        -o media/antpush-trained.mp4
      "$brhpo" render "$run" --checkpoint best --episodes 2 -o runs/media/antpush.mp4
      cp runs/media/antpush-ep1.png media/antpush-trap.png
      ;;
    antpush-damped)
      run=${AP_RUN:-runs/learning/AntPush-brhpo-s1}
      [[ -d "$run" ]] || { echo "make-media: no AntPush run at $run (bench/learning.sh paper AntPush)" >&2; exit 1; }
      log=$("$brhpo" render "$run" --checkpoint best --episodes 10 --stride 5 \
        -o runs/media/antpush-damped.mp4)
      echo "$log"
      won=$(sed -n 's/^\(runs\/media\/[^ ]*\.png\) (episode [0-9]*: success yes.*/\1/p' <<< "$log" | head -n 1)
      lost=$(sed -n 's/^\(runs\/media\/[^ ]*\.png\) (episode [0-9]*: success no.*/\1/p' <<< "$log" | head -n 1)
      [[ -n "$won" && -n "$lost" ]] || { echo "make-media: no successful and failed episode among the ten" >&2; exit 1; }
      cp "$won" media/antpush-damped.png
      cp "$lost" media/antpush-damped-fail.png
      ;;
    antfall)
      run=${AF_RUN:-runs/learning/AntFall-brhpo-s1}
      [[ -d "$run" ]] || { echo "make-media: no AntFall run at $run (bench/learning.sh paper AntFall)" >&2; exit 1; }
      "$brhpo" render "$run" --checkpoint "${AF_CHECKPOINT:-best}" --episodes 1 --camera top \
        --size 480x480 -o media/antfall-trained.mp4
      ;;
    antbigmaze)
      # The checkpoint ABM_CHECKPOINT (default the run's latest) of the AntBigMaze run ABM_RUN:
      # its first five evaluation episodes (the evaluation's goals: three near, then two far),
      # the first that succeeds and the first that fails as stills from above.
      run=${ABM_RUN:-runs/learning/AntBigMaze-brhpo-s1}
      [[ -d "$run" ]] || { echo "make-media: no AntBigMaze run at $run (bench/learning.sh paper AntBigMaze)" >&2; exit 1; }
      log=$("$brhpo" render "$run" --checkpoint "${ABM_CHECKPOINT:-$run/checkpoints/latest.ckpt}" \
        --episodes 5 --stride 25 --size 800x400 -o runs/media/antbigmaze.mp4)
      echo "$log"
      won=$(sed -n 's/^\(runs\/media\/[^ ]*\.png\) (episode [0-9]*: success yes.*/\1/p' <<< "$log" | head -n 1)
      lost=$(sed -n 's/^\(runs\/media\/[^ ]*\.png\) (episode [0-9]*: success no.*/\1/p' <<< "$log" | head -n 1)
      if [[ -n "$won" ]]; then cp "$won" media/antbigmaze-near.png; fi
      if [[ -n "$lost" ]]; then cp "$lost" media/antbigmaze-far.png; fi
      ;;
    antbigmaze-both)
      # The same five evaluation episodes of ABM_RUN at ABM_CHECKPOINT as a video,
      # media/antbigmaze-trained.mp4, and the first far-goal episode (the fourth or fifth) that
      # succeeds as media/antbigmaze-far-reached.png; nothing is copied if none does.
      run=${ABM_RUN:-runs/learning/AntBigMaze-brhpo-s1}
      [[ -d "$run" ]] || { echo "make-media: no AntBigMaze run at $run" >&2; exit 1; }
      log=$("$brhpo" render "$run" --checkpoint "${ABM_CHECKPOINT:-$run/checkpoints/latest.ckpt}" \
        --episodes 5 --stride 25 --size 800x400 -o runs/media/antbigmaze-both.mp4)
      echo "$log"
      far=$(sed -n 's/^\(runs\/media\/[^ ]*-ep[34]\.png\) (episode [34]: success yes.*/\1/p' <<< "$log" | head -n 1)
      if [[ -n "$far" ]]; then
        cp runs/media/antbigmaze-both.mp4 media/antbigmaze-trained.mp4
        cp "$far" media/antbigmaze-far-reached.png
      else
        echo "make-media: no far-goal episode of $run succeeded; media/ unchanged" >&2
      fi
      ;;
    paper-curves)
      results=bench/results/learning
      "$brhpo" plot "$results"/Pusher-{brhpo,sac}-s* -o media/pusher-curves.png --size 900x360 \
        --right final_distance --title "Pusher: BrHPO and flat SAC (mean +- s.e. over the seeds)"
      "$brhpo" plot "$results"/AntPush-{brhpo,sac}-s* -o media/antpush-curves.png --size 900x360 \
        --right final_distance --title "AntPush: BrHPO and flat SAC"
      # Seed 1 and the uncapped seed 2 share a configuration (value_cap off), seed 2's rerun
      # with value_cap (the default since 2026-12-25) has its own curve.
      "$brhpo" plot "$results"/AntFall-brhpo-s* bench/results/trials/antfall-uncapped-s2 \
        bench/results/trials/antfall-olddefaults-s1 \
        -o media/antfall-curves.png --size 900x360 --right final_distance \
        --title "AntFall: BrHPO with and without value_cap, and the old high_gamma"
      "$brhpo" plot "$results"/AntMazeSmall-brhpo-noise_sigma=*-s1 "$results"/AntMazeSmall-brhpo-s1 \
        bench/results/trials/ams-sig01-uncapped-s1 bench/results/trials/ams-sig10-uncapped-s1 \
        -o media/stochastic-curves.png --size 900x360 --right final_distance \
        --title "AntMazeSmall, seed 1: noise sigma 0.01, 0.05, 0.1 and none"
      ablations=()
      # BrHPO under the defaults the ablations ran with (before AntMazeSmall's egocentric low
      # level), then the three variants.
      for d in bench/results/trials/ams-pre-ego-s*; do [[ -d "$d" ]] && ablations+=("$d"); done
      for algo in noreg nobonus vanilla; do
        for d in "$results"/AntMazeSmall-$algo-s*; do [[ -d "$d" ]] && ablations+=("$d"); done
      done
      "$brhpo" plot "${ablations[@]}" -o media/ablations-curves.png --size 900x360 \
        --title "AntMazeSmall: BrHPO and its ablations (mean +- s.e. over the seeds)"
      # k = 20 under the defaults the k rows ran with (before the egocentric low level).
      "$brhpo" plot "$results"/AntMazeSmall-brhpo-k=10-s1 bench/results/trials/ams-pre-ego-s1 \
        "$results"/AntMazeSmall-brhpo-k=50-s1 -o media/k-curves.png --size 900x360 \
        --right final_distance --title "AntMazeSmall, seed 1: k = 10, 20 and 50"
      "$brhpo" plot bench/results/trials/ams-pre-ego-s* "$results"/AntMazeSmall-released-s* \
        -o media/released-curves.png --size 900x360 --right final_distance \
        --title "AntMazeSmall: the paper's formulas (brhpo) and the released code's"
      "$brhpo" plot "$results"/Reacher3D-brhpo-s* "$results"/Reacher3D-released-s* \
        -o media/released-reacher-curves.png --size 900x360 --right final_distance \
        --title "Reacher3D: the paper's formulas (brhpo) and the released code's"
      "$brhpo" plot "$results"/AntBigMaze-brhpo-s1 bench/results/trials/abm-starts-s1 \
        bench/results/trials/abm-starts-hrs01-s1 -o media/antbigmaze-curves.png --size 900x360 \
        --right final_distance \
        --title "AntBigMaze, seed 1: starts at S (the row) and anywhere (train_starts: free)"
      "$brhpo" plot "$results"/HumanoidMaze-brhpo-s1 -o media/humanoidmaze-curves.png \
        --size 900x360 --right final_distance --title "HumanoidMaze, seed 1"
      ;;
    *)
      echo "make-media: unknown part '$part' (previews, quality, ant, pointmaze, antmazesmall, antmaze, antpush, antpush-damped, antfall, antbigmaze, antbigmaze-both, paper-curves)" >&2
      exit 1
      ;;
  esac
done
du -ch media/* | tail -1
