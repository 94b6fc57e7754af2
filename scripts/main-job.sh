#!/usr/bin/env bash
# The main job (called by ./dev run): learn the two gestures from the committed synthetic
# demonstrations, roll them out around the pegs of the paper's board, and draw the pictures.
# Usage: scripts/main-job.sh SURGAUTO_EXE OUT_DIR
set -euo pipefail
exe=$1
out=$2
cd "$(dirname "$0")/.."
mkdir -p "$out"
demos=fixtures/demos

"$exe" learn --demo-dir $demos/MoveAndGrasp --gesture MoveAndGrasp --basis 50 --out "$out/MoveAndGrasp.dmp.json"
"$exe" learn --demo-dir $demos/CarryAndLeave --gesture CarryAndLeave --basis 50 --out "$out/CarryAndLeave.dmp.json"

# The paper's board (fixtures/scenes/paper.yaml): carry the blue ring (0.42, 0) to the blue peg far
# on the diagonal (0.62, -0.22); the green peg (0.60, -0.12) is in the way, enlarged to the 8 cm
# carrying radius; the red peg (0.42, 0.25) is beside.
carry_pegs=(--peg 0.60,-0.12,0.08 --peg 0.42,0.25,0.08)
"$exe" rollout --dmp "$out/CarryAndLeave.dmp.json" --start 0.42,-0.03,0.012 --goal 0.62,-0.25,0.11 \
  "${carry_pegs[@]}" --out "$out/carry_blue.csv"
"$exe" plot --dmp "$out/CarryAndLeave.dmp.json" --demo-dir $demos/CarryAndLeave \
  --start 0.42,-0.03,0.012 --goal 0.62,-0.25,0.11 "${carry_pegs[@]}" --out "$out/fig6_carry_and_leave.png"

# Move to grasp the green ring (0.42, -0.12) from the standard location, pegs at the 3 cm radius,
# with the ring moved 4 cm while the arm approaches (goal change at t = 1 s).
grasp_pegs=(--peg 0.60,-0.12,0.03 --peg 0.62,-0.22,0.03 --peg 0.42,0.25,0.03)
"$exe" rollout --dmp "$out/MoveAndGrasp.dmp.json" --start 0.40,0.0,0.30 --goal 0.42,-0.15,0.006 \
  "${grasp_pegs[@]}" --goal-change 1.0,0.46,-0.17,0.006 --out "$out/grasp_green_moved.csv"
"$exe" plot --dmp "$out/MoveAndGrasp.dmp.json" --demo-dir $demos/MoveAndGrasp \
  --start 0.40,0.0,0.30 --goal 0.42,-0.15,0.006 "${grasp_pegs[@]}" --goal-change 1.0,0.46,-0.17,0.006 \
  --out "$out/move_and_grasp.png"

echo "main job done: pictures and files in $out"
