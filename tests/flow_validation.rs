//! The flow solver against exact and published solutions: the decay of the 2-D Taylor–Green vortex, the
//! lid-driven cavity at Re 100 (and, as a longer run, Re 1000) against Ghia, Ghia & Shin (1982).

use gyrolab::flow::{Boundaries, Boundary, Flow, Grid};
use std::f64::consts::PI;

/// A 2-D problem: one cell across z, periodic in z.
fn plane(n: usize, length: f64) -> Grid {
    let h = length / n as f64;
    Grid {
        n: [n, n, 1],
        h,
        origin: [0.0; 3],
    }
}

#[test]
fn taylor_green_vortex_decays_at_the_exact_rate() {
    let (n, nu) = (32, 0.05);
    let grid = plane(n, 2.0 * PI);
    let periodic = [Boundary::Periodic; 2];
    let mut flow = Flow::new(grid, Boundaries([periodic; 3]), nu).unwrap();
    flow.set_velocity(0, |x| x[0].cos() * x[1].sin());
    flow.set_velocity(1, |x| -x[0].sin() * x[1].cos());
    let e0 = flow.kinetic_energy();
    let dt = 0.5 * flow.stable_step(0.5);
    let end = 2.0;
    while flow.time < end - 1e-12 {
        flow.step(dt.min(end - flow.time)).unwrap();
    }
    let rate = -(flow.kinetic_energy() / e0).ln() / flow.time;
    let exact = 4.0 * nu;
    eprintln!(
        "Taylor-Green, {n}²: energy decay rate {rate:.6} against 4ν = {exact:.6} ({:+.3} %)",
        100.0 * (rate / exact - 1.0)
    );
    // The second-order error of the discrete Laplacian on this mode is h²/12 = 0.3 %.
    assert!((rate / exact - 1.0).abs() < 0.005, "rate {rate}");
    // The field keeps its shape: u = cos x sin y e^{-2νt} at every face.
    let decay = (-2.0 * nu * flow.time).exp();
    let mut worst = 0.0f64;
    for j in 1..=n {
        for i in 1..=n {
            let x = grid.face(0, i, j, 1);
            let exact = x[0].cos() * x[1].sin() * decay;
            worst = worst.max((flow.u[0].at(i, j, 1) - exact).abs());
        }
    }
    assert!(worst < 2e-3 * decay, "largest error of u: {worst}");
    assert!(flow.max_divergence() < 1e-10, "{}", flow.max_divergence());
}

/// Ghia, Ghia & Shin (1982): u on the vertical centreline x = 0.5 (reference.md).
const GHIA_Y: [f64; 8] = [0.0547, 0.1719, 0.2813, 0.4531, 0.5, 0.7344, 0.8516, 0.9766];
const GHIA_RE100: [f64; 8] = [
    -0.03717, -0.10150, -0.15662, -0.21090, -0.20581, 0.00332, 0.23151, 0.84123,
];
const GHIA_RE1000: [f64; 8] = [
    -0.18109, -0.38289, -0.27805, -0.10648, -0.06080, 0.18719, 0.33304, 0.65928,
];

/// The unit cavity, its lid at y = 1 moving at 1 m/s, run until steady; returns u on x = 0.5 at Ghia's points.
fn cavity(n: usize, reynolds: f64, until: f64) -> Vec<f64> {
    assert!(n % 2 == 0);
    let grid = plane(n, 1.0);
    let still = Boundary::Wall([0.0; 3]);
    let lid = Boundary::Wall([1.0, 0.0, 0.0]);
    let boundaries = Boundaries([[still, still], [still, lid], [Boundary::Periodic; 2]]);
    let mut flow = Flow::new(grid, boundaries, 1.0 / reynolds).unwrap();
    flow.set_velocity(0, |_| 0.0);
    let mut before = flow.u[0].data.clone();
    let mut check = 1.0;
    while flow.time < until {
        let dt = flow.stable_step(0.8);
        flow.step(dt).unwrap();
        if flow.time >= check {
            let change = flow.u[0]
                .data
                .iter()
                .zip(&before)
                .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
            before.clone_from(&flow.u[0].data);
            check += 1.0;
            if change < 1e-5 {
                break;
            }
        }
    }
    eprintln!("cavity Re {reynolds}, {n}²: steady by t = {:.1}", flow.time);
    // u faces on x = 0.5 are i = n/2; their heights are the cell centres (j - 1/2) h, the walls give u = 0 at
    // y = 0 and u = 1 at y = 1.
    let i = n / 2;
    let mut heights = vec![0.0];
    let mut values = vec![0.0];
    for j in 1..=n {
        heights.push(grid.face(0, i, j, 1)[1]);
        values.push(flow.u[0].at(i, j, 1));
    }
    heights.push(1.0);
    values.push(1.0);
    GHIA_Y
        .iter()
        .map(|&y| {
            let k = heights.partition_point(|&h| h < y);
            let s = (y - heights[k - 1]) / (heights[k] - heights[k - 1]);
            values[k - 1] + s * (values[k] - values[k - 1])
        })
        .collect()
}

fn compare(name: &str, got: &[f64], reference: &[f64]) -> f64 {
    let mut worst = 0.0f64;
    for ((y, g), r) in GHIA_Y.iter().zip(got).zip(reference) {
        eprintln!("{name}: y = {y:.4}  u = {g:+.5}  Ghia {r:+.5}  ({:+.5})", g - r);
        worst = worst.max((g - r).abs());
    }
    worst
}

#[test]
fn lid_driven_cavity_at_re_100_matches_ghia() {
    let u = cavity(64, 100.0, 40.0);
    let worst = compare("Re 100", &u, &GHIA_RE100);
    assert!(worst < 0.01, "largest difference from Ghia: {worst}");
}

/// A longer run (about a minute): `cargo test --release --test flow_validation -- --ignored`.
#[test]
#[ignore]
fn lid_driven_cavity_at_re_1000_matches_ghia() {
    let u = cavity(128, 1000.0, 80.0);
    let worst = compare("Re 1000", &u, &GHIA_RE1000);
    assert!(worst < 0.02, "largest difference from Ghia: {worst}");
}
