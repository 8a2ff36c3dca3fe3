#!/usr/bin/env python3
"""The paper's figures from one command: the runs of each figure, then its PNG and the CSV of exactly
what the PNG shows (examples/10_paper/README.md; scripts/reproduce_paper.sh calls this).

    paper.py run     [--only fig2,...] [--quick] [--jobs N] [--out DIR] [--build DIR] [--window T]
    paper.py measure [--only fig2,...] [--quick] [--jobs N] [--out DIR] [--build DIR]
    paper.py plot    [--only fig2,...] [--quick] [--out DIR]
    paper.py status  [--out DIR]
    paper.py park    [--out DIR]

run executes the runs the figures need (campaign.py: parallel, resumable, a manifest), then the
measurements on their snapshots, then draws the figures; measure makes the measurements that the
finished runs allow and draws (it starts no run: safe beside a running campaign); park, after a
stopped campaign, compresses each interrupted run's checkpoint into its resume.ckpt.xz so that
committing the run folders lets a later sitting on a fresh machine continue them. --quick: fewer seeds and shorter windows,
to show the pipeline working. The figures (--only):
  fig2        Fig. 2(a, c): side views at t~ = 120, k/k0 against t~, kappa_q = 0, 0.079, 0.14 (fig2.py)
  fig2_rp2.5  the same at r_p = 2.5 um, the size Fig. 2's Re = 0.087 points to
  fig3        Figs. 3(a, b) and 4: N* against kappa_q at four St, the fits, the phase diagram (kappa_series.py)
  capture     Figs. 5, 6, 9(a), Tables II-III: capture efficiency on frozen structures (structures.py)
  fig8        Fig. 8(a): phi_L histograms of the structures (structures.py)
  adhesion    Sec. III E: no stable clog below Ad = 12 (adhesion_threshold.py)
"""
import argparse
from pathlib import Path

import adhesion_threshold
import campaign
import fig2
import kappa_series
import structures

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]


FIGURES = {  # name: (its runs, its measurements on their snapshots, its plot)
    "fig2": (fig2.fig2_runs, None, lambda out, runs, plt, quick: fig2.fig2_plot(out, runs, plt)),
    "fig2_rp2.5": (lambda quick: fig2.fig2_runs(quick, 2.5), None,
                   lambda out, runs, plt, quick: fig2.fig2_plot(out, runs, plt, "_rp2.5")),
    "fig3": (kappa_series.kappa_runs, None, kappa_series.kappa_plot),
    "capture": (lambda quick: structures.structure_runs(quick, [(480.0, 0.0)] + list(structures.SERIES2)),
                structures.capture_measurements, lambda out, runs, plt, quick: structures.capture_plots(out, quick, plt)),
    "fig8": (structures.fig8_runs, structures.voronoi_measurements,
             lambda out, runs, plt, quick: structures.voronoi_plot(out, quick, plt)),
    "adhesion": (adhesion_threshold.adhesion_runs, None, adhesion_threshold.adhesion_plot),
}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("command", choices=["run", "measure", "plot", "status", "park"])
    parser.add_argument("--only", default=",".join(FIGURES), help="comma-separated figures (default: all)")
    parser.add_argument("--quick", action="store_true", help="fewer seeds, shorter windows")
    parser.add_argument("--jobs", type=int, default=2, help="runs at once (one core each)")
    parser.add_argument("--out", default=str(ROOT / "docs" / "results" / "paper"), help="results folder")
    parser.add_argument("--build", default=str(ROOT / "build"), help="CMake build folder with bin/clog_clogging")
    parser.add_argument("--window", type=float, default=0.0,
                        help="override every run's window t~ (the pipeline's smoke test; 0: the figures' own)")
    a = parser.parse_args()
    figures = [f for f in a.only.split(",") if f]
    unknown = [f for f in figures if f not in FIGURES]
    if unknown:
        parser.error(f"--only: unknown figure(s) {', '.join(unknown)} (valid: {', '.join(FIGURES)})")
    if not 1 <= a.jobs <= 64:
        parser.error(f"--jobs {a.jobs} is out of range (valid: 1 to 64)")
    out = Path(a.out) / ("quick" if a.quick else "")
    def runs_of(figure):
        found = FIGURES[figure][0](a.quick)
        for r in found:
            r.t_end = a.window or r.t_end
        return found

    runs = {}
    for f in figures:
        for r in runs_of(f):
            kept = runs.setdefault(r.run_id, r)
            kept.figures = sorted(set(kept.figures) | set(r.figures))
    if a.command == "park":
        parked = campaign.park(out)
        print(f"[campaign] parked {len(parked)} interrupted run(s): {' '.join(parked) or '-'}; commit their "
              f"folders' resume.ckpt.xz, series.csv and run.txt to continue them elsewhere")
        return
    if a.command == "status":
        engine = campaign.Campaign(out, a.build, a.jobs)
        for run in runs.values():
            row = engine.rows.get(run.run_id, {})
            print(f"{run.run_id:24} {row.get('status', 'pending'):12} {row.get('wall_s', '')}")
        return
    if a.command == "run":
        campaign.Campaign(out, a.build, a.jobs).run_all(list(runs.values()))
    if a.command in ("run", "measure"):
        measurements = [m for f in figures if FIGURES[f][1] for m in FIGURES[f][1](out, a.quick)]
        if measurements:
            campaign.measure_all(a.build, measurements, a.jobs)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    for f in figures:
        FIGURES[f][2](out, runs_of(f), plt, a.quick)


if __name__ == "__main__":
    main()
