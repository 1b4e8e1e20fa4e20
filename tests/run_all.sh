#!/usr/bin/env bash
# THE test command: every Rust and Python test. Fails on the first failing stage.
# Needs only the Rust toolchain and python3: creates .venv from tests/requirements.txt
# and installs the few system packages the tests need (tests/setup_system.sh).
set -euo pipefail
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"

stage() { echo; echo "=== $* ($(date -u +%H:%M:%S))"; }

stage "system packages"
bash tests/setup_system.sh

stage "python virtualenv"
bash tests/setup_venv.sh
python=.venv/bin/python
EXAMPLE_ROBOT_DATA_DIR="$("$python" tests/repo_paths.py)"
export EXAMPLE_ROBOT_DATA_DIR
echo "EXAMPLE_ROBOT_DATA_DIR=$EXAMPLE_ROBOT_DATA_DIR"
# The Rust tests that use the third-party robots fail without it (the opt-out,
# ALLOW_MISSING_EXAMPLE_ROBOT_DATA=1, is never set here).
unset ALLOW_MISSING_EXAMPLE_ROBOT_DATA

stage "cargo fmt"
cargo fmt --all -- --check

stage "cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings

stage "cargo fmt + clippy: mil's native loop (its own crate, built by maturin)"
cargo fmt --manifest-path mil/Cargo.toml -- --check
cargo clippy --manifest-path mil/Cargo.toml --release --all-targets -- -D warnings

stage "build FMUs"
bash tests/fmu_builds.sh arm7 panda ur5 baxter
# fmu-interop-tests (cargo test) imports these fresh FMUs with the crates.io `fmi` crate.
export FMU_DIR="$repo_root/build/fmus/arm7"

stage "cargo test"
# This run's figures (the Rust tests' and then pytest's) start from an empty file, so the
# check below compares the docs with this run alone (the previous run's records are kept
# beside it).
figures=build/validation/figures.jsonl
if [ -f "$figures" ]; then mv -f "$figures" "$figures.previous"; fi
cargo test --workspace --release

stage "pytest"
"$python" -m pytest -q tests/

stage "cargo clippy: the generated Python module projects pytest built"
# The projects `codegen generate … --python` writes are code users build: a chain with the
# lane kernel and a whole tree, warnings denied.
for project in arm7 tiago_tree; do
  CARGO_TARGET_DIR="$repo_root/target/generated-python" cargo clippy --quiet --release \
    --manifest-path "target/generated-python-projects/$project/Cargo.toml" -- -D warnings
done

stage "docs tables vs this run's figures"
# Every generated table of docs/ (tests/figures_table.py): each figure within 10× of what
# this run measured, and no figure the run did not record.
"$python" tests/figures_table.py --check

stage "all tests passed"
