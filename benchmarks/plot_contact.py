#!/usr/bin/env python3
"""Plots the contact benchmarks: cake throughput (libclog vs LAMMPS) and the price of accuracy.

    python3 benchmarks/plot_contact.py [--out DIR]

Reads DIR/contact_cake.csv (libclog) and, if present, DIR/lammps_contact.csv; writes
DIR/contact_cake.png: particle-steps per second, one bar per code, grouped by N and thread count
(LAMMPS threads = MPI ranks), with the ratio libclog / LAMMPS over each group.
Reads DIR/restitution_accuracy.csv if present; writes DIR/restitution_accuracy.png: left, the
error of the effective restitution against the wall time of one impact (one line per case, points
labelled with the safety factor; cases captured at every step size have no error to show);
right, e_eff against the safety factor.
"""
import os

import plot_common  # noqa: E402
from plot_common import log_axes, plt, read, save  # noqa: E402




def short(header):
    """The machine/commit part of a CSV header (LAMMPS's also names its pair_coeff: cut it)."""
    return header.split(", pair_coeff")[0]






def plot_cake(out):
    clog_rows, clog_header = read(os.path.join(out, "contact_cake.csv"))
    lmp_rows, lmp_header = read(os.path.join(out, "lammps_contact.csv"))
    rows = clog_rows + lmp_rows
    if not rows:
        print(f"plot_contact.py: no contact_cake.csv in {out}; no cake plot")
        return
    groups = sorted({(int(r["n"]), int(r["threads"])) for r in rows})
    rate = {(r["code"], int(r["n"]), int(r["threads"])): float(r["particle_steps_per_s"])
            for r in rows}
    cpp = {(int(r["n"])): float(r["contacts_per_particle"]) for r in clog_rows}
    codes = [c for c in ("libclog", "lammps") if any(k[0] == c for k in rate)]
    colors = {"libclog": "tab:blue", "lammps": "tab:red"}
    width = 0.8 / len(codes)
    fig, ax = plt.subplots(figsize=(1.9 * len(groups) + 2.5, 4.4))
    for ci, code in enumerate(codes):
        xs, ys = [], []
        for gi, g in enumerate(groups):
            if (code, *g) in rate:
                xs.append(gi + (ci - (len(codes) - 1) / 2) * width)
                ys.append(rate[(code, *g)] / 1e6)
        ax.bar(xs, ys, width=width, color=colors[code],
               label=code if code == "libclog" else "LAMMPS (pair granular)")
    top = max(rate.values()) / 1e6
    for gi, g in enumerate(groups):
        if ("libclog", *g) in rate and ("lammps", *g) in rate:
            ratio = rate[("libclog", *g)] / rate[("lammps", *g)]
            hi = max(rate[("libclog", *g)], rate[("lammps", *g)]) / 1e6
            ax.text(gi, hi + 0.02 * top, f"{ratio:.2f}x", ha="center", va="bottom", fontsize=9)
    labels = []
    for n, t in groups:
        extra = f"\n{cpp[n]:.2f} contacts/p" if n in cpp else ""
        labels.append(f"N = {n:.0e}\n{t} thread{'s' if t > 1 else ''}{extra}".replace("e+0", "e"))
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels(labels, fontsize=8)
    ax.set_ylim(0, 1.15 * top)
    ax.set_ylabel("million particle-steps / s")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title("Dense adhesive cake (JKR + damping + sliding/twisting/rolling), "
                 "ratio = libclog / LAMMPS", fontsize=10)
    note = "  |  ".join(short(h) for h in (clog_header, lmp_header) if h)
    save(fig, note, 5.5, os.path.join(out, "contact_cake.png"))


def plot_accuracy(out):
    rows, header = read(os.path.join(out, "restitution_accuracy.csv"))
    if not rows:
        print(f"plot_contact.py: no restitution_accuracy.csv in {out}; no accuracy plot")
        return
    cases = []
    for r in rows:
        key = (r["case"], float(r["speed"]))
        if key not in cases:
            cases.append(key)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.4))
    for case, speed in cases:
        sel = sorted((r for r in rows if r["case"] == case and float(r["speed"]) == speed),
                     key=lambda r: float(r["safety_factor"]))
        ref = max(sel, key=lambda r: float(r["safety_factor"]))
        pts = [r for r in sel if r is not ref and float(r["abs_error"]) > 0.0]
        label = f"{case}, v = {speed:g} m/s"
        if all(int(r.get("stuck", "0")) for r in sel):
            label += " (captured at every step size)"
        if pts:  # a case captured at every step size has no error to show on a log axis
            line, = ax.plot([float(r["wall_seconds"]) for r in pts],
                            [float(r["abs_error"]) for r in pts], marker="o", label=label)
            color = line.get_color()
            for r in pts:
                ax.annotate(f"{float(r['safety_factor']):g}", (float(r["wall_seconds"]),
                            float(r["abs_error"])), fontsize=6, xytext=(3, 3),
                            textcoords="offset points", color=color)
        else:
            color = "0.4"
        bx.plot([float(r["safety_factor"]) for r in sel], [float(r["e_eff"]) for r in sel],
                marker="o", color=color, label=label)
    ax.set_yscale("log")
    log_axes(ax, "wall time of one impact, s", "|e_eff - e_eff(safety factor 4000)|",
             "Price of accuracy (labels: safety factor = t_c / dt)")
    log_axes(bx, "safety factor (t_c / dt)", "effective restitution e_eff",
             "Convergence of e_eff (target e = 0.7 without adhesion)")
    save(fig, header, 6, os.path.join(out, "restitution_accuracy.png"))


if __name__ == "__main__":
    plot_common.main(__doc__.splitlines()[0], plot_cake, plot_accuracy)
