"""The thrust line's height over the centre of gravity against the 6-DOF aircraft's longitudinal modes: the
G600's propeller moved up and down (its mass distribution kept) and `trim --modes` run at each height. Writes
docs/figures/thrust_line.csv and prints a Markdown table; run after `cargo build --release`:

    python3 scripts/thrust_line.py
"""
import csv
import re
import subprocess
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
BIN = ROOT / "target" / "release" / "gyrolab"
SPEEDS = "20:40:10"
# The thrust line's height above the centre of gravity [m]; the preset's is 0.40.
OFFSETS = [0.8, 0.6, 0.4, 0.2, 0.0, -0.2]
CG_Z = -1.30
LONGITUDINAL = ["phugoid", "short_period", "rotor_speed"]


def variant(offset, folder):
    """The G600 with its propeller `offset` above the centre of gravity."""
    text = (ROOT / "presets" / "aircraft" / "g600.toml").read_text().replace("../../assets", f"{ROOT}/assets")
    text, n = re.subn(r"centre_from_hub_m = \[2\.3, -0\.9\]", f"centre_from_hub_m = [2.3, {CG_Z + offset:.3f}]",
                      text)
    assert n == 1, "the propeller's position in the preset"
    path = Path(folder) / f"g600_{offset:+.1f}.toml"
    path.write_text(text)
    return path


def main():
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for offset in OFFSETS:
            out = Path(folder) / f"out_{offset:+.1f}"
            subprocess.run([str(BIN), "--headless", "trim", str(variant(offset, folder)), "--out", str(out),
                            "--speeds", SPEEDS, "--modes"], check=True, capture_output=True)
            pitch = {r["airspeed_mps"]: r["pitch_deg"] for r in csv.DictReader(open(out / "trim_6dof.csv"))}
            for m in csv.DictReader(open(out / "modes.csv")):
                if m["mode"] in LONGITUDINAL:
                    rows.append({"thrust_line_above_cg_m": offset, "airspeed_mps": m["airspeed_mps"],
                                 "pitch_deg": pitch[m["airspeed_mps"]], "mode": m["mode"], "real": m["real"],
                                 "imag": m["imag"], "damping": m["damping"], "period_s": m["period_s"]})
    with open(ROOT / "docs" / "figures" / "thrust_line.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("| thrust line above c.g. (m) | airspeed (m/s) | pitch (deg) | phugoid λ (1/s) | short period λ (1/s) "
          "| rotor speed λ (1/s) |")
    print("|---|---|---|---|---|---|")
    keys = sorted({(r["thrust_line_above_cg_m"], r["airspeed_mps"]) for r in rows},
                  key=lambda k: (-k[0], float(k[1])))
    for offset, speed in keys:
        cell = {}
        for r in rows:
            if (r["thrust_line_above_cg_m"], r["airspeed_mps"]) == (offset, speed):
                im = float(r["imag"])
                root = f"{float(r['real']):.3f}" + (f" ± {im:.3f}i" if im > 0 else "")
                cell[r["mode"]] = (cell[r["mode"]] + ", " if r["mode"] in cell else "") + root
        pitch = next(r["pitch_deg"] for r in rows if (r["thrust_line_above_cg_m"], r["airspeed_mps"]) == (offset, speed))
        print(f"| {offset:+.1f} | {float(speed):.0f} | {float(pitch):.2f} | " +
              " | ".join(cell.get(m, "—") for m in LONGITUDINAL) + " |")


if __name__ == "__main__":
    main()
