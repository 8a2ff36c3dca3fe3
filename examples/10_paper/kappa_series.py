"""Figs. 3 and 4 of the paper: the clogging-nonclogging transition against kappa_q at four Stokes
numbers. Each (r_p, kappa_q) is three seeds of the scene, t~ = 0 ... 120 (Fig. 2's window, so that
Fig. 2's runs are shared).

  fig3a  N* (through the gap before the clog) against kappa_q at the main size, kappa_q,crit marked
  fig3b  N~* = N0*/N*(kappa_q) against kappa_q/kappa_q,crit for the four St, fitted with
         N~* = 1 - (kappa_q/kappa_q,crit)^lambda (fits.fit_penetration_drop)
  fig4   the phase diagram kappa_q against 1/P0*: clogged and open runs, kappa_q,crit and the fit
         kappa_q,crit = A (1/P0*)^beta (fits.fit_power_law; the paper: beta = -1.44)

kappa_q,crit follows the paper's definition (Sec. III A): the smallest kappa_q at which none of the
three runs clogs; it lies above the largest kappa_q below it at which some run clogs, and that
bracket is its uncertainty. A run that has not clogged by the end of the window gives N* at the end,
a lower bound.
"""
import math
import statistics
from pathlib import Path

import campaign
import fig2
import fits
from tables import sd, write_csv

RADII_UM = (2.5, 1.0, 5.0, 3.0)  # St = 0.78, 0.31, 1.55, 0.93 (docs/reproduction.md, "cases"), in the order run:
                                 # the paper's size first (Fig. 3a), then the widest spread of St (Fig. 4)
KAPPAS = (0.0, 0.035, 0.079, 0.107, 0.14, 0.2)
MORE_KAPPAS = {1.0: (0.28,)}     # r_p = 1 um still clogs at 0.14 (Fig. 2)
SEEDS = (1, 2, 3)
QUICK = {"radii": (1.0, 2.5), "kappas": (0.0, 0.079, 0.14), "seeds": (1,), "t_end": 20.0}


def stokes_number(radius_um):
    """St = 2 rho_p r_p^2 U0 / (9 mu_f r_f) with r_f = 10 r_p (the scene's constants)."""
    return 2 * 2500.0 * (radius_um * 1e-6) * 0.1 / (9 * 1.79e-5 * 10)


def kappa_runs(quick):
    """The runs of the series. Those that are Fig. 2's (its kappa_q at its sizes) run to t~ = 120 as
    Fig. 2 needs them; the others stop once clogged (--stop-when-clogged: N* and the clogging
    instant are known then, and the piling up after a clog is the costliest part of a run)."""
    if quick:
        return [campaign.scene_run("fig3", k, s, QUICK["t_end"], r)
                for r in QUICK["radii"] for s in QUICK["seeds"] for k in QUICK["kappas"]]
    def extra(r, k):
        return [] if r in fig2.RADII_UM and k in fig2.FIG2_KAPPAS else ["--stop-when-clogged"]
    return [campaign.scene_run("fig3", k, s, 120.0, r, extra=extra(r, k))
            for r in RADII_UM for s in SEEDS for k in KAPPAS + MORE_KAPPAS.get(r, ())]


def transition(done, radius_um):
    """Per kappa_q at one size: the seeds, how many clogged, N* of the clogged ones and the lower
    bounds of the open ones; and the bracket (kappa below, kappa_crit) of the transition."""
    points = {}
    for s in done.values():
        if s["particle_radius_um"] != radius_um:
            continue
        p = points.setdefault(s["kappa_q"], {"seeds": 0, "clogged": [], "open": []})
        p["seeds"] += 1
        (p["clogged"] if s["clogged"] else p["open"]).append(s["n_star_at_clog"] if s["clogged"] else s["n_star"])
    below, crit = bracket({k: len(p["clogged"]) for k, p in points.items()})
    return points, below, crit


def bracket(clogged):
    """The paper's kappa_q,crit from {kappa_q: seeds clogged}: the smallest kappa_q from which on no
    run clogs, and the largest kappa_q below it at which some run clogs (None where there is none)."""
    kappas = sorted(clogged)
    crit = next((k for k in kappas if all(clogged[j] == 0 for j in kappas if j >= k)), None)
    below = max((k for k in kappas if clogged[k] and (crit is None or k < crit)), default=None)
    return below, crit


def penetration_drop_data(points, crit):
    """(kappa, N~*, sigma) for Fig. 3(b): N~* = N0*/N* from the clogged seeds' mean N*; sigma from the
    seed scatter (standard errors of both means; a single seed takes the pooled relative s.d.). The
    kappa_crit point enters as N~* = 0 with sigma half of N0* over the open runs' largest N*."""
    n0 = points.get(0.0, {}).get("clogged")
    if not n0:
        return []
    spreads = [sd(p["clogged"]) / statistics.mean(p["clogged"]) for p in points.values() if len(p["clogged"]) > 1]
    pooled = statistics.mean(spreads) if spreads else 0.1
    def relative_error(values):
        return (sd(values) / statistics.mean(values) if len(values) > 1 else pooled) / math.sqrt(len(values))
    data = []
    for k in sorted(points):
        clogged = points[k]["clogged"]
        if crit is not None and k >= crit:
            if k == crit:
                data.append((k, 0.0, 0.5 * statistics.mean(n0) / max(points[k]["open"])))
            continue
        if clogged:
            ratio = statistics.mean(n0) / statistics.mean(clogged)
            data.append((k, ratio, ratio * math.hypot(relative_error(n0), relative_error(clogged))))
    return data


def kappa_plot(out, runs, plt, quick=False):
    """fig3a, fig3b, fig4 and fig3_numbers (the fits) from the finished runs."""
    done = campaign.load_summaries(out, runs, current_counts=True)  # N* and the clogs are what Fig. 3 counts
    if not done:
        print("fig3: no finished runs yet")
        return
    out = Path(out)
    radii = sorted({r.particle_radius_um for r in runs})  # the plots go by St
    main = campaign.PAPER_RADIUS_UM if campaign.PAPER_RADIUS_UM in radii else radii[0]
    per_size = {r: transition(done, r) for r in radii}

    # (a) N* against kappa_q at the main size: clogged seeds filled, open ones (lower bounds) hollow.
    points, below, crit = per_size[main]
    fig, ax = plt.subplots(figsize=(5.5, 4))
    rows_a = []
    for k, p in sorted(points.items()):
        for n in p["clogged"]:
            rows_a.append([f"{k:g}", n, 1])
        for n in p["open"]:
            rows_a.append([f"{k:g}", n, 0])
        if p["clogged"]:
            ax.errorbar(k, statistics.mean(p["clogged"]), yerr=sd(p["clogged"]), fmt="o", color="C0", capsize=3)
        if p["open"]:
            ax.plot([k] * len(p["open"]), p["open"], "^", mfc="none", color="C3")
    ax.plot([], [], "o", color="C0", label="clogged runs: N* mean ± s.d.")
    ax.plot([], [], "^", mfc="none", color="C3", label="open at the end: N* there (a lower bound)")
    if crit is not None:
        ax.axvline(crit, color="k", ls="--", lw=1, label=rf"$\kappa_{{q,crit}}$ = {crit:g} (no run clogs)")
    ax.set_xlabel(r"$\kappa_q$")
    ax.set_ylabel(r"$N^*$")
    ax.legend(fontsize=7)
    counts = sorted({p["seeds"] for p in points.values()}) or [0]  # the seeds finished so far
    seeds = f"{counts[0]}" if counts[0] == counts[-1] else f"{counts[0]}-{counts[-1]}"
    ax.set_title(f"Fig. 3(a): N* against kappa_q, r_p = {main:g} um (St = {stokes_number(main):.2f}), "
                 f"{seeds} of {len(SEEDS) if not quick else 1} seeds per kappa_q", fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "fig3a.png", dpi=130)
    write_csv(out / "fig3a.csv", ["kappa_q", "n_star", "clogged"], rows_a,
              f"Fig. 3(a): N* of every run at r_p = {main:g} um (clogged 1: N* before the clog; 0: N* at the end, a lower bound)")

    # (b) N~* against kappa_q / kappa_q,crit with the fits; and the numbers of every size.
    fig, ax = plt.subplots(figsize=(5.5, 4))
    rows_b, rows_n, phase = [], [], []
    for i, r in enumerate(radii):
        points, below, crit = per_size[r]
        data = penetration_drop_data(points, crit)
        fit = None
        if len(data) >= 3:
            try:
                fit = fits.fit_penetration_drop([d[0] for d in data], [d[1] for d in data], [d[2] for d in data],
                                                kappa_crit_guess=crit)
            except (ValueError, RuntimeError) as e:
                print(f"fig3: no fit at r_p = {r:g} um: {e}")
        scale = fit.values["kappa_crit"] if fit else crit
        label = f"St = {stokes_number(r):.2f}"
        if scale:
            xs = [d[0] / scale for d in data]
            ax.errorbar(xs, [d[1] for d in data], yerr=[d[2] for d in data], fmt="os^D"[i % 4], color=f"C{i}",
                        capsize=2, label=label + (f": {fit.describe().split(' (')[0]}" if fit else ""))
            if fit:
                grid = [j / 100 for j in range(101)]
                ax.plot(grid, fits.penetration_drop([g * scale for g in grid], *fit.values.values()), color=f"C{i}", lw=1)
            rows_b += [[f"{r:g}", f"{d[0]:g}", f"{d[0] / scale:.4f}", f"{d[1]:.4f}", f"{d[2]:.4f}"] for d in data]
        p0 = clean_p0_star(done, r)
        rows_n.append([f"{r:g}", f"{stokes_number(r):.3f}", f"{p0:.1f}" if p0 else "",
                       "" if below is None else f"{below:g}", "" if crit is None else f"{crit:g}",
                       f"{fit.values['kappa_crit']:.4f}" if fit else "", f"{fit.errors['kappa_crit']:.4f}" if fit else "",
                       f"{fit.values['lambda']:.3f}" if fit else "", f"{fit.errors['lambda']:.3f}" if fit else "",
                       " ".join(f"{k:g}:{len(p['clogged'])}/{p['seeds']}" for k, p in sorted(points.items()))])
        for k, p in points.items():
            phase.append((r, p0, k, len(p["clogged"]) > 0))
    ax.set_xlabel(r"$\kappa_q/\kappa_{q,crit}$ (the fitted $\kappa_{q,crit}$)")
    ax.set_ylabel(r"$\tilde N^* = N_0^*/N^*$")
    ax.set_xlim(0, 1.1)
    ax.set_ylim(-0.05, 1.3)
    ax.legend(fontsize=6)
    ax.set_title(r"Fig. 3(b): $\tilde N^*$ and the fits $1-(\kappa_q/\kappa_{q,crit})^\lambda$", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "fig3b.png", dpi=130)
    write_csv(out / "fig3b.csv", ["particle_radius_um", "kappa_q", "kappa_over_crit", "n_tilde", "n_tilde_sigma"], rows_b,
              "Fig. 3(b): N~* = N0*/N* (clogged seeds' means; the kappa_crit point is 0) against kappa_q over the fitted kappa_crit")
    write_csv(out / "fig3_numbers.csv", ["particle_radius_um", "stokes", "p0_star", "kappa_below", "kappa_crit",
                                         "kappa_crit_fit", "kappa_crit_fit_sigma", "lambda", "lambda_sigma",
                                         "clogged_of_seeds"], rows_n,
              "Figs. 3-4: per size, the bracket of the transition (kappa_below: the largest kappa_q with a clogged run "
              "below kappa_crit, where no run clogs) and the fit of Fig. 3(b)")
    phase_plot(out, phase, rows_n, plt)
    criterion_sensitivity(out, done, radii)
    print(f"fig3: wrote fig3a, fig3b, fig4 (.png/.csv), fig3_numbers.csv and fig3_criterion.csv in {out}")


CRITERION_WINDOWS = (2.5, 5.0, 10.0)  # t~ without a passage through the gap; 10 is the runs' --clog-window


def clogs_within(series, window, t_end=120.0):
    """Whether the run's N* (passed_constriction) stays constant for `window` t~ at some point before
    t_end, from its thinned series (rows 0.5 t~ apart): the --clog-window rule applied afterwards,
    each span of constant N* counted from the last row before it (the passage lies within the 0.5 t~
    after it; so counted, the window-10 verdicts reproduce the runs' own but for a run whose series
    is cut short). A run stopped by --stop-when-clogged ends 10 t~ after its last passage, so
    windows up to 10 can be judged on every run, longer ones only on runs that went on."""
    rows = [(float(r["time_tilde"]), float(r["passed_constriction"])) for r in series if float(r["time_tilde"]) <= t_end + 1e-9]
    before = None  # the last row before the current span of constant N* (none before a first passage)
    for i, (t, n) in enumerate(rows):
        if i > 0 and n != rows[i - 1][1]:
            before = i - 1
        if before is not None and t - rows[before][0] >= window - 1e-9:
            return True
    return False


def criterion_sensitivity(out, done, radii):
    """fig3_criterion.csv: per size and clogging window, the seeds clogged per kappa_q and the
    bracket of kappa_q,crit by the paper's definition (empty where nothing clogs, or where the
    largest kappa_q still clogs); the rows of window 10 should agree with the runs' own verdicts
    (a mismatch is printed)."""
    rows = []
    for r in radii:
        for window in CRITERION_WINDOWS:
            clogged = {}
            for s in done.values():
                if s["particle_radius_um"] != r:
                    continue
                c = clogs_within(s["series"], window)
                if window == 10.0 and c != bool(s["clogged"]):
                    print(f"fig3: {s['run_id']}: the series' window-10 verdict {c} differs from the run's {s['clogged']}")
                n, k = clogged.get(s["kappa_q"], (0, 0))
                clogged[s["kappa_q"]] = (n + c, k + 1)
            kappas = sorted(clogged)
            below, crit = bracket({k: clogged[k][0] for k in kappas})
            if below is None:
                crit = None  # no run clogs: kappa_q,crit is not defined on this window
            rows.append([f"{r:g}", f"{window:g}", "" if below is None else f"{below:g}", "" if crit is None else f"{crit:g}",
                         " ".join(f"{k:g}:{clogged[k][0]}/{clogged[k][1]}" for k in kappas)])
    write_csv(Path(out) / "fig3_criterion.csv", ["particle_radius_um", "clog_window_tilde", "kappa_below", "kappa_crit",
                                                 "clogged_of_seeds"], rows,
              "kappa_q,crit against the clogging criterion's window (t~ without a passage through the gap, within "
              "t~ = 120), judged afterwards on each run's series (0.5 t~ resolution)")


def clean_p0_star(done, radius_um):
    folders = [s["folder"] for s in done.values() if s["particle_radius_um"] == radius_um]
    return campaign.clean_pore(folders[0])[1] if folders else None


def phase_plot(out, phase, rows_n, plt):
    """Fig. 4: every (1/P0*, kappa_q) clogged (filled) or open (hollow), kappa_q,crit as the bracket's
    top with the bracket as its error bar, and the power-law fit through kappa_q,crit."""
    fig, ax = plt.subplots(figsize=(5.5, 4))
    rows = []
    for r, p0, k, clogged in sorted(phase):
        if p0:
            rows.append([f"{r:g}", f"{1 / p0:.5g}", f"{k:g}", int(clogged)])
            ax.plot(1 / p0, k, "o", color="k", mfc="k" if clogged else "none")
    crit = [(1 / float(n[2]), float(n[4]), float(n[4]) - float(n[3])) for n in rows_n if n[2] and n[3] and n[4]]
    if crit:
        ax.errorbar([c[0] for c in crit], [c[1] for c in crit], yerr=[[c[2] for c in crit], [0] * len(crit)],
                    fmt="s", color="C3", capsize=3, label=r"$\kappa_{q,crit}$ (bar: down to the last clogging $\kappa_q$)")
    note = ""
    if len(crit) >= 3:
        # sigma: the bracket as a uniform interval, width/sqrt(12)
        fit = fits.fit_power_law([c[0] for c in crit], [c[1] for c in crit], [c[2] / math.sqrt(12) for c in crit])
        grid = [min(c[0] for c in crit) * (1 + j / 50) for j in range(51)]
        grid = [g for g in grid if g <= max(c[0] for c in crit) * 1.05]
        ax.plot(grid, fit.curve(grid), color="C3", lw=1, label=rf"fit: $\beta$ = {fit.values['beta']:.2f} ± {fit.errors['beta']:.2f}")
        note = fit.describe()
    ax.plot([], [], "o", color="k", label="clogged (some seed)")
    ax.plot([], [], "o", color="k", mfc="none", label="open (every seed)")
    ax.set_xscale("log")
    ax.set_yscale("symlog", linthresh=0.03)
    ax.set_xlabel(r"$1/P_0^*$, $P_0^* = \Delta P_0/(\rho_f U_0^2)$")
    ax.set_ylabel(r"$\kappa_q$")
    ax.legend(fontsize=7)
    ax.set_title(r"Fig. 4: the phase diagram; the paper: $\kappa_{q,crit} \propto (1/P_0^*)^{-1.44}$", fontsize=9)
    fig.tight_layout()
    fig.savefig(Path(out) / "fig4.png", dpi=130)
    write_csv(Path(out) / "fig4.csv", ["particle_radius_um", "inverse_p0_star", "kappa_q", "clogged"], rows,
              "Fig. 4: each (size, kappa_q) clogged (some seed clogs) or open" + (f"; fit {note}" if note else ""))
