#!/usr/bin/env bash
# The runs behind benchmarks/capacity.md, in two streams (one core each), as they were made (the
# budgets are CPU minutes, so the two streams and other work on the machine do not change them):
#   bash benchmarks/capacity_runs.sh a & bash benchmarks/capacity_runs.sh b & wait
#   bash benchmarks/capacity_runs.sh panda
#   bash benchmarks/capacity_runs.sh panda20k
#   bash benchmarks/capacity_runs.sh panda40k
#   bash benchmarks/capacity_runs.sh panda40k-b
#   bash benchmarks/capacity_runs.sh clearance
#   python benchmarks/capacity.py report
set -euo pipefail
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
cap() { .venv/bin/python benchmarks/capacity.py "$@"; }
case "$1" in
  a)
    cap data difficult3 --paths 20000 --shards 2
    cap data difficult3 --paths 100000 --shards 4
    cap train difficult3 mlp3x256-20k --kind mlp --layers 3 --units 256 --paths 20000 --minutes 8
    cap train difficult3 lstm4x256-20k --kind lstm --layers 4 --units 256 --paths 20000 --minutes 8
    cap train difficult3 mlp3x256-100k --kind mlp --layers 3 --units 256 --paths 100000 --minutes 8
    cap train difficult3 mlp4x512-20k --kind mlp --layers 4 --units 512 --paths 20000 --minutes 8
    cap train difficult3 mlp2x128-20k --kind mlp --layers 2 --units 128 --paths 20000 --minutes 8
    ;;
  b)
    cap data arm4 --paths 20000 --shards 2
    cap data arm4 --paths 60000 --shards 4
    cap train arm4 mlp3x256-20k --kind mlp --layers 3 --units 256 --paths 20000 --minutes 8
    cap train arm4 lstm3x256-20k --kind lstm --layers 3 --units 256 --paths 20000 --minutes 8
    cap train arm4 mlp3x256-60k --kind mlp --layers 3 --units 256 --paths 60000 --minutes 8
    cap train arm4 mlp4x512-20k --kind mlp --layers 4 --units 512 --paths 20000 --minutes 8
    ;;
  panda)  # the shipped spec's 4,000 OMPL paths, then the two networks side by side
    cap data panda_shelf --paths 4000 --shards 2
    cap train panda_shelf mlp3x256-4k --kind mlp --layers 3 --units 256 --paths 4000 --minutes 6 &
    cap train panda_shelf lstm3x256-4k --kind lstm --layers 3 --units 256 --paths 4000 --minutes 6 &
    wait
    ;;
  panda20k)  # 20,000 OMPL paths (4 shards on the 2 cores), the MLP at the same 6 minutes (an AMD EPYC: the 4k
    # runs above came from an Intel Xeon)
    cap data panda_shelf --paths 20000 --shards 4
    cap train panda_shelf mlp3x256-20k --kind mlp --layers 3 --units 256 --paths 20000 --minutes 6
    ;;
  clearance)  # optimal oracle paths against paths that keep their distance (oracle.clearance), on this
    # machine side by side (the first runs above came from another), then their planned lengths against A*
    cap data difficult3 --paths 20000 --shards 2 --workers 1
    cap data difficult3 --paths 20000 --shards 2 --clearance 2
    cap data difficult3 --paths 20000 --shards 2 --workers 1 --clearance 1
    cap train difficult3 mlp3x256-20k-epyc --kind mlp --layers 3 --units 256 --paths 20000 --minutes 8 &
    cap train difficult3 mlp3x256-20k-clear2 --kind mlp --layers 3 --units 256 --paths 20000 --minutes 8 \
      --clearance 2 &
    wait
    cap train difficult3 mlp3x256-20k-clear1 --kind mlp --layers 3 --units 256 --paths 20000 --minutes 8 --clearance 1
    cap lengths difficult3 mlp3x256-20k-epyc mlp3x256-20k-clear2 mlp3x256-20k-clear1
    # and on difficult1, the map whose repaired share misses the target
    cap data difficult1 --paths 20000 --shards 2 --workers 1
    cap data difficult1 --paths 20000 --shards 2 --workers 1 --clearance 2
    cap train difficult1 mlp3x256-20k --kind mlp --layers 3 --units 256 --paths 20000 --minutes 8 &
    cap train difficult1 mlp3x256-20k-clear2 --kind mlp --layers 3 --units 256 --paths 20000 --minutes 8 \
      --clearance 2 &
    wait
    cap lengths difficult1 mlp3x256-20k mlp3x256-20k-clear2
    ;;
  panda40k)  # the paper's 40,000 paths, an hour of training each: optimal (one simplified RRT-Connect run a
    # path) against paths whose covering spheres keep 8 cm from the shelf (oracle.sphere_clearance)
    cap data panda_shelf --paths 40000 --shards 4 --clearance 0.08
    cap data panda_shelf --paths 40000 --shards 4
    cap train panda_shelf mlp3x256-40k-clear8-60min --kind mlp --layers 3 --units 256 --paths 40000 \
      --clearance 0.08 --minutes 60 --marks 2 5 10 20 30 45 60 &
    cap train panda_shelf mlp3x256-40k-60min --kind mlp --layers 3 --units 256 --paths 40000 \
      --minutes 60 --marks 2 5 10 20 30 45 60 &
    wait
    ;;
  panda40k-b)  # after panda40k, on its 8 cm paths: a wider network (3x512); and paths that keep 8 cm
    # where a query's ends allow it and halve it down to 1 cm where they do not
    # (oracle.sphere_clearance_floor), the 3x256 again
    cap data panda_shelf --paths 40000 --shards 4 --clearance 0.08 --floor 0.01
    cap train panda_shelf mlp3x512-40k-clear8-60min --kind mlp --layers 3 --units 512 --paths 40000 \
      --clearance 0.08 --minutes 60 --marks 2 5 10 20 30 45 60 &
    cap train panda_shelf mlp3x256-40k-clear8-floor1-60min --kind mlp --layers 3 --units 256 --paths 40000 \
      --clearance 0.08 --floor 0.01 --minutes 60 --marks 2 5 10 20 30 45 60 &
    wait
    ;;
  shipped)  # the shipped models (first training + aggregation rounds) on the same queries
    for env in difficult3 arm4 panda_shelf; do cap shipped "$env"; done
    ;;
esac
