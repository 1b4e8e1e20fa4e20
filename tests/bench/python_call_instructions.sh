#!/usr/bin/env bash
# Instructions per single `terms(q, dq)` call of a generated Python module, Python's own
# share included (docs/python.md, docs/benchmarks.md): valgrind's callgrind counts a loop
# of 2,000 and one of 22,000 calls on the same state, and the difference over 20,000 is
# the per-call figure (start-up and imports cancel). Instruction counts do not move with
# the load of a shared machine (PYTHONHASHSEED=0: string hashing, and so the dict probes,
# would otherwise differ from run to run). Not part of CI.
#   bash tests/bench/python_call_instructions.sh [MODULE]   (default: panda_tcp_model)
# The module must be importable by .venv/bin/python (the Python module tests install
# panda_tcp_model, ur5_model and arm7_model); PYTHONPATH=DIR selects another build.
set -euo pipefail
cd "$(dirname "$0")/../.."
module=${1:-panda_tcp_model}
command -v valgrind >/dev/null || { echo "python_call_instructions: valgrind is not installed" >&2; exit 2; }
python=.venv/bin/python
"$python" -c "import $module" || { echo "python_call_instructions: cannot import $module" >&2; exit 2; }
program='
import sys
import numpy as np
import '"$module"' as model
q = np.linspace(-0.9, 0.9, model.DOF)
dq = np.linspace(0.5, -0.5, model.DOF)
for _ in range(int(sys.argv[1])):
    result = model.terms(q, dq)
'
instructions() {
    PYTHONHASHSEED=0 valgrind --tool=callgrind --callgrind-out-file=/dev/null "$python" -c "$program" "$1" 2>&1 |
        sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
short=$(instructions 2000)
long=$(instructions 22000)
echo "$module terms(): $(( (long - short) / 20000 )) instructions per call"
