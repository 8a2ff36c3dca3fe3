"""Rows and plot of benchmarks/run_clogging.sh.

  clogging_results.py header                       the CSV's column line
  clogging_results.py row NAME SEED WALL LOAD LOG SERIES
                                                   one run's row, from its log and series.csv
  clogging_results.py plot --out DIR               DIR/clogging.png from DIR/clogging.csv
"""
import argparse
import csv
import re
import statistics
import sys

STAGES = [  # timing-table stages of clog_clogging, by the start of their names
    ("integrate", "integrate"), ("contact", "contact"), ("drag", "drag"), ("coulomb", "coulomb"),
    ("neighbours", "neighbour"), ("rest_and_reach", "multi-rate"), ("gas_steps", "gas step"),
    ("gas_deposition", "gas: deposition"),
    ("gas_clean_pore", "gas: clean"),
]
COLUMNS = (["config", "seed", "wall_s", "load"] + [f"{s}_s" for s, _ in STAGES] +
           ["injected", "deposited", "n_star", "k_over_k0_end", "k_over_k0_mean_late", "k_over_k0_sd_late",
            "late_window"])


def series_rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def row(name, seed, wall, load, log_path, series_path):
    log = open(log_path).read()
    seconds = {}
    for line in log.split("Timing:")[-1].splitlines():
        fields = line.split()
        if len(fields) < 4:
            continue
        for key, prefix in STAGES:
            if line.startswith(prefix):
                seconds[key] = seconds.get(key, 0.0) + float(fields[-3])  # wall [s] column
    summary = re.search(r"injected (\d+), deposited (\d+), through the gap N\* = (\d+)", log)
    if not summary:
        sys.exit(f"clogging_results.py: no summary line in {log_path} (did the run fail?)")
    rows = series_rows(series_path)
    t_end = float(rows[-1]["time_tilde"])
    late = [float(r["k_over_k0"]) for r in rows if float(r["time_tilde"]) >= 2.0 / 3.0 * t_end]
    values = [name, seed, f"{float(wall):.2f}", load] + [f"{seconds.get(k, 0.0):.3f}" for k, _ in STAGES]
    values += list(summary.groups()) + [rows[-1]["k_over_k0"][:8], f"{statistics.mean(late):.5f}",
                                        f"{statistics.pstdev(late):.5f}", f"{2.0 / 3.0 * t_end:.3g}-{t_end:.3g}"]
    print(",".join(values))


def plot(out):
    sys.path.insert(0, __file__.rsplit("/", 1)[0])
    from plot_common import plt, read, save  # noqa: E402

    rows, note = read(f"{out}/clogging.csv")
    if not rows:
        sys.exit(f"clogging_results.py: no rows in {out}/clogging.csv")
    configs = list(dict.fromkeys(r["config"] for r in rows))
    fig, (ax_t, ax_k) = plt.subplots(1, 2, figsize=(11, 4.2))
    bottom = [0.0] * len(configs)
    for key, _ in STAGES:
        means = [statistics.mean(float(r[f"{key}_s"]) for r in rows if r["config"] == c) for c in configs]
        ax_t.bar(configs, means, bottom=bottom, label=key.replace("_", " "))
        bottom = [b + m for b, m in zip(bottom, means)]
    walls = [statistics.mean(float(r["wall_s"]) for r in rows if r["config"] == c) for c in configs]
    ax_t.plot(configs, walls, "k_", markersize=30, label="wall time")
    ax_t.set_ylabel("seconds (mean over seeds)")
    ax_t.set_title("cost per stage", fontsize=10)
    ax_t.legend(fontsize=7)
    ax_t.tick_params(axis="x", labelrotation=20, labelsize=8)
    for i, c in enumerate(configs):
        ks = [float(r["k_over_k0_mean_late"]) for r in rows if r["config"] == c]
        ax_k.plot([i] * len(ks), ks, "o", alpha=0.6)
        if len(ks) > 1:
            ax_k.errorbar(i + 0.15, statistics.mean(ks), yerr=statistics.stdev(ks), fmt="ks", capsize=4)
    ax_k.set_xticks(range(len(configs)), configs, rotation=20, fontsize=8)
    ax_k.set_ylabel(f"mean k/k0, t~ = {rows[0]['late_window']}")
    ax_k.set_title("what each scheme gives (dots: seeds; squares: mean ± s.d.)", fontsize=10)
    ax_k.grid(True, alpha=0.3)
    save(fig, note, 7, f"{out}/clogging.png")


def main():
    if len(sys.argv) >= 2 and sys.argv[1] == "header":
        print(",".join(COLUMNS))
    elif len(sys.argv) == 8 and sys.argv[1] == "row":
        row(*sys.argv[2:])
    elif len(sys.argv) >= 2 and sys.argv[1] == "plot":
        parser = argparse.ArgumentParser()
        parser.add_argument("--out", required=True)
        plot(parser.parse_args(sys.argv[2:]).out)
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
