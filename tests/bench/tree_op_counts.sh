#!/usr/bin/env bash
# Operation counts of the whole-tree models of docs/benchmarks.md ("Whole trees and
# forward/inverse dynamics"): generates each module with the default options and prints
# one Markdown row per robot from the header of the generated file, with the wall time of
# the generation. Not part of CI (about 10 s).
#   bash tests/bench/tree_op_counts.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
robots="$(.venv/bin/python tests/repo_paths.py)"
[ -n "${CODEGEN:-}" ] || cargo build --quiet --release -p codegen
codegen=${CODEGEN:-./target/release/codegen}  # CODEGEN=path: another build, for before/after
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$codegen" tree-urdf --trunk 2 --branches 3 --per-branch 4 > "$out/spatial_tree.urdf"

row() { # label urdf args...
  local label=$1 urdf=$2; shift 2
  local start end
  start=$(date +%s.%N)
  "$codegen" generate "$urdf" "$@" --module "$out/model.rs" -q
  end=$(date +%s.%N)
  local header="$out/model.rs"
  count() { grep -m1 "^//   $1: " "$header" | sed -E 's/.*: ([0-9]+) ops.*/\1/'; }
  local dof m c id fd tree dense
  dof=$(grep -m1 -oE '[0-9]+ DOF' "$header" | cut -d' ' -f1)
  m=$(count mass_matrix); c=$(count coriolis); id=$(count inverse_dynamics)
  fd=$(count forward_dynamics); tree=$(count tree_terms)
  dense=$((m + id + dof * dof * dof / 3 + 2 * dof * dof))
  # Structural zeros of M: pairs of joints neither of which supports the other (from the
  # module's JOINT_PARENTS).
  zeros=$(sed -n '/^pub const JOINT_PARENTS/,/^];/p' "$header" | grep -oE 'None|Some\([0-9]+\)' |
    python3 -c '
import sys
parents = [None if t == "None" else int(t[5:-1]) for t in sys.stdin.read().split()]
def ancestors(k):
    while k is not None:
        yield k
        k = parents[k]
n = len(parents)
support = [set(ancestors(k)) for k in range(n)]
print(sum(1 for i in range(n) for j in range(n) if i not in support[j] and j not in support[i]))')
  printf '| %s | %s | %s/%s | %s | %s | %s | %s | %s | %s | %.2f s |\n' \
    "$label" "$dof" "$zeros" "$((dof * dof))" "$m" "$c" "$id" "$fd" "$dense" "$tree" "$(echo "$end - $start" | bc)"
}

echo "| robot | DOF | zero M entries | M | c | ID | FD (emitted) | M + ID + dense solve | \`tree_terms\` | generation |"
echo "|---|---|---|---|---|---|---|---|---|---|"
row "Panda (\`--tip panda_link8\`)" "$robots/panda_description/urdf/panda.urdf" --tip panda_link8
row "TIAGo (\`tiago_no_hand.urdf\`, 3 frames)" "$robots/tiago_description/robots/tiago_no_hand.urdf" \
  --frame arm_tool_link --frame xtion_optical_frame --frame wheel_left_link
row "spatial tree 2 + 3×4 (3 frames)" "$out/spatial_tree.urdf" --frame tip_1 --frame tip_2 --frame tip_3
row "Baxter (3 frames)" "$robots/baxter_description/urdf/baxter.urdf" \
  --frame left_gripper --frame right_gripper --frame head_camera_link
row "iCub (\`icub_reduced.urdf\`, 5 frames)" "$robots/icub_description/robots/icub_reduced.urdf" \
  --frame l_hand_dh_frame --frame r_hand_dh_frame --frame l_sole --frame r_sole --frame imu_frame
row "Talos (\`talos_full_v2.urdf\`, 6 fingertip + 2 sole frames)" "$robots/talos_data/robots/talos_full_v2.urdf" \
  --frame gripper_left_fingertip_1_link --frame gripper_left_fingertip_2_link --frame gripper_left_fingertip_3_link \
  --frame gripper_right_fingertip_1_link --frame gripper_right_fingertip_2_link --frame gripper_right_fingertip_3_link \
  --frame left_sole_link --frame right_sole_link
