"""k/k0, N_dep and N* against t~ of every run that benchmarks/run_clogging.sh kept, one colour per
scheme (cf. the paper's Fig. 2c), and their values every 10 t~ as a small CSV.

  plot_clogging_window.py --runs DIR [--out DIR]

DIR holds the run folders NAME_sSEED/ (each with its series.csv). Writes clogging_window.png and
clogging_window.csv (config, seed, time_tilde, k_over_k0, deposited, passed_constriction) into
--out (default: the parent of --runs).
"""
import argparse
import csv
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_common import plt  # noqa: E402


def series(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", required=True)
    parser.add_argument("--out")
    args = parser.parse_args()
    out = args.out or os.path.dirname(os.path.abspath(args.runs))
    runs = []
    for name in sorted(os.listdir(args.runs)):
        m = re.fullmatch(r"(.+)_s(\d+)", name)
        path = os.path.join(args.runs, name, "series.csv")
        if m and os.path.exists(path):
            runs.append((m.group(1), int(m.group(2)), series(path)))
    if not runs:
        sys.exit(f"plot_clogging_window.py: no NAME_sSEED/series.csv under {args.runs}")
    configs = list(dict.fromkeys(r[0] for r in runs))
    colours = dict(zip(configs, plt.rcParams["axes.prop_cycle"].by_key()["color"]))
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    with open(os.path.join(out, "clogging_window.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["config", "seed", "time_tilde", "k_over_k0", "deposited", "passed_constriction"])
        for config, seed, rows in runs:
            t = [float(r["time_tilde"]) for r in rows]
            style = dict(color=colours[config], lw=1, alpha=0.8, label=f"{config}" if seed == 1 else None)
            axes[0].plot(t, [float(r["k_over_k0"]) for r in rows], **style)
            axes[1].plot(t, [float(r["deposited"]) for r in rows], **style)
            axes[2].plot(t, [float(r["passed_constriction"]) for r in rows], **style)
            next_t = 0.0
            for r in rows:
                if float(r["time_tilde"]) >= next_t - 1e-9:
                    w.writerow([config, seed, f"{float(r['time_tilde']):.2f}", f"{float(r['k_over_k0']):.4f}",
                                int(float(r["deposited"])), int(float(r["passed_constriction"]))])
                    next_t += 10.0
    axes[0].set_ylabel("k/k0")
    axes[1].set_ylabel("N_dep")
    axes[2].set_ylabel("N* (through the gap)")
    axes[2].set_xlabel("t~ = t U0 / r_f")
    axes[0].legend(fontsize=8)
    axes[0].set_title("clogging scene, every run kept (one line per seed)", fontsize=10)
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "clogging_window.png"), dpi=110)
    print(f"wrote {out}/clogging_window.png and clogging_window.csv")


if __name__ == "__main__":
    main()
