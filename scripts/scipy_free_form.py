"""The free-form bound at N = 16 knots against an independent optimizer on the same problem: scipy's SLSQP drives
the program as a black box, every call one `gyrolab --headless simulate PRESET --procedure CURVES.csv --point
gradient` process (H(X), the safety margins and their gradients, the flight's own, from point.json), from the
same start (the paper form's optimum sampled at the knots, from `optimize --procedure free`), with the same boxes,
the rate limits as its linear inequalities and the margins as its nonlinear ones (≥ 0). The 3-DOF classic and
jump. Prints a Markdown table; run after `cargo build --release` with scipy installed:

    python3 scripts/scipy_free_form.py
"""
import json
import subprocess
import tempfile
import time
import tomllib
from pathlib import Path

import numpy as np
import scipy
from scipy.optimize import minimize

ROOT = Path(__file__).resolve().parent.parent
BIN = ROOT / "target" / "release" / "gyrolab"
KNOTS = 16


def gyrolab_free_form(preset, folder):
    out = Path(folder) / f"gyrolab_{preset}"
    subprocess.run([str(BIN), "--headless", "optimize", str(ROOT / "presets" / f"{preset}.toml"), "--out", str(out),
                    "--dynamics", "3dof", "--procedure", "free", "--knots", str(KNOTS)], check=True,
                   capture_output=True)
    return json.loads((out / "result.json").read_text())


def boxes(preset, start, n):
    """The free form's boxes as the program makes them: each curve boxed by the paper-form angles that set it,
    widened to hold the start, capped by phi_r_max / theta0_max."""
    study = tomllib.loads((ROOT / "presets" / f"{preset}.toml").read_text())
    p, limits = study["parameters"], study["limits"]
    collectives = ["F2"] if study["scenario"] == "classic" else ["F2", "F3"]
    out = []
    for names, cap, values in [(["F1"], limits["phi_r_max_deg"], start[:n]),
                               (collectives, limits["theta0_max_deg"], start[n:])]:
        lo = min([p[k]["min"] for k in names] + list(values))
        hi = max([p[k]["max"] for k in names] + list(values))
        out += [(lo, max(min(hi, cap), lo))] * n
    return out, limits


def rate_rows(times, limits, n):
    """A x <= b: both curves' slopes between knots within lambda1 and lambda2, both ways."""
    rows, bounds = [], []
    for offset, rate in [(0, limits["phi_r_rate_deg_s"]), (n, limits["theta0_rate_deg_s"])]:
        for k in range(1, n):
            for sign in (1.0, -1.0):
                a = np.zeros(2 * n)
                a[offset + k], a[offset + k - 1] = sign, -sign
                rows.append(a)
                bounds.append(rate * (times[k] - times[k - 1]))
    return np.array(rows), np.array(bounds)


class Flights:
    """Flies a curve vector once per distinct x (SLSQP asks for the value and the gradients separately)."""

    def __init__(self, preset, times, folder):
        self.preset, self.times, self.folder, self.cache, self.count = preset, times, Path(folder), {}, 0

    def __call__(self, x):
        key = tuple(np.round(x, 15))
        if key not in self.cache:
            self.count += 1
            n = len(self.times)
            csv = self.folder / f"{self.preset}_{self.count}.csv"
            csv.write_text("t_s,phi_r_deg,theta0_deg\n" + "".join(
                f"{float(t)!r},{float(x[k])!r},{float(x[n + k])!r}\n" for k, t in enumerate(self.times)))
            out = self.folder / f"{self.preset}_point"
            subprocess.run([str(BIN), "--headless", "simulate", str(ROOT / "presets" / f"{self.preset}.toml"),
                            "--out", str(out), "--dynamics", "3dof", "--procedure", str(csv), "--point",
                            "gradient"], check=True, capture_output=True)
            point = json.loads((out / "point.json").read_text())
            if point.get("error"):
                raise RuntimeError(point["error"])
            self.cache[key] = (point["objective_m"], np.array(point["margins"]), np.array(point["gradient"]))
        return self.cache[key]


def main():
    print(f"SLSQP of scipy {scipy.__version__} against gyrolab's optimizer on the free form at N = {KNOTS} knots, "
          f"3 DOF, BET; made {time.strftime('%Y-%m-%d')}.\n")
    print("| takeoff | start | gyrolab: H(X), flights | SLSQP: H(X), flights (value and gradient each) | SLSQP's "
          "worst margin, worst rate excess | SLSQP's stop |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as folder:
        for preset in ["classic", "jump"]:
            r = gyrolab_free_form(preset, folder)
            f = r["free_form"]
            times = f["initial"]["params"]["knots_s"]
            n = len(times)
            x0 = np.array(f["initial"]["params"]["phi_r_deg"] + f["initial"]["params"]["theta0_deg"])
            bounds, limits = boxes(preset, x0, n)
            a, b = rate_rows(times, limits, n)
            fly = Flights(preset, times, folder)
            constraints = [
                {"type": "ineq", "fun": lambda x: b - a @ x, "jac": lambda x: -a},
                {"type": "ineq", "fun": lambda x: fly(x)[1], "jac": lambda x: fly(x)[2][1:]},
            ]
            res = minimize(lambda x: -fly(x)[0], x0, jac=lambda x: -fly(x)[2][0], method="SLSQP", bounds=bounds,
                           constraints=constraints, options={"maxiter": 200, "ftol": 1e-10})
            h, margins, _ = fly(res.x)
            excess = float(np.max(a @ res.x - b))
            print(f"| {preset} | {f['initial']['objective_m']:.3f} m | {f['objective_m']:.3f} m, "
                  f"{f['evaluations_total']} | {h:.3f} m, {fly.count} | {margins.min():.3g}, {excess:.2g} | "
                  f"{res.message} ({res.nit} iterations) |", flush=True)


if __name__ == "__main__":
    main()
