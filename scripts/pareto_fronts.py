"""The Pareto fronts of docs/pareto.md: each takeoff in each dynamics model, H(X) against one margin
(`optimize --pareto MARGIN --points 10`, the BET model), into FOLDER/<takeoff>_<dynamics>_<margin>/; prints a
Markdown table and draws docs/figures/pareto.png from the fronts' pareto.csv. Run after
`cargo build --release`:

    python3 scripts/pareto_fronts.py FOLDER
"""
import csv
import json
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = ROOT / "target" / "release" / "gyrolab"
CASES = [
    ("classic", "3dof", "rotor_floor"),
    ("classic", "6dof", "rotor_floor"),
    ("jump", "3dof", "rotor_floor"),
    ("classic", "3dof", "touchdown"),
    ("classic", "3dof", "ground_run"),
    ("classic", "6dof", "load_factor"),
]


def run(folder, takeoff, dynamics, margin):
    out = Path(folder) / f"{takeoff}_{dynamics}_{margin}"
    start = time.time()
    p = subprocess.run([str(BIN), "--headless", "optimize", str(ROOT / "presets" / f"{takeoff}.toml"), "--out",
                        str(out), "--dynamics", dynamics, "--pareto", margin, "--points", "10"],
                       capture_output=True, text=True)
    wall = time.time() - start
    if p.returncode != 0:
        return None, (p.stderr.strip().splitlines() or [f"exit {p.returncode}"])[-1]
    rows = list(csv.DictReader((out / "pareto.csv").open()))
    front = json.loads((out / "result.json").read_text())["pareto"]
    return (rows, front), wall


def main():
    folder = Path(sys.argv[1])
    cpu = platform.processor() or platform.machine()
    print(f"Made {time.strftime('%Y-%m-%d')} on {cpu}, the BET model, `optimize --pareto MARGIN --points 10`.\n")
    print("| takeoff | dynamics | margin | at the optimum | H(X) there | at the safest end | H(X) there "
          "| H(X) at the middle level | points safe, beaten | flights | time |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    fronts = []
    for takeoff, dynamics, margin in CASES:
        got, wall = run(folder, takeoff, dynamics, margin)
        if got is None:
            print(f"| {takeoff} | {dynamics} | {margin} | failed: {wall} | | | | | | | |")
            continue
        rows, front = got
        unit = front["unit"]
        m = [float(r[k]) for r in rows for k in r if k.startswith("margin_")]
        h = [float(r["objective_m"]) for r in rows]
        safe = sum(r["safe"] == "true" for r in rows)
        beaten = sum(r["dominated"] == "true" for r in rows)
        flights = sum(int(r["evaluations"]) for r in rows)
        mid = len(rows) // 2
        print(f"| {takeoff} | {dynamics} | {margin} | {m[0]:.3f} {unit} | {h[0]:.3f} m | {m[-1]:.3f} {unit} | "
              f"{h[-1]:.3f} m | {h[mid]:.3f} m at {m[mid]:.3f} {unit} | {safe} of {len(rows)}, {beaten} | "
              f"{flights} | {wall:.1f} s |", flush=True)
        fronts.append((takeoff, dynamics, margin, unit, m, h))
    draw(fronts)


def draw(fronts):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    margins = sorted({f[2] for f in fronts}, key=[c[2] for c in CASES].index)
    fig, axes = plt.subplots(1, len(margins), figsize=(4.2 * len(margins), 3.6))
    for ax, margin in zip(axes, margins):
        for takeoff, dynamics, mg, unit, m, h in fronts:
            if mg != margin:
                continue
            ax.plot(m, h, "o-", ms=4, label=f"{takeoff}, {dynamics}")
            ax.set_xlabel(f"{margin.replace('_', ' ')} margin [{unit}]")
        ax.set_ylabel("H(X) [m]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Pareto fronts: the most H(X) found at each margin (BET model)", fontsize=10)
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "figures" / "pareto.png", dpi=110)


if __name__ == "__main__":
    main()
