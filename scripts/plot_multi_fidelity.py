#!/usr/bin/env python3
"""Plots a multi-fidelity study of each takeoff (the BET model to its optimum, then the flow solver from there):
the flights and the objective over both stages (docs/figures/multi_fidelity_*.png), and the speed of the flow on
the symmetry plane at the paper's times, initial and optimized side by side, as the paper's Figures 11-13
(classic) and 20-22 (jump) (docs/figures/flow_snapshots_*.png).

Runs `optimize --fidelity multi --fields` with the release binary (6 to 12 minutes per takeoff on 2 cores), or
reads the output folders given. Needs matplotlib and numpy.
Usage: python3 scripts/plot_multi_fidelity.py [CLASSIC_OUT JUMP_OUT]   (from the repository root)
"""
import json
import re
import sys
import tempfile
from pathlib import Path

import numpy as np

from figures import FIG, plt, read_csv, run

SCENARIOS = [("classic", "Classic takeoff"), ("jump", "Jump takeoff")]


def history(result):
    """The objective per iteration over all stages, numbered on from one stage to the next."""
    points, before = [], 0
    for stage in result["stages"]:
        its = stage["iterations"]
        points.append(
            (stage["fidelity"], [before + it["iteration"] for it in its], [it["objective_m"] for it in its])
        )
        before += len(its)
    return points


def plot_flights(name, title, out):
    result = json.loads((out / "result.json").read_text())
    bet, cfd = result["stages"]
    flights = [
        ("start, CFD", "trajectory_initial.csv", "0.45", "--", cfd["initial"]["objective_m"]),
        ("BET optimum, BET", "trajectory_optimized_bet.csv", "C0", ":", bet["optimized"]["objective_m"]),
        ("CFD optimum, CFD", "trajectory_optimized.csv", "C3", "-", cfd["optimized"]["objective_m"]),
    ]
    target = result["target_distance_m"]
    fig, ax = plt.subplots(1, 3, figsize=(16, 4.8))
    for label, csv_name, color, ls, h in flights:
        d = read_csv(out / csv_name)
        ax[0].plot(d["x_m"], d["z_m"], color=color, ls=ls, label=f"{label}: H(X) = {h:.2f} m")
        ax[1].plot(d["t_s"], d["rotor_rpm"], color=color, ls=ls, label=label)
    ax[0].axvline(target, color="k", lw=0.8)
    ax[0].set(title=f"{title}: path (X = {target:.0f} m)", xlabel="x [m]", ylabel="z [m]")
    ax[1].set(title="rotor speed", xlabel="t [s]", ylabel="Ω [rpm]")
    for fidelity, x, y in history(result):
        ax[2].plot(x, y, "o-", color="C0" if fidelity == "bet" else "C3", label=f"{fidelity.upper()} stage")
    ax[2].set(title="H(X) per iteration", xlabel="iteration", ylabel="H(X) [m]")
    for a in ax:
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(FIG / f"multi_fidelity_{name}.png", dpi=110)
    plt.close(fig)


def box(vti):
    """(nx, ny, nz), origin and cell size from a .vti file's header."""
    with open(vti) as f:
        head = f.read(600)
    extent = [int(v) for v in re.search(r'WholeExtent="([^"]+)"', head).group(1).split()]
    origin = [float(v) for v in re.search(r'Origin="([^"]+)"', head).group(1).split()]
    h = float(re.search(r'Spacing="([^"]+)"', head).group(1).split()[0])
    return extent[1::2], origin, h


def plot_snapshots(name, title, out):
    fields = out / "fields"
    stems = sorted(p.name[len("flow"):-len(".vti")] for p in (fields / "initial").glob("flow_t*.vti"))
    result = json.loads((out / "result.json").read_text())
    fig, ax = plt.subplots(len(stems), 2, figsize=(12, 3.2 * len(stems)), squeeze=False)
    for row, stem in enumerate(stems):
        for col, flight in enumerate(["initial", "optimized"]):
            (nx, ny, nz), origin, h = box(fields / flight / f"flow{stem}.vti")
            image = plt.imread(fields / flight / f"speed_symmetry_plane{stem}.png")
            a = ax[row, col]
            a.imshow(image, extent=[origin[0], origin[0] + nx * h, 0.0, nz * h], interpolation="nearest")
            # The flight's height at that time, to keep the picture on the rotor and the ground.
            d = read_csv(out / f"trajectory_{flight}.csv")
            t = float(stem[2:])
            z = float(np.interp(t, d["t_s"], d["z_m"]))
            a.set_ylim(0.0, min(nz * h, max(z, 0.0) + 14.0))
            h_x = result[flight]["objective_m"]
            a.set(title=f"{flight} (H(X) = {h_x:.2f} m), t = {t:g} s", xlabel="x from the hub [m]",
                  ylabel="z [m]")
    sm = plt.cm.ScalarMappable(cmap="viridis", norm=plt.Normalize(0, 40))
    fig.colorbar(sm, ax=ax, label="|u| [m/s] (frame of the aircraft)", shrink=0.8)
    fig.suptitle(f"{title}: speed on the symmetry plane (flow solver)")
    fig.savefig(FIG / f"flow_snapshots_{name}.png", dpi=100)
    plt.close(fig)


def main():
    outs = [Path(p) for p in sys.argv[1:3]]
    for k, (name, title) in enumerate(SCENARIOS):
        if k < len(outs):
            out = outs[k]
        else:
            out = Path(tempfile.mkdtemp(prefix=f"gyrolab-multi-{name}-"))
            run("optimize", f"presets/{name}.toml", "--out", str(out), "--fidelity", "multi",
                "--fields", str(out / "fields"))
        plot_flights(name, title, out)
        plot_snapshots(name, title, out)
        print(f"{name}: {FIG}/multi_fidelity_{name}.png, {FIG}/flow_snapshots_{name}.png")


if __name__ == "__main__":
    main()
