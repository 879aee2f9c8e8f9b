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
# takeoff, dynamics, margin, the form (paper, or the free form on so many knots)
CASES = [
    ("classic", "3dof", "rotor_floor", None),
    ("classic", "6dof", "rotor_floor", None),
    ("jump", "3dof", "rotor_floor", None),
    ("classic", "3dof", "touchdown", None),
    ("classic", "3dof", "ground_run", None),
    ("classic", "6dof", "load_factor", None),
    ("classic", "3dof", "rotor_floor", 16),
]


def run(folder, takeoff, dynamics, margin, knots):
    form = "paper" if knots is None else f"free{knots}"
    out = Path(folder) / f"{takeoff}_{dynamics}_{margin}_{form}"
    free = [] if knots is None else ["--procedure", "free", "--knots", str(knots)]
    start = time.time()
    p = subprocess.run([str(BIN), "--headless", "optimize", str(ROOT / "presets" / f"{takeoff}.toml"), "--out",
                        str(out), "--dynamics", dynamics, "--pareto", margin, "--points", "10"] + free,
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
    print("| takeoff | dynamics | form | margin | at the optimum | H(X) there | highest point | at the safest end "
          "| H(X) there | points safe, beaten | flights | time |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    fronts = []
    for takeoff, dynamics, margin, knots in CASES:
        form = "paper" if knots is None else f"free, {knots} knots"
        got, wall = run(folder, takeoff, dynamics, margin, knots)
        if got is None:
            print(f"| {takeoff} | {dynamics} | {form} | {margin} | failed: {wall} | | | | | | | |")
            continue
        rows, front = got
        unit = front["unit"]
        m = [float(r[k]) for r in rows for k in r if k.startswith("margin_")]
        h = [float(r["objective_m"]) for r in rows]
        safe = sum(r["safe"] == "true" for r in rows)
        beaten = sum(r["dominated"] == "true" for r in rows)
        flights = front["flights"]
        top = max(range(len(rows)), key=lambda k: h[k])
        print(f"| {takeoff} | {dynamics} | {form} | {margin} | {m[0]:.3f} {unit} | {h[0]:.3f} m | "
              f"{h[top]:.3f} m at {m[top]:.3f} {unit} | {m[-1]:.3f} {unit} | {h[-1]:.3f} m | "
              f"{safe} of {len(rows)}, {beaten} | {flights} | {wall:.1f} s |", flush=True)
        label = f"{takeoff}, {dynamics}" + ("" if knots is None else f", free {knots}")
        fronts.append((label, margin, unit, m, h))
    draw(fronts)


def draw(fronts):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    margins = sorted({f[1] for f in fronts}, key=[c[2] for c in CASES].index)
    fig, axes = plt.subplots(1, len(margins), figsize=(4.2 * len(margins), 3.6))
    for ax, margin in zip(axes, margins):
        for label, mg, unit, m, h in fronts:
            if mg != margin:
                continue
            ax.plot(m, h, "o-", ms=4, label=label)
            ax.set_xlabel(f"{margin.replace('_', ' ')} margin [{unit}]")
        ax.set_ylabel("H(X) [m]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Pareto fronts: the most H(X) found at each margin (BET model)", fontsize=10)
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "figures" / "pareto.png", dpi=110)


if __name__ == "__main__":
    main()
