"""knob_<option>.csv and .png from the continuations of run_knob.sh: per value of the knob the
continuation's cost, how far k/k0 strays from the reference value's, and (where the shared state
has a particle frame) how the cake's creep over the window differs from the reference's."""
import argparse
import csv
import math
import os
import re
import sys
from pathlib import Path

from plot_common import plt, save

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))
from clog_vtk import read_series  # noqa: E402

NOT_FREE = (1 << 3) | (1 << 4)  # ParticleFlag flag_at_rest | flag_collision_step (particle_store.hpp)


def series(path, t_start):
    """Rows of an example-08 series.csv after t_start (in r_f/U0), as dicts of floats."""
    with open(path, newline="") as f:
        lines = [line for line in f.read().splitlines() if not line.startswith("#")]
    rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(lines)]
    return [r for r in rows if r["time_tilde"] > t_start + 1e-9]


def stage(text, name):
    """Wall seconds and calls of a stage of the run's timing table (0, 0 if absent)."""
    m = re.search(r"^" + re.escape(name) + r"\s+(\d+)\s+(\S+)", text, re.M)
    return (float(m.group(2)), int(m.group(1))) if m else (0.0, 0)


def log_figures(path):
    """The continuation's cost from its log: total, gas step per call, contact, gas iterations."""
    text = open(path).read()
    total = re.search(r"^total\s+(\S+)", text, re.M)
    its = re.search(r"gas: \d+ steps, (\S+) momentum \+ (\S+) pressure MGPCG", text)
    if not (total and its):
        raise SystemExit(f"{path}: no timing table or gas summary (did the run finish?)")
    gas_s, gas_calls = stage(text, "gas step (Eqs. 1-2)")
    contact_s, _ = stage(text, "contact (JKR)")
    coulomb = re.search(r"^coulomb \(.*?\)\s+(\d+)\s+(\S+)", text, re.M)
    drag = re.search(r"^drag \(.*?\)\s+(\d+)\s+(\S+)", text, re.M)
    substeps = re.search(r"multi-rate stepping: (\S+) sub-steps \((\S+) per particle step", text)
    particle = re.search(r"(\S+) colliding particle sub-steps", text)
    return {"wall_s": float(total.group(1)), "gas_step_s": gas_s / max(gas_calls, 1), "contact_s": contact_s,
            "coulomb_s": float(coulomb.group(2)) if coulomb else 0.0,
            "drag_s": float(drag.group(2)) if drag else 0.0,
            "gas_iterations": float(its.group(1)) + float(its.group(2)),
            "substeps_per_step": float(substeps.group(2)) if substeps else 0.0,
            "particle_substeps": float(particle.group(1)) if particle else 0.0}


def last_frame(folder):
    """The last particle frame of a run folder (its particles.pvd), or None."""
    pvd = Path(folder) / "particles.pvd"
    return read_series(pvd)[-1][1] if pvd.exists() else None


def creep(start, end, cake):
    """Per particle id of `cake`: its displacement from frame `start` to frame `end`, in r_p."""
    r_p = sum(start["radius"]) / len(start["radius"])
    x0 = dict(zip(start["id"], start["position"]))
    x1 = dict(zip(end["id"], end["position"]))
    return {i: tuple((x1[i][c] - x0[i][c]) / r_p for c in range(3)) for i in cake if i in x1}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    for name in ("--runs", "--option", "--values", "--header", "--csv", "--png"):
        ap.add_argument(name, required=True)
    ap.add_argument("--t-start", type=float, required=True)
    ap.add_argument("--state", help="the shared state's folder (its last particle frame starts the creep)")
    a = ap.parse_args()
    values = a.values.split()
    ref = series(os.path.join(a.runs, f"{a.option}_{values[0]}", "series.csv"), a.t_start)
    # The cake's creep under the flow (what the rest rule may freeze): the particles in contact or
    # at rest at the start (not free), present at every continuation's end; each one's
    # displacement over the window, its median along the flow (x), and its rms difference from
    # the reference's. Absent when the shared state has no particle frame.
    start = last_frame(a.state) if a.state else None
    ends = {v: last_frame(os.path.join(a.runs, f"{a.option}_{v}")) for v in values}
    moves = {}
    if start is not None and all(e is not None for e in ends.values()):
        cake = {i for i, f in zip(start["id"], start["flags"]) if f & NOT_FREE}
        for e in ends.values():
            cake &= set(e["id"])
        moves = {v: creep(start, ends[v], cake) for v in values}
    rows = []
    for value in values:
        s = series(os.path.join(a.runs, f"{a.option}_{value}", "series.csv"), a.t_start)
        if len(s) != len(ref):
            raise SystemExit(f"{a.option} {value}: {len(s)} rows after t~ = {a.t_start}, the reference has {len(ref)}")
        dev = [abs(x["k_over_k0"] - r["k_over_k0"]) / r["k_over_k0"] for x, r in zip(s, ref)]
        cost = log_figures(os.path.join(a.runs, f"{a.option}_{value}.log"))
        rows.append({a.option: value, "wall_s": f"{cost['wall_s']:.4g}", "gas_step_s": f"{cost['gas_step_s']:.4g}",
                     "contact_s": f"{cost['contact_s']:.4g}", "coulomb_s": f"{cost['coulomb_s']:.4g}",
                     "drag_s": f"{cost['drag_s']:.4g}",
                     "gas_iterations_per_step": f"{cost['gas_iterations']:.1f}",
                     "substeps_per_particle_step": f"{cost['substeps_per_step']:.3g}",
                     "particle_substeps": f"{cost['particle_substeps']:.3g}",
                     "max_rel_dev_k": f"{max(dev):.3g}", "mean_rel_dev_k": f"{sum(dev) / len(dev):.3g}",
                     "k_over_k0_end": f"{s[-1]['k_over_k0']:.6f}", "deposited_end": int(s[-1]["deposited"]),
                     "passed_constriction_end": int(s[-1]["passed_constriction"]), "fluid_steps": len(s)})
        if moves:
            d, d_ref = moves[value], moves[values[0]]
            along = sorted(m[0] for m in d.values())
            rows[-1]["cake_particles"] = len(d)
            rows[-1]["cake_creep_median_x_rp"] = f"{along[len(along) // 2]:.4g}"
            rows[-1]["cake_creep_rms_dev_rp"] = f"{math.sqrt(sum(sum((d[i][c] - d_ref[i][c]) ** 2 for c in range(3)) for i in d) / len(d)):.3g}"
    with open(a.csv, "w", newline="") as f:
        f.write(f"# {a.header}, t_start={a.t_start}, reference {a.option}={values[0]}\n")
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    try:
        x = [float(r[a.option]) for r in rows]
        numeric = True
    except ValueError:  # a choice (e.g. --collision-step): the values side by side
        x, numeric = list(range(len(rows))), False
    fig, ax = plt.subplots(1, 3 if moves else 2, figsize=(13.5 if moves else 9, 3.6))
    ax[0].plot(x[1:], [max(float(r["max_rel_dev_k"]), 1e-16) for r in rows[1:]], "o-", label="largest")
    ax[0].plot(x[1:], [max(float(r["mean_rel_dev_k"]), 1e-16) for r in rows[1:]], "s--", label="mean")
    ax[0].set_ylabel(f"|k/k0 - k/k0({a.option} {values[0]})| / k/k0")
    ax[0].set_title(f"deviation over t~ = {a.t_start:g} + {len(ref)} fluid steps", fontsize=10)
    ax[1].plot(x, [float(r["wall_s"]) for r in rows], "o-", label="continuation")
    ax[1].plot(x, [float(r["contact_s"]) for r in rows], "s--", label="contacts")
    ax[1].plot(x, [float(r["gas_step_s"]) * r["fluid_steps"] for r in rows], "^:", label="gas steps")
    if any(float(r["coulomb_s"]) > 0 for r in rows):
        ax[1].plot(x, [float(r["coulomb_s"]) for r in rows], "v-.", label="Coulomb")
    ax[1].plot(x, [float(r["drag_s"]) for r in rows], "d-", label="drag")
    ax[1].set_ylabel("wall time, s (one thread)")
    ax[1].set_title("cost of the continuation", fontsize=10)
    panels = [(ax[0], True), (ax[1], False)]
    if moves:
        ax[2].plot(x[1:], [max(float(r["cake_creep_rms_dev_rp"]), 1e-16) for r in rows[1:]], "o-",
                   label="rms difference from the reference")
        ax[2].plot(x, [abs(float(r["cake_creep_median_x_rp"])) for r in rows], "s--", label="|median creep along x|")
        ax[2].set_ylabel("r_p")
        ax[2].set_title(f"the cake's {rows[0]['cake_particles']} particles' displacement", fontsize=10)
        panels.append((ax[2], True))
    for axis, log_y in panels:
        if numeric and min(x) > 0 and max(x) / min(x) > 20:
            axis.set_xscale("log")
        if not numeric:
            axis.set_xticks(x, values)
        if log_y:
            axis.set_yscale("log")
        axis.set_xlabel(f"--{a.option}")
        axis.grid(True, which="both", alpha=0.3)
        axis.legend(fontsize=8)
    save(fig, a.header, 7, a.png)


if __name__ == "__main__":
    main()
