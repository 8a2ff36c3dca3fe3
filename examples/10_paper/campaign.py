#!/usr/bin/env python3
"""The campaign engine of the paper's reproduction (examples/10_paper): a table of runs, a manifest,
parallel execution over the cores, resumption, and the small summary each finished run leaves.

A run is one call of clog_clogging (the scene) with its own folder. The engine
  - skips a run whose folder holds summary.json (finished);
  - restarts an interrupted clogging run from its checkpoint (final.ckpt, written every
    --checkpoint-every minutes and on SIGINT/SIGTERM), and starts the others afresh;
  - after a run, writes summary.json (parameters, wall time, the end-of-run counts, the clogging
    instant), final_particles.csv (x, y, z, r, flags of the last frame: the side views), keeps
    series.csv (every 10th row: thin_series), run.log and the snapshots, and deletes the large files (checkpoint, ParaView
    frames), so that the folder can be committed (the gas snapshots, .gas, are git-ignored);
  - keeps manifest.csv (run id, figure, parameters, seed, status, wall time, folder) up to date,
    rewritten atomically after every change;
  - parks an interrupted run for a later sitting on another machine (park): its checkpoint
    compressed into resume.ckpt.xz (about 40 % of final.ckpt), which git keeps with the run's
    series.csv and run.txt; a run without final.ckpt but with resume.ckpt.xz continues from it.
A measurement is one call of a measuring tool (clog_capture, clog_voronoi) on a finished run's
snapshots; its small result (a CSV the figures read) is written atomically, so a measurement whose
result exists is skipped and one whose snapshot is missing waits for its run.
Standard library only (matplotlib is needed by the figures, not here).
"""
import csv
import json
import lzma
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
from clog_vtk import read_series  # noqa: E402

MANIFEST_COLUMNS = ["run_id", "figure", "kappa_q", "particle_radius_um", "adhesion", "t_end", "seed", "options",
                    "status", "wall_s", "folder"]
KEPT = {"series.csv", "summary.json", "final_particles.csv", "run.log", "run.txt"}
PARKED = "resume.ckpt.xz"  # an interrupted run's checkpoint, compressed, for a sitting elsewhere (park)
# The rule by which the runs count N_dep, and so N* and the clogging instant (analysis::DepositFinder;
# docs/reproduction.md, "N_dep"). A finished run of an earlier rule is stale: it runs again (its
# dynamics are the same, its counts are not). 2: a particle stays deposited while it stays connected.
DEPOSIT_RULE = 2


@dataclass
class Run:
    """One clog_clogging run of the campaign: the scene's parameters and the figures that use it."""
    run_id: str
    figures: list
    kappa_q: float
    seed: int
    t_end: float = 120.0
    particle_radius_um: float = 1.0
    adhesion: float = 480.0
    extra: list = field(default_factory=list)  # further clog_clogging options

    def arguments(self):
        return ["--kappa-q", f"{self.kappa_q:g}", "--seed", str(self.seed), "--t-end", f"{self.t_end:g}",
                "--particle-radius", f"{self.particle_radius_um:g}", "--adhesion-parameter", f"{self.adhesion:g}",
                "--frames", "1", "--quiet", "--checkpoint-every", "5"] + self.extra


PAPER_RADIUS_UM = 2.5  # the size of the paper's main case (Figs. 2, 3a, 5-9): docs/reproduction.md, "Results"


def scene_run(figure, kappa_q, seed, t_end, radius_um=1.0, adhesion=480.0, extra=(), kind=""):
    """The campaign's run of the scene at these parameters, under its one id: figures that need the
    same run (Fig. 2's and Fig. 3's kappa_q = 0.079, say) share it; `kind` names runs of another
    purpose at the same parameters (the structures, which stop at an N_dep)."""
    size = "" if radius_um == 1.0 else f"rp{radius_um:g}_"
    stickiness = "" if adhesion == 480.0 else f"ad{adhesion:g}_"
    return Run(run_id=f"{kind + '_' if kind else ''}{size}{stickiness}k{kappa_q:g}_s{seed}", figures=[figure], kappa_q=kappa_q, seed=seed,
               t_end=t_end, particle_radius_um=radius_um, adhesion=adhesion, extra=list(extra))


class Campaign:
    def __init__(self, out, build, jobs):
        self.out = Path(out)
        self.build = Path(build)
        self.jobs = jobs
        self.lock = threading.Lock()
        self.rows = {}
        self.stop = threading.Event()
        self.out.mkdir(parents=True, exist_ok=True)
        manifest = self.out / "manifest.csv"
        if manifest.exists():
            with open(manifest) as f:
                for row in csv.DictReader(f):
                    self.rows[row["run_id"]] = row

    # --- the manifest -------------------------------------------------------------------------
    def record(self, run, status, wall=""):
        with self.lock:
            row = self.rows.get(run.run_id, {})
            row.update({"run_id": run.run_id, "figure": " ".join(sorted(set(run.figures) | set(row.get("figure", "").split()))),
                        "kappa_q": f"{run.kappa_q:g}", "particle_radius_um": f"{run.particle_radius_um:g}",
                        "adhesion": f"{run.adhesion:g}", "t_end": f"{run.t_end:g}", "seed": str(run.seed),
                        "options": " ".join(run.extra),
                        "status": status, "wall_s": wall or row.get("wall_s", ""),
                        "folder": str(self.folder(run).relative_to(self.out))})
            self.rows[run.run_id] = row
            temporary = self.out / "manifest.csv.tmp"
            with open(temporary, "w", newline="") as f:
                writer = csv.DictWriter(f, MANIFEST_COLUMNS)
                writer.writeheader()
                for key in sorted(self.rows):
                    writer.writerow({k: self.rows[key].get(k, "") for k in MANIFEST_COLUMNS})
            os.replace(temporary, self.out / "manifest.csv")

    def folder(self, run):
        return self.out / "runs" / run.run_id

    def finished(self, run):
        """Its summary exists and its counts are of the current DEPOSIT_RULE."""
        summary = self.folder(run) / "summary.json"
        return summary.exists() and json.loads(summary.read_text()).get("deposit_rule") == DEPOSIT_RULE

    # --- one run ------------------------------------------------------------------------------
    def execute(self, run):
        if self.stop.is_set():
            return
        folder = self.folder(run)
        if self.finished(run):
            return
        folder.parent.mkdir(parents=True, exist_ok=True)
        command = [str(self.build / "bin" / "clog_clogging"), "--output", str(folder)] + run.arguments()
        (folder / "summary.json").unlink(missing_ok=True)  # a stale run's (finished() said so)
        checkpoint = folder / "final.ckpt"
        if not checkpoint.exists() and (folder / PARKED).exists():  # parked in an earlier sitting
            temporary = folder / "final.ckpt.tmp"
            with lzma.open(folder / PARKED, "rb") as src, open(temporary, "wb") as dst:
                shutil.copyfileobj(src, dst)
            os.replace(temporary, checkpoint)
        resumed = checkpoint.exists() and (folder / "run.txt").exists()
        command += ["--restart", str(checkpoint)] if resumed else ["--overwrite"]
        identity = (folder / "run.txt").read_text() if resumed else ""
        if resumed and "gas_tolerance" not in identity:
            command += ["--gas-tolerance", "1e-8"]  # begun before the option existed: continue as it began
        if resumed and "two_level_substeps" not in identity:
            command += ["--collision-step", "adaptive"]  # begun under one level (before it was example 08's default)
        if resumed and "coulomb_refresh_distance" not in identity:
            command += ["--coulomb-refresh-distance", "0"]  # begun with a field every particle step (the default before)
        self.record(run, "running")
        print(f"[campaign] {'resume' if resumed else 'start '} {run.run_id}", flush=True)
        start = time.monotonic()
        with open(part_log(folder), "a") as log:
            log.write(f"$ {' '.join(command)}\n")
            log.flush()
            process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT,
                                       env=dict(os.environ, OMP_NUM_THREADS="1"), start_new_session=True)
            while process.poll() is None:
                if self.stop.is_set():
                    process.send_signal(signal.SIGINT)  # the run writes its checkpoint and stops
                    process.wait()
                    break
                time.sleep(0.5)
        wall = time.monotonic() - start
        previous = float(self.rows.get(run.run_id, {}).get("wall_s") or 0.0) if resumed else 0.0
        if process.returncode != 0:
            status = "interrupted" if self.stop.is_set() or process.returncode in (130, 143) else "failed"
            self.record(run, status, f"{previous + wall:.1f}")
            print(f"[campaign] {status} {run.run_id} (exit {process.returncode}; log {part_log(folder)})",
                  flush=True)
            return
        shutil.move(str(part_log(folder)), str(folder / "run.log"))
        summarise(run, folder, previous + wall)
        self.record(run, "done", f"{previous + wall:.1f}")
        print(f"[campaign] done   {run.run_id} in {wall:.0f} s", flush=True)

    def run_all(self, runs):
        todo = [r for r in runs if not self.finished(r)]
        for r in runs:
            if self.finished(r):
                summary = json.loads((self.folder(r) / "summary.json").read_text())
                self.record(r, "done", f"{summary['wall_s']:.1f}")
        print(f"[campaign] {len(runs)} runs, {len(runs) - len(todo)} finished already, {len(todo)} to run "
              f"on {self.jobs} jobs", flush=True)
        previous = signal.signal(signal.SIGINT, lambda *_: self.stop.set())
        try:
            with ThreadPoolExecutor(max_workers=self.jobs) as pool:
                list(pool.map(self.execute, todo))
        finally:
            signal.signal(signal.SIGINT, previous)
        if self.stop.is_set():
            sys.exit("[campaign] interrupted: rerun the same command to resume (finished runs are kept, "
                     "interrupted ones continue from their checkpoints)")
        failed = [r.run_id for r in runs if self.rows.get(r.run_id, {}).get("status") == "failed"]
        if failed:
            sys.exit(f"[campaign] failed runs: {' '.join(failed)} (see their .log.part files)")


@dataclass
class Measurement:
    """One call of a measuring tool: `command` (its first word a tool of the build's bin/, `{raw}`
    standing for a scratch file the tool writes), the snapshot files it needs, and `reduce`, which
    turns the scratch file into the rows of `output` (a small CSV: header, then rows)."""
    output: Path
    command: list
    inputs: list
    reduce: object  # callable(raw path) -> (header, rows)
    comment: str = ""


def measure(build, m):
    """Runs one measurement unless its result exists; False when a snapshot it needs is missing."""
    if m.output.exists():
        return True
    if not all(Path(i).exists() for i in m.inputs):
        return False
    m.output.parent.mkdir(parents=True, exist_ok=True)
    raw = m.output.with_name(m.output.name + ".raw.part")
    command = [str(Path(build) / "bin" / m.command[0])] + [str(a).replace("{raw}", str(raw)) for a in m.command[1:]]
    result = subprocess.run(command, capture_output=True, text=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    if result.returncode != 0:
        raise SystemExit(f"campaign: measurement failed ({' '.join(command)}):\n{result.stdout}{result.stderr}")
    header, rows = m.reduce(raw)
    temporary = m.output.with_name(m.output.name + ".tmp")
    with open(temporary, "w", newline="") as f:
        f.write(f"# {m.comment or ' '.join(m.command)}\n")
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(rows)
    os.replace(temporary, m.output)
    raw.unlink(missing_ok=True)
    return True


def measure_all(build, measurements, jobs):
    """Every measurement whose inputs exist, `jobs` at once, in passes until none can be made (a
    measurement may need another's result); prints how many wait for their runs."""
    unique = {str(m.output): m for m in measurements}
    todo = [m for m in unique.values() if not m.output.exists()]
    made = 0
    while todo:
        with ThreadPoolExecutor(max_workers=jobs) as pool:
            done = list(pool.map(lambda m: measure(build, m), todo))
        if not any(done):
            break
        made += done.count(True)
        todo = [m for m, d in zip(todo, done) if not d]
    print(f"[campaign] {len(unique)} measurements, {len(unique) - made - len(todo)} made already, {made} made now"
          + (f", {len(todo)} waiting for their runs' snapshots" if todo else ""), flush=True)


def part_log(folder):
    """The log of a run while it is not finished (beside its folder, which --overwrite may empty)."""
    return folder.parent / (folder.name + ".log.part")


def park(out):
    """Compresses the checkpoint of every interrupted run under out/runs into its resume.ckpt.xz
    (written atomically), so that committing the folder's small files lets a later sitting on a
    fresh machine continue it; returns the run ids parked. Run it after the campaign has stopped
    (its runs write final.ckpt when interrupted)."""
    parked = []
    for folder in sorted((Path(out) / "runs").glob("*")):
        checkpoint = folder / "final.ckpt"
        if not checkpoint.exists() or (folder / "summary.json").exists():
            continue
        temporary = folder / (PARKED + ".tmp")
        with open(checkpoint, "rb") as src, lzma.open(temporary, "wb", preset=6) as dst:
            shutil.copyfileobj(src, dst)
        os.replace(temporary, folder / PARKED)
        parked.append(folder.name)
    return parked


def summarise(run, folder, wall):
    """summary.json and final_particles.csv from the run's log and last frame; the large files go."""
    log = (folder / "run.log").read_text()
    counts = re.search(r"injected (\d+), deposited (\d+), through the gap N\* = (\d+), passed the outlet (\d+), "
                       r"in the domain (\d+), k/k0 = ([0-9.]+)", log)
    if not counts:
        raise SystemExit(f"campaign: no end-of-run line in {folder / 'run.log'}")
    clog = re.search(r"clogged at t~ = ([0-9.]+) \(N\* = (\d+), N_dep = (\d+)\)", log)
    early = re.search(r"stopped at t~ = ([0-9.]+): (.*)", log)  # --stop-at-deposit, --stop-when-clogged
    summary = {"run_id": run.run_id, "kappa_q": run.kappa_q, "seed": run.seed, "t_end": run.t_end,
               "particle_radius_um": run.particle_radius_um, "adhesion": run.adhesion, "wall_s": round(wall, 1),
               "injected": int(counts[1]), "deposited": int(counts[2]), "n_star": int(counts[3]),
               "passed_outlet": int(counts[4]), "in_domain": int(counts[5]), "k_over_k0": float(counts[6]),
               "clogged": bool(clog), "clog_time_tilde": float(clog[1]) if clog else None,
               "n_star_at_clog": int(clog[2]) if clog else None, "n_dep_at_clog": int(clog[3]) if clog else None,
               "options": run.extra, "deposit_rule": DEPOSIT_RULE, "stopped_at_tilde": float(early[1]) if early else None,
               "stopped_because": early[2] if early else None}
    time_s, last = read_series(folder / "particles.pvd")[-1]
    with open(folder / "final_particles.csv", "w") as f:
        f.write(f"# the last particle frame of {run.run_id}, t = {time_s:.6g} s (SI)\nx,y,z,r,flags\n")
        for (x, y, z), r, flags in zip(last["position"], last["radius"], last["flags"]):
            f.write(f"{x:.6e},{y:.6e},{z:.6e},{r:.6e},{int(flags)}\n")
    thin_series(folder / "series.csv")
    temporary = folder / "summary.json.tmp"
    temporary.write_text(json.dumps(summary, indent=1) + "\n")
    os.replace(temporary, folder / "summary.json")
    for path in folder.iterdir():  # snapshots (deposit .csv, gas .gas) stay for the capture measurements
        if path.name not in KEPT and not path.name.startswith("snapshot_ndep_"):
            path.unlink()


SERIES_STRIDE = 10  # rows kept: every 10th fluid step (0.5 t~ at the default 0.05), and the last


def thin_series(path):
    """Keeps every SERIES_STRIDE-th data row of a run's series (and its last), so that a finished
    run stays small enough to commit (400 kB → 40 kB for t~ = 120). Idempotent: a thinned file says so."""
    lines = path.read_text().splitlines(keepends=True)
    if any(line.startswith("# thinned") for line in lines):
        return
    comments = [line for line in lines if line.startswith("#")]
    table = [line for line in lines if not line.startswith("#")]
    header, rows = table[0], table[1:]
    kept = [row for k, row in enumerate(rows) if k % SERIES_STRIDE == 0 or k == len(rows) - 1]
    note = f"# thinned by examples/10_paper/campaign.py: every {SERIES_STRIDE}th row of {len(rows)} and the last\n"
    temporary = path.with_suffix(".csv.tmp")
    temporary.write_text("".join(comments) + note + header + "".join(kept))
    os.replace(temporary, path)


def clean_pore(folder):
    """(dP0 in Pa, P0* = dP0/(rho_f U0^2)) of a finished run, from its log's gas line."""
    found = re.search(r"dP0 = ([0-9.]+) Pa .*P0\* = dP0/\(rho_f U0\^2\) = ([0-9.]+)", (Path(folder) / "run.log").read_text())
    if not found:
        raise SystemExit(f"campaign: no clean-pore line in {Path(folder) / 'run.log'}")
    return float(found[1]), float(found[2])


def load_summaries(out, runs, current_counts=False):
    """The summaries and series of the finished runs among `runs` (a dict by run id); with
    current_counts, only those whose N_dep, N* and clogging instant are of DEPOSIT_RULE."""
    found = {}
    for run in runs:
        folder = Path(out) / "runs" / run.run_id
        if (folder / "summary.json").exists():
            summary = json.loads((folder / "summary.json").read_text())
            if current_counts and summary.get("deposit_rule") != DEPOSIT_RULE:
                continue
            with open(folder / "series.csv") as f:
                summary["series"] = list(csv.DictReader(line for line in f if not line.startswith("#")))
            summary["folder"] = folder
            found[run.run_id] = summary
    return found
