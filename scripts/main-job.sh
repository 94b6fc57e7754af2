#!/usr/bin/env bash
# The main job (called by ./dev run): the peg-and-ring task of the paper in the physics world, closed loop,
# with its report and pictures, and the DMP picture of the paper's Fig. 6.
# Usage: scripts/main-job.sh SURGAUTO_EXE OUT_DIR [SCENARIO]
set -euo pipefail
exe=$1
out=$2
scenario=${3:-fixtures/tasks/peg_and_ring/scenarios/paper.yaml}
cd "$(dirname "$0")/.."
mkdir -p "$out"

# 1. The whole task in the physics world (MuJoCo: the arm a dynamic body, the rings held by
#    friction, the verdict from the physics state): ontology decides, DMPs move, the arm avoids
#    the pegs, the camera sees.
status=0
"$exe" run "$scenario" --out "$out/run" --mcap || status=$?

# 2. The CarryAndLeave DMP against its 15 (synthetic) demonstrations, adapted to a new start and
#    goal with the green peg in the way at the 8 cm carrying radius (the paper's Fig. 6).
"$exe" plot --dmp fixtures/tasks/peg_and_ring/dmps/CarryAndLeave.dmp.json --demo-dir fixtures/tasks/peg_and_ring/demos/CarryAndLeave \
  --start 0.42,-0.03,0.012 --goal 0.62,-0.25,0.11 --peg 0.60,-0.12,0.08 --peg 0.42,0.25,0.08 \
  --out "$out/dmp_fig6.png" >/dev/null

echo "main job: report $out/run/report.json; pictures $out/run/{camera_view,trajectories,timeline}.png, $out/dmp_fig6.png; for Foxglove $out/run/run.mcap (docs/viewing.md)"
exit $status
