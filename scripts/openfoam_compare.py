#!/usr/bin/env python3
"""This flow solver against OpenFOAM's pisoFoam on the same takeoff box, in one run on one machine.

The box of `cargo bench --bench flow` ("flow step"): cells of 0.5 m, the wind of 20 m/s entering at x = 0 and
leaving at the far end (zero pressure), the ground a no-slip wall moving at the wind's speed, slip sides and top,
the Smagorinsky LES (C_s = 0.17; OpenFOAM's Ck 0.094, Ce 1.048), the same initial field. Both run at Courant 0.8
(OpenFOAM's fixed step 0.02 s, this solver's criterion bench at half its stable step).

Per step, this solver: three Runge-Kutta stages (Wray's RK3), each a central-difference momentum update and an
exact projection (a direct pressure solve to round-off). pisoFoam: one implicit Euler momentum predictor
(symGaussSeidel to 1e-5) and 2 PISO correctors, each a GAMG pressure solve to 1e-6 (relTol 0.05, the final one
to 1e-6): a first-order step with an iterative projection, against a third-order one with an exact projection.

It installs Debian's `openfoam` if pisoFoam is missing (apt, as root), runs pisoFoam serial and on 2 MPI ranks
and this solver's bench on 2 threads, and prints cell updates per second and the ratio.

    python3 scripts/openfoam_compare.py [--grids 64x32x32,128x64x64] [--steps 25] [--work DIR]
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
DT = 0.8 * H / WIND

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


def case(root, n, steps):
    nx, ny, nz = n
    lx, ly, lz = nx * H, ny * H, nz * H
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
endTime {steps * DT};
deltaT {DT};
writeControl timeStep;
writeInterval {10 * steps};
purgeWrite 0;
writeFormat binary;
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
    values = []
    for k in range(nz):
        z = (k + 0.5) * H
        for j in range(ny):
            y = (j + 0.5) * H
            row_u = WIND + math.sin(0.7 * y) * math.cos(0.3 * z)
            for i in range(nx):
                x = (i + 0.5) * H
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


def openfoam(n, steps, work):
    root = work / f"foam_{'x'.join(map(str, n))}"
    shutil.rmtree(root, ignore_errors=True)
    case(root, n, steps)
    run(["blockMesh"], root)
    serial = seconds_per_step(run(["pisoFoam"], root), 5)
    run(["decomposePar", "-force"], root)
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    parallel = seconds_per_step(run(["mpirun", "-np", "2", "pisoFoam", "-parallel"], root, env), 5)
    return serial, parallel


def this_solver(grids):
    names = "|".join(f"flow step/{'x'.join(map(str, n))} cells" for n in grids)
    run(["cargo", "bench", "--bench", "flow", "--", f"^({names})$"], REPO,
        dict(os.environ, RAYON_NUM_THREADS="2"))
    out = {}
    for n in grids:
        tag = "x".join(map(str, n))
        est = REPO / "target/criterion" / "flow step" / f"{tag} cells" / "new" / "estimates.json"
        out[tuple(n)] = json.loads(est.read_text())["mean"]["point_estimate"] * 1e-9
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--grids", default="64x32x32,128x64x64")
    p.add_argument("--steps", type=int, default=25)
    p.add_argument("--work", type=pathlib.Path)
    a = p.parse_args()
    grids = [tuple(int(v) for v in g.split("x")) for g in a.grids.split(",")]
    if shutil.which("pisoFoam") is None:
        subprocess.run(["apt-get", "update"], check=True)
        subprocess.run(["apt-get", "install", "-y", "--no-install-recommends", "openfoam"], check=True,
                       env=dict(os.environ, DEBIAN_FRONTEND="noninteractive"))
    work = a.work or pathlib.Path(tempfile.mkdtemp(prefix="openfoam-compare-"))
    work.mkdir(parents=True, exist_ok=True)
    ours = this_solver(grids)
    print(f"{'grid':>12} | {'pisoFoam 1 rank':>16} | {'pisoFoam 2 ranks':>16} | {'gyrolab 2 threads':>17} | ratio (2 cores)")
    rows = []
    for n in grids:
        cells = n[0] * n[1] * n[2]
        serial, parallel = openfoam(n, a.steps, work)
        mine = ours[n]
        ratio = parallel / mine
        rows.append(dict(grid=n, cells=cells, pisofoam_serial_s=serial, pisofoam_2_ranks_s=parallel,
                         gyrolab_2_threads_s=mine, ratio=ratio))
        m = lambda s: f"{cells / s / 1e6:.2f} M/s"
        print(f"{'x'.join(map(str, n)):>12} | {m(serial):>16} | {m(parallel):>16} | {m(mine):>17} | {ratio:.1f}x",
              flush=True)
    (work / "openfoam_compare.json").write_text(json.dumps(rows, indent=2))
    print(f"cell updates per second (cells / wall time of a step); the details in {work}/openfoam_compare.json")


if __name__ == "__main__":
    main()
