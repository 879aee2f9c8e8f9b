//! The free-form machinery on an optimal-control problem whose optimum is known in closed form: two controls as
//! knot curves (`control::Knots`, `control::polyline`), their rate limits as the knots' linear constraints, the integrator's
//! gradient on the tape (`real::tape`), and the optimizer that flies the takeoffs (`optim::optimize`).
//!
//! Two double integrators, ẍ = u₁ and ÿ = u₂, over T = 2 s from rest, maximize J = x(T) + y(T) − ∫(u₁² + u₂²)/2 dt.
//! Pontryagin: the costates of x and y are 1, of their speeds T − t, so unconstrained u = T − t.
//! - u₁ ≤ 1.5 (its box): u₁* = min(T − t, 1.5), J₁* = 0.75 + 1.5³/6 = 1.3125.
//! - |u̇₂| ≤ 0.5 (its rate limit, half the slope T − t has): u₂* = 1.5 − 0.5 t, the line of the largest slope
//!   allowed that is best on average (∫(T − t − u₂) dt = 0); with G(t) = ∫₀ᵗ (T − s − u₂*) ds ≥ 0 and G(T) = 0,
//!   every change δu₂ the limit allows (δu₂' ≥ 0) loses −∫ G δu₂' dt ≤ 0. J₂* = 1.25.
//!
//! Both optima are linear between knots 0.25 s apart (u₁'s corner at t = 0.5 s is a knot), and classical
//! Runge-Kutta integrates cubics exactly, so the discrete problem's optimum is the continuous one's.

use gyrolab::control::{Knots, Limits, polyline};
use gyrolab::optim::{Problem, Sense, Settings, Value, optimize};
use gyrolab::real::tape::Recording;
use gyrolab::real::{Real, Taped};
use std::sync::atomic::AtomicBool;

const T: f64 = 2.0;
const STEPS: usize = 40;

/// J for the knot values `u` (u₁'s, then u₂'s), integrated by classical Runge-Kutta on a step grid that holds
/// the knots.
fn objective<R: Real>(knots: &Knots, u: &[R]) -> R {
    let (u1, u2) = u.split_at(knots.len());
    // State: x, ẋ, y, ẏ, and the cost ∫(u₁² + u₂²)/2.
    let rate = |t: f64, s: &[R; 5]| -> [R; 5] {
        let at = |u: &[R]| polyline(knots.times(), u, R::from(t));
        let (a, b) = (at(u1), at(u2));
        [s[1], a, s[3], b, (a * a + b * b) * 0.5]
    };
    let h = T / STEPS as f64;
    let mut s = [R::from(0.0); 5];
    for k in 0..STEPS {
        let t = k as f64 * h;
        let along = |s: &[R; 5], d: &[R; 5], f: f64| std::array::from_fn(|i| s[i] + d[i] * f);
        let k1 = rate(t, &s);
        let k2 = rate(t + h / 2.0, &along(&s, &k1, h / 2.0));
        let k3 = rate(t + h / 2.0, &along(&s, &k2, h / 2.0));
        let k4 = rate(t + h, &along(&s, &k3, h));
        s = std::array::from_fn(|i| s[i] + (k1[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i]) * (h / 6.0));
    }
    s[0] + s[2] - s[4]
}

/// J and its gradient, by one flight of the integrator on the tape.
fn value(knots: &Knots, u: &[f64]) -> Result<Value, String> {
    let tape = Recording::start().ok_or("a tape is recording")?;
    let inputs: Vec<Taped> = u.iter().map(|&v| tape.input(v)).collect();
    let j = objective(knots, &inputs);
    let gradient = tape.gradients(&[j], &inputs)?;
    Ok(Value {
        objective: j.re(),
        margins: Vec::new(),
        gradient: Some(gradient),
    })
}

#[test]
fn the_free_form_optimizer_finds_the_known_optimal_controls() {
    let n = 9;
    let knots = Knots::new((0..n).map(|k| k as f64 * T / (n - 1) as f64).collect()).unwrap();
    let limits = Limits {
        phi_r_rate_deg_s: 5.0,
        theta0_rate_deg_s: 0.5,
        phi_r_max_deg: 1.5,
        theta0_max_deg: 3.0,
    };
    let problem = Problem {
        names: knots.parameter_names(),
        lower: vec![-3.0; 2 * n],
        upper: [vec![1.5; n], vec![3.0; n]].concat(),
        constraints: knots.rate_constraints(&limits),
        state: Vec::new(),
        sense: Sense::Maximize,
    };
    let outcome = optimize(
        &|u: &[f64]| value(&knots, u),
        &problem,
        &vec![0.0; 2 * n],
        &Settings {
            plateau: 0.0,
            ..Settings::default()
        },
        &mut |_| {},
        &AtomicBool::new(false),
    )
    .expect("optimizes");
    let best = 1.3125 + 1.25;
    println!(
        "J = {} against {best} in {} iterations ({:?}); u = {:?}",
        outcome.value,
        outcome.iterations.len() - 1,
        outcome.stop,
        outcome.x
    );
    // The optimizer stops when an iteration gains less than 1e7 ε of J: the controls are then within about
    // the square root of that, relative, of the optimum.
    assert!((outcome.value - best).abs() < 1e-8, "J = {}", outcome.value);
    for (k, &t) in knots.times().iter().enumerate() {
        let (u1, u2) = ((T - t).min(1.5), 1.5 - 0.5 * t);
        assert!(
            (outcome.x[k] - u1).abs() < 1e-3,
            "u₁({t}) = {}",
            outcome.x[k]
        );
        assert!(
            (outcome.x[n + k] - u2).abs() < 1e-3,
            "u₂({t}) = {}",
            outcome.x[n + k]
        );
    }
    // The exact optimum's value, flown by the same integrator: the discrete optimum is the continuous one's.
    let exact: Vec<f64> = knots
        .times()
        .iter()
        .map(|&t| (T - t).min(1.5))
        .chain(knots.times().iter().map(|&t| 1.5 - 0.5 * t))
        .collect();
    assert!((objective(&knots, &exact) - best).abs() < 1e-13);
}
