#!/usr/bin/env python3
"""Plots the neighbour-list benchmark: build time per particle (ns) against N, libclog vs LAMMPS.

    python3 benchmarks/plot_neighbors.py [--out DIR]

Reads DIR/neighbor_build.csv (libclog) and, if present, DIR/lammps_neighbors.csv; writes
DIR/neighbor_build.png with one panel per volume fraction (columns) and thread count (rows).
Solid lines: spatially sorted particles; dashed: as generated (unsorted).
"""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    """Rows of a benchmark CSV (the leading '# machine=...' comment line is returned apart)."""
    rows, header = [], ""
    if not os.path.exists(path):
        return rows, header
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    if lines and lines[0].startswith("#"):
        header = lines[0].lstrip("# ").strip()
        lines = lines[1:]
    for r in csv.DictReader(lines):
        rows.append({
            "code": r["code"], "n": int(r["n"]), "phi": float(r["phi"]),
            "threads": int(r["threads"]), "sorted": int(r["sorted"]),
            "build_s": float(r["build_s"]), "traversal_s": float(r["traversal_s"]),
        })
    return rows, header


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=os.path.join(here, "results"))
    args = ap.parse_args()

    clog_rows, clog_header = read(os.path.join(args.out, "neighbor_build.csv"))
    lmp_rows, lmp_header = read(os.path.join(args.out, "lammps_neighbors.csv"))
    rows = clog_rows + lmp_rows
    if not rows:
        raise SystemExit(f"plot_neighbors.py: no CSV in {args.out}")

    phis = sorted({r["phi"] for r in rows})
    threads = sorted({r["threads"] for r in rows})
    fig, axes = plt.subplots(len(threads), len(phis), figsize=(5.0 * len(phis), 3.8 * len(threads)),
                             squeeze=False, sharex=True)
    colors = {"libclog": "tab:blue", "lammps": "tab:red"}
    for ti, t in enumerate(threads):
        for pi, phi in enumerate(phis):
            ax = axes[ti][pi]
            for code in ("libclog", "lammps"):
                for s in (1, 0):
                    sel = sorted((r for r in rows if r["code"] == code and r["phi"] == phi
                                  and r["threads"] == t and r["sorted"] == s),
                                 key=lambda r: r["n"])
                    if not sel:
                        continue
                    ax.plot([r["n"] for r in sel], [1e9 * r["build_s"] / r["n"] for r in sel],
                            color=colors[code], linestyle="-" if s else "--", marker="o",
                            label=f"{code}, {'sorted' if s else 'unsorted'}")
            ax.set_xscale("log")
            ax.set_ylim(bottom=0)
            ax.grid(True, which="both", alpha=0.3)
            ax.set_title(f"phi = {phi:g}, {t} thread{'s' if t > 1 else ''}")
            if ti == len(threads) - 1:
                ax.set_xlabel("N particles")
            if pi == 0:
                ax.set_ylabel("neighbour build, ns / particle")
            ax.legend(fontsize=8)
    note = "  |  ".join(h for h in (clog_header, lmp_header) if h)
    fig.suptitle("Neighbour-list build, libclog vs LAMMPS (LAMMPS threads = MPI ranks)", fontsize=11)
    fig.text(0.5, 0.005, note, ha="center", fontsize=6, wrap=True)
    fig.tight_layout(rect=(0, 0.03, 1, 0.97))
    path = os.path.join(args.out, "neighbor_build.png")
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
