#!/usr/bin/env python3
"""Plots the electrostatics benchmarks: time against N, and the price of accuracy.

    python3 benchmarks/plot_field.py [--out DIR]

Reads DIR/field_scaling.csv; writes DIR/field_scaling.png: wall time of one field evaluation
against N (log-log), one line per method and thread count, with N and N^2 guides, and the
exafmm-t and FMM3D anchors of issue 4 (1 thread).
Reads DIR/field_accuracy.csv; writes DIR/field_accuracy.png: left, the achieved relative L2 field
error against the wall time (one line per method, points labelled with the requested accuracy or
order: the Pareto front of each method); right, achieved against requested error with the line
y = x (points above it missed the request).
Reads DIR/field_reuse.csv; writes DIR/field_reuse.png: wall time per evaluation for the FMM
rebuilt each time and with the deposited cake's field reused.
Reads DIR/fmm_price.csv; writes DIR/fmm_price.png: the FMM's price of accuracy at N = 1e5 and
1e6, wall time against the achieved relative L2 field error (requests 1e-3 ... 1e-10 with the
error control; later calls solid, first calls hollow; 1 and 2 threads), with the exafmm-t and
FMM3D anchors of issue 14 (measured on this machine by the issue's author).
"""
import os

import plot_common  # noqa: E402
from plot_common import log_axes, plt, read, save  # noqa: E402








LABELS = {"direct": "direct sum (open)", "fmm": "FMM (open, requested 1e-6)",
          "fmm_p23": "FMM order 23 (open, ~1e-7)", "pme": "PME (periodic, 1e-6)",
          "slab_pme": "slab PME (periodic yz, 1e-6)"}
ACCURACY_LABELS = {"ewald": "Ewald (xyz)", "pme": "PME (xyz)", "fmm": "FMM (open)",
                   "fmm_order": "FMM, order set (open)", "slab_ewald": "slab Ewald (yz)",
                   "slab_pme": "slab PME (yz)"}
# Issue 4's anchors, one thread, uniform random charges: (N, seconds)
ANCHORS = {"exafmm-t (1e-7)": [(1e5, 0.39), (1e6, 11.2)], "FMM3D (1e-6)": [(1e5, 1.48), (1e6, 17.4)]}


def plot_scaling(out):
    rows, header = read(os.path.join(out, "field_scaling.csv"))
    if not rows:
        print(f"plot_field.py: no field_scaling.csv in {out}; no scaling plot")
        return
    fig, ax = plt.subplots(figsize=(7, 5))
    series = sorted({(r["method"], int(r["threads"])) for r in rows})
    colors = {"direct": "tab:blue", "pme": "tab:red", "fmm": "tab:green", "fmm_p23": "tab:olive",
              "slab_pme": "tab:purple"}
    for method, threads in series:
        sel = sorted((r for r in rows if r["method"] == method and int(r["threads"]) == threads),
                     key=lambda r: int(r["n"]))
        ax.plot([int(r["n"]) for r in sel], [float(r["seconds"]) for r in sel],
                marker="o", linestyle="-" if threads == 1 else "--",
                color=colors.get(method), label=f"{LABELS.get(method, method)}, {threads} thr.")
    for (name, pts), marker in zip(ANCHORS.items(), ("*", "P")):
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=marker, linestyle="none",
                markersize=10, color="black", label=name)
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
    methods = [m for m in ACCURACY_LABELS if any(r["method"] == m for r in rows)]
    for method in methods:
        sel = [r for r in rows if r["method"] == method and float(r["achieved_error"]) > 0]
        if method == "fmm_order":
            sel.sort(key=lambda r: float(r["seconds"]))
            tags = [r["parameters"].split()[0].replace("order=", "p=") for r in sel]
        else:
            sel.sort(key=lambda r: -float(r["requested_accuracy"]))
            tags = [f"{float(r['requested_accuracy']):.0e}".replace("e-0", "e-") for r in sel]
        err = [float(r["achieved_error"]) for r in sel]
        sec = [float(r["seconds"]) for r in sel]
        line, = ax.plot(sec, err, marker="o", label=ACCURACY_LABELS.get(method, method))
        for s, e, tag in zip(sec, err, tags):
            ax.annotate(tag, (s, e), fontsize=6, xytext=(3, 3), textcoords="offset points",
                        color=line.get_color())
        if method != "fmm_order":
            bx.plot([float(r["requested_accuracy"]) for r in sel], err, marker="o",
                    color=line.get_color(), label=ACCURACY_LABELS.get(method, method))
    req_rows = [r for r in rows if r["method"] != "fmm_order" and float(r["achieved_error"]) > 0]
    lo = min(min(float(r["requested_accuracy"]), float(r["achieved_error"])) for r in req_rows)
    hi = max(max(float(r["requested_accuracy"]), float(r["achieved_error"])) for r in req_rows)
    bx.plot([lo, hi], [lo, hi], color="0.5", linestyle="--", label="achieved = requested")
    log_axes(ax, "wall time of one field evaluation, s", "relative L2 error of E",
             "Price of accuracy (labels: requested accuracy)", log_y=True)
    log_axes(bx, "requested accuracy", "achieved relative L2 error of E",
             "Achieved against requested (above the line: missed)", log_y=True)
    save(fig, header, 5.5, os.path.join(out, "field_accuracy.png"))


# Issue 14's anchors on this machine, uniform random charges, field and potential:
# (N, threads, seconds, achieved error)
PRICE_ANCHORS = {"exafmm-t, order 8": [(1e5, 1, 0.39, 1.1e-7), (1e5, 2, 0.21, 1.1e-7), (1e6, 1, 11.2, 1.1e-7),
                                       (1e6, 2, 6.5, 1.1e-7)],
                 "FMM3D, eps 1e-6": [(1e5, 1, 1.48, 7.5e-8), (1e5, 2, 0.78, 7.5e-8), (1e6, 1, 17.4, 7.0e-8),
                                     (1e6, 2, 10.1, 7.0e-8)]}


def plot_price(out):
    rows, header = read(os.path.join(out, "fmm_price.csv"))
    if not rows:
        print(f"plot_field.py: no fmm_price.csv in {out}; no price plot")
        return
    sizes = sorted({int(r["n"]) for r in rows})
    fig, axes = plt.subplots(1, len(sizes), figsize=(6 * len(sizes), 4.8), squeeze=False)
    for ax, n in zip(axes[0], sizes):
        for threads, color in ((1, "tab:green"), (2, "tab:blue")):
            sel = sorted((r for r in rows if int(r["n"]) == n and int(r["threads"]) == threads),
                         key=lambda r: float(r["achieved_error"]))
            if not sel:
                continue
            err = [float(r["achieved_error"]) for r in sel]
            ax.plot(err, [float(r["seconds"]) for r in sel], marker="o", color=color,
                    label=f"libclog FMM, {threads} thr. (later call)")
            ax.plot(err, [float(r["first_call_seconds"]) for r in sel], marker="o", color=color,
                    markerfacecolor="none", linestyle=":", label=f"libclog FMM, {threads} thr. (first call)")
            for r, e in zip(sel, err):
                ax.annotate(f"{float(r['requested_accuracy']):.0e}".replace("e-0", "e-"),
                            (e, float(r["seconds"])), fontsize=6, xytext=(3, 3), textcoords="offset points")
        for (name, pts), marker in zip(PRICE_ANCHORS.items(), ("*", "P")):
            for threads, color in ((1, "tab:green"), (2, "tab:blue")):
                sel = [p for p in pts if p[0] == n and p[1] == threads]
                ax.plot([p[3] for p in sel], [p[2] for p in sel], marker=marker, linestyle="none",
                        markersize=11, color=color, markeredgecolor="black",
                        label=f"{name}, {threads} thr." if sel else None)
        ax.set_xscale("log")
        log_axes(ax, "achieved relative L2 error of E", "wall time of one evaluation (E and phi), s",
                 f"FMM price of accuracy, N = {n:.0e} (labels: requested)", log_y=True)
        ax.legend(fontsize=6)
    save(fig, header, 5.5, os.path.join(out, "fmm_price.png"))


def plot_reuse(out):
    rows, header = read(os.path.join(out, "field_reuse.csv"))
    if not rows:
        print(f"plot_field.py: no field_reuse.csv in {out}; no reuse plot")
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for scenario in sorted({r["scenario"] for r in rows}):
        for method in sorted({r["method"] for r in rows if r["scenario"] == scenario}):
            sel = sorted((r for r in rows if r["scenario"] == scenario and r["method"] == method),
                         key=lambda r: int(r["evaluation"]))
            ax.plot([int(r["evaluation"]) for r in sel], [float(r["seconds"]) for r in sel],
                    marker="o", label=f"{scenario}: {method}")
    ax.set_yscale("log")
    ax.set_xlabel("evaluation (0: trees built, cache filled)")
    ax.set_ylabel("wall time, s")
    ax.set_title("Reusing the deposited cake's field")
    ax.legend(fontsize=7)
    save(fig, header, 5.5, os.path.join(out, "field_reuse.png"))


if __name__ == "__main__":
    plot_common.main(__doc__.splitlines()[0], plot_scaling, plot_accuracy, plot_reuse, plot_price)
