"""Helpers shared by the benchmark plot scripts: reading benchmark CSVs, axes, saving."""
import argparse
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (re-exported for the scripts)


def read(path):
    """Rows of a benchmark CSV as dicts of strings, and its leading '# machine=...' line."""
    if not os.path.exists(path):
        return [], ""
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    header = ""
    if lines and lines[0].startswith("#"):
        header = lines[0].lstrip("# ").strip()
        lines = lines[1:]
    return list(csv.DictReader(lines)), header


def log_axes(ax, xlabel, ylabel, title, log_y=False):
    """Logarithmic x (and optionally y) axis, labels, title, grid and legend of one panel."""
    ax.set_xscale("log")
    if log_y:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)


def save(fig, note, fontsize, path, bottom=0.04):
    """Writes the figure to path (PNG, 120 dpi) with the machine/commit note at the bottom."""
    fig.text(0.5, 0.005, note, ha="center", fontsize=fontsize, wrap=True)
    fig.tight_layout(rect=(0, bottom, 1, 1))
    fig.savefig(path, dpi=120)
    plt.close(fig)
    print(f"wrote {path}")


def main(description, *plots):
    """Command line of a plot script: --out DIR (default benchmarks/results), then each plot."""
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--out", default=os.path.join(here, "results"))
    args = ap.parse_args()
    for plot in plots:
        plot(args.out)
