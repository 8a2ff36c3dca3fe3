#!/usr/bin/env python3
"""Effective restitution coefficient against impact speed, for r_p = 1, 2.5, 5 um and
surface energies 1-30 mJ/m^2 (Table I of the paper), sphere-sphere head-on impacts.

    /usr/bin/python3 examples/02_collision/plot_collision.py [build/bin/clog_collision] [out_dir]

Runs clog_collision --sweep for every case, writes restitution.csv and restitution.png.
"""
import csv
import io
import subprocess
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

RADII = [1e-6, 2.5e-6, 5e-6]            # m
GAMMAS = [1e-3, 3e-3, 10e-3, 30e-3]     # J/m^2


def sweep(binary, radius, gamma):
    out = subprocess.run([binary, "--radius", str(radius), "--surface-energy", str(gamma),
                          "--sweep", "0.01", "20", "40", "--find-sticking-velocity"],
                         check=True, capture_output=True, text=True).stdout
    lines = out.strip().splitlines()
    v_stick = float(lines[-1].split(",")[1])
    rows = list(csv.DictReader(io.StringIO("\n".join(lines[:-1]))))
    return rows, v_stick


def main(binary, out_dir):
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    fig, axes = plt.subplots(1, len(RADII), figsize=(13, 4), sharey=True)
    with open(out_dir / "restitution.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["radius", "surface_energy", "v_in", "e_eff", "v_stick"])
        for ax, radius in zip(axes, RADII):
            for gamma in GAMMAS:
                rows, v_stick = sweep(binary, radius, gamma)
                v = [float(r["v_in"]) for r in rows]
                e = [float(r["e_eff"]) for r in rows]
                for r in rows:
                    w.writerow([radius, gamma, r["v_in"], r["e_eff"], v_stick])
                ax.semilogx(v, e, marker=".", label=r"$\gamma$ = %g mJ/m$^2$, $v_s$ = %.2g m/s"
                            % (gamma * 1e3, v_stick))
            ax.axhline(0.7, color="grey", ls=":", lw=1)
            ax.set_title(r"$r_p$ = %g $\mu$m" % (radius * 1e6))
            ax.set_xlabel("impact speed $v_{in}$ [m/s]")
            ax.legend(fontsize=7, loc="lower right")
    axes[0].set_ylabel("effective restitution $e_{eff}$")
    fig.suptitle("JKR impacts of equal spheres (E = 2e8 Pa, e = 0.7): capture below $v_s$", fontsize=10)
    fig.tight_layout()
    fig.savefig(out_dir / "restitution.png", dpi=130)
    print("wrote", out_dir / "restitution.csv", "and", out_dir / "restitution.png")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "build/bin/clog_collision",
         sys.argv[2] if len(sys.argv) > 2 else "out/02_collision")
