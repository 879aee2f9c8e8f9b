//! The flow solver's speed: one time step (three Runge–Kutta stages, each with its pressure solve) on a box with
//! the boundaries of a takeoff (inflow, outflow, a moving ground, slip sides and top) and the Smagorinsky model,
//! reported as cell updates per second (cells / time per step). Targets: at least 5 million per second on 2 cores,
//! and a cost per cell at 256 × 128 × 128 no more than 1.5 times that at 64 × 32 × 32. The same on the classic
//! preset's stretched rotor box, at the default 16 cells per radius and refined to 24 (the grids
//! `scripts/openfoam_compare.py` gives OpenFOAM, from `examples/rotor_box.rs`).
//! And the coupled classic takeoff at the default grid.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use gyrolab::flow::{Boundaries, Boundary, Flow, Grid};
use gyrolab::vbm::CoupledFlow;

fn classic() -> gyrolab::Study {
    gyrolab::load_study(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("presets/classic.toml"),
    )
    .unwrap()
}

fn takeoff_box(grid: Grid) -> Flow {
    let wind = [20.0, 0.0, 0.0];
    let boundaries = Boundaries([
        [Boundary::Inflow(wind), Boundary::Outflow(wind)],
        [Boundary::Slip, Boundary::Slip],
        [Boundary::Wall(wind), Boundary::Slip],
    ]);
    let mut flow = Flow::new(grid, boundaries, 1.5e-5).unwrap();
    flow.set_smagorinsky(Some(0.17));
    flow.set_velocity(0, |x| 20.0 + (x[1] * 0.7).sin() * (x[2] * 0.3).cos());
    flow.set_velocity(2, |x| (x[0] * 0.5).sin());
    flow
}

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("flow step");
    group.sample_size(10);
    let uniform = [[64, 32, 32], [96, 64, 48], [128, 64, 64], [256, 128, 128]].map(|n| {
        (
            format!("{}x{}x{} cells", n[0], n[1], n[2]),
            Grid::uniform(n, 0.5, [0.0; 3]),
        )
    });
    let study = classic();
    let rotor_box = [16, 24].map(|n| {
        let grid = CoupledFlow::grid(&study.aircraft, &study.flow.refined(n)).unwrap();
        (format!("rotor box, {n} cells per radius"), grid)
    });
    for (name, grid) in uniform.into_iter().chain(rotor_box) {
        let mut flow = takeoff_box(grid);
        let dt = 0.5 * flow.stable_step(0.8);
        group.throughput(Throughput::Elements(flow.grid().cells() as u64));
        group.bench_function(name, |b| b.iter(|| flow.step(dt).unwrap()));
    }
    group.finish();
}

/// The coupled classic takeoff at the default grid (flown to the target and 6 s beyond, about 19 s of flight).
/// Target: under two minutes.
fn coupled_takeoff(c: &mut Criterion) {
    let study = classic();
    let params = study.parameter_values();
    let go = std::sync::atomic::AtomicBool::new(false);
    let mut group = c.benchmark_group("coupled flight");
    group.sample_size(10);
    group.bench_function("classic takeoff, default grid", |b| {
        b.iter(|| {
            study
                .fly(
                    gyrolab::FlightId::SIMULATION,
                    &params,
                    gyrolab::study::Fidelity::Cfd,
                    &mut |_: &gyrolab::study::RunEvent| {},
                    &go,
                )
                .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, step, coupled_takeoff);
criterion_main!(benches);
