"""The free-form bound of docs/free_form.md: each takeoff in each dynamics model optimized in the paper's form, then
free-form from that optimum on N = 8, 16, 32, 64 knots (`optimize --procedure free --knots N`, the BET model).
Prints a Markdown table (and the curves of the finest run of each case to FOLDER/<case>_<N>/free_form.csv when a
folder is given); run after `cargo build --release`:

    python3 scripts/free_form_convergence.py [FOLDER]
"""
import json
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = ROOT / "target" / "release" / "gyrolab"
KNOTS = [8, 16, 32, 64]
CASES = [("classic", "3dof"), ("classic", "6dof"), ("jump", "3dof"), ("jump", "6dof")]


def run(preset, dynamics, knots, folder):
    out = Path(folder) / f"{preset}_{dynamics}_{knots}"
    start = time.time()
    p = subprocess.run([str(BIN), "--headless", "optimize", str(ROOT / "presets" / f"{preset}.toml"), "--out",
                        str(out), "--dynamics", dynamics, "--procedure", "free", "--knots", str(knots)],
                       capture_output=True, text=True)
    wall = time.time() - start
    if p.returncode != 0:
        return None, p.stderr.strip().splitlines()[-1] if p.stderr.strip() else f"exit {p.returncode}"
    r = json.loads((out / "result.json").read_text())
    return r, wall


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else tempfile.mkdtemp()
    cpu = platform.processor() or platform.machine()
    print(f"Made {time.strftime('%Y-%m-%d')} on {cpu}, the BET model, `optimize --procedure free --knots N`.\n")
    print("| takeoff | dynamics | paper-form optimum | N | free-form H(X) | paper share | iterations | flights "
          "| free-form time | safe | stop |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for preset, dynamics in CASES:
        for knots in KNOTS:
            r, wall = run(preset, dynamics, knots, folder)
            if r is None:
                print(f"| {preset} | {dynamics} | | {knots} | failed: {wall} | | | | | | |")
                continue
            f = r["free_form"]
            safety = f["optimized"]["safety"]
            broken = [m["limit"] for m in safety["limits"] if not m["holds"]]
            safe = "yes" if not broken else "breaks " + ", ".join(broken)
            print(f"| {preset} | {dynamics} | {r['optimized']['objective_m']:.3f} m | {knots} | "
                  f"{f['objective_m']:.3f} m | {100 * f['paper_share']:.1f} % | {len(f['iterations']) - 1} | "
                  f"{f['evaluations_total']} | {f['wall_time_s']:.1f} s | {safe} | {f['stop_reason']} |",
                  flush=True)


if __name__ == "__main__":
    main()
