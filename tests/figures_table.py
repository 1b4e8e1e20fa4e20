"""Print the figures recorded in build/validation/figures.jsonl as Markdown tables (for docs/validation.md)."""

from __future__ import annotations

import json
import sys
from collections import defaultdict

from repo_paths import REPO_ROOT


def main() -> int:
    path = REPO_ROOT / "build" / "validation" / "figures.jsonl"
    if not path.is_file():
        print(f"{path} does not exist: run the tests first", file=sys.stderr)
        return 1
    latest: dict[tuple, dict] = {}
    for line in path.read_text().splitlines():
        row = json.loads(line)
        key = (row["scenario"], row["robot"], row.get("law"), row.get("quantity"), row.get("step_ms"))
        latest[key] = row  # the last run wins
    by_scenario = defaultdict(list)
    for row in latest.values():
        by_scenario[row["scenario"]].append(row)
    for scenario, rows in by_scenario.items():
        columns = [c for c in rows[0] if c not in ("scenario",)]
        print(f"\n### {scenario}\n")
        print("| " + " | ".join(columns) + " |")
        print("|" + "---|" * len(columns))
        for row in rows:
            cells = [f"{row.get(c):.3g}" if isinstance(row.get(c), float) else str(row.get(c, "")) for c in columns]
            print("| " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
