"""Operations per step of one generated function, from the section comments the emitter
writes (`// body panda_link4: RNEA body force`, docs/codegen.md §4): where a function's
operation count goes. Not part of CI.

    codegen generate URDF --tip TIP --module /tmp/model.rs -q
    .venv/bin/python tests/bench/section_op_counts.py /tmp/model.rs terms

Each `+ - * /` and unary minus of a statement counts as one operation (the sine–cosine
pairs are not counted); a statement is counted under the last comment above it, with the
body name dropped, so the rows sum the same step over every body. The output stores at
the end of the function form the row "outputs". The total is the count in the function's
doc comment less its `trig` (a negative literal would count once more: the emitter writes
none in products today; for the Panda's `terms` 1267 = 1274 − 7).
"""

from __future__ import annotations

import argparse
import re
import sys
from collections import Counter
from pathlib import Path

OPERATOR = re.compile(r"(?<![eE])[-+*/](?!=)")


def function_body(text: str, name: str) -> list[str]:
    """The lines of `fn {name}_body` (the emitter's straight-line body) up to its `}`."""
    lines = text.splitlines()
    start = next((i for i, line in enumerate(lines) if line.startswith(f"fn {name}_body(")), None)
    if start is None:
        raise SystemExit(f"section_op_counts: no `fn {name}_body(` in the module")
    end = next(i for i in range(start + 1, len(lines)) if lines[i] == "}")
    return lines[start + 1:end]


def step_name(comment: str) -> str:
    """`body panda_link4: RNEA body force` → `RNEA body force`; `M: column 3 (panda_link4)`
    → `M: column`."""
    text = re.sub(r"^body \S+: ", "", comment)
    text = re.sub(r" \(\S+\)$", "", text)
    text = re.sub(r" of body \S+", "", text)
    return re.sub(r" \d+$", "", text)


def count(lines: list[str]) -> Counter:
    steps: Counter = Counter()
    step = "start"
    for line in lines:
        text = line.strip()
        if text.startswith("//"):
            step = step_name(text[2:].strip())
            continue
        if text.startswith("out"):
            step = "outputs"
        if "=" not in text:
            continue
        steps[step] += len(OPERATOR.findall(text.split("=", 1)[1]))
    return steps


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("module", type=Path, help="a module written by `codegen generate --module`")
    parser.add_argument("function", help="e.g. terms, coriolis, mass_matrix")
    arguments = parser.parse_args()
    steps = count(function_body(arguments.module.read_text(), arguments.function))
    for step, operations in steps.most_common():
        print(f"{operations:6d}  {step}")
    print(f"{sum(steps.values()):6d}  total")
    return 0


if __name__ == "__main__":
    sys.exit(main())
