# The learning suite of bench/README.md (bench/learning.sh's), as a sweep: one command runs it
# on this machine or as a Slurm job array, and `brhpo report` makes its tables.
#
#   brhpo sweep plan bench/sweeps/paper.yaml            # the 19 runs
#   brhpo sweep run bench/sweeps/paper.yaml --jobs 2    # here, two at a time
#   brhpo sweep slurm bench/sweeps/paper.yaml --submit  # on a cluster, one array task each
#   brhpo sweep status bench/sweeps/paper.yaml
#   brhpo report runs/paper -o runs/paper/report
#
# The run directories are named as bench/learning.sh names them (<world>-<algo>-s<seed>), so
# `--out runs/learning` continues that script's runs. Budgets, evaluation and checkpoint periods
# are bench/learning.sh's; one update thread per run (its THREADS default).
name: paper
out: runs/paper
algos: [brhpo]
set: {threads: 1}
worlds:
  - world: PointMaze
    steps: 200k
    seeds: 1-5
    set: {eval_every: 10000, checkpoint_every: 10000}
  - world: AntMazeSmall
    steps: 1M
    algos: [brhpo, sac]
    seeds: 1-3
    set: {eval_every: 25000, checkpoint_every: 25000}
  - world: AntMaze
    steps: 2M
    seeds: 1-2
    set: {eval_every: 50000, checkpoint_every: 50000}
  - world: Reacher3D
    steps: 200k
    algos: [brhpo, sac]
    seeds: 1-3
    set: {eval_every: 10000, checkpoint_every: 10000}
# Per array task: the trainer's one thread (plus the env), and a time limit under which the
# longest run (AntMaze, 2M steps) finishes at a few hundred steps/s. A task stopped by its limit
# has its checkpoint (SIGTERM 5 minutes before): submit again and it resumes; done tasks exit
# at once.
slurm:
  cpus_per_task: 2
  mem: 4G
  time: "12:00:00"
  signal_seconds: 300
