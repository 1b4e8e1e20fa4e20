#!/usr/bin/env bash
# Create or refresh the virtualenv at <repo>/.venv from tests/requirements.txt, plus the
# campaign package mil/ (Python + its Rust loop, built by maturin with cargo).
# Idempotent: packages are (re)installed only when the requirements file (or mil/'s
# sources) changed, tracked by SHA-256 stamps stored inside the venv.
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv_dir="${VENV_DIR:-$repo_root/.venv}"
requirements="$repo_root/tests/requirements.txt"
stamp="$venv_dir/.requirements.sha256"
python="${PYTHON:-python3}"

if ! command -v "$python" >/dev/null 2>&1; then
    echo "setup_venv: '$python' not found; Python 3 is required" >&2
    exit 1
fi

if [ ! -x "$venv_dir/bin/python" ]; then
    echo "setup_venv: creating $venv_dir"
    if ! "$python" -m venv "$venv_dir"; then
        echo "setup_venv: '$python -m venv' failed (on Debian/Ubuntu: apt-get install python3-venv)" >&2
        rm -rf "$venv_dir"
        exit 1
    fi
fi

wanted="$(sha256sum "$requirements" | cut -d' ' -f1)"
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$wanted" ]; then
    echo "setup_venv: $venv_dir requirements are up to date"
else
    echo "setup_venv: installing $requirements"
    "$venv_dir/bin/python" -m pip install --quiet --upgrade pip
    "$venv_dir/bin/python" -m pip install --quiet -r "$requirements"
    echo "$wanted" > "$stamp"
    rm -f "$venv_dir/.mil.sha256"
fi

# The campaign package: rebuilt when any of its sources changed (maturin is pinned in
# requirements.txt, so no isolated build environment is fetched).
mil_stamp="$venv_dir/.mil.sha256"
mil_wanted="$(cd "$repo_root/mil" && find Cargo.toml Cargo.lock pyproject.toml src python -type f \
    ! -name '*.so' ! -path '*__pycache__*' | LC_ALL=C sort | xargs sha256sum | sha256sum | cut -d' ' -f1)"
if [ -f "$mil_stamp" ] && [ "$(cat "$mil_stamp")" = "$mil_wanted" ]; then
    echo "setup_venv: mil is up to date"
else
    echo "setup_venv: building and installing mil/ (cargo + maturin)"
    PATH="$venv_dir/bin:$PATH" "$venv_dir/bin/python" -m pip install --quiet --no-build-isolation --no-deps --force-reinstall "$repo_root/mil"
    echo "$mil_wanted" > "$mil_stamp"
fi
echo "setup_venv: done"
