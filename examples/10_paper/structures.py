"""Figs. 5, 6, 8, 9 and Tables II-III of the paper: measurements on frozen deposits ("structures").

The structure runs are the scene at Ad = 32, 480 x kappa_q = 0, 0.035, 0.079 (seed 1; Fig. 8 also
seeds 2 and 3), each run until N_dep = 1500 and writing snapshots (the deposit and the gas) at the
N_dep of FULL.snapshots. On the snapshots:
  Series 1 (Table II; Fig. 6): the structures of the basic clogging case (Ad = 480, kappa_q = 0),
    N_dep = 0 ... 800, each measured at kappa_q = 0, 0.035, 0.079, 0.107, 0.14 (test particles
    and deposit charged alike): eta(N_dep) and eta(kappa_q)/eta(0).
  Fig. 5: on one Series-1 structure, (a) the paths of a neutral and a charged test particle
    released at the same point, (b) the release maps, captured or escaped.
  Series 2 (Table II; Fig. 9a, Table III): the structures of Ad = 32, 480 x kappa_q = 0, 0.079,
    measured at kappa_q = 0, fitted with Eq. 16, eta = chi exp(-N_c/N_dep) + eta0.
  Fig. 8: phi_L (Voronoi) histograms in bins of 0.1 and means at N_dep = 500, 1000, 1500 for
    Ad = 32, 480 x kappa_q = 0, 0.035, 0.079, averaged over the seeds whose structure reached that
    N_dep (mean +- s.d. of the seeds' means); the Ad = 480 seeds are run first (minutes each), the
    Ad = 32 ones (hours) after.
The capture measurement is clog_capture (example 06) on the run's own gas and deposit, 15 x 20
nodal release points; phi_L is clog_voronoi (example 05) with the fiber and its periodic image.
"""
import csv
import statistics
from dataclasses import dataclass
from pathlib import Path

import campaign
import fits
from tables import write_csv

SERIES1_KAPPAS = (0.0, 0.035, 0.079, 0.107, 0.14)
SERIES2 = ((32.0, 0.0), (32.0, 0.079), (480.0, 0.0), (480.0, 0.079))
FIG8 = tuple((ad, k) for ad in (32.0, 480.0) for k in (0.0, 0.035, 0.079))
FIG8_SEEDS = (1, 2, 3)
FIG5_KAPPAS = (0.0, 0.079)


@dataclass(frozen=True)
class Plan:
    """The N_dep of the snapshots and of each measurement, the runs' window and size."""
    snapshots: tuple
    series1_ndep: tuple
    fig8_ndep: tuple
    fig5_ndep: int
    t_max: float  # the structure runs' window, t~; they stop at N_dep = snapshots[-1] well before
    radius_um: float


FULL = Plan(snapshots=(0, 100, 200, 300, 400, 500, 600, 700, 800, 1000, 1250, 1500),
            series1_ndep=(0, 100, 200, 300, 400, 500, 600, 700, 800), fig8_ndep=(500, 1000, 1500), fig5_ndep=200,
            t_max=300.0, radius_um=campaign.PAPER_RADIUS_UM)
QUICK = Plan(snapshots=(0, 10, 20, 30), series1_ndep=(0, 10, 20, 30), fig8_ndep=(10, 20, 30), fig5_ndep=20,
             t_max=80.0, radius_um=1.0)


def plan(quick):
    return QUICK if quick else FULL


def structure_run(figure, adhesion, kappa_q, quick, seed=1):
    setup = plan(quick)
    return campaign.scene_run(figure, kappa_q, seed, setup.t_max, setup.radius_um, adhesion,
                              ["--stop-at-deposit", str(setup.snapshots[-1]), "--snapshots", ",".join(map(str, setup.snapshots))],
                              kind="structure")


def structure_runs(quick, cases):
    return [structure_run("structures", ad, k, quick) for ad, k in cases]


def fig8_cases(quick):
    """(Ad, kappa_q, seed) of Fig. 8, in the order they run: every seed at Ad = 480 (minutes each),
    then at Ad = 32 (hours each; seed 1 is the structures' own); the quick mode seed 1 only."""
    seeds = (1,) if quick else FIG8_SEEDS
    cases = [(ad, k, s) for ad, k in FIG8 for s in seeds]
    return sorted(cases, key=lambda c: (c[0] != 480.0, c[2]))


def fig8_runs(quick):
    return [structure_run("fig8", ad, k, quick, s) for ad, k, s in fig8_cases(quick)]


def snapshot(out, run, n_dep):
    folder = Path(out) / "runs" / run.run_id
    return folder / f"snapshot_ndep_{n_dep}_deposit.csv", folder / f"snapshot_ndep_{n_dep}.gas"


# --- capture efficiency (clog_capture on a snapshot) ----------------------------------------------
def capture_measurement(out, run, n_dep, kappas, name, paths_of=None):
    """clog_capture on one snapshot at `kappas`: its release map, or (paths_of: a release map of the
    same snapshot) the two paths of Fig. 5(a)."""
    deposit, gas = snapshot(out, run, n_dep)
    command = ["clog_capture", "--deposit", deposit, "--gas-state", gas, "--grid-spacing", "2", "--fiber-x", "50",
               "--particle-radius", f"{run.particle_radius_um:g}", "--kappa", ",".join(f"{k:g}" for k in kappas),
               "--grid", "15", "20", "--threads", "1", "--allow-long", "--map", "{raw}"]
    output = Path(out) / "measurements" / f"{name}_map.csv"
    inputs, reduce = [deposit, gas], copy_table
    if paths_of:
        command[-2:] = ["--trajectories", "{raw}"]
        output = Path(out) / "measurements" / f"{name}_paths.csv"
        inputs, reduce = inputs + [paths_of], lambda raw: fig5_paths(paths_of, raw)
    return campaign.Measurement(output=output, command=command, inputs=inputs, reduce=reduce,
                                comment=f"clog_capture on {run.run_id} at N_dep = {n_dep} (Sec. III B: 15 x 20 nodal release points)")


def copy_table(raw):
    with open(raw) as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    return rows[0], rows[1:]


def efficiencies(map_path):
    """{kappa_q: (captured, released)} of a release map (kappa_q,y,z,outcome)."""
    counts = {}
    with open(map_path) as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            c = counts.setdefault(float(row["kappa_q"]), [0, 0])
            c[0] += row["outcome"] == "captured"
            c[1] += 1
    return counts


def series1_name(n_dep):
    return f"series1_ndep_{n_dep}"


def series2_name(run, n_dep):
    return f"series2_{run.run_id}_ndep_{n_dep}"


def capture_measurements(out, quick):
    setup = plan(quick)
    basic = structure_run("series1", 480.0, 0.0, quick)
    found = [capture_measurement(out, basic, n, SERIES1_KAPPAS, series1_name(n)) for n in setup.series1_ndep]
    for ad, k in SERIES2:
        run = structure_run("series2", ad, k, quick)
        found += [capture_measurement(out, run, n, (0.0,), series2_name(run, n)) for n in setup.snapshots]
    release_map = Path(out) / "measurements" / f"{series1_name(setup.fig5_ndep)}_map.csv"
    found.append(capture_measurement(out, basic, setup.fig5_ndep, FIG5_KAPPAS, f"fig5_ndep_{setup.fig5_ndep}", release_map))
    return found


def fig5_paths(release_map, raw):
    """The paths of one release point (Fig. 5a): the first point of the release map where the
    neutral test particle is captured and the charged one escapes (else the first point); the
    paths of all 300 are too many to keep."""
    with open(release_map) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    neutral, charged = ({(r["y"], r["z"]): (i, r["outcome"]) for i, r in enumerate(x for x in rows if float(x["kappa_q"]) == k)}
                        for k in FIG5_KAPPAS)
    point = next((p for p, (i, o) in neutral.items() if o == "captured" and charged.get(p, (0, ""))[1] == "escaped"),
                 next(iter(neutral)))
    index = str(neutral[point][0])
    with open(raw) as f:
        paths = [r for r in csv.reader(line for line in f if not line.startswith("#"))]
    header = paths[0]
    kept = [r for r in paths[1:] if r[header.index("particle")] == index]
    return header + ["release_y", "release_z"], [r + list(point) for r in kept]


def capture_plots(out, quick, plt):
    out = Path(out)
    setup = plan(quick)
    # Fig. 6 and Table II, Series 1: eta against N_dep per kappa_q, and eta(kappa_q)/eta(0).
    table = {}
    for n in setup.series1_ndep:
        path = out / "measurements" / f"{series1_name(n)}_map.csv"
        if path.exists():
            table[n] = efficiencies(path)
    rows = []
    if table:
        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        for i, k in enumerate(SERIES1_KAPPAS):
            pts = [(n, c[k][0] / c[k][1], fits.binomial_sigma(c[k][0] / c[k][1], c[k][1])) for n, c in sorted(table.items()) if k in c]
            axes[0].errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], fmt="o-", ms=3,
                             capsize=2, color=f"C{i}", label=rf"$\kappa_q$ = {k:g}")
            for n, c in sorted(table.items()):
                if k in c:
                    eta, eta0 = c[k][0] / c[k][1], c[0.0][0] / c[0.0][1]
                    rows.append([n, f"{k:g}", c[k][0], c[k][1], f"{eta:.4f}", f"{eta / eta0:.4f}" if eta0 else ""])
        for n, c in sorted(table.items()):
            eta0 = c[0.0][0] / c[0.0][1]
            if eta0 > 0:
                axes[1].plot(SERIES1_KAPPAS, [c[k][0] / c[k][1] / eta0 for k in SERIES1_KAPPAS], "o-", ms=3,
                             label=f"N_dep = {n}")
        axes[0].set_xlabel(r"$N_{dep}$")
        axes[0].set_ylabel(r"$\eta$ (bars: binomial s.e. of 300 test particles)")
        axes[0].legend(fontsize=7)
        axes[0].set_title("Fig. 6(a): capture efficiency on one structure per N_dep", fontsize=9)
        axes[1].set_xlabel(r"$\kappa_q$")
        axes[1].set_ylabel(r"$\eta(\kappa_q)/\eta(0)$")
        axes[1].legend(fontsize=6, ncol=2)
        axes[1].set_title("Fig. 6(b, c): scaled capture efficiency", fontsize=9)
        fig.tight_layout()
        fig.savefig(out / "fig6.png", dpi=130)
        write_csv(out / "fig6.csv", ["n_dep", "kappa_q", "captured", "released", "eta", "eta_over_eta0"], rows,
                  "Fig. 6 / Table II Series 1: eta on the structures of Ad = 480, kappa_q = 0, measured at each kappa_q")
    # Fig. 5: (b) the maps at kappa_q = 0 and 0.079 on the N_dep = FIG5 structure, (a) one point's paths.
    map_path = out / "measurements" / f"{series1_name(setup.fig5_ndep)}_map.csv"
    paths = out / "measurements" / f"fig5_ndep_{setup.fig5_ndep}_paths.csv"
    if map_path.exists() and paths.exists():
        fig5_plot(out, map_path, paths, snapshot(out, structure_run("series1", 480.0, 0.0, quick), setup.fig5_ndep)[0],
                  setup.fig5_ndep, plt)
    # Fig. 9(a) and Table III, Series 2: eta(N_dep) of four structures at kappa_q = 0, fitted with Eq. 16.
    fig, ax = plt.subplots(figsize=(5.5, 4))
    rows, rows_t = [], []
    for i, (ad, k) in enumerate(SERIES2):
        run = structure_run("series2", ad, k, quick)
        pts = []
        for n in setup.snapshots:
            path = out / "measurements" / f"{series2_name(run, n)}_map.csv"
            if path.exists():
                captured, released = efficiencies(path)[0.0]
                pts.append((n, captured / released, fits.binomial_sigma(captured / released, released)))
                rows.append([f"{ad:g}", f"{k:g}", n, captured, released, f"{captured / released:.4f}"])
        if not pts:
            continue
        label = f"Ad = {ad:g}, kappa_q = {k:g}"
        ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], fmt="os^D"[i], ms=4, capsize=2,
                    color=f"C{i}", label=label)
        eta0 = pts[0][1] if pts[0][0] == 0 else None
        fitted = [p for p in pts if p[0] > 0]
        if len(fitted) >= 3:
            try:
                fit = fits.fit_capture_growth([p[0] for p in fitted], [p[1] for p in fitted], [p[2] for p in fitted],
                                              eta0=eta0)
                grid = [max(fitted[-1][0], 1) * j / 100 for j in range(1, 101)]
                ax.plot(grid, fit.curve(grid), color=f"C{i}", lw=1)
                rows_t.append([f"{ad:g}", f"{k:g}", f"{fit.values['chi']:.3f}", f"{fit.errors['chi']:.3f}",
                               f"{fit.values['n_c']:.1f}", f"{fit.errors['n_c']:.1f}",
                               f"{eta0:.4f}" if eta0 is not None else "", fit.describe()])
            except (ValueError, RuntimeError) as e:
                print(f"fig9: no fit for {label}: {e}")
    ax.set_xlabel(r"$N_{dep}$")
    ax.set_ylabel(r"$\eta$ at $\kappa_q$ = 0")
    ax.legend(fontsize=7)
    ax.set_title(r"Fig. 9(a): $\eta$ of four structures; lines: Eq. 16, $\eta_0$ held at the clean fiber's", fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "fig9a.png", dpi=130)
    write_csv(out / "fig9a.csv", ["adhesion", "kappa_q", "n_dep", "captured", "released", "eta"], rows,
              "Fig. 9(a) / Table II Series 2: eta at kappa_q = 0 on the structures of four (Ad, kappa_q)")
    write_csv(out / "table3.csv", ["adhesion", "kappa_q", "chi", "chi_sigma", "n_c", "n_c_sigma", "eta0", "fit"], rows_t,
              "Table III: eta = chi exp(-N_c/N_dep) + eta0, eta0 held at the measured N_dep = 0 value "
              "(the paper: 0.123 for all four)")
    print(f"structures: wrote fig5, fig6, fig9a (.png/.csv), table3.csv in {out}")


def unwrapped(y, period):
    """A periodic coordinate made continuous along a path (no jump of more than half a period)."""
    out = list(y[:1])
    for value in y[1:]:
        out.append(value + period * round((out[-1] - value) / period))
    return out


def fig5_plot(out, map_path, paths, deposit, n_dep, plt):
    with open(map_path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    with open(paths) as f:
        path_rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6), gridspec_kw={"width_ratios": [2, 1, 1]})
    with open(deposit) as f:
        cake = list(csv.DictReader(f))
    from matplotlib.patches import Circle
    rp = float(cake[0]["r"]) if cake else 1.0
    for p in cake:
        axes[0].add_patch(Circle((float(p["x"]) / rp, float(p["y"]) / rp), 1.0, color="#bbbbbb", lw=0))
    for yc in (-30.0, 0.0, 30.0):  # the fiber on the seam and its periodic images (the paths are unwrapped)
        axes[0].add_patch(Circle((50.0, yc), 10.0, fill=False, color="k", lw=1))
    for i, k in enumerate(FIG5_KAPPAS):
        mine = [r for r in path_rows if float(r["kappa_q"]) == k]
        if mine:
            axes[0].plot([float(r["x"]) / rp for r in mine], unwrapped([float(r["y"]) / rp for r in mine], 30.0), color=f"C{i}",
                         label=rf"$\kappa_q$ = {k:g}")
        points = [r for r in rows if float(r["kappa_q"]) == k]
        axes[1 + i].scatter([float(r["z"]) / rp for r in points], [float(r["y"]) / rp for r in points], s=14,
                            c=["#1f77b4" if r["outcome"] == "captured" else "white" for r in points], edgecolors="#444444",
                            linewidths=0.4)
        captured = sum(r["outcome"] == "captured" for r in points)
        axes[1 + i].set_title(rf"(b) $\kappa_q$ = {k:g}: $\eta$ = {captured}/{len(points)}", fontsize=8)
        axes[1 + i].set_xlabel(r"$z/r_p$")
        axes[1 + i].set_ylabel(r"$y/r_p$")
        axes[1 + i].set_aspect("equal")
    axes[0].set_xlim(0, 120)
    axes[0].set_ylim(-32, 35)
    axes[0].set_aspect("equal")
    axes[0].set_xlabel(r"$x/r_p$")
    axes[0].set_ylabel(r"$y/r_p$ (deposit projected on x-y)")
    axes[0].legend(fontsize=7)
    axes[0].set_title(f"Fig. 5(a): one release point, N_dep = {n_dep} (Series 1 structure)", fontsize=8)
    fig.suptitle("Fig. 5(b): release points, captured (blue) or escaped (white)", fontsize=8, x=0.75)
    fig.tight_layout()
    fig.savefig(out / "fig5.png", dpi=130)
    write_csv(out / "fig5a.csv", list(path_rows[0].keys()) if path_rows else ["kappa_q"],
              [list(r.values()) for r in path_rows], f"Fig. 5(a): the two paths from one release point, N_dep = {n_dep}")
    write_csv(out / "fig5b.csv", ["kappa_q", "y", "z", "outcome"],
              [[r["kappa_q"], r["y"], r["z"], r["outcome"]] for r in rows if float(r["kappa_q"]) in FIG5_KAPPAS],
              f"Fig. 5(b): the release maps, N_dep = {n_dep}")


# --- local volume fraction (clog_voronoi on a snapshot) -------------------------------------------
BINS = [i / 10 for i in range(11)]


def voronoi_measurement(out, run, n_dep):
    deposit, _ = snapshot(out, run, n_dep)
    rp = run.particle_radius_um * 1e-6
    command = ["clog_voronoi", "--input", deposit, "--output", "{raw}", "--box", "0", f"{300 * rp:g}", "0", f"{30 * rp:g}",
               "0", f"{40 * rp:g}", "--periodic", "yz", "--fiber", f"{50 * rp:g}", "0", f"{10 * rp:g}", "--allow-long"]
    return campaign.Measurement(output=Path(out) / "measurements" / f"fig8_{run.run_id}_ndep_{n_dep}.csv",
                                command=command, inputs=[deposit], reduce=histogram,
                                comment=f"clog_voronoi on {run.run_id} at N_dep = {n_dep}: phi_L histogram, bins of 0.1")


def histogram(raw):
    """phi_L per particle -> the counts in bins of 0.1 (Fig. 8a) and the mean (finite cells), of every
    deposited particle and of those inside the deposit (cells that do not reach the inlet or outlet
    plane: clog_voronoi's reaches_box)."""
    with open(raw) as f:
        cells = [(float(r["phi_local"]), r["reaches_box"] == "1") for r in csv.DictReader(f)]
    groups = {"all": [p for p, _ in cells if p != float("inf")],
              "inside": [p for p, surface in cells if p != float("inf") and not surface]}
    def counts(phi):
        return [sum(BINS[i] <= p < BINS[i + 1] or (i == 9 and p >= 1.0) for p in phi) for i in range(10)]
    def mean(phi):
        return f"{statistics.mean(phi):.4f}" if phi else ""
    c_all, c_in = counts(groups["all"]), counts(groups["inside"])
    return (["bin_low", "bin_high", "count", "count_inside", "particles", "particles_inside", "mean_phi_local",
             "mean_phi_local_inside"],
            [[f"{BINS[i]:.1f}", f"{BINS[i + 1]:.1f}", c_all[i], c_in[i], len(groups["all"]), len(groups["inside"]),
              mean(groups["all"]), mean(groups["inside"])] for i in range(10)])


def voronoi_measurements(out, quick):
    return [voronoi_measurement(out, run, n) for run in fig8_runs(quick) for n in plan(quick).fig8_ndep]


def voronoi_plot(out, quick, plt):
    """Fig. 8(a): per structure and N_dep the histogram averaged over the seeds measured there, and
    the mean phi_L as mean +- s.d. of the seeds' means (fig8.csv: exactly what is drawn;
    fig8_seeds.csv: each seed's mean)."""
    out = Path(out)
    fig8_ndep = plan(quick).fig8_ndep
    fig, axes = plt.subplots(2, 3, figsize=(11, 6), sharex=True, sharey=True)
    rows, seed_rows = [], []
    for ax, (ad, k) in zip(axes.flat, FIG8):
        for j, n in enumerate(fig8_ndep):
            measured = []  # (seed, its table) of each seed whose structure reached N_dep = n
            for _, _, seed in (c for c in fig8_cases(quick) if c[:2] == (ad, k)):
                run = structure_run("fig8", ad, k, quick, seed)
                path = out / "measurements" / f"fig8_{run.run_id}_ndep_{n}.csv"
                if not path.exists():
                    continue
                with open(path) as f:
                    table = list(csv.DictReader(line for line in f if not line.startswith("#")))
                if int(table[0]["particles_inside"]):
                    measured.append((seed, table))
            if not measured:
                continue
            fractions = [[int(r["count_inside"]) / int(r["particles_inside"]) for r in t] for _, t in measured]
            means = [float(t[0]["mean_phi_local_inside"]) for _, t in measured]
            mean_fraction = [statistics.mean(col) for col in zip(*fractions)]
            sd_fraction = [statistics.stdev(col) if len(col) > 1 else 0.0 for col in zip(*fractions)]
            mean = statistics.mean(means)
            sd = statistics.stdev(means) if len(means) > 1 else 0.0
            seeds = "+".join(str(seed) for seed, _ in measured)
            ax.errorbar([b + 0.05 for b in BINS[:-1]], mean_fraction, yerr=sd_fraction if len(means) > 1 else None,
                        fmt="o-", ms=3, capsize=2, color=f"C{j}",
                        label=f"N_dep = {n}: " + (rf"$\bar\phi_L$ = {mean:.3f} ± {sd:.3f} ({len(means)} seeds)"
                                                  if len(means) > 1 else rf"$\bar\phi_L$ = {mean:.3f} (seed {seeds})"))
            ax.axvline(mean, color=f"C{j}", ls="--", lw=0.8)
            for i in range(10):
                rows.append([f"{ad:g}", f"{k:g}", n, seeds, BINS[i], BINS[i + 1], f"{mean_fraction[i]:.4f}",
                             f"{sd_fraction[i]:.4f}", sum(int(t[i]["count_inside"]) for _, t in measured),
                             f"{mean:.4f}", f"{sd:.4f}"])
            seed_rows += [[f"{ad:g}", f"{k:g}", n, seed, t[0]["particles_inside"], t[0]["mean_phi_local_inside"],
                           t[0]["particles"], t[0]["mean_phi_local"]] for seed, t in measured]
        ax.set_title(rf"Ad = {ad:g}, $\kappa_q$ = {k:g}", fontsize=9)
        ax.legend(fontsize=6)
    for ax in axes[-1]:
        ax.set_xlabel(r"$\phi_L$ (bins of 0.1; dashed: mean)")
    for ax in axes[:, 0]:
        ax.set_ylabel("fraction of the deposit")
    fig.suptitle("Fig. 8(a): local volume fraction of the deposited particles inside the deposit "
                 "(radical Voronoi, fiber cut out; cells reaching the inlet or outlet plane left out;\n"
                 "mean over the seeds measured, bars: their s.d.)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "fig8.png", dpi=130)
    write_csv(out / "fig8.csv", ["adhesion", "kappa_q", "n_dep", "seeds", "bin_low", "bin_high", "fraction_inside",
                                 "fraction_inside_sd", "count_inside", "mean_phi_local_inside", "mean_phi_local_inside_sd"],
              rows, "Fig. 8(a): phi_L histograms of the deposit at three N_dep (inside the deposit), the fractions and "
                    "mean phi_L averaged over the seeds listed (s.d. over them)")
    write_csv(out / "fig8_seeds.csv", ["adhesion", "kappa_q", "n_dep", "seed", "particles_inside",
                                       "mean_phi_local_inside", "particles", "mean_phi_local"],
              seed_rows, "Fig. 8: each seed's deposit at each N_dep, its mean phi_L inside the deposit and over every "
                         "deposited particle (finite cells)")
    write_deposit_losses(out, quick)
    print(f"fig8: wrote fig8.png/csv in {out}")


LOSS = 100  # a loss: N_dep falls this far below its largest value so far


def deposit_losses(times, counts):
    """The deposit's losses along a run's series: (t~ and N_dep of the peak, t~ and N_dep of the
    trough) each time N_dep falls more than LOSS below its largest value since the last loss; the
    trough is where the count stops falling."""
    losses, peak, peak_time, i = [], 0, 0.0, 0
    while i < len(counts):
        if counts[i] > peak:
            peak, peak_time = counts[i], times[i]
        if peak - counts[i] > LOSS:
            j = i
            while j + 1 < len(counts) and counts[j + 1] <= counts[j]:
                j += 1
            losses.append((peak_time, peak, times[j], counts[j]))
            peak, peak_time, i = counts[j], times[j], j
        i += 1
    return losses


def write_deposit_losses(out, quick):
    """structure_losses.csv: for each finished Fig. 8 run, its largest N_dep, every loss of more
    than LOSS particles (the cake parting from the fiber) and its end, from its series (every 0.5 t~)."""
    rows = []
    for ad, k, seed in fig8_cases(quick):
        folder = Path(out) / "runs" / structure_run("fig8", ad, k, quick, seed).run_id
        if not (folder / "summary.json").exists():
            continue
        with open(folder / "series.csv") as f:
            series = list(csv.DictReader(line for line in f if not line.startswith("#")))
        times = [float(r["time_tilde"]) for r in series]
        counts = [int(r["deposited"]) for r in series]
        top = max(range(len(counts)), key=counts.__getitem__)
        losses = deposit_losses(times, counts)
        rows.append([f"{ad:g}", f"{k:g}", seed, counts[top], f"{times[top]:.1f}", len(losses),
                     "; ".join(f"{a} at {ta:.1f} -> {b} at {tb:.1f}" for ta, a, tb, b in losses),
                     counts[-1], f"{times[-1]:.1f}", f"{float(series[-1]['k_over_k0']):.3f}"])
    write_csv(Path(out) / "structure_losses.csv",
              ["adhesion", "kappa_q", "seed", "largest_n_dep", "at_t_tilde", "losses", "each_loss", "end_n_dep",
               "end_t_tilde", "end_k_over_k0"], rows,
              f"The Fig. 8 structure runs' deposits: the largest N_dep, each fall of more than {LOSS} below the "
              "largest so far (peak -> trough, t~), and the end (N_dep, t~, k/k0); from each run's series")
