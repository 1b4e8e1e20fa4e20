#!/usr/bin/env bash
# Instruction counts per control step and per FMU exchange (docs/benchmarks.md), measured
# with valgrind's callgrind: unlike times they do not move with the load of a shared
# machine. Per-step count = (Ir(11000 steps) − Ir(1000 steps)) / 10000, so start-up and
# loading cancel. Not part of the test suite. Usage: bash tests/bench_instructions.sh
set -euo pipefail
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"
command -v valgrind >/dev/null || { echo "bench_instructions: valgrind is not installed" >&2; exit 2; }
cargo build --release -q -p control --example step_timing --example hierarchy_steps
cargo build --release -q -p fmu-controller --lib --example exchange_instructions
cargo build --release -q -p robots --example terms_instructions

instructions() {
    local log
    log=$(valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1) || {
        # valgrind exits with the program's status; a program it stops (such as SIGILL on
        # an instruction valgrind cannot decode) has no count worth printing.
        echo "bench_instructions: valgrind could not run $*: $(grep -m1 -E 'signal|unhandled' <<<"$log")" >&2
        return 1
    }
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p' <<<"$log"
}
per_step() {
    local short long
    short=$(instructions "$@" 1000) && long=$(instructions "$@" 11000) || { echo "n/a"; return; }
    echo $(( (long - short) / 10000 ))
}
# The generated model functions (the Panda and iCub with EXAMPLE_ROBOT_DATA_DIR at build
# time, else arm7; iCub's tree_terms only then).
model_functions="terms forward_dynamics"
if [ -n "${EXAMPLE_ROBOT_DATA_DIR:-}" ]; then model_functions="$model_functions tree_terms"; fi
for function in $model_functions; do
    echo "model $function: $(per_step target/release/examples/terms_instructions "$function") instructions"
done
for law in osid resolved_acceleration cartesian_pd joint_computed_torque; do
    echo "control step arm7 $law: $(per_step target/release/examples/step_timing "$law") instructions"
done
echo "controller FMU set -> get -> doStep arm7: $(per_step target/release/examples/exchange_instructions) instructions"
# The task hierarchy bench's configurations (baxter needs EXAMPLE_ROBOT_DATA_DIR at build time).
hierarchies="arm7 spatial_tree"
if [ -n "${EXAMPLE_ROBOT_DATA_DIR:-}" ]; then hierarchies="$hierarchies baxter"; fi
for configuration in $hierarchies; do
    echo "multi-task step $configuration: $(per_step target/release/examples/hierarchy_steps "$configuration") instructions"
done
