#!/usr/bin/env python3
"""This flow solver against OpenFOAM's pisoFoam on the same takeoff box, in one run on one machine.

The boxes of `cargo bench --bench flow` ("flow step"): equal cells of 0.5 m, and the classic preset's stretched
rotor box (fine cubes about the disc, growing by up to 1.2 outside; the faces from `examples/rotor_box.rs`, so that
OpenFOAM gets the very mesh: blockMesh makes the topology, the points are then moved onto these faces). The wind of
20 m/s enters at the low-x end and leaves at the far end (zero pressure), the ground a no-slip wall moving at the
wind's speed, slip sides and top, the Smagorinsky LES (C_s = 0.17; OpenFOAM's Ck 0.094, Ce 1.048), the same
initial field. Both run at Courant 0.8 on the wind and the smallest cell (OpenFOAM's fixed step, this solver's
criterion bench at half its stable step).

Per step, this solver: three Runge-Kutta stages (Wray's RK3), each a central-difference momentum update and an
exact projection (a direct pressure solve to round-off). pisoFoam: one implicit Euler momentum predictor
(symGaussSeidel to 1e-5) and 2 PISO correctors, each a GAMG pressure solve to 1e-6 (relTol 0.05, the final one
to 1e-6): a first-order step with an iterative projection, against a third-order one with an exact projection.

It installs Debian's `openfoam` if pisoFoam is missing (apt, as root), runs pisoFoam serial and on 2 MPI ranks
and this solver's bench on 2 threads, and prints cell updates per second and the ratio.

    python3 scripts/openfoam_compare.py [--grids 64x32x32,128x64x64] [--rotor-box 16,24] [--steps 25] [--work DIR]
"""
import argparse
import json
import math
import os
import pathlib
import re
import shutil
import subprocess
import tempfile

REPO = pathlib.Path(__file__).resolve().parent.parent
H = 0.5
WIND = 20.0

HEADER = """FoamFile
{{
    version 2.0;
    format ascii;
    class {cls};
    object {obj};
}}
"""


def foam(path, cls, obj, body):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEADER.format(cls=cls, obj=obj) + body)


class Box:
    """A box of the bench: its name there and its faces in each direction [m], starting at 0."""

    def __init__(self, name, faces):
        self.name = name
        self.faces = [[f - line[0] for f in line] for line in faces]
        self.n = tuple(len(line) - 1 for line in self.faces)
        self.cells = self.n[0] * self.n[1] * self.n[2]
        self.dt = 0.8 * min(b - a for line in self.faces for a, b in zip(line, line[1:])) / WIND

    @staticmethod
    def uniform(n):
        return Box(f"{'x'.join(map(str, n))} cells", [[i * H for i in range(m + 1)] for m in n])

    @staticmethod
    def rotor(cells):
        out = subprocess.run(["cargo", "run", "--release", "--quiet", "--example", "rotor_box", "--", str(cells)],
                             cwd=REPO, check=True, capture_output=True, text=True).stdout
        faces = json.loads(out)
        return Box(f"rotor box, {cells} cells per radius", [faces[d] for d in "xyz"])

    def label(self):
        return "x".join(map(str, self.n)) + (" stretched" if self.name.startswith("rotor") else "")


def case(root, box, steps):
    nx, ny, nz = box.n
    lx, ly, lz = (line[-1] for line in box.faces)
    foam(root / "system/blockMeshDict", "dictionary", "blockMeshDict", f"""
convertToMeters 1;
vertices ( (0 0 0) ({lx} 0 0) ({lx} {ly} 0) (0 {ly} 0) (0 0 {lz}) ({lx} 0 {lz}) ({lx} {ly} {lz}) (0 {ly} {lz}) );
blocks ( hex (0 1 2 3 4 5 6 7) ({nx} {ny} {nz}) simpleGrading (1 1 1) );
boundary
(
    inlet {{ type patch; faces ((0 4 7 3)); }}
    outlet {{ type patch; faces ((1 2 6 5)); }}
    ground {{ type wall; faces ((0 3 2 1)); }}
    top {{ type patch; faces ((4 5 6 7)); }}
    sides {{ type patch; faces ((0 1 5 4) (3 7 6 2)); }}
);
""")
    foam(root / "system/controlDict", "dictionary", "controlDict", f"""
application pisoFoam;
startFrom startTime;
startTime 0;
stopAt endTime;
endTime {steps * box.dt};
deltaT {box.dt};
writeControl timeStep;
writeInterval {10 * steps};
purgeWrite 0;
writeFormat ascii;
runTimeModifiable false;
""")
    foam(root / "system/fvSchemes", "dictionary", "fvSchemes", """
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    default none;
    div(phi,U) Gauss linear;
    div((nuEff*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
""")
    foam(root / "system/fvSolution", "dictionary", "fvSolution", """
solvers
{
    p { solver GAMG; smoother GaussSeidel; tolerance 1e-06; relTol 0.05; }
    pFinal { $p; relTol 0; }
    "(U|UFinal)" { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-05; relTol 0; }
}
PISO { nCorrectors 2; nNonOrthogonalCorrectors 0; }
""")
    foam(root / "system/decomposeParDict", "dictionary", "decomposeParDict", """
numberOfSubdomains 2;
method simple;
coeffs { n (2 1 1); }
""")
    foam(root / "constant/transportProperties", "dictionary", "transportProperties", """
transportModel Newtonian;
nu 1.5e-05;
""")
    foam(root / "constant/turbulenceProperties", "dictionary", "turbulenceProperties", """
simulationType LES;
LES
{
    LESModel Smagorinsky;
    turbulence on;
    printCoeffs on;
    delta cubeRootVol;
    cubeRootVolCoeffs { deltaCoeff 1; }
    SmagorinskyCoeffs { Ck 0.094; Ce 1.048; }
}
""")
    # The bench's initial field, at the cell centres (blockMesh numbers x fastest, then y, then z).
    centres = [[0.5 * (a + b) for a, b in zip(line, line[1:])] for line in box.faces]
    values = []
    for z in centres[2]:
        for y in centres[1]:
            row_u = WIND + math.sin(0.7 * y) * math.cos(0.3 * z)
            for x in centres[0]:
                values.append(f"({row_u:.6f} 0 {math.sin(0.5 * x):.6f})")
    internal = f"nonuniform List<vector>\n{len(values)}\n(\n" + "\n".join(values) + "\n)"
    foam(root / "0/U", "volVectorField", "U", f"""
dimensions [0 1 -1 0 0 0 0];
internalField {internal};
boundaryField
{{
    inlet {{ type fixedValue; value uniform ({WIND} 0 0); }}
    outlet {{ type zeroGradient; }}
    ground {{ type fixedValue; value uniform ({WIND} 0 0); }}
    top {{ type slip; }}
    sides {{ type slip; }}
}}
""")
    foam(root / "0/p", "volScalarField", "p", """
dimensions [0 2 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    inlet { type zeroGradient; }
    outlet { type fixedValue; value uniform 0; }
    ground { type zeroGradient; }
    top { type zeroGradient; }
    sides { type zeroGradient; }
}
""")
    foam(root / "0/nut", "volScalarField", "nut", """
dimensions [0 2 -1 0 0 0 0];
internalField uniform 0;
boundaryField
{
    inlet { type calculated; value uniform 0; }
    outlet { type calculated; value uniform 0; }
    ground { type zeroGradient; }
    top { type calculated; value uniform 0; }
    sides { type calculated; value uniform 0; }
}
""")


def seconds_per_step(log, skip):
    """From pisoFoam's log: the mean time of a step after the first `skip` (start-up and warm-up). OpenFOAM's
    ExecutionTime is the master rank's CPU time, which with one busy rank per core is its wall time."""
    execs = [float(t) for t in re.findall(r"ExecutionTime = ([0-9.e+-]+) s", log)]
    if len(execs) <= skip + 1:
        raise SystemExit("pisoFoam ran too few steps:\n" + log[-2000:])
    return (execs[-1] - execs[skip]) / (len(execs) - 1 - skip)


# Debian's OpenFOAM finds its etc/ files (the global controlDict) through WM_PROJECT_DIR.
FOAM_ENV = {"WM_PROJECT_DIR": "/usr/share/openfoam"}


def run(cmd, cwd, env=None):
    env = dict(env or os.environ, **FOAM_ENV)
    out = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{out.stdout[-3000:]}\n{out.stderr[-3000:]}")
    return out.stdout


def move_points(root, box):
    """Moves blockMesh's points (one hex block of equal cells, numbered x fastest, then y, then z) onto the box's
    faces, after checking that they are numbered so."""
    path = root / "constant/polyMesh/points"
    head, body = path.read_text().split("\n(\n", 1)
    count = int(head.split()[-1])
    nx, ny, nz = (m + 1 for m in box.n)
    if count != nx * ny * nz:
        raise SystemExit(f"blockMesh made {count} points, not {nx * ny * nz}")
    old = re.findall(r"\(([^()]+)\)", body)[:count]
    lengths = [line[-1] for line in box.faces]
    for idx in range(0, count, max(1, count // 97)):
        at = [float(v) for v in old[idx].split()]
        ijk = (idx % nx, (idx // nx) % ny, idx // (nx * ny))
        if any(abs(a - i / m * l) > 1e-6 * l for a, i, m, l in zip(at, ijk, box.n, lengths)):
            raise SystemExit(f"blockMesh's point {idx} is at {at}, not where x-fastest numbering puts it")
    fx, fy, fz = box.faces
    points = "\n".join(f"({x!r} {y!r} {z!r})" for z in fz for y in fy for x in fx)
    path.write_text(head + "\n(\n" + points + "\n)\n")


def openfoam(box, steps, work):
    root = work / f"foam_{box.label().replace(' ', '_')}"
    shutil.rmtree(root, ignore_errors=True)
    case(root, box, steps)
    run(["blockMesh"], root)
    move_points(root, box)
    run(["checkMesh"], root)
    serial = seconds_per_step(run(["pisoFoam"], root), 5)
    run(["decomposePar", "-force"], root)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    parallel = seconds_per_step(run(["mpirun", "-np", "2", "pisoFoam", "-parallel"], root, env), 5)
    return serial, parallel


def this_solver(boxes):
    names = "|".join(re.escape(f"flow step/{box.name}") for box in boxes)
    run(["cargo", "bench", "--bench", "flow", "--", f"^({names})$"], REPO,
        dict(os.environ, RAYON_NUM_THREADS="2"))
    out = {}
    for box in boxes:
        est = REPO / "target/criterion" / "flow step" / box.name / "new" / "estimates.json"
        out[box.name] = json.loads(est.read_text())["mean"]["point_estimate"] * 1e-9
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--grids", default="64x32x32,128x64x64", help="uniform boxes (none: '')")
    p.add_argument("--rotor-box", default="16,24", help="the rotor box at these cells per radius (none: '')")
    p.add_argument("--steps", type=int, default=25)
    p.add_argument("--work", type=pathlib.Path)
    a = p.parse_args()
    if shutil.which("pisoFoam") is None:
        subprocess.run(["apt-get", "update"], check=True)
        subprocess.run(["apt-get", "install", "-y", "--no-install-recommends", "openfoam"], check=True,
                       env=dict(os.environ, DEBIAN_FRONTEND="noninteractive"))
    boxes = [Box.uniform(tuple(int(v) for v in g.split("x"))) for g in a.grids.split(",") if g]
    boxes += [Box.rotor(int(n)) for n in a.rotor_box.split(",") if n]
    work = a.work or pathlib.Path(tempfile.mkdtemp(prefix="openfoam-compare-"))
    work.mkdir(parents=True, exist_ok=True)
    ours = this_solver(boxes)
    print(f"{'grid':>19} | {'cells':>7} | {'pisoFoam 1 rank':>16} | {'pisoFoam 2 ranks':>16} | "
          f"{'gyrolab 2 threads':>17} | ratio (2 cores)")
    rows = []
    for box in boxes:
        serial, parallel = openfoam(box, a.steps, work)
        mine = ours[box.name]
        ratio = parallel / mine
        rows.append(dict(grid=box.label(), cells=box.cells, dt_s=box.dt, pisofoam_serial_s=serial,
                         pisofoam_2_ranks_s=parallel, gyrolab_2_threads_s=mine, ratio=ratio))
        m = lambda s: f"{box.cells / s / 1e6:.2f} M/s"
        print(f"{box.label():>19} | {box.cells:>7} | {m(serial):>16} | {m(parallel):>16} | {m(mine):>17} | "
              f"{ratio:.1f}x", flush=True)
    (work / "openfoam_compare.json").write_text(json.dumps(rows, indent=2))
    print(f"cell updates per second (cells / wall time of a step); the details in {work}/openfoam_compare.json")


if __name__ == "__main__":
    main()
