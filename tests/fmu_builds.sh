#!/usr/bin/env bash
# Build the controller and plant FMUs of the robots the Python tests co-simulate:
# arm7 (the default robot), Panda (panda_link0 → panda_hand_tcp) and UR5 (→ tool0), and
# `baxter`: Baxter's whole-tree plant with the multi-task controllers of tests/tasks/.
# Usage: tests/fmu_builds.sh [robot...]   (default: arm7 panda ur5; panda, ur5, baxter need the venv of
# tests/setup_venv.sh or EXAMPLE_ROBOT_DATA_DIR)
# The binaries are linked for glibc 2.17 with cargo-zigbuild and PyPI's zig, which
# tests/setup_venv.sh installs into .venv (build-fmus finds them there).
set -euo pipefail
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
bash tests/setup_venv.sh >/dev/null

robot_data() {
    # example-robot-data's robots/ dir: $EXAMPLE_ROBOT_DATA_DIR, else asked from the venv.
    if [ -z "${EXAMPLE_ROBOT_DATA_DIR:-}" ]; then
        EXAMPLE_ROBOT_DATA_DIR="$("$repo_root/.venv/bin/python" "$repo_root/tests/repo_paths.py")"
    fi
    echo "$EXAMPLE_ROBOT_DATA_DIR"
}

robots=("$@")
[ ${#robots[@]} -eq 0 ] && robots=(arm7 panda ur5)

for robot in "${robots[@]}"; do
    if [ "$robot" = baxter ]; then
        # Baxter's whole tree (19 DOF): the plant, the single-task controller of the left
        # gripper (issue 8) and the multi-task controller FMUs of
        # issue 9, one per task file tests/tasks/baxter_<hierarchy>.json, each in
        # build/fmus/baxter_<hierarchy>/ (same model name, so one cargo target dir).
        urdf="$(robot_data)/baxter_description/urdf/baxter.urdf"
        echo "== building FMUs for baxter (plant, single-task controller of left_gripper, task hierarchies)"
        cargo run --release -p fmu-packaging --bin build-fmus -- --urdf "$urdf" --frame left_gripper \
            --name baxter --out build/fmus/baxter
        for tasks in tests/tasks/baxter_*.json; do
            hierarchy="$(basename "$tasks" .json)"
            cargo run --release -p fmu-packaging --bin build-fmus -- --urdf "$urdf" --name baxter \
                --tasks "$tasks" --only hierarchy --out "build/fmus/$hierarchy"
            if [ ! -f "build/fmus/$hierarchy/baxter_hierarchy.fmu" ]; then
                echo "fmu_builds: build/fmus/$hierarchy/baxter_hierarchy.fmu was not produced" >&2
                exit 1
            fi
        done
        for kind in plant controller; do
            if [ ! -f "build/fmus/baxter/baxter_$kind.fmu" ]; then
                echo "fmu_builds: build/fmus/baxter/baxter_$kind.fmu was not produced" >&2
                exit 1
            fi
        done
        continue
    fi
    case "$robot" in
        arm7)
            args=(--urdf models/arm7.urdf --name arm7) ;;
        panda)
            args=(--urdf "$(robot_data)/panda_description/urdf/panda.urdf"
                  --base panda_link0 --tip panda_hand_tcp --name panda) ;;
        ur5)
            args=(--urdf "$(robot_data)/ur_description/urdf/ur5_robot.urdf"
                  --tip tool0 --name ur5) ;;
        *)
            echo "fmu_builds: unknown robot '$robot'" >&2; exit 2 ;;
    esac
    echo "== building FMUs for $robot"
    cargo run --release -p fmu-packaging --bin build-fmus -- "${args[@]}" --out "build/fmus/$robot"
    for role in controller plant; do
        # build-fmus skips FMU crates that are not ready: that must not pass silently.
        if [ ! -f "build/fmus/$robot/${robot}_$role.fmu" ]; then
            echo "fmu_builds: build/fmus/$robot/${robot}_$role.fmu was not produced" >&2
            exit 1
        fi
    done
done
