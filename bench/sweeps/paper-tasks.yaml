# The paper's other tasks and its ablations (bench/learning.sh's `paper` rows, issue 12), as a
# sweep. Same conventions as paper.yaml: run directories <world>-<algo>-s<seed>, one update
# thread per run, so `--out runs/learning` continues bench/learning.sh's runs.
#
#   brhpo sweep plan bench/sweeps/paper-tasks.yaml            # the 27 runs
#   brhpo sweep run bench/sweeps/paper-tasks.yaml --jobs 2    # here, two at a time
#   brhpo sweep slurm bench/sweeps/paper-tasks.yaml --submit  # on a cluster
#   brhpo report runs/paper-tasks -o runs/paper-tasks/report
#
# The ablations' BrHPO seeds are paper.yaml's AntMazeSmall runs (the defaults, seeds 1-2); the
# k and noise variants' directories are named as bench/learning.sh's (AntMazeSmall-brhpo-k=10-s1).
name: paper-tasks
out: runs/paper-tasks
algos: [brhpo]
set: {threads: 1}
worlds:
  - world: AntPush
    steps: 2M
    algos: [brhpo, sac]
    seeds: 1-2
    set: {eval_every: 50000, checkpoint_every: 50000}
  - world: AntFall
    steps: 2M
    seeds: 1-2
    set: {eval_every: 50000, checkpoint_every: 50000}
  - world: AntBigMaze
    steps: 3M
    seeds: 1
    set: {eval_every: 50000, checkpoint_every: 50000}
  - world: HumanoidMaze
    steps: 2M
    seeds: 1
    set: {eval_every: 50000, checkpoint_every: 50000}
  - world: Pusher
    steps: 500k
    algos: [brhpo, sac]
    seeds: 1-2
    set: {eval_every: 25000, checkpoint_every: 25000}
  - world: AntMazeSmall
    steps: 1M
    algos: [noreg, nobonus, vanilla, released]
    seeds: 1-2
    set: {eval_every: 25000, checkpoint_every: 25000}
  - world: AntMazeSmall  # the k ablation (k = 20 is paper.yaml's) and the stochastic variants
    steps: 1M
    seeds: 1
    grid: {k: [10, 50]}
    set: {eval_every: 25000, checkpoint_every: 25000}
  - world: AntMazeSmall
    steps: 1M
    seeds: 1
    grid: {noise_sigma: [0.01, 0.05, 0.1]}
    set: {eval_every: 25000, checkpoint_every: 25000}
  - world: Reacher3D  # the released code's formulas beside paper.yaml's brhpo
    steps: 200k
    algos: [released]
    seeds: 1-2
    set: {eval_every: 10000, checkpoint_every: 10000}
# The longest run (AntBigMaze, 3M steps) at a few hundred steps/s needs about 3-4 hours; the
# limit leaves room, and a task stopped by it resumes when submitted again.
slurm:
  cpus_per_task: 2
  mem: 4G
  time: "12:00:00"
  signal_seconds: 300
