"""The campaign report: one self-contained HTML file (plots as embedded PNG, no script)."""

from __future__ import annotations

import base64
import html
import io
import json
import math
from pathlib import Path

import pyarrow.parquet as pq

from mil.campaign_file import METRICS, Criterion


def _figure_png(figure) -> str:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=90, bbox_inches="tight")
    import matplotlib.pyplot as plt

    plt.close(figure)
    return "data:image/png;base64," + base64.b64encode(buffer.getvalue()).decode()


def _fmt(value) -> str:
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        if math.isinf(value):
            return "∞"
        return f"{value:.4g}"
    return html.escape(str(value))


def write_report(directory: Path) -> Path:
    """Render DIR/report.html from runs.parquet, worst_series.parquet, summary.json and the
    echoed campaign file; returns its path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    directory = Path(directory)
    manifest = json.loads((directory / "manifest.json").read_text())
    summary = json.loads((directory / "summary.json").read_text())
    runs = pq.read_table(directory / "runs.parquet").to_pylist()
    worst = pq.read_table(directory / "worst_series.parquet").to_pylist()
    variables = manifest["variables"]
    criteria = manifest["criteria"]
    metric_names = list(dict.fromkeys([c["metric"] for c in criteria] + ["rms_pos", "max_pos"]))
    verdict = summary["verdict"]
    colour = {"PASS": "#1a7f37", "FAIL": "#cf222e"}.get(verdict, "#9a6700")

    images: list[tuple[str, str]] = []
    # Metric distributions.
    columns = min(3, len(metric_names))
    rows_n = math.ceil(len(metric_names) / columns)
    figure, axes = plt.subplots(rows_n, columns, figsize=(4.2 * columns, 3.0 * rows_n), squeeze=False)
    for axis, metric in zip(axes.flat, metric_names):
        values = [r[metric] for r in runs if math.isfinite(r[metric])]
        axis.hist(values, bins=min(30, max(5, len(values) // 3)), color="#4c72b0")
        for c in criteria:
            if c["metric"] == metric:
                for bound in ("min", "max"):
                    if c.get(bound) is not None:
                        axis.axvline(c[bound], color="#cf222e", linestyle="--", label=f"{bound} {c[bound]:g}")
                axis.legend(fontsize=7)
        axis.set_title(f"{metric}", fontsize=9)
        axis.set_xlabel(METRICS[metric], fontsize=7)
    for axis in list(axes.flat)[len(metric_names):]:
        axis.axis("off")
    figure.suptitle("Metric distributions over all runs")
    images.append(("Metric distributions", _figure_png(figure)))

    # Each metric against each swept variable.
    if variables:
        figure, axes = plt.subplots(len(metric_names), len(variables),
                                    figsize=(3.6 * len(variables), 2.8 * len(metric_names)), squeeze=False)
        for i, metric in enumerate(metric_names):
            for j, variable in enumerate(variables):
                axis = axes[i][j]
                for ok, mark in ((True, "#1a7f37"), (False, "#cf222e")):
                    points = [(r[variable], r[metric]) for r in runs if r["passed"] == ok and math.isfinite(r[metric])]
                    if points:
                        axis.scatter(*zip(*points), s=12, color=mark, label="pass" if ok else "fail")
                if i == len(metric_names) - 1:
                    axis.set_xlabel(variable, fontsize=8)
                if j == 0:
                    axis.set_ylabel(metric, fontsize=8)
                axis.tick_params(labelsize=7)
        axes[0][0].legend(fontsize=7)
        figure.suptitle("Metrics against the swept variables (green pass, red fail)")
        images.append(("Metrics against swept variables", _figure_png(figure)))

    # Worst runs' error over time.
    if worst:
        figure, (top, bottom) = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
        by_run: dict[int, list] = {}
        for row in worst:
            by_run.setdefault(row["run_index"], []).append(row)
        for index, rows in by_run.items():
            t = [r["time"] for r in rows]
            top.plot(t, [r["err_pos"] * 1e3 for r in rows], label=f"run {index}")
            bottom.plot(t, [r["err_ori"] for r in rows], label=f"run {index}")
        top.set_ylabel("position error [mm]")
        bottom.set_ylabel("orientation error [rad]")
        bottom.set_xlabel("time [s]")
        top.legend(fontsize=7)
        top.set_title("Worst runs: tracking error over time")
        images.append(("Worst runs over time", _figure_png(figure)))

    campaign_text = (directory / "campaign.toml").read_text()
    header = ["run", *variables, *metric_names, "verdict", "failed criteria"]
    shown = sorted(runs, key=lambda r: (r["passed"], -r["severity"], r["run_index"]))[:500]
    table_rows = []
    for r in shown:
        cells = [str(r["run_index"]), *(_fmt(r[v]) for v in variables), *(_fmt(r[m]) for m in metric_names),
                 '<span class="pass">pass</span>' if r["passed"] else '<span class="fail">fail</span>',
                 html.escape(r["failed"])]
        table_rows.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
    criteria_rows = "".join(
        f"<tr><td>{html.escape(c['metric'])}</td><td>{html.escape(METRICS[c['metric']])}</td>"
        f"<td>{_fmt(c.get('min')) if c.get('min') is not None else ''}</td>"
        f"<td>{_fmt(c.get('max')) if c.get('max') is not None else ''}</td>"
        f"<td>{sum(1 for r in runs if not Criterion(c['metric'], c['min'], c['max']).passes(r[c['metric']]))}</td></tr>"
        for c in criteria)
    figures = "".join(f'<h2>{html.escape(title)}</h2><img alt="{html.escape(title)}" src="{src}">'
                      for title, src in images)
    note = "" if len(shown) == len(runs) else f"<p>The {len(shown)} worst of {len(runs)} runs.</p>"
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<title>Campaign report: {html.escape(manifest['name'])}</title>
<style>
body {{ font-family: sans-serif; margin: 2em; max-width: 1200px; color: #1f2328; }}
.verdict {{ display: inline-block; padding: .3em .8em; color: white; background: {colour};
            font-size: 1.6em; font-weight: bold; border-radius: .3em; }}
table {{ border-collapse: collapse; font-size: .85em; }}
td, th {{ border: 1px solid #d0d7de; padding: .2em .5em; text-align: right; }}
th {{ background: #f6f8fa; }}
.pass {{ color: #1a7f37; font-weight: bold; }} .fail {{ color: #cf222e; font-weight: bold; }}
img {{ max-width: 100%; }} pre {{ background: #f6f8fa; padding: 1em; overflow-x: auto; }}
</style></head><body>
<h1>{html.escape(manifest['name'])}</h1>
<p>{html.escape(manifest.get('description', ''))}</p>
<p id="verdict" class="verdict">{verdict}</p>
<p>{summary['passed']} of {summary['runs']} runs passed ({summary['pass_fraction']:.1%}; the campaign passes at
≥ {summary['required_fraction']:.1%}); {summary['finished']} of {summary['runs']} runs finished.
Swept: {html.escape(', '.join(variables) or 'nothing')}. Scenario: {html.escape(manifest['scenario'])}.</p>
<h2>Acceptance criteria</h2>
<table><tr><th>metric</th><th>meaning</th><th>min</th><th>max</th><th>runs failing it</th></tr>{criteria_rows}</table>
{figures}
<h2>Runs (failing and worst first)</h2>{note}
<table id="runs"><tr>{''.join(f'<th>{html.escape(h)}</th>' for h in header)}</tr>{''.join(table_rows)}</table>
<h2>Campaign file</h2>
<pre id="campaign-file">{html.escape(campaign_text)}</pre>
</body></html>
"""
    path = directory / "report.html"
    temporary = directory / ".report.html.tmp"
    temporary.write_text(page)
    temporary.replace(path)
    return path
