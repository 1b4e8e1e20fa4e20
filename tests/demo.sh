#!/usr/bin/env bash
# README's main command: build the default robot's FMUs (models/arm7.urdf) and
# co-simulate controller + plant tracking a circle; prints the tracking figures and
# writes plots to build/demo/.
set -euo pipefail
repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$repo_root"

bash tests/setup_venv.sh
bash tests/fmu_builds.sh arm7
.venv/bin/python tests/demo.py "$@"
