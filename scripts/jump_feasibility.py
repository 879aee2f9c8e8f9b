"""Is there a 6-DOF jump inside the safety limits? A pattern search (compass search in the parameters scaled to
their bounds) that maximizes the smallest safety margin, each in its own scale, from the preset's start and from
the 3-DOF optimum, flying `simulate --dynamics 6dof`. Prints the best point, its margins and H(X); run after
`cargo build --release`:

    python3 scripts/jump_feasibility.py
"""
import json
import shutil
import subprocess
import tempfile
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = ROOT / "target" / "release" / "gyrolab"
PRESET = ROOT / "presets" / "jump.toml"
# A margin's size that counts as one: what a pilot would call a clear miss of each limit.
SCALE = {"rotor_floor": 10.0, "touchdown": 0.2, "overspeed": 10.0, "teeter": 1.0, "load_factor": 0.1,
         "bank": 2.0, "tail_strike": 0.1, "pitch_rate": 2.0}
# The 3-DOF optimum (optimize presets/jump.toml --dynamics 3dof).
THREE_DOF = {"D1": 2.892, "D2": 1.982, "D3": 4.057, "D4": 5.354, "F1": 20.0, "F2": 6.201, "F3": 5.780}


def bounds():
    params = tomllib.loads(PRESET.read_text())["parameters"]
    return {k: (v["min"], v["max"], v["start"]) for k, v in params.items()}


def fly(params, folder):
    """(smallest scaled margin, its limit, H(X), every margin) of the 6-DOF flight, or None where it failed."""
    out = Path(folder) / "out"
    shutil.rmtree(out, ignore_errors=True)  # a failed flight must not leave the last one's summary to be read
    args = [str(BIN), "--headless", "simulate", str(PRESET), "--out", str(out), "--dynamics", "6dof"]
    for k, v in params.items():
        args += ["--set", f"{k}={v}"]
    subprocess.run(args, capture_output=True)
    if not (out / "summary.json").exists():
        return None
    s = json.loads((out / "summary.json").read_text())
    margins = {m["limit"]: m["margin"] for m in s["safety"]["limits"]}
    worst = min(margins, key=lambda k: margins[k] / SCALE[k])
    return margins[worst] / SCALE[worst], worst, s["objective_m"], margins


def search(start, box, folder, evaluations=400):
    names = list(box)
    unit = {k: (start[k] - box[k][0]) / (box[k][1] - box[k][0]) for k in names}
    point = lambda u: {k: box[k][0] + u[k] * (box[k][1] - box[k][0]) for k in names}
    best = fly(point(unit), folder)
    step, n = 0.1, 1
    while step > 0.004 and n < evaluations:
        moved = False
        for k in names:
            for sign in (1, -1):
                trial = dict(unit)
                trial[k] = min(1.0, max(0.0, unit[k] + sign * step))
                if trial[k] == unit[k]:
                    continue
                got = fly(point(trial), folder)
                n += 1
                if got is not None and (best is None or got[0] > best[0]):
                    unit, best, moved = trial, got, True
        if not moved:
            step /= 2
    return point(unit), best, n


def main():
    box = {k: (lo, hi) for k, (lo, hi, _) in bounds().items()}
    starts = {"the preset's start": {k: s for k, (_, _, s) in bounds().items()}, "the 3-DOF optimum": THREE_DOF}
    with tempfile.TemporaryDirectory() as folder:
        for name, start in starts.items():
            params, best, n = search(start, box, folder)
            if best is None:
                print(f"from {name}: the start does not fly")
                continue
            worst, limit, h, margins = best
            print(f"from {name}: {n} flights; smallest scaled margin {worst:+.3f} ({limit}), H(X) {h:.3f} m")
            print("  params " + ", ".join(f"{k}={v:.3f}" for k, v in params.items()))
            print("  margins " + ", ".join(f"{k} {v:+.3f}" for k, v in margins.items()))


if __name__ == "__main__":
    main()
