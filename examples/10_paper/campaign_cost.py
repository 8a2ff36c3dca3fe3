#!/usr/bin/env python3
"""What the whole campaign would cost with today's binaries: replays a sample of finished runs.

The manifest's wall times are those of the binaries each run was made with, over many sittings;
this replays one or more finished runs per class (the same scene: r_p, Ad, window and options, for
whichever figures) with the given build, one core each, and scales each class's total by its
sample's today / as-run ratio (a class without a sample counts as run).

  campaign_cost.py --build build [--out docs/results/paper] [--runs ID,ID,...] [--jobs 2]
      [--known ID=CPU_S[/WALL_S],...] [--csv campaign_cost.csv]

Each replay runs the command in the run's run.log (its first line) into a scratch folder, with
OMP_NUM_THREADS=1, and is timed by its CPU time (user + system), so that other work on the machine
does not count; the CSV's header names the machine, the commit and the load. --runs defaults to
the first finished run of each class (none when --known is given); --known adds replays timed
before (the same command, its CPU seconds), so that an hours-long one need not run twice.
"""
import argparse
import csv
import os
import shlex
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


def scene(row):
    """A manifest row's class: its scene and window (the options name what ends it)."""
    return row["particle_radius_um"], row["adhesion"], row["t_end"], row["options"].split(" --snapshots")[0]


def replay(run_id, out, build, scratch):
    """CPU seconds of run_id's command (from its run.log) with build's clog_clogging."""
    command = shlex.split((out / "runs" / run_id / "run.log").read_text().splitlines()[0].lstrip("$ "))
    command[0] = str(Path(build) / "bin" / "clog_clogging")
    command[command.index("--output") + 1] = str(Path(scratch) / run_id)
    start = time.monotonic()
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               env=dict(os.environ, OMP_NUM_THREADS="1"))
    _, status, usage = os.wait4(process.pid, 0)
    if status != 0:
        raise SystemExit(f"campaign_cost: {run_id} failed (status {status}): {' '.join(command)}")
    return usage.ru_utime + usage.ru_stime, time.monotonic() - start


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", required=True, help="build folder with bin/clog_clogging")
    parser.add_argument("--out", default=str(ROOT / "docs" / "results" / "paper"), help="campaign results folder")
    parser.add_argument("--runs", default="", help="run ids to replay (default: one per class)")
    parser.add_argument("--jobs", type=int, default=1, help="replays at once")
    parser.add_argument("--known", default="", help="ID=CPU_S[/WALL_S],...: replays already timed (seconds)")
    parser.add_argument("--csv", default="campaign_cost.csv", help="output CSV, in --out")
    args = parser.parse_args()
    out = Path(args.out)
    with open(out / "manifest.csv") as f:
        rows = [r for r in csv.DictReader(f) if r["status"] == "done"]
    classes = defaultdict(list)
    for r in rows:
        classes[scene(r)].append(r)
    by_id = {r["run_id"]: r for r in rows}
    known = {}
    for item in (i for i in args.known.split(",") if i):
        run_id, seconds = item.split("=")
        cpu, _, wall = seconds.partition("/")
        known[run_id] = (float(cpu), float(wall) if wall else float("nan"))
    sample = [i for i in args.runs.split(",") if i]
    if not sample and not known:
        sample = [runs[0]["run_id"] for runs in classes.values()]
    for run_id in sample + list(known):
        if run_id not in by_id:
            raise SystemExit(f"campaign_cost: --runs: '{run_id}' is not a finished run of {out / 'manifest.csv'}")
    with tempfile.TemporaryDirectory() as scratch, ThreadPoolExecutor(max_workers=args.jobs) as pool:
        timed = dict(zip(sample, pool.map(lambda i: replay(i, out, args.build, scratch), sample)))
    timed.update(known)
    sample += list(known)
    commit = subprocess.run(["git", "-C", str(ROOT), "describe", "--always", "--dirty"], capture_output=True,
                            text=True).stdout.strip()
    machine = f"{os.uname().nodename} ({os.cpu_count()} cores)"
    lines, total_as_run, total_today = [], 0.0, 0.0
    for key, runs in sorted(classes.items()):
        as_run = sum(float(r["wall_s"]) for r in runs)
        ids = [i for i in sample if scene(by_id[i]) == key]
        ratio = (sum(timed[i][0] for i in ids) / sum(float(by_id[i]["wall_s"]) for i in ids)) if ids else 1.0
        total_as_run += as_run
        total_today += as_run * ratio
        figures = " ".join(sorted({f for r in runs for f in r["figure"].split()}))
        lines.append([figures, *key, len(runs), f"{as_run:.0f}", " ".join(ids) or "(none: as run)",
                      " ".join(f"{float(by_id[i]['wall_s']):.0f}" for i in ids),
                      " ".join(f"{timed[i][0]:.0f}" for i in ids), " ".join(f"{timed[i][1]:.0f}" for i in ids),
                      f"{ratio:.3f}", f"{as_run * ratio:.0f}"])
    lines.append(["all", "", "", "", "", len(rows), f"{total_as_run:.0f}", "", "", "", "", f"{total_today / total_as_run:.3f}",
                  f"{total_today:.0f}"])
    with open(out / args.csv, "w", newline="") as f:
        given = f"; timed before and given with --known: {' '.join(known)}" if known else ""
        f.write(f"# machine={machine}, threads=1 per run, commit={commit}, load={os.getloadavg()[0]:.2f}; "
                "the campaign's runs by class: their wall time as run, a sample replayed today (CPU s) and the "
                f"class scaled by it{given}\n")
        writer = csv.writer(f)
        writer.writerow(["figures", "particle_radius_um", "adhesion", "t_end", "options", "runs", "as_run_s", "sample", "sample_as_run_s",
                         "sample_today_cpu_s", "sample_today_wall_s", "ratio", "estimate_today_s"])
        writer.writerows(lines)
    print(f"campaign_cost: {len(rows)} runs, {total_as_run / 3600:.1f} core-hours as run, "
          f"{total_today / 3600:.1f} with today's binaries ({total_today / 3600 / (os.cpu_count() or 1):.1f} h on "
          f"{os.cpu_count()} cores); {out / args.csv}")


if __name__ == "__main__":
    sys.exit(main())
