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
Reads DIR/field_reuse_periodic.csv; writes DIR/field_reuse_periodic.png: the clogged pore's cake
cache, mean wall time per evaluation against the field error, one point per update distance,
beside the exact image sum.
Reads DIR/fmm_price.csv; writes DIR/fmm_price.png: the FMM's price of accuracy at N = 1e4, 1e5
and 1e6, wall time against the achieved relative L2 field error (requests 1e-3 ... 1e-10 with the
error control; later calls solid, first calls hollow; 1 and 2 threads), with exafmm-t (orders 4
... 16) and FMM3D (eps 1e-3 ... 1e-10) measured on this machine (fmm_anchors.csv, in DIR or
docs/results/fmm/).
Writes DIR/fmm_vs_anchors.csv: each anchor point beside the cheapest libclog run at least as
accurate (compare_anchors).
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


# The anchors of issue 14 (exafmm-t and FMM3D on this machine, every accuracy, N = 1e4 ... 1e6,
# 1 and 2 threads), measured beside libclog and committed with the results (benchmarks/README.md,
# "The FMM against exafmm-t and FMM3D"); the copy in DIR, else the repository's.
ANCHOR_FILE = "fmm_anchors.csv"
REPO_RESULTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs", "results", "fmm")


def read_anchors(out):
    for folder in (out, REPO_RESULTS):
        rows, _ = read(os.path.join(folder, ANCHOR_FILE))
        if rows:
            return rows
    return []


def plot_price(out):
    rows, header = read(os.path.join(out, "fmm_price.csv"))
    if not rows:
        print(f"plot_field.py: no fmm_price.csv in {out}; no price plot")
        return
    anchors = read_anchors(out)
    sizes = sorted({int(r["n"]) for r in rows})
    fig, axes = plt.subplots(1, len(sizes), figsize=(5.5 * len(sizes), 4.8), squeeze=False)
    colors = {1: "tab:green", 2: "tab:blue"}
    for ax, n in zip(axes[0], sizes):
        for threads, color in colors.items():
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
        for code, marker in (("exafmm-t", "*"), ("fmm3d", "P")):
            for threads, color in colors.items():
                sel = sorted((a for a in anchors if a["code"] == code and int(float(a["N"])) == n
                              and int(a["threads"]) == threads and a["seconds"] not in ("", "nan")),
                             key=lambda a: float(a["field_rel_l2_error"]))
                if not sel:
                    continue
                ax.plot([float(a["field_rel_l2_error"]) for a in sel], [float(a["seconds"]) for a in sel],
                        marker=marker, linestyle="--", linewidth=0.8, markersize=9, color=color,
                        markeredgecolor="black", label=f"{code}, {threads} thr.")
                for a in sel:
                    ax.annotate(("p" if code == "exafmm-t" else "") + a["eps_or_order"],
                                (float(a["field_rel_l2_error"]), float(a["seconds"])), fontsize=5,
                                xytext=(3, -7), textcoords="offset points")
        ax.set_xscale("log")
        log_axes(ax, "achieved relative L2 error of E", "wall time of one evaluation (E and phi), s",
                 f"FMM price of accuracy, N = {n:.0e} (labels: request, order, eps)", log_y=True)
        ax.legend(fontsize=6)
    save(fig, header, 5.5, os.path.join(out, "fmm_price.png"))


def compare_anchors(out):
    """DIR/fmm_vs_anchors.csv: for every anchor point with an error in [1e-10, 1e-3], the cheapest
    libclog run (later call, and first call) of the same N and threads whose achieved error is at
    most the anchor's, and the ratio of the times (below 1: libclog faster)."""
    rows, header = read(os.path.join(out, "fmm_price.csv"))
    anchors = read_anchors(out)
    if not rows or not anchors:
        return
    path = os.path.join(out, "fmm_vs_anchors.csv")
    with open(path, "w") as f:
        f.write(f"# {header}; anchors: {ANCHOR_FILE}\n")
        f.write("code,n,threads,setting,anchor_seconds,anchor_error,libclog_request,libclog_error,"
                "libclog_seconds,libclog_first_call_seconds,ratio,first_call_ratio\n")
        for a in anchors:
            if a["seconds"] in ("", "nan"):
                continue
            n, t, e = int(float(a["N"])), int(a["threads"]), float(a["field_rel_l2_error"])
            if not 1e-10 <= e <= 1e-3:
                continue
            ours = [r for r in rows if int(r["n"]) == n and int(r["threads"]) == t and float(r["achieved_error"]) <= e]
            if not ours:
                continue
            best = min(ours, key=lambda r: float(r["seconds"]))
            first = min(float(r["first_call_seconds"]) for r in ours)
            sec = float(a["seconds"])
            f.write(f"{a['code']},{n},{t},{a['eps_or_order']},{sec:.4g},{e:.3g},{best['requested_accuracy']},"
                    f"{float(best['achieved_error']):.3g},{float(best['seconds']):.4g},{first:.4g},"
                    f"{float(best['seconds']) / sec:.3f},{first / sec:.3f}\n")
    print(f"wrote {path}")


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


def plot_reuse_periodic(out):
    rows, header = read(os.path.join(out, "field_reuse_periodic.csv"))
    if not rows:
        print(f"plot_field.py: no field_reuse_periodic.csv in {out}; no periodic reuse plot")
        return
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    cache = [r for r in rows if r["method"] == "cake_cache" and float(r["distance_rp"]) > 0]
    ax.plot([float(r["mean_error"]) for r in cache], [float(r["mean_seconds"]) for r in cache], marker="o",
            label="cake cache (mean error over the evaluations)")
    for r in cache:
        ax.annotate(f"d = {float(r['distance_rp']):g} r_p", (float(r["mean_error"]), float(r["mean_seconds"])),
                    textcoords="offset points", xytext=(5, 5), fontsize=8)
    for r in rows:
        if r["method"] == "image_sum" or float(r["distance_rp"]) == 0:
            label = "image sum, exact" if r["method"] == "image_sum" else "cake cache, d = 0 (exact)"
            ax.axhline(float(r["mean_seconds"]), ls="--" if r["method"] == "image_sum" else ":", color="gray",
                       label=label)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("relative L2 field error against the image sum")
    ax.set_ylabel("wall time per evaluation, s")
    ax.set_title("The clogged pore's cached cake field: error against time")
    ax.legend(fontsize=7)
    save(fig, header, 5.5, os.path.join(out, "field_reuse_periodic.png"))


if __name__ == "__main__":
    plot_common.main(__doc__.splitlines()[0], plot_scaling, plot_accuracy, plot_reuse, plot_reuse_periodic,
                     plot_price, compare_anchors)
