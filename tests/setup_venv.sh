#!/usr/bin/env bash
# Create or refresh the virtualenv at <repo>/.venv from tests/requirements.txt.
# Idempotent: packages are (re)installed only when the requirements file changed,
# tracked by a SHA-256 stamp stored inside the venv.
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
    echo "setup_venv: $venv_dir is up to date"
    exit 0
fi

echo "setup_venv: installing $requirements"
"$venv_dir/bin/python" -m pip install --quiet --upgrade pip
"$venv_dir/bin/python" -m pip install --quiet -r "$requirements"
echo "$wanted" > "$stamp"
echo "setup_venv: done"
