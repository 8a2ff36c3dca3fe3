#!/usr/bin/env python3
"""Plots the gas-solver benchmarks: cost of a fluid step and the price of the drag's accuracy.

    python3 benchmarks/plot_fluid.py [--out DIR]

Reads DIR/fluid_step.csv; writes DIR/fluid_step.png: left, wall time of one full fluid step and
of one pressure solve against the number of cells (log-log, one line per multigrid coarse space
and thread count, with an ~N guide); right, iterations per pressure solve (in the step and
stand-alone) and per step of the three momentum solves, against the grid spacing, per coarse space.
Reads DIR/fluid_cylinder.csv; writes DIR/fluid_cylinder.png: left, |relative error| of the
cylinder-array drag F/(μU) against Sangani & Acrivos (1982) against cells per diameter (with a
second-order guide); right, the same error against the wall time of the steady solve (the price
of accuracy), one line per solid fraction.
"""
import os

import plot_common  # noqa: E402
from plot_common import log_axes, plt, read, save  # noqa: E402


def plot_step(out):
    rows, header = read(os.path.join(out, "fluid_step.csv"))
    if not rows:
        print(f"plot_fluid.py: no fluid_step.csv in {out}; no step plot")
        return
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.6))
    space_of = lambda r: r.get("coarse_space", "aggregation")  # older CSVs: aggregation only
    spaces = sorted({space_of(r) for r in rows})
    colours = {"aggregation": "tab:blue", "interpolating": "tab:orange"}
    for space in spaces:
        for threads in sorted({int(r["threads"]) for r in rows}):
            sel = sorted((r for r in rows if int(r["threads"]) == threads and space_of(r) == space),
                         key=lambda r: int(r["cells"]))
            if not sel:
                continue
            cells = [int(r["cells"]) for r in sel]
            style = "-" if threads == 1 else "--"
            ax.plot(cells, [float(r["step_seconds"]) for r in sel], marker="o", linestyle=style,
                    color=colours.get(space), label=f"step, {space}, {threads} thr.")
            ax.plot(cells, [float(r["pressure_seconds"]) for r in sel], marker="s", linestyle=style,
                    color=colours.get(space), alpha=0.5, label=f"pressure solve, {space}, {threads} thr.")
            for r, c in zip(sel, cells):
                ax.annotate(f"h={float(r['spacing_rp']):g}", (c, float(r["step_seconds"])), fontsize=6,
                            xytext=(3, 3), textcoords="offset points")
    one = sorted((r for r in rows if int(r["threads"]) == 1 and space_of(r) == spaces[0]),
                 key=lambda r: int(r["cells"]))
    if len(one) > 1:
        n0, n1 = int(one[0]["cells"]), int(one[-1]["cells"])
        t0 = float(one[0]["step_seconds"])
        ax.plot([n0, n1], [t0, t0 * n1 / n0], color="0.6", linestyle=":", label="~ cells")
    log_axes(ax, "cells", "wall time, s", "Paper's pore (300 x 30 x 40 r_p), dt = 1e-5 s",
             log_y=True)
    ax.legend(fontsize=6)
    one_t = min(int(r["threads"]) for r in rows)
    for space in spaces:
        sel = sorted((r for r in rows if int(r["threads"]) == one_t and space_of(r) == space),
                     key=lambda r: -float(r["spacing_rp"]))
        h = [float(r["spacing_rp"]) for r in sel]
        c = colours.get(space)
        bx.plot(h, [float(r["step_pressure_iterations"]) for r in sel], marker="o", color=c,
                label=f"pressure, in the step ({space})")
        bx.plot(h, [int(r["pressure_iterations"]) for r in sel], marker="s", linestyle="--", color=c,
                label=f"pressure, stand-alone ({space})")
        bx.plot(h, [float(r["step_momentum_iterations"]) for r in sel], marker="^", linestyle=":", color=c,
                label=f"momentum, x + y + z ({space})")
    log_axes(bx, "grid spacing h / r_p", "MGPCG iterations to 1e-10",
             "Iterations per solve against refinement")
    bx.legend(fontsize=6)
    bx.invert_xaxis()
    bx.set_yscale("linear")
    save(fig, header, 5.5, os.path.join(out, "fluid_step.png"))


def plot_cylinder(out):
    rows, header = read(os.path.join(out, "fluid_cylinder.csv"))
    if not rows:
        print(f"plot_fluid.py: no fluid_cylinder.csv in {out}; no cylinder plot")
        return
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.6))
    for c in sorted({float(r["solid_fraction"]) for r in rows}):
        sel = sorted((r for r in rows if float(r["solid_fraction"]) == c),
                     key=lambda r: float(r["cells_per_diameter"]))
        n = [float(r["cells_per_diameter"]) for r in sel]
        err = [abs(float(r["relative_error"])) for r in sel]
        sec = [float(r["seconds"]) for r in sel]
        line, = ax.plot(n, err, marker="o", label=f"c = {c:g}")
        bx.plot(sec, err, marker="o", color=line.get_color(), label=f"c = {c:g}")
        for s, e, r in zip(sec, err, sel):
            bx.annotate(f"{float(r['cells_per_diameter']):.0f}", (s, e), fontsize=6, xytext=(3, 3),
                        textcoords="offset points", color=line.get_color())
        if len(n) > 1:
            ax.plot([n[0], n[-1]], [err[0], err[0] * (n[0] / n[-1]) ** 2], color=line.get_color(),
                    linestyle=":", alpha=0.6)
    ax.plot([], [], color="0.5", linestyle=":", label="~ N^-2")
    log_axes(ax, "cells per diameter N", "|F/(muU) / Sangani-Acrivos - 1|",
             "Cylinder array drag error against resolution", log_y=True)
    log_axes(bx, "wall time of the steady solve, s (1 thread)", "|relative drag error|",
             "Price of accuracy (labels: cells per diameter)", log_y=True)
    save(fig, header, 5.5, os.path.join(out, "fluid_cylinder.png"))


if __name__ == "__main__":
    plot_common.main(__doc__.splitlines()[0], plot_step, plot_cylinder)
