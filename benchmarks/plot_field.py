#!/usr/bin/env python3
"""Plots the electrostatics benchmarks: time against N, and the price of accuracy.

    python3 benchmarks/plot_field.py [--out DIR]

Reads DIR/field_scaling.csv; writes DIR/field_scaling.png: wall time of one field evaluation
against N (log-log), one line per method and thread count, with N and N^2 guides.
Reads DIR/field_accuracy.csv; writes DIR/field_accuracy.png: left, the achieved relative L2 field
error against the wall time (one line per method, points labelled with the requested accuracy);
right, achieved against requested error with the line y = x (points above it missed the request).
"""
import os

import plot_common  # noqa: E402
from plot_common import log_axes, plt, read, save  # noqa: E402








LABELS = {"direct": "direct sum (open)", "pme": "PME (periodic, 1e-6)"}
ACCURACY_LABELS = {"ewald": "Ewald", "pme": "PME"}


def plot_scaling(out):
    rows, header = read(os.path.join(out, "field_scaling.csv"))
    if not rows:
        print(f"plot_field.py: no field_scaling.csv in {out}; no scaling plot")
        return
    fig, ax = plt.subplots(figsize=(7, 5))
    series = sorted({(r["method"], int(r["threads"])) for r in rows})
    colors = {"direct": "tab:blue", "pme": "tab:red"}
    for method, threads in series:
        sel = sorted((r for r in rows if r["method"] == method and int(r["threads"]) == threads),
                     key=lambda r: int(r["n"]))
        ax.plot([int(r["n"]) for r in sel], [float(r["seconds"]) for r in sel],
                marker="o", linestyle="-" if threads == 1 else "--",
                color=colors.get(method), label=f"{LABELS.get(method, method)}, {threads} thr.")
    ns = sorted({int(r["n"]) for r in rows})
    t0 = min(float(r["seconds"]) for r in rows if int(r["n"]) == ns[0])
    for power, style in ((1, ":"), (2, "-.")):
        ax.plot([ns[0], ns[-1]], [t0, t0 * (ns[-1] / ns[0]) ** power], color="0.6",
                linestyle=style, label=f"~ N^{power}")
    log_axes(ax, "N (charges)", "wall time of one field evaluation, s",
             "Electrostatic field: cost against N", log_y=True)
    save(fig, header, 5.5, os.path.join(out, "field_scaling.png"))


def plot_accuracy(out):
    rows, header = read(os.path.join(out, "field_accuracy.csv"))
    if not rows:
        print(f"plot_field.py: no field_accuracy.csv in {out}; no accuracy plot")
        return
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.6))
    methods = [m for m in ("ewald", "pme") if any(r["method"] == m for r in rows)]
    for method in methods:
        sel = sorted((r for r in rows if r["method"] == method),
                     key=lambda r: -float(r["requested_accuracy"]))
        req = [float(r["requested_accuracy"]) for r in sel]
        err = [float(r["achieved_error"]) for r in sel]
        sec = [float(r["seconds"]) for r in sel]
        line, = ax.plot(sec, err, marker="o", label=ACCURACY_LABELS.get(method, method))
        for s, e, q in zip(sec, err, req):
            ax.annotate(f"{q:.0e}".replace("e-0", "e-"), (s, e), fontsize=6, xytext=(3, 3),
                        textcoords="offset points", color=line.get_color())
        bx.plot(req, err, marker="o", color=line.get_color(),
                label=ACCURACY_LABELS.get(method, method))
    lo = min(min(float(r["requested_accuracy"]), float(r["achieved_error"])) for r in rows)
    hi = max(max(float(r["requested_accuracy"]), float(r["achieved_error"])) for r in rows)
    bx.plot([lo, hi], [lo, hi], color="0.5", linestyle="--", label="achieved = requested")
    log_axes(ax, "wall time of one field evaluation, s", "relative L2 error of E",
             "Price of accuracy (labels: requested accuracy)", log_y=True)
    log_axes(bx, "requested accuracy", "achieved relative L2 error of E",
             "Achieved against requested (above the line: missed)", log_y=True)
    save(fig, header, 5.5, os.path.join(out, "field_accuracy.png"))


if __name__ == "__main__":
    plot_common.main(__doc__.splitlines()[0], plot_scaling, plot_accuracy)
