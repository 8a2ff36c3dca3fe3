"""Fig. 2 of the paper: the side views at t~ = 120 (a) and k/k0 against t~ (c) for kappa_q = 0, 0.079
and 0.14, three seeds each; and the numbers the paper states about it (docs/reproduction.md)."""
import csv
import statistics
from pathlib import Path

import campaign
from tables import interpolate, sd, write_csv

FLAG_DEPOSITED = 2

FIG2_KAPPAS = (0.0, 0.079, 0.14)
RADII_UM = (1.0, 2.5)  # the default scene's size and the paper's (fig2 and fig2_rp2.5)


def fig2_runs(quick, radius_um=1.0):
    """The default scene (r_p = 1 um); radius_um = 2.5 is the size Fig. 2's Re = 0.087 points to."""
    seeds, t_end = ((1,), 20.0) if quick else ((1, 2, 3), 120.0)
    figure = "fig2" if radius_um == 1.0 else f"fig2_rp{radius_um:g}"
    return [campaign.scene_run(figure, k, s, t_end, radius_um)
            for s in seeds for k in FIG2_KAPPAS]  # seed-major: the first seed's side views come first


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
