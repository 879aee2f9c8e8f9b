"""docs/figures/free_form.png: the paper form's optimum against the free-form optimum, a column per output folder
of `optimize --procedure free` (those scripts/free_form_convergence.py leaves in its FOLDER): the controls φ_R(t),
θ₀(t) and the paths z(x).

    python3 scripts/plot_free_form.py FOLDER/classic_3dof_32 FOLDER/classic_6dof_32 FOLDER/jump_3dof_32 [OUT.png]
"""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

ROOT = Path(__file__).resolve().parent.parent


def columns(path, *names):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [[float(r[n]) for r in rows] for n in names]


def main():
    folders = [Path(p) for p in sys.argv[1:] if not p.endswith(".png")]
    pictures = [Path(p) for p in sys.argv[1:] if p.endswith(".png")]
    out = pictures[0] if pictures else ROOT / "docs" / "figures" / "free_form.png"
    fig, axes = plt.subplots(3, len(folders), figsize=(5.5 * len(folders), 9), squeeze=False)
    for j, folder in enumerate(folders):
        r = json.loads((folder / "result.json").read_text())
        f = r["free_form"]
        target = r["target_distance_m"]
        title = f"{r['scenario']}, {r['dynamics']}: paper form {r['optimized']['objective_m']:.2f} m, " \
                f"free form on {f['knots']} knots {f['objective_m']:.2f} m"
        for name, style, label in [("trajectory_optimized.csv", "C0-", "paper form's optimum"),
                                   ("trajectory_free_form.csv", "C3-", "free-form optimum")]:
            t, x, z, phi, theta = columns(folder / name, "t_s", "x_m", "z_m", "phi_r_deg", "theta0_deg")
            axes[0][j].plot(t, phi, style, label=label)
            axes[1][j].plot(t, theta, style, label=label)
            axes[2][j].plot(x, z, style, label=label)
        knots, phi_k, theta_k = columns(folder / "free_form.csv", "t_s", "phi_r_deg", "theta0_deg")
        axes[0][j].plot(knots, phi_k, "C3o", ms=3, label="knots")
        axes[1][j].plot(knots, theta_k, "C3o", ms=3, label="knots")
        axes[0][j].set_title(title, fontsize=9)
        axes[0][j].set_ylabel("φ_R [deg]")
        axes[1][j].set_ylabel("θ₀ [deg]")
        axes[1][j].set_xlabel("t [s]")
        axes[2][j].axvline(target, color="k", lw=0.8, ls=":")
        axes[2][j].set_xlim(0, target * 1.3)
        axes[2][j].set_ylim(-0.5, f["objective_m"] * 1.6)
        axes[2][j].set_xlabel("x [m]")
        axes[2][j].set_ylabel("wheel height z [m]")
        for a in axes[:, j]:
            a.grid(alpha=0.3)
            a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
