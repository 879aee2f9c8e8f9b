#!/usr/bin/env python3
"""Plots the flow solver's validation (docs/figures/flow_validation.png, shown in docs/validation.md): the
Taylor-Green decay, the Re 100 cavity against Ghia et al., the hovering actuator disc against momentum theory,
the virtual blades against the BET model in hover, forward flight and autorotation, the rotor in ground effect
against Cheeseman-Bennett and Hayden, and the immersed sphere's drag against Johnson & Patel.

Runs the validation tests (the long ones too, some 10 minutes) with GYROLAB_VALIDATION_OUT set, so that they write their comparisons as CSV, then
plots those. Needs matplotlib. Usage: python3 scripts/plot_flow_validation.py [CSV_DIR]   (from the repository
root; with CSV_DIR, plots the CSV files already there instead of running the tests)
"""
import csv
import os
import subprocess
import sys
import tempfile
from pathlib import Path

from figures import FIG, ROOT, plt, read_csv


def main():
    if len(sys.argv) > 1:
        out = Path(sys.argv[1])
    else:
        out = Path(tempfile.mkdtemp(prefix="gyrolab-validation-"))
        env = dict(os.environ, GYROLAB_VALIDATION_OUT=str(out))
        subprocess.run(
            ["cargo", "test", "--release", "--test", "flow_validation", "--", "--include-ignored"],
            check=True,
            cwd=ROOT,
            env=env,
        )
    fig, ax = plt.subplots(3, 3, figsize=(16, 13.5))

    tg = read_csv(out / "taylor_green.csv")
    a = ax[0, 0]
    a.semilogy(tg["t"], tg["exact"], "k-", label="exact, e^(-4νt)")
    a.semilogy(tg["t"][::20], tg["energy_ratio"][::20], "C0o", label="solver, 32²")
    a.set(title="Taylor-Green vortex: kinetic energy", xlabel="t [s]", ylabel="E / E₀")
    a.legend()

    line = read_csv(out / "cavity_re100_centreline.csv")
    ghia = read_csv(out / "cavity_re100_ghia.csv")
    a = ax[0, 1]
    a.plot(line["u"], line["y"], "C0-", label="solver, 64²")
    a.plot(ghia["ghia"], ghia["y"], "ks", label="Ghia, Ghia & Shin 1982")
    a.set(title="Lid-driven cavity, Re 100: u on x = 0.5", xlabel="u / U_lid", ylabel="y / L")
    a.legend()

    disc = read_csv(out / "actuator_disc_axis.csv")
    a = ax[0, 2]
    a.plot(disc["w_over_vh"], disc["z_over_r"], "C0-", label="solver, 6 cells per radius")
    a.axvline(1.0, color="k", ls=":", label="momentum theory at the disc, v_h")
    a.axvline(2.0, color="k", ls="--", label="far wake, 2 v_h")
    a.axhline(0.0, color="0.6", lw=0.8)
    a.set(
        title="Hovering actuator disc: downwash on the axis",
        xlabel="w / v_h",
        ylabel="z / R (disc at 0)",
    )
    a.legend(fontsize=8)

    for a, name, title in [
        (ax[1, 0], "vbm_hover", "Virtual blades vs BET: hover, 400 rpm, θ 4°"),
        (ax[1, 1], "vbm_forward_flight", "Forward flight, 25 m/s, 350 rpm, shaft 8°, θ 2°"),
    ]:
        with open(out / f"{name}.csv") as f:
            rows = {r["quantity"]: r for r in csv.DictReader(f)}
        # Each quantity in a unit that puts it near 1-10, so that forces, torques, speeds and angles share an axis.
        shown = [
            ("thrust_n", 1e-3, "thrust [kN]"),
            ("h_force_n", 1e-2, "H [100 N]"),
            ("torque_nm", 1e-2, "torque [100 N m]"),
            ("induced_velocity_mps", 1.0, "induced [m/s]"),
            ("flap_a1_deg", 1.0, "a₁ [deg]"),
            ("flap_b1_deg", 1.0, "b₁ [deg]"),
        ]
        x = range(len(shown))
        for offset, column, label in [(-0.2, "virtual_blades", "virtual blades"), (0.2, "bet", "BET")]:
            values = [float(rows[q][column]) * k for q, k, _ in shown]
            a.bar([i + offset for i in x], values, 0.4, label=label)
        a.set_xticks(list(x), [t for _, _, t in shown], rotation=30, fontsize=8)
        a.set(title=title)
        a.axhline(0.0, color="0.6", lw=0.8)
        a.legend()

    auto = read_csv(out / "vbm_autorotation.csv")
    bet = read_csv(out / "vbm_autorotation_bet.csv")
    a = ax[1, 2]
    a.plot(auto["t_s"], auto["rotor_rpm"], "C0-", label="virtual blades, free rotor")
    a.axhline(bet["bet_rpm"][0], color="k", ls="--", label="BET autorotation speed")
    a.set(title="Autorotation at 25 m/s, shaft 8°, θ 2°", xlabel="flow time [s]", ylabel="rotor speed [rpm]")
    a.legend()

    ground = read_csv(out / "ground_effect.csv")
    a = ax[2, 0]
    z = [0.4 + 0.02 * i for i in range(131)]
    a.plot(z, [1.0 - (0.25 / v) ** 2 for v in z], "k--", label="Cheeseman & Bennett 1955")
    a.plot(z, [1.0 / (0.9926 + 0.03794 * (2.0 / v) ** 2) for v in z], "k:", label="Hayden 1976 (flight data)")
    a.plot(ground["z_over_r"], ground["kappa_ratio"], "C0o", ms=8, label="virtual blades, 16 cells per radius (default)")
    a.set(
        title="Hover in ground effect: induced power at a given thrust",
        xlabel="hub height z / R",
        ylabel="κ / κ∞,  κ = v / √(T / 2ρA)",
    )
    a.legend(fontsize=8)

    a = ax[2, 1]
    a.plot(ground["z_over_r"], ground["thrust_ratio"], "C0o-", label="virtual blades")
    a.plot(ground["z_over_r"], ground["thrust_ratio_bet"], "C1s--", label="BET with Cheeseman & Bennett")
    a.set(title="Thrust at the same collective and rotor speed", xlabel="hub height z / R", ylabel="T / T∞")
    a.legend(fontsize=8)

    sphere = read_csv(out / "sphere_drag.csv")
    a = ax[2, 2]
    a.bar([0], sphere["cd"], 0.4, label="immersed sphere, 8 cells across")
    a.bar([0.45], sphere["reference"], 0.4, label="Johnson & Patel 1999 (body-fitted)")
    a.set_xticks([0.225], [f"Re {sphere['re'][0]:.0f}"])
    a.set(title="Sphere in a uniform stream: drag", ylabel="C_D")
    a.legend(fontsize=8)

    fig.tight_layout()
    FIG.mkdir(parents=True, exist_ok=True)
    fig.savefig(FIG / "flow_validation.png", dpi=110)
    print(FIG / "flow_validation.png")


if __name__ == "__main__":
    main()
