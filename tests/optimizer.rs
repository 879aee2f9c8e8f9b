//! The optimizer against scipy's L-BFGS-B on the Rosenbrock problems of `reference.md` (scipy 1.17.1, default
//! options), against closed-form constrained optima, and for its contract: noise, failures, cancellation,
//! observers and thread-count independence. Run with `--nocapture` to see the evaluation counts.

use gyrolab::optim::noise::{NoiseEstimate, ecnoise};
use gyrolab::optim::{
    self, Event, FdStep, Gradient, LinearConstraint, OptimError, Outcome, Problem, Purpose, Sense,
    Settings, StateConstraint, StopReason, Value,
};
use std::sync::atomic::{AtomicBool, Ordering};

fn rosenbrock(x: &[f64]) -> f64 {
    x.windows(2)
        .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
        .sum()
}

/// A deterministic uniform variate in [-1, 1]: SplitMix64 of a seed.
fn uniform(seed: u64) -> f64 {
    let mut z = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    2.0 * (z >> 11) as f64 / (1u64 << 53) as f64 - 1.0
}

/// Noise of amplitude `a` that depends on x alone (so it is the same on every thread and every run).
fn noise_at(x: &[f64], a: f64) -> f64 {
    let seed = x
        .iter()
        .fold(0u64, |h, v| (h ^ v.to_bits()).wrapping_mul(0x100_0000_01B3));
    a * uniform(seed)
}

fn problem(n: usize, lower: f64, upper: f64) -> Problem {
    Problem {
        names: (0..n).map(|i| format!("x{i}")).collect(),
        lower: vec![lower; n],
        upper: vec![upper; n],
        constraints: Vec::new(),
        state: Vec::new(),
        sense: Sense::Minimize,
    }
}

fn start(n: usize) -> Vec<f64> {
    (0..n).map(|i| if i == 0 { -1.2 } else { 1.0 }).collect()
}

fn run_with(
    f: &(dyn Fn(&[f64]) -> Result<f64, String> + Sync),
    p: &Problem,
    x0: &[f64],
    s: &Settings,
) -> Outcome {
    optim::optimize(&f, p, x0, s, &mut |_| {}, &AtomicBool::new(false)).expect("runs")
}

fn fixed(h: f64) -> Settings {
    Settings {
        fd_step: FdStep::Fixed(h),
        ..Settings::default()
    }
}

/// Prints the run next to scipy's iteration and evaluation counts (reference.md) where there are some.
fn report(case: &str, o: &Outcome, scipy: Option<(usize, usize)>) {
    let (nit, nfev) = scipy.map_or(("-".into(), "-".into()), |(a, b)| {
        (a.to_string(), b.to_string())
    });
    eprintln!(
        "{case}: x = {:?}, f = {:.6e}, iterations {} (scipy {nit}), evaluations {} (scipy {nfev}), stop: {}",
        o.x,
        o.value,
        o.iterations.len() - 1,
        o.evaluations,
        o.stop.describe()
    );
}

fn clip(x: &[f64], lo: f64, hi: f64) -> Vec<f64> {
    x.iter().map(|v| v.clamp(lo, hi)).collect()
}

#[test]
fn rosenbrock_2d_unbounded_reaches_scipys_optimum() {
    let f = |x: &[f64]| Ok(rosenbrock(x));
    let p = problem(2, f64::NEG_INFINITY, f64::INFINITY);
    for (label, s) in [
        ("step 1e-8", fixed(1e-8)),
        ("auto step", Settings::default()),
    ] {
        let o = run_with(&f, &p, &start(2), &s);
        report(&format!("2-D unbounded, {label}"), &o, Some((36, 132)));
        // scipy: (0.99999625, 0.99999259), f = 1.5e-11. Same accuracy class: within 1e-4 of (1, 1).
        assert!(o.value < 1e-8, "{label}: f = {:e}", o.value);
        assert!(
            o.x.iter().all(|v| (v - 1.0).abs() < 1e-4),
            "{label}: {:?}",
            o.x
        );
    }
}

#[test]
fn rosenbrock_2d_boxed_stops_on_the_corner_of_the_box() {
    let f = |x: &[f64]| Ok(rosenbrock(x));
    let p = problem(2, -2.0, 0.8);
    for (label, s) in [
        ("step 1e-8", fixed(1e-8)),
        ("auto step", Settings::default()),
    ] {
        let o = run_with(&f, &p, &clip(&start(2), -2.0, 0.8), &s);
        report(&format!("2-D boxed, {label}"), &o, Some((3, 12)));
        // scipy: (0.8, 0.64), f = 0.04; x1 on its bound, x2 = x1² inside.
        assert!(
            (o.x[0] - 0.8).abs() < 1e-9 && (o.x[1] - 0.64).abs() < 1e-6,
            "{:?}",
            o.x
        );
        assert!((o.value - 0.04).abs() < 1e-9);
        let active: Vec<&str> = o.active.iter().map(|a| a.name.as_str()).collect();
        assert_eq!(active, ["x0 <= 0.8"]);
        // The multiplier is -∂f/∂x0 at the optimum: 2(1 - x0) + 400 x0 (x0² - x1) = 0.4.
        assert!(
            (o.active[0].multiplier - 0.4).abs() < 1e-4,
            "{:?}",
            o.active
        );
    }
}

const X5: [f64; 5] = [-0.88846628, 0.8, 0.65091908, 0.42940163, 0.18438576];
const F5: f64 = 4.080218;

#[test]
fn rosenbrock_5d_boxed_finds_scipys_local_minimum() {
    let f = |x: &[f64]| Ok(rosenbrock(x));
    let p = problem(5, -2.0, 0.8);
    for (label, s) in [
        ("step 1e-8", fixed(1e-8)),
        ("auto step", Settings::default()),
    ] {
        let o = run_with(&f, &p, &clip(&start(5), -2.0, 0.8), &s);
        report(&format!("5-D boxed, {label}"), &o, Some((11, 78)));
        assert!((o.value - F5).abs() < 1e-5, "{label}: f = {}", o.value);
        for (a, b) in o.x.iter().zip(X5) {
            assert!((a - b).abs() < 1e-4, "{label}: {:?}", o.x);
        }
    }
}

#[test]
fn rosenbrock_5d_boxed_with_noise_needs_the_noise_aware_step() {
    let f = |x: &[f64]| Ok(rosenbrock(x) + noise_at(x, 1e-6));
    let p = problem(5, -2.0, 0.8);
    let x0 = clip(&start(5), -2.0, 0.8);
    let naive = run_with(&f, &p, &x0, &fixed(1e-8));
    report("5-D boxed + noise 1e-6, step 1e-8", &naive, None);
    // reference.md: a 1e-8 step leaves f - f* at about 4 to 20.
    assert!(
        naive.value - F5 > 0.1,
        "the naive step should fail: f = {}",
        naive.value
    );
    let aware = run_with(&f, &p, &x0, &Settings::default());
    report("5-D boxed + noise 1e-6, auto step", &aware, None);
    eprintln!(
        "  measured noise {:.3e} (uniform 1e-6 has standard deviation {:.3e}); steps {:?}",
        aware.noise,
        1e-6 / 3f64.sqrt(),
        aware.fd_steps
    );
    assert!(
        aware.noise > 1e-7 && aware.noise < 3e-6,
        "noise {:e}",
        aware.noise
    );
    // With gradient errors of order √(ε μ) ≈ 1e-4, the optimum is resolved to about 1e-3 in x, 1e-5 in f.
    assert!((aware.value - F5).abs() < 1e-4, "f = {}", aware.value);
    for (a, b) in aware.x.iter().zip(X5) {
        assert!((a - b).abs() < 1e-2, "{:?}", aware.x);
    }
}

#[test]
fn ecnoise_recovers_the_level_of_uniform_noise_on_a_smooth_function() {
    let a = 1e-6;
    let estimates: Vec<f64> = (0..20u64)
        .map(|trial| {
            let values: Vec<f64> = (0..9)
                .map(|i| (0.3 + 1e-3 * i as f64).sin() + 2.0 + a * uniform(100 * trial + i))
                .collect();
            match ecnoise(&values) {
                NoiseEstimate::Level(e) => e,
                other => panic!("trial {trial}: {other:?}"),
            }
        })
        .collect();
    let mean = estimates.iter().sum::<f64>() / estimates.len() as f64;
    // Uniform noise on [-a, a] has standard deviation a/√3; nine values give a rough estimate each, and the
    // mean of 20 is within 30 % of the truth.
    let sigma = a / 3f64.sqrt();
    assert!((mean / sigma - 1.0).abs() < 0.3, "{mean:e} vs {sigma:e}");
}

/// min (x-2)² + (y-2)² subject to x + y ≤ 2 and x ≤ 1.5: the optimum (1, 1) lies on the first constraint with
/// multiplier 2 (∇f = (-2, -2) = -2 ∇(x + y)).
fn disc_problem() -> Problem {
    Problem {
        names: vec!["x".into(), "y".into()],
        lower: vec![-5.0, -5.0],
        upper: vec![1.5, 5.0],
        constraints: vec![LinearConstraint {
            name: "x + y <= 2".into(),
            coefficients: vec![1.0, 1.0],
            bound: 2.0,
        }],
        state: Vec::new(),
        sense: Sense::Minimize,
    }
}

fn bowl(x: &[f64]) -> Result<f64, String> {
    Ok((x[0] - 2.0).powi(2) + (x[1] - 2.0).powi(2))
}

#[test]
fn linear_constraint_is_met_exactly_with_its_multiplier() {
    let p = disc_problem();
    let mut seen = Vec::new();
    let o = optim::optimize(
        &bowl,
        &p,
        &[-3.0, 0.5],
        &Settings::default(),
        &mut |e| {
            if let Event::Evaluation(r) = e {
                seen.push((r.x.clone(), r.feasible));
            }
        },
        &AtomicBool::new(false),
    )
    .unwrap();
    assert!(
        (o.x[0] - 1.0).abs() < 1e-6 && (o.x[1] - 1.0).abs() < 1e-6,
        "{:?}",
        o.x
    );
    assert_eq!(o.active.len(), 1);
    assert_eq!(o.active[0].name, "x + y <= 2");
    assert!((o.active[0].multiplier - 2.0).abs() < 1e-4);
    // Every point respected the constraint (a difference step goes to the feasible side), and says so.
    assert!(seen.iter().all(|(_, feasible)| *feasible));
    let worst = seen
        .iter()
        .map(|(x, _)| x[0] + x[1] - 2.0)
        .fold(f64::MIN, f64::max);
    assert!(worst <= 1e-9, "a point violated x + y <= 2 by {worst:e}");
}

#[test]
fn maximizing_is_minimizing_the_negative() {
    let mut p = disc_problem();
    p.sense = Sense::Maximize;
    let neg = |x: &[f64]| bowl(x).map(|v| -v);
    let o = run_with(&neg, &p, &[-3.0, 0.5], &Settings::default());
    assert!((o.x[0] - 1.0).abs() < 1e-6 && (o.x[1] - 1.0).abs() < 1e-6);
    assert!((o.value + 2.0).abs() < 1e-9);
    let g = o.gradient.unwrap();
    assert!(
        (g[0] - 2.0).abs() < 1e-4 && (g[1] - 2.0).abs() < 1e-4,
        "{g:?}"
    );
}

#[test]
fn points_where_the_objective_fails_are_rejected_and_the_run_goes_on() {
    // The objective is undefined (NaN) beyond x = 0.5 and errs beyond y = 3; the optimum (0.5, 1.5) of the
    // remaining region is on its edge, so the line search keeps running into the failures.
    let f = |x: &[f64]| {
        if x[1] > 3.0 {
            Err("solver diverged".to_string())
        } else if x[0] > 0.5 {
            Ok(f64::NAN)
        } else {
            bowl(x)
        }
    };
    let mut failed = 0;
    let o = optim::optimize(
        &f,
        &disc_problem(),
        &[-3.0, 0.5],
        &Settings::default(),
        &mut |e| {
            if let Event::Evaluation(r) = e {
                failed += r.value.is_err() as usize;
            }
        },
        &AtomicBool::new(false),
    )
    .unwrap();
    eprintln!(
        "{failed} failed evaluations; stop: {:?} at {:?}, f = {}",
        o.stop, o.x, o.value
    );
    assert!(failed > 0, "the test should hit the failing region");
    assert!(o.value.is_finite() && o.x[0] <= 0.5 && o.x[1] <= 3.0);
    // The failures hide the edge from the gradient model, so the optimizer crawls along it until the line
    // search gives up, and says so; by then it has cut the start's f = 27.25 at least fivefold (optimum 2.5).
    assert!(o.value < 27.25 / 5.0, "{:?} f = {}", o.x, o.value);
    assert!(
        matches!(o.stop, StopReason::LineSearch | StopReason::ObjectiveChange),
        "{:?}",
        o.stop
    );
}

#[test]
fn bad_problems_are_refused_before_any_evaluation() {
    let f = |x: &[f64]| bowl(x);
    let cancel = AtomicBool::new(false);
    let go = |p: &Problem, x0: &[f64]| {
        optim::optimize(&f, p, x0, &Settings::default(), &mut |_| {}, &cancel)
    };
    let mut reversed = disc_problem();
    reversed.upper[1] = -6.0;
    assert!(
        matches!(go(&reversed, &[0.0, 0.0]), Err(OptimError::Invalid(m)) if m.contains("reversed"))
    );
    match go(&disc_problem(), &[1.2, 1.2]) {
        Err(OptimError::InfeasibleStart(v)) => {
            assert_eq!(v.len(), 1);
            assert_eq!(v[0].0, "x + y <= 2");
            assert!((v[0].1 - 0.4).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        go(&disc_problem(), &[2.0, 0.0]),
        Err(OptimError::InfeasibleStart(_))
    ));
    // A start past a bound by round-off of the scaled space (an optimizer's own result, as a next run's start)
    // is taken; one past it by a millionth of the box is not.
    assert!(go(&disc_problem(), &[1.5 + 1e-10, 0.0]).is_ok());
    assert!(matches!(
        go(&disc_problem(), &[1.5 + 6.5e-6, 0.0]),
        Err(OptimError::InfeasibleStart(_))
    ));
    let fails = |_: &[f64]| Err::<f64, _>("no".to_string());
    let r = optim::optimize(
        &fails,
        &disc_problem(),
        &[0.0, 0.0],
        &Settings::default(),
        &mut |_| {},
        &cancel,
    );
    assert!(matches!(r, Err(OptimError::StartFailed(m)) if m == "no"));
}

#[test]
fn cancelling_stops_at_the_next_batch_and_keeps_the_best_iterate() {
    let f = |x: &[f64]| Ok(rosenbrock(x));
    let cancel = AtomicBool::new(false);
    let mut iterations = 0;
    let o = optim::optimize(
        &f,
        &problem(2, f64::NEG_INFINITY, f64::INFINITY),
        &start(2),
        &Settings::default(),
        &mut |e| {
            if let Event::Iteration(_) = e {
                iterations += 1;
                if iterations == 4 {
                    cancel.store(true, Ordering::Relaxed);
                }
            }
        },
        &cancel,
    )
    .unwrap();
    assert_eq!(o.stop, StopReason::Cancelled);
    assert_eq!(o.iterations.len(), 4);
    assert_eq!(o.value, o.iterations[3].value);
    assert!(o.value < rosenbrock(&start(2)));
}

#[test]
fn observer_hears_every_evaluation_in_order_and_the_budget_holds() {
    let f = |x: &[f64]| Ok(rosenbrock(x));
    let mut indices = Vec::new();
    let mut purposes = Vec::new();
    let settings = Settings {
        max_evaluations: 60,
        ..Settings::default()
    };
    let o = optim::optimize(
        &f,
        &problem(5, -2.0, 0.8),
        &clip(&start(5), -2.0, 0.8),
        &settings,
        &mut |e| {
            if let Event::Evaluation(r) = e {
                indices.push(r.index);
                purposes.push(r.purpose);
            }
        },
        &AtomicBool::new(false),
    )
    .unwrap();
    assert_eq!(o.stop, StopReason::MaxEvaluations);
    assert!(o.evaluations <= 60);
    assert_eq!(indices, (0..o.evaluations).collect::<Vec<_>>());
    assert_eq!(purposes[0], Purpose::Start);
    for p in [Purpose::Noise, Purpose::Gradient, Purpose::LineSearch] {
        assert!(purposes.contains(&p), "{p:?}");
    }
    let last = o.iterations.last().unwrap();
    assert!(last.evaluations <= o.evaluations);
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let f = |x: &[f64]| Ok(rosenbrock(x) + noise_at(x, 1e-6));
    let p = problem(5, -2.0, 0.8);
    let x0 = clip(&start(5), -2.0, 0.8);
    let on = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| run_with(&f, &p, &x0, &Settings::default()))
    };
    let (a, b) = (on(1), on(3));
    assert_eq!(a.x, b.x);
    assert_eq!(a.value.to_bits(), b.value.to_bits());
    assert_eq!(a.evaluations, b.evaluations);
}

/// Maximize x + y inside the unit circle, known only by evaluating (margin 1 - x² - y²): the optimum is
/// (√½, √½), H = √2, and relaxing the margin by δ gains d√(2 + 2δ)/dδ = 1/√2 per unit.
fn circle_problem() -> Problem {
    Problem {
        names: vec!["x".into(), "y".into()],
        lower: vec![-2.0, -2.0],
        upper: vec![2.0, 2.0],
        constraints: Vec::new(),
        state: vec![StateConstraint {
            name: "inside the circle".into(),
            scale: 0.01,
        }],
        sense: Sense::Maximize,
    }
}

fn circle(x: &[f64]) -> Result<Value, String> {
    Ok(Value {
        objective: x[0] + x[1],
        margins: vec![1.0 - x[0] * x[0] - x[1] * x[1]],
        gradient: None,
    })
}

#[test]
fn state_constraint_is_met_with_its_multiplier_from_inside_and_from_outside() {
    let half = 0.5f64.sqrt();
    for start in [[0.0, -0.5], [1.9, 1.5]] {
        let o = run_state(&circle, &circle_problem(), &start);
        let label = format!("from {start:?}");
        report(&label, &o, None);
        assert!(
            (o.x[0] - half).abs() < 1e-4 && (o.x[1] - half).abs() < 1e-4,
            "{label}: {:?}",
            o.x
        );
        let m = &o.state[0];
        // Met to the stopping tolerance's order (a step of 1e-5 box widths).
        assert!(m.margin > -1e-5, "{label}: margin {}", m.margin);
        assert!(
            (m.multiplier - half).abs() < 1e-3,
            "{label}: multiplier {}",
            m.multiplier
        );
    }
}

/// min (x-2)² + (y-1)² with y ≥ x² (a state constraint, margin y - x²) and x + y ≤ 2 (linear): both hold with
/// equality at (1, 1), -∇f = (2, 0) = ⅔ (2, -1) + ⅔ (1, 1), so both multipliers are ⅔.
#[test]
fn state_and_linear_constraints_active_together() {
    let p = Problem {
        names: vec!["x".into(), "y".into()],
        lower: vec![-3.0, -3.0],
        upper: vec![3.0, 3.0],
        constraints: vec![LinearConstraint {
            name: "x + y <= 2".into(),
            coefficients: vec![1.0, 1.0],
            bound: 2.0,
        }],
        state: vec![StateConstraint {
            name: "y >= x^2".into(),
            scale: 0.1,
        }],
        sense: Sense::Minimize,
    };
    let f = |x: &[f64]| -> Result<Value, String> {
        Ok(Value {
            objective: (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2),
            margins: vec![x[1] - x[0] * x[0]],
            gradient: None,
        })
    };
    for start in [[-1.5, -1.0], [0.0, 1.0]] {
        let o = run_state(&f, &p, &start);
        let label = format!("from {start:?}");
        report(&label, &o, None);
        assert!(
            (o.x[0] - 1.0).abs() < 1e-4 && (o.x[1] - 1.0).abs() < 1e-4,
            "{label}: {:?}",
            o.x
        );
        assert_eq!(o.active.len(), 1, "{label}");
        assert!(
            (o.active[0].multiplier - 2.0 / 3.0).abs() < 1e-3,
            "{label}: {:?}",
            o.active
        );
        assert!(
            (o.state[0].multiplier - 2.0 / 3.0).abs() < 1e-3,
            "{label}: {:?}",
            o.state
        );
    }
}

fn run_state(
    f: &(dyn Fn(&[f64]) -> Result<Value, String> + Sync),
    p: &Problem,
    x0: &[f64],
) -> Outcome {
    optim::optimize(
        &f,
        p,
        x0,
        &Settings::default(),
        &mut |_| {},
        &AtomicBool::new(false),
    )
    .expect("runs")
}

/// An objective whose values carry their gradients is optimized without a difference: the circle's optimum,
/// its multiplier and the iteration as with differences, in a fraction of the evaluations; with
/// `Gradient::Differences` the carried gradients are ignored.
#[test]
fn carried_gradients_replace_the_differences() {
    let with_gradient = |x: &[f64]| -> Result<Value, String> {
        Ok(Value {
            gradient: Some(vec![vec![1.0, 1.0], vec![-2.0 * x[0], -2.0 * x[1]]]),
            ..circle(x)?
        })
    };
    let half = 0.5f64.sqrt();
    let run = |gradient| {
        let settings = Settings {
            gradient,
            ..Settings::default()
        };
        optim::optimize(
            &with_gradient,
            &circle_problem(),
            &[0.0, -0.5],
            &settings,
            &mut |_| {},
            &AtomicBool::new(false),
        )
        .expect("runs")
    };
    let analytic = run(Gradient::Analytic);
    let differences = run(Gradient::Differences);
    report("circle, carried gradients", &analytic, None);
    report("circle, differences", &differences, None);
    for o in [&analytic, &differences] {
        assert!(
            (o.x[0] - half).abs() < 1e-4 && (o.x[1] - half).abs() < 1e-4,
            "{:?}",
            o.x
        );
        assert!((o.state[0].multiplier - half).abs() < 1e-3);
    }
    assert_eq!(analytic.gradient_source, Gradient::Analytic);
    assert_eq!(differences.gradient_source, Gradient::Differences);
    assert!(analytic.fd_steps.is_empty() && analytic.noise == 0.0);
    // Every evaluation is an iterate or a line-search point: at most one batch of two per iteration, the start
    // and a last failed search.
    let iterations = analytic.iterations.len() - 1;
    assert!(
        analytic.evaluations <= 1 + 2 * iterations + 8,
        "{} evaluations over {iterations} iterations",
        analytic.evaluations
    );
    assert!(analytic.evaluations * 2 < differences.evaluations);
}

/// Along carried gradients the run ends where the curvature model predicts less for its next step than a
/// millionth of what has been gained, without flying a line search that cannot gain: on a bowl whose values
/// carry round-off-like noise of 1e-9 (the gradients exact), nothing is evaluated after the last iterate.
/// Before this stop test the run ended with such a search failing, its whole budget of 8 spent.
#[test]
fn carried_gradients_stop_when_the_model_sees_nothing_left() {
    let f = |x: &[f64]| -> Result<Value, String> {
        let (a, b) = (x[0] - 1.0, x[1] + 0.5);
        Ok(Value {
            objective: a * a + 10.0 * b * b + a * b + noise_at(x, 1e-9),
            margins: Vec::new(),
            gradient: Some(vec![vec![2.0 * a + b, 20.0 * b + a]]),
        })
    };
    let o = optim::optimize(
        &f,
        &problem(2, -2.0, 2.0),
        &[0.0, 0.0],
        &Settings::default(),
        &mut |_| {},
        &AtomicBool::new(false),
    )
    .expect("runs");
    report("bowl with noise 1e-9, carried gradients", &o, None);
    // The minimum is 0 at (1, -0.5), up to the noise.
    let gained = o.iterations[0].value - o.value;
    assert!(o.value < 1e-6 * gained, "f = {:e}", o.value);
    assert!(
        (o.x[0] - 1.0).abs() < 2e-3 && (o.x[1] + 0.5).abs() < 2e-3,
        "{:?}",
        o.x
    );
    assert_eq!(o.stop, StopReason::ObjectiveChange, "{}", o.stop.describe());
    let last = o.iterations.last().unwrap().evaluations;
    assert_eq!(
        o.evaluations, last,
        "{} evaluations, the last iterate at {last}",
        o.evaluations
    );
}
