"""The paper's statement on weak adhesion (Sec. III E): "when Ad decreases further below 12, the
deposited particles will be continuously resuspended into the fluid, and no stable cloggings can
be formed". Runs of the scene at kappa_q = 0 and Ad = 6, 12, 24 (seed 1, t~ = 0 ... 120, the
paper's size), plotted as N_dep and k/k0 against t~ beside Fig. 2's Ad = 480 runs of the same seed.
"""
from pathlib import Path

import campaign
from tables import interpolate, write_csv

ADHESIONS = (6.0, 12.0, 24.0)
QUICK = {"adhesions": (6.0,), "t_end": 20.0, "radius_um": 1.0}


def adhesion_runs(quick):
    if quick:
        return [campaign.scene_run("adhesion", 0.0, 1, QUICK["t_end"], QUICK["radius_um"], ad) for ad in QUICK["adhesions"]]
    return [campaign.scene_run("adhesion", 0.0, 1, 120.0, campaign.PAPER_RADIUS_UM, ad) for ad in ADHESIONS]


def adhesion_plot(out, runs, plt, quick=False):
    """adhesion.png/csv: N_dep and k/k0 against t~ per Ad (and Ad = 480 where Fig. 2 has it)."""
    reference = campaign.scene_run("fig2", 0.0, 1, runs[0].t_end, runs[0].particle_radius_um)
    done = campaign.load_summaries(out, runs + [reference])
    if not done:
        print("adhesion: no finished runs yet")
        return
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    rows = []
    t_end = runs[0].t_end
    grid = [t_end * i / 120 for i in range(121)]
    for s in sorted(done.values(), key=lambda s: s["adhesion"]):
        deposited = interpolate(s["series"], grid, "deposited")
        k = interpolate(s["series"], grid, "k_over_k0")
        label = f"Ad = {s['adhesion']:g}" + (", clogged" if s["clogged"] else "")
        axes[0].plot(grid, deposited, label=label)
        axes[1].plot(grid, k, label=label)
        rows += [[f"{s['adhesion']:g}", f"{t:g}", f"{d:.0f}", f"{kk:.4f}"] for t, d, kk in zip(grid, deposited, k)]
    axes[0].set_ylabel(r"$N_{dep}$")
    axes[1].set_ylabel(r"$k/k_0$")
    for ax in axes:
        ax.set_xlabel(r"$\tilde t$")
        ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)
    fig.suptitle(rf"Weak adhesion, $\kappa_q$ = 0, r_p = {runs[0].particle_radius_um:g} um, seed 1 "
                 "(the paper: below Ad = 12 no stable clog)", fontsize=9)
    fig.tight_layout()
    fig.savefig(Path(out) / "adhesion.png", dpi=130)
    write_csv(Path(out) / "adhesion.csv", ["adhesion", "time_tilde", "deposited", "k_over_k0"], rows,
              "N_dep and k/k0 against t~ for each Ad (kappa_q = 0, seed 1), each run's series interpolated")
    print(f"adhesion: wrote adhesion.png/csv in {out}")
