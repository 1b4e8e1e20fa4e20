"""`mil campaign run CAMPAIGN.toml [--workers N | --scheduler tcp://HOST:PORT] [--out DIR] [--resume]`
and `mil campaign report DIR`.

Exit codes: 0 the campaign passed, 1 it failed (or finished incomplete), 2 bad input
(campaign file, options, unreachable scheduler: one message naming the key and line, and
nothing written), 130 interrupted by Ctrl-C (finished runs are kept; --resume continues).
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import tomllib
from pathlib import Path

from mil.campaign_file import Campaign, CampaignError, check_scheduler_address, load_campaign


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="mil", description="Model-in-the-loop campaigns on Dask.")
    commands = parser.add_subparsers(dest="command", required=True)
    campaign = commands.add_parser("campaign", help="run or report a campaign")
    actions = campaign.add_subparsers(dest="action", required=True)
    run = actions.add_parser("run", help="run a campaign file")
    run.add_argument("campaign", type=Path, help="the campaign TOML file")
    where = run.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, help="local worker processes (default: one per core)")
    where.add_argument("--scheduler", help="address of a running Dask scheduler, tcp://HOST:PORT")
    run.add_argument("--out", type=Path, help="output directory (default: campaign-<file stem>/ beside the file)")
    run.add_argument("--resume", action="store_true", help="keep the finished runs in --out and run the rest")
    run.add_argument("--backend", choices=("native", "fmpy"), default="native",
                     help="co-simulation loop: native (Rust, default) or fmpy (the reference)")
    run.add_argument("--no-report", action="store_true", help="do not write report.html")
    report = actions.add_parser("report", help="(re)write DIR/report.html")
    report.add_argument("directory", type=Path)
    return parser


def _fail(message: str) -> int:
    print(f"mil: error: {message}", file=sys.stderr)
    return 2


def _find_build_fmus(*starts: Path) -> list[str] | None:
    """The build-fmus tool: on PATH, or `cargo run` in the repository holding one of `starts`."""
    if shutil.which("build-fmus"):
        return ["build-fmus"]
    for directory in [d for start in starts for d in (start, *start.parents)]:
        if (directory / "fmu" / "Cargo.toml").is_file() and shutil.which("cargo"):
            return ["cargo", "run", "--quiet", "--release", "--manifest-path", str(directory / "Cargo.toml"),
                    "-p", "fmu-packaging", "--bin", "build-fmus", "--"]
    return None


def _prepare(arguments) -> tuple[Campaign, Path | None]:
    """Validate everything; build FMUs from a URDF into a temporary directory."""
    campaign = load_campaign(arguments.campaign)
    built = None
    if campaign.urdf is not None:
        command = _find_build_fmus(campaign.urdf.parent, campaign.path.resolve().parent, Path.cwd())
        if command is None:
            raise campaign.located.error("robot.urdf", "building FMUs from a URDF needs the build-fmus tool "
                                                       "(on PATH, or run inside the repository with cargo)")
        built = Path(tempfile.mkdtemp(prefix="mil-fmus-"))
        robot_name = tomllib.loads(campaign.text)["robot"].get("name", campaign.urdf.stem)
        build = command + ["--urdf", str(campaign.urdf), "--name", robot_name, "--out", str(built)]
        if campaign.base:
            build += ["--base", campaign.base]
        if campaign.tip:
            build += ["--tip", campaign.tip]
        print(f"mil: building the FMUs of {campaign.urdf.name} ...", file=sys.stderr)
        done = subprocess.run(build, capture_output=True, text=True)
        if done.returncode != 0:
            shutil.rmtree(built, ignore_errors=True)
            raise campaign.located.error("robot.urdf", f"build-fmus failed: {done.stderr.strip()[-800:]}")
        campaign = load_campaign(arguments.campaign, fmu_dir=built)
    return campaign, built


def campaign_run(arguments) -> int:
    from mil.execution import Progress, SchedulerUnreachable, check_reachable, run_on_dask
    from mil.results import ResultStore, finalise
    from mil.runs import expand_sweep, make_context, run_key

    if arguments.workers is not None and arguments.workers < 1:
        return _fail(f"--workers must be ≥ 1, got {arguments.workers}")
    try:
        campaign, built = _prepare(arguments)
    except CampaignError as error:
        return _fail(str(error))
    try:
        scheduler = arguments.scheduler or (None if arguments.workers else campaign.scheduler)
        workers = arguments.workers or (None if arguments.scheduler else campaign.workers)
        if scheduler is not None:
            key, line = ("--scheduler", None) if arguments.scheduler else \
                ("execution.scheduler", campaign.located.line("execution.scheduler"))
            try:
                check_scheduler_address(scheduler, key, None)
                check_reachable(scheduler)
            except (CampaignError, SchedulerUnreachable) as error:
                where = f"{campaign.path}: key '{key}'" + (f" (line {line})" if line else "")
                return _fail(f"{where}: {error}" if isinstance(error, SchedulerUnreachable) else str(error))
        out = arguments.out or campaign.path.resolve().parent / f"campaign-{campaign.path.stem}"
        if out.exists() and any(out.iterdir()):
            if not (out / "manifest.json").exists():
                return _fail(f"{out} exists, is not empty and holds no campaign: choose another --out")
            if not arguments.resume:
                return _fail(f"{out} holds results of a campaign: add --resume to continue it, or choose another --out")
        context = make_context(campaign, arguments.backend)
        fingerprint = context.fingerprint()
        runs = expand_sweep(campaign)
        keyed = [(index, run_key(fingerprint, values), values) for index, values in enumerate(runs)]
        if len({k for _, k, _ in keyed}) != len(keyed):
            return _fail(f"{campaign.path}: the sweep produces identical runs (a random choice with repeated "
                         f"draws?); make every run distinct")
        manifest = {"name": campaign.name, "description": campaign.description, "fingerprint": fingerprint,
                    "runs": len(keyed), "variables": campaign.swept_variables, "pass_fraction": campaign.pass_fraction,
                    "worst_runs": campaign.worst_runs, "scenario": campaign.scenario["type"],
                    "criteria": [{"metric": c.metric, "min": c.min, "max": c.max} for c in campaign.acceptance],
                    "backend": arguments.backend}
        if arguments.resume and (out / "manifest.json").exists():
            previous = json.loads((out / "manifest.json").read_text())
            if previous.get("fingerprint") != fingerprint:
                return _fail(f"{out} holds a different campaign (its FMUs, parameters or scenario differ); "
                             f"--resume needs the same campaign")
        store = ResultStore(out, campaign.swept_variables)
        out.mkdir(parents=True, exist_ok=True)
        store.open(manifest, campaign.text)
        if built is not None:
            shutil.copytree(built, out / "fmus", dirs_exist_ok=True)
        todo = [item for item in keyed if item[1] not in store.finished_keys]
        skipped = len(keyed) - len(todo)
        print(f"mil: {campaign.name}: {len(keyed)} runs, {skipped} already finished (skipped), {len(todo)} to run",
              file=sys.stderr)
        from mil.metrics import verdict

        passed = [0]

        def keep(record) -> bool:
            new = store.add(record)
            if new and not record["error"] and verdict(record["metrics"], campaign.acceptance)[0]:
                passed[0] += 1
            return new

        progress = Progress(len(keyed), skipped)
        outcome = run_on_dask(context, todo, keep, workers=workers, scheduler=scheduler, progress=progress,
                              passed_so_far=lambda: passed[0])
        store.flush()
        progress.close()
        stats = {"runs": len(keyed), "skipped": skipped, "computed": outcome.computed,
                 "duplicates_dropped": outcome.duplicates_dropped, "interrupted": outcome.interrupted,
                 "not_executed": outcome.not_executed}
        if outcome.not_executed:
            print(f"mil: {len(outcome.not_executed)} runs could not be executed (first: {outcome.not_executed[0]}); "
                  f"--resume retries them", file=sys.stderr)
        (out / "last_execution.json").write_text(json.dumps(stats, indent=2))
        print(f"mil: computed {outcome.computed}, skipped {skipped}, duplicates dropped "
              f"{outcome.duplicates_dropped}", file=sys.stderr)
        if not store.part_files():
            print("mil: no run finished", file=sys.stderr)
            return 130 if outcome.interrupted else 1
        summary = finalise(out, manifest, campaign.acceptance)
        if not arguments.no_report:
            from mil.report import write_report

            report = write_report(out)
            print(f"mil: report {report}", file=sys.stderr)
        if outcome.interrupted:
            print(f"mil: interrupted: {summary['finished']} of {summary['runs']} runs kept in {out}; "
                  f"run again with --resume to finish", file=sys.stderr)
            return 130
        print(f"mil: verdict {summary['verdict']}: {summary['passed']}/{summary['runs']} runs passed", file=sys.stderr)
        return 0 if summary["verdict"] == "PASS" else 1
    finally:
        if built is not None:
            shutil.rmtree(built, ignore_errors=True)


def campaign_report(arguments) -> int:
    from mil.report import write_report
    from mil.results import finalise

    directory = arguments.directory
    if not (directory / "manifest.json").is_file():
        return _fail(f"{directory} is not a campaign output directory (no manifest.json)")
    manifest = json.loads((directory / "manifest.json").read_text())
    from mil.campaign_file import Criterion

    criteria = [Criterion(c["metric"], c["min"], c["max"]) for c in manifest["criteria"]]
    try:
        summary = finalise(directory, manifest, criteria)
    except FileNotFoundError as error:
        return _fail(str(error))
    print(f"mil: report {write_report(directory)}: verdict {summary['verdict']}", file=sys.stderr)
    return 0 if summary["verdict"] == "PASS" else 1


def main(argv: list[str] | None = None) -> int:
    arguments = _parser().parse_args(argv)
    if arguments.command == "campaign" and arguments.action == "run":
        return campaign_run(arguments)
    return campaign_report(arguments)


if __name__ == "__main__":
    sys.exit(main())
