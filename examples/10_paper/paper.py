#!/usr/bin/env python3
"""The paper's figures from one command: the runs of each figure, then its PNG and the CSV of exactly
what the PNG shows (examples/10_paper/README.md; scripts/reproduce_paper.sh calls this).

    paper.py run    [--only fig2,...] [--quick] [--jobs N] [--out DIR] [--build DIR] [--window T]
    paper.py plot   [--only fig2,...] [--quick] [--out DIR]
    paper.py status [--out DIR]

run executes the runs the figures need (campaign.py: parallel, resumable, a manifest), then
draws the figures. --quick: fewer seeds and shorter windows, to show the pipeline working.
Figures so far: fig2 (side views at t~ = 120 and k/k0 against t~ for kappa_q = 0, 0.079, 0.14, the default
scene, r_p = 1 um) and fig2_rp2.5 (the same at r_p = 2.5 um, the size Fig. 2's Re = 0.087 points to).
"""
import argparse
import csv
import statistics
import sys
from pathlib import Path

import campaign

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
FLAG_DEPOSITED = 2


# --- Fig. 2: the clogging-to-nonclogging transition with kappa_q -------------------------------------
FIG2_KAPPAS = (0.0, 0.079, 0.14)


def fig2_runs(quick, radius_um=1.0):
    """The default scene (r_p = 1 um); radius_um = 2.5 is the size Fig. 2's Re = 0.087 points to."""
    seeds, t_end = ((1,), 20.0) if quick else ((1, 2, 3), 120.0)
    prefix = "" if radius_um == 1.0 else f"rp{radius_um:g}_"
    figure = "fig2" if radius_um == 1.0 else f"fig2_rp{radius_um:g}"
    return [campaign.Run(run_id=f"{prefix}k{k:g}_s{s}", figures=[figure], kappa_q=k, seed=s, t_end=t_end,
                         particle_radius_um=radius_um)
            for s in seeds for k in FIG2_KAPPAS]  # seed-major: the first seed's side views come first


def write_csv(path, header, rows, comment):
    with open(path, "w", newline="") as f:
        f.write(f"# {comment}\n")
        writer = csv.writer(f)
        writer.writerow(header)
        writer.writerows(rows)


def fig2_plot(out, runs, plt, tag=""):
    """fig2a, fig2c and fig2_numbers (with `tag` in the names, e.g. "_rp2.5")."""
    done = campaign.load_summaries(out, runs)
    if not done:
        print("fig2: no finished runs yet")
        return
    t_end = max(r.t_end for r in runs)
    seeds = sorted({r.seed for r in runs})
    # (c) k/k0 against t~, mean ± s.d. over the seeds, on a grid of 1 t~ (t_end/50 for short
    # windows; each run's series interpolated linearly; rows come every fluid step, 0.05 t~).
    step = 1.0 if t_end >= 50 else t_end / 50
    grid = [i * step for i in range(round(t_end / step) + 1)]
    rows_c = []
    fig, ax = plt.subplots(figsize=(6, 4))
    for k in FIG2_KAPPAS:
        curves = [interpolate(s["series"], grid) for s in done.values() if s["kappa_q"] == k]
        if not curves:
            continue
        mean = [statistics.mean(c[i] for c in curves) for i in range(len(grid))]
        spread = [sd([c[i] for c in curves]) for i in range(len(grid))]
        rows_c += [[f"{k:g}", f"{t:g}", f"{m:.5f}", f"{d:.5f}", len(curves)] for t, m, d in zip(grid, mean, spread)]
        line, = ax.plot(grid, mean, label=rf"$\kappa_q$ = {k:g} ({len(curves)} seeds)")
        ax.fill_between(grid, [m - d for m, d in zip(mean, spread)], [m + d for m, d in zip(mean, spread)],
                        color=line.get_color(), alpha=0.2, lw=0)
    ax.set_xlabel(r"$\tilde t = t\,U_0/r_f$")
    ax.set_ylabel(r"$k/k_0$")
    ax.set_ylim(0, 1.05)
    ax.set_xlim(0, t_end)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"Fig. 2(c): scaled permeability, mean ± s.d. over seeds (libclog, r_p = {runs[0].particle_radius_um:g} um)",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(Path(out) / f"fig2c{tag}.png", dpi=130)
    write_csv(Path(out) / f"fig2c{tag}.csv", ["kappa_q", "time_tilde", "k_over_k0_mean", "k_over_k0_sd", "seeds"], rows_c,
              f"Fig. 2(c): k/k0 against t~, mean and s.d. over the seeds, each run's series interpolated every {step:g} t~")

    # (a) side views at the end of seed 1's runs, projected on x-y; deposited particles dark for
    # z > Z/2 and light for z < Z/2 (the paper: z > 0 dark, z < 0 light), free ones outlined.
    first = [s for s in done.values() if s["seed"] == seeds[0]]
    first.sort(key=lambda s: s["kappa_q"])
    fig, axes = plt.subplots(len(first), 1, figsize=(9, 2.6 * len(first)), squeeze=False)
    rows_a = []
    from matplotlib.patches import Circle
    for ax, s in zip(axes[:, 0], first):
        with open(s["folder"] / "final_particles.csv") as f:
            particles = list(csv.DictReader(line for line in f if not line.startswith("#")))
        rp = s["particle_radius_um"] * 1e-6
        for p in particles:
            x, y, z, r = (float(p[c]) / rp for c in "xyzr")
            deposited = int(p["flags"]) & FLAG_DEPOSITED != 0
            rows_a.append([f"{s['kappa_q']:g}", f"{x:.3f}", f"{y:.3f}", f"{z:.3f}", f"{r:.3f}", int(deposited)])
            colour = ("#1f4e79" if z > 20.0 else "#9dc3e6") if deposited else "none"
            ax.add_patch(Circle((x, y), r, facecolor=colour, edgecolor="#999999" if not deposited else "none", lw=0.4))
        for yc in (0.0, 30.0):  # the fiber on the seam y = 0 and its periodic image
            ax.add_patch(Circle((50.0, yc), 10.0, fill=False, color="k", lw=1.2))
        ax.set_xlim(0, 150)
        ax.set_ylim(0, 30)
        ax.set_aspect("equal")
        ax.set_ylabel(r"$y/r_p$")
        state = f"clogged at t~ = {s['clog_time_tilde']:.0f}" if s["clogged"] else "not clogged"
        ax.set_title(rf"$\kappa_q$ = {s['kappa_q']:g}, seed {s['seed']}, $\tilde t$ = {s['t_end']:g}: "
                     f"N_dep = {s['deposited']}, N* = {s['n_star']}, k/k0 = {s['k_over_k0']:.3f}, {state}", fontsize=8)
    axes[-1, 0].set_xlabel(r"$x/r_p$ (x > 150 $r_p$ not shown)")
    fig.suptitle("Fig. 2(a): side views (deposited: dark z > Z/2, light z < Z/2; free: outlined)", fontsize=9)
    fig.tight_layout()
    fig.savefig(Path(out) / f"fig2a{tag}.png", dpi=130)
    write_csv(Path(out) / f"fig2a{tag}.csv", ["kappa_q", "x_over_rp", "y_over_rp", "z_over_rp", "r_over_rp", "deposited"],
              rows_a, f"Fig. 2(a): every particle at the end of the seed-{seeds[0]} runs")

    # The numbers the paper states about Fig. 2, per kappa_q, for docs/reproduction.md.
    rows_n = []
    for k in FIG2_KAPPAS:
        mine = [s for s in done.values() if s["kappa_q"] == k]
        if not mine:
            continue
        at75 = [interpolate(s["series"], [min(75.0, t_end)])[0] for s in mine]
        late = [statistics.mean(interpolate(s["series"], [t for t in grid if t >= 0.75 * t_end])) for s in mine]
        clogged = [s for s in mine if s["clogged"]]
        rows_n.append([f"{k:g}", len(mine), f"{statistics.mean(at75):.3f}", f"{sd(at75):.3f}",
                       f"{statistics.mean(late):.3f}", f"{sd(late):.3f}", len(clogged),
                       " ".join(f"{s['clog_time_tilde']:.1f}" for s in clogged),
                       " ".join(str(s["n_star_at_clog"]) for s in clogged),
                       f"{statistics.mean(s['wall_s'] for s in mine):.0f}"])
    write_csv(Path(out) / f"fig2_numbers{tag}.csv",
              ["kappa_q", "seeds", "k_over_k0_at_75_mean", "k_over_k0_at_75_sd", "k_over_k0_late_mean",
               "k_over_k0_late_sd", "clogged_runs", "clog_times_tilde", "n_star_at_clog", "wall_s_mean"], rows_n,
              f"Fig. 2: k/k0 at t~ = 75 and its mean over the last quarter of the window (t~ >= {0.75 * t_end:g}), "
              "mean and s.d. over seeds; clogged runs (nothing through the gap for 10 t~)")
    print(f"fig2{tag}: wrote fig2a{tag}.png/csv, fig2c{tag}.png/csv, fig2_numbers{tag}.csv in {out}")


def sd(values):
    return statistics.stdev(values) if len(values) > 1 else 0.0


def interpolate(series, grid):
    """k/k0 of a run's series at the times of `grid` (t~), linear between rows, held past the end."""
    t = [float(r["time_tilde"]) for r in series]
    k = [float(r["k_over_k0"]) for r in series]
    values, j = [], 0
    for g in grid:
        while j + 1 < len(t) and t[j + 1] < g:
            j += 1
        if j + 1 >= len(t) or g <= t[0]:
            values.append(k[-1] if g > t[-1] else k[0])
        else:
            w = (g - t[j]) / (t[j + 1] - t[j])
            values.append((1 - w) * k[j] + w * k[j + 1])
    return values


FIGURES = {
    "fig2": (fig2_runs, fig2_plot),
    "fig2_rp2.5": (lambda quick: fig2_runs(quick, 2.5), lambda out, runs, plt: fig2_plot(out, runs, plt, "_rp2.5")),
}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("command", choices=["run", "plot", "status"])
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
            runs.setdefault(r.run_id, r)
    if a.command == "status":
        engine = campaign.Campaign(out, a.build, a.jobs)
        for run in runs.values():
            row = engine.rows.get(run.run_id, {})
            print(f"{run.run_id:24} {row.get('status', 'pending'):12} {row.get('wall_s', '')}")
        return
    if a.command == "run":
        campaign.Campaign(out, a.build, a.jobs).run_all(list(runs.values()))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    for f in figures:
        FIGURES[f][1](out, runs_of(f), plt)


if __name__ == "__main__":
    main()
