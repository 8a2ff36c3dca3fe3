"""gas_tolerance.csv and gas_tolerance.png from the continuations of run_gas_tolerance.sh: per
tolerance the gas step's cost and how far k/k0 strays from the tightest tolerance's."""
import argparse
import csv
import os
import re

from plot_common import plt, save


def series(path, t_start):
    """Rows of an example-08 series.csv after t_start (in r_f/U0), as dicts of floats."""
    with open(path, newline="") as f:
        lines = [line for line in f.read().splitlines() if not line.startswith("#")]
    rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(lines)]
    return [r for r in rows if r["time_tilde"] > t_start + 1e-9]


def log_figures(path):
    """The gas step's wall time per call and the MGPCG iterations per step from a run's log."""
    text = open(path).read()
    step = re.search(r"^gas step \(Eqs\. 1-2\)\s+\d+\s+\S+\s+(\S+)", text, re.M)
    its = re.search(r"gas: \d+ steps, (\S+) momentum \+ (\S+) pressure MGPCG", text)
    res = re.search(r"continuity residual <= (\S+) U/h", text)
    if not (step and its and res):
        raise SystemExit(f"{path}: no timing table or gas summary (did the run finish?)")
    return float(step.group(1)), float(its.group(1)), float(its.group(2)), float(res.group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runs", required=True)
    ap.add_argument("--t-start", type=float, required=True)
    ap.add_argument("--tolerances", required=True)
    ap.add_argument("--header", required=True)
    ap.add_argument("--csv", required=True)
    ap.add_argument("--png", required=True)
    a = ap.parse_args()
    tols = a.tolerances.split()
    ref = series(os.path.join(a.runs, f"tol_{tols[0]}", "series.csv"), a.t_start)
    rows = []
    for tol in tols:
        s = series(os.path.join(a.runs, f"tol_{tol}", "series.csv"), a.t_start)
        if len(s) != len(ref):
            raise SystemExit(f"tolerance {tol}: {len(s)} rows after t~ = {a.t_start}, the reference has {len(ref)}")
        dev = [abs(x["k_over_k0"] - r["k_over_k0"]) / r["k_over_k0"] for x, r in zip(s, ref)]
        step_s, mom, pres, cont = log_figures(os.path.join(a.runs, f"tol_{tol}.log"))
        rows.append({"tolerance": tol, "gas_step_s": f"{step_s:.4g}", "momentum_iterations": mom,
                     "pressure_iterations": pres, "continuity_residual": cont,
                     "max_rel_dev_k": f"{max(dev):.3g}", "mean_rel_dev_k": f"{sum(dev) / len(dev):.3g}",
                     "k_over_k0_end": f"{s[-1]['k_over_k0']:.6f}", "deposited_end": int(s[-1]["deposited"]),
                     "passed_constriction_end": int(s[-1]["passed_constriction"]), "fluid_steps": len(s)})
    with open(a.csv, "w", newline="") as f:
        f.write(f"# {a.header}, t_start={a.t_start}, reference tolerance={tols[0]}\n")
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
    t = [float(r["tolerance"]) for r in rows[1:]]
    ax[0].loglog(t, [max(float(r["max_rel_dev_k"]), 1e-16) for r in rows[1:]], "o-", label="largest")
    ax[0].loglog(t, [max(float(r["mean_rel_dev_k"]), 1e-16) for r in rows[1:]], "s--", label="mean")
    ax[0].set_xlabel("--gas-tolerance (relative residual of each solve)")
    ax[0].set_ylabel(f"|k/k0 - k/k0(tol {tols[0]})| / k/k0")
    ax[0].set_title(f"deviation over t~ = {a.t_start:g} + {len(ref)} fluid steps", fontsize=10)
    ax[0].grid(True, which="both", alpha=0.3)
    ax[0].legend(fontsize=8)
    ax[1].semilogx([float(r["tolerance"]) for r in rows], [1e3 * float(r["gas_step_s"]) for r in rows], "o-")
    ax[1].set_xlabel("--gas-tolerance")
    ax[1].set_ylabel("gas step, ms")
    ax[1].set_title("cost of a gas step (one thread)", fontsize=10)
    ax[1].grid(True, which="both", alpha=0.3)
    save(fig, a.header, 7, a.png)


if __name__ == "__main__":
    main()
