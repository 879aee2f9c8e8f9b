//! The corrected-model optimizer (trust-region model management) on problems whose fine optimum is known in
//! closed form, the cheap model a different quadratic: it must reach the fine optimum on a dozen fine
//! evaluations where the quasi-Newton iteration on the fine objective alone needs several times more, hold a
//! state constraint that only the fine model gets right (pulling a step that broke a concave one back to where
//! its chord holds), and keep its contract (failures, budget, stop).

use gyrolab::optim::{
    self, Batch, Event, Management, Models, OptimError, Problem, Purpose, Sense, Settings,
    StateConstraint, StopReason, Value,
};
use std::sync::atomic::AtomicBool;

fn unit_box(n: usize) -> Problem {
    Problem {
        names: (0..n).map(|i| format!("x{i}")).collect(),
        lower: vec![0.0; n],
        upper: vec![1.0; n],
        constraints: Vec::new(),
        state: Vec::new(),
        sense: Sense::Maximize,
    }
}

/// A height-like objective: a peak of `top` at `at`, falling off by `curvature` per unit² along each axis, with
/// a coupling between the first two.
fn peak(x: &[f64], at: &[f64], curvature: &[f64], top: f64) -> f64 {
    let d: Vec<f64> = x.iter().zip(at).map(|(x, a)| x - a).collect();
    let bowl: f64 = d.iter().zip(curvature).map(|(d, c)| c * d * d).sum();
    top - bowl - 0.5 * d[0] * d[1]
}

const FINE_AT: [f64; 3] = [0.38, 0.62, 0.47];
const FINE_CURVATURE: [f64; 3] = [4.0, 2.5, 6.0];

fn fine(x: &[f64]) -> f64 {
    peak(x, &FINE_AT, &FINE_CURVATURE, 4.5)
}

/// Noise of amplitude `a` that depends on x alone (a SplitMix64 hash of its bits), as a flow solver's does.
fn noise_at(x: &[f64], a: f64) -> f64 {
    let mut z = x
        .iter()
        .fold(0u64, |h, v| (h ^ v.to_bits()).wrapping_mul(0x100_0000_01B3))
        .wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    a * (2.0 * (z >> 11) as f64 / (1u64 << 53) as f64 - 1.0)
}

/// The fine objective as a flow solver gives it: with noise of a hundredth of the gain to be had.
fn noisy_fine(x: &[f64]) -> f64 {
    fine(x) + noise_at(x, 1e-3)
}

/// The cheap model: its peak elsewhere and lower, its curvatures off by up to a factor of two.
fn coarse(x: &[f64]) -> f64 {
    peak(x, &[0.5, 0.5, 0.5], &[2.5, 4.0, 4.0], 3.4)
}

fn batch_of(f: fn(&[f64]) -> f64) -> impl Fn(&[Vec<f64>]) -> Vec<Result<Value, String>> {
    move |xs: &[Vec<f64>]| xs.iter().map(|x| Ok(f(x).into())).collect()
}

fn run(
    fine: &Batch,
    coarse: &Batch,
    problem: &Problem,
    x0: &[f64],
    observer: &mut dyn FnMut(Event),
) -> Result<optim::Outcome, OptimError> {
    optim::optimize_corrected(
        Models { fine, coarse },
        problem,
        x0,
        &Settings::default(),
        &Management::default(),
        observer,
        &AtomicBool::new(false),
    )
}

/// The fine objective's maximum: at FINE_AT every slope vanishes and the curvature is negative definite.
fn fine_maximum() -> f64 {
    fine(&FINE_AT)
}

#[test]
fn the_corrected_cheap_model_reaches_the_fine_optimum_on_a_dozen_fine_evaluations() {
    let problem = unit_box(3);
    // From the cheap model's optimum, as the multi-fidelity plan starts.
    let x0 = [0.5, 0.5, 0.5];
    let mut heard = Vec::new();
    let o = run(
        &batch_of(fine),
        &batch_of(coarse),
        &problem,
        &x0,
        &mut |e| {
            if let Event::Evaluation(r) = e {
                heard.push((r.purpose, r.value.clone()));
            }
        },
    )
    .expect("runs");
    let gap0 = fine_maximum() - fine(&x0);
    let gap = fine_maximum() - o.value;
    eprintln!(
        "corrected: {} fine evaluations, gap {gap0:.4} -> {gap:.2e}, x = {:?}, stop: {}",
        o.evaluations,
        o.x,
        o.stop.describe()
    );
    assert!(o.evaluations <= 12, "{} fine evaluations", o.evaluations);
    assert_eq!(heard.len(), o.evaluations);
    assert_eq!(heard[0].0, Purpose::Start);
    assert!(heard.iter().any(|(p, _)| *p == Purpose::Trial));
    // The value reported is a fine value at the point reported.
    assert_eq!(o.value, fine(&o.x));
    // To what its differences resolve: one-sided over a fiftieth of the box, the discrepancy's curvature
    // biases them, and the run stops when its steps shrink to a quarter of that.
    let h = Management::default().difference_step;
    let off =
        o.x.iter()
            .zip(FINE_AT)
            .map(|(x, a)| (x - a).abs())
            .fold(0.0, f64::max);
    assert!(off < h, "{off} from the fine optimum");
    assert!(
        gap < 0.02 * gap0,
        "the gap to the fine maximum went from {gap0} to only {gap}"
    );
}

#[test]
fn with_noise_it_needs_a_fraction_of_the_fine_evaluations_of_the_quasi_newton_iteration() {
    let problem = unit_box(3);
    let x0 = [0.5, 0.5, 0.5];
    let o = run(
        &batch_of(noisy_fine),
        &batch_of(coarse),
        &problem,
        &x0,
        &mut |_| {},
    )
    .expect("runs");
    let gap = fine_maximum() - fine(&o.x);
    eprintln!(
        "noisy, corrected: {} fine evaluations, gap {:.4} -> {gap:.2e}, stop: {}",
        o.evaluations,
        fine_maximum() - fine(&x0),
        o.stop.describe()
    );
    assert!(o.evaluations <= 12);
    assert!(gap < 0.05 * (fine_maximum() - fine(&x0)), "gap {gap}");
    // The quasi-Newton iteration on the fine objective alone, its steps from the noise it measures (the plan
    // before this one), to the same height.
    let mut needed = None;
    let plain = optim::optimize(
        &|x: &[f64]| Ok::<f64, String>(noisy_fine(x)),
        &problem,
        &x0,
        &Settings::default(),
        &mut |e| {
            if let Event::Evaluation(r) = e
                && needed.is_none()
                && r.value.is_ok()
                && fine_maximum() - fine(&r.x) <= gap
            {
                needed = Some(r.index + 1);
            }
        },
        &AtomicBool::new(false),
    )
    .expect("runs");
    eprintln!(
        "noisy, the fine objective alone: {needed:?} evaluations to the same height, {} in all (gap {:.2e})",
        plain.evaluations,
        fine_maximum() - fine(&plain.x)
    );
    let needed = needed.unwrap_or(plain.evaluations);
    assert!(
        needed >= 2 * o.evaluations,
        "the fine iteration got there in {needed}, the corrected one in {}",
        o.evaluations
    );
}

/// The objective `f` with one state constraint's `margin`.
fn limited(
    f: fn(&[f64]) -> f64,
    margin: impl Fn(&[f64]) -> f64,
) -> impl Fn(&[Vec<f64>]) -> Vec<Result<Value, String>> {
    move |xs: &[Vec<f64>]| {
        xs.iter()
            .map(|x| {
                Ok(Value {
                    objective: f(x),
                    margins: vec![margin(x)],
                    gradient: None,
                })
            })
            .collect()
    }
}

/// A limit x0 ≤ `limit` (only the fine model places it right: 0.30, where the cheap model puts it at 0.45).
fn with_limit(
    f: fn(&[f64]) -> f64,
    limit: f64,
) -> impl Fn(&[Vec<f64>]) -> Vec<Result<Value, String>> {
    limited(f, move |x| limit - x[0])
}

#[test]
fn a_state_limit_is_held_where_the_fine_model_places_it() {
    let mut problem = unit_box(3);
    problem.state = vec![StateConstraint {
        name: "x0 limit".into(),
        scale: 0.01,
    }];
    let x0 = [0.25, 0.5, 0.5];
    let o = run(
        &with_limit(fine, 0.30),
        &with_limit(coarse, 0.45),
        &problem,
        &x0,
        &mut |_| {},
    )
    .expect("runs");
    eprintln!("limited: x = {:?}, H = {}, {:?}", o.x, o.value, o.state);
    // The limit binds (the fine peak is at x0 = 0.38): held to round-off, and the rest is near its best.
    assert!(o.state[0].margin >= -1e-9, "margin {}", o.state[0].margin);
    assert!((o.x[0] - 0.30).abs() < 0.01, "x0 = {}", o.x[0]);
    assert!(o.state[0].multiplier > 0.0, "{:?}", o.state);
}

/// A limit the start cannot see: the margin is flat up to x0 = 0.3, then falls off a cliff (as a rotor's speed
/// holds, then decays once the procedure asks too much of it).
fn cliff(x: &[f64]) -> f64 {
    0.001 - 10.0 * (x[0] - 0.3).max(0.0).powi(2)
}

#[test]
fn a_step_that_breaks_a_limit_is_never_taken_for_the_height_it_gains() {
    let mut problem = unit_box(3);
    problem.state = vec![StateConstraint {
        name: "cliff".into(),
        // Wide: breaking the limit by a few thousandths costs the merit less than the height it gains.
        scale: 1.0,
    }];
    let x0 = [0.25, 0.5, 0.5];
    // The cheap model sees no limit at all.
    let o = run(
        &limited(fine, cliff),
        &with_limit(coarse, 10.0),
        &problem,
        &x0,
        &mut |_| {},
    )
    .expect("runs");
    eprintln!(
        "unseen limit: x = {:?}, H = {}, {:?}",
        o.x, o.value, o.state
    );
    assert!(o.state[0].margin >= 0.0, "margin {}", o.state[0].margin);
    assert!(o.value > fine(&x0));
}

/// A limit the fine model places nearer and curves (concave, as a minimum over a flight is where its
/// minimum moves): margin 0.32 - x0 - 2 (x0 - 0.25)², zero at x0 = 0.3122; the cheap model's is 0.33 - x0.
fn concave_limit(x: &[f64]) -> f64 {
    0.32 - x[0] - 2.0 * (x[0] - 0.25).powi(2)
}

#[test]
fn a_step_that_breaks_a_concave_limit_is_pulled_back_to_where_its_chord_holds() {
    let mut problem = unit_box(3);
    problem.state = vec![StateConstraint {
        name: "concave".into(),
        scale: 1.0,
    }];
    let x0 = [0.25, 0.5, 0.5];
    // (purpose, point, margin) of every fine evaluation.
    let mut seen: Vec<(Purpose, Vec<f64>, f64)> = Vec::new();
    let o = run(
        &limited(fine, concave_limit),
        &with_limit(coarse, 0.33),
        &problem,
        &x0,
        &mut |e| {
            if let Event::Evaluation(r) = e {
                seen.push((r.purpose, r.x.clone(), r.margins[0]));
            }
        },
    )
    .expect("runs");
    eprintln!(
        "concave limit: x = {:?}, H = {}, {:?}",
        o.x, o.value, o.state
    );
    // The first-order model extrapolates the margin from the start and holds the limit at x0 = 0.32, past
    // it: that trial is refused, and the next is the point along it where the margin's chord from the start
    // reaches zero, which the concave margin holds.
    let pulled_back = seen.windows(2).enumerate().any(|(k, w)| {
        let [(Purpose::Trial, broke, m), (Purpose::Trial, next, m_next)] = w else {
            return false;
        };
        *m < 0.0
            && *m_next >= 0.0
            && seen[..k].iter().any(|(_, centre, m_centre)| {
                let t = m_centre / (m_centre - m);
                *m_centre >= 0.0
                    && (0..3)
                        .all(|i| (centre[i] + t * (broke[i] - centre[i]) - next[i]).abs() < 1e-9)
            })
    });
    assert!(pulled_back, "no trial pulled back: {seen:?}");
    assert!(o.state[0].margin >= 0.0, "margin {}", o.state[0].margin);
    assert!((o.x[0] - 0.3122).abs() < 0.01, "x0 = {}", o.x[0]);
}

#[test]
fn a_failed_trial_shrinks_the_region_and_the_run_goes_on() {
    // The fine model fails beyond x1 = 0.6: the first trial, towards its peak at 0.62, may land there.
    let failing = |xs: &[Vec<f64>]| -> Vec<Result<Value, String>> {
        xs.iter()
            .map(|x| {
                if x[1] > 0.6 {
                    Err("crashed".into())
                } else {
                    Ok(fine(x).into())
                }
            })
            .collect()
    };
    let x0 = [0.5, 0.5, 0.5];
    let o = run(&failing, &batch_of(coarse), &unit_box(3), &x0, &mut |_| {}).expect("runs");
    assert!(o.x[1] <= 0.6);
    assert!(o.value > fine(&x0), "no progress: {}", o.value);
}

#[test]
fn bad_starts_and_budgets_are_refused() {
    let problem = unit_box(3);
    let fails = |xs: &[Vec<f64>]| -> Vec<Result<Value, String>> {
        xs.iter().map(|_| Err("no flight".into())).collect()
    };
    let e = run(&fails, &batch_of(coarse), &problem, &[0.5; 3], &mut |_| {}).unwrap_err();
    assert!(matches!(e, OptimError::StartFailed(_)), "{e}");
    let small = Management {
        max_evaluations: 4,
        ..Management::default()
    };
    let e = optim::optimize_corrected(
        Models {
            fine: &batch_of(fine),
            coarse: &batch_of(coarse),
        },
        &problem,
        &[0.5; 3],
        &Settings::default(),
        &small,
        &mut |_| {},
        &AtomicBool::new(false),
    )
    .unwrap_err();
    assert!(e.to_string().contains("at least 5"), "{e}");
    let e = run(
        &batch_of(fine),
        &batch_of(coarse),
        &problem,
        &[1.5, 0.5, 0.5],
        &mut |_| {},
    )
    .unwrap_err();
    assert!(matches!(e, OptimError::InfeasibleStart(_)), "{e}");
}

#[test]
fn a_stop_during_a_trial_keeps_the_best_point_found() {
    let stop = AtomicBool::new(false);
    let calls = std::cell::Cell::new(0);
    // Stops during the second fine batch (the first trial): its value may be cut short and is not taken.
    let fine_then_stop = |xs: &[Vec<f64>]| -> Vec<Result<Value, String>> {
        calls.set(calls.get() + 1);
        if calls.get() == 2 {
            stop.store(true, std::sync::atomic::Ordering::Relaxed);
        }
        xs.iter().map(|x| Ok(fine(x).into())).collect()
    };
    let x0 = [0.5, 0.5, 0.5];
    let o = optim::optimize_corrected(
        Models {
            fine: &fine_then_stop,
            coarse: &batch_of(coarse),
        },
        &unit_box(3),
        &x0,
        &Settings::default(),
        &Management::default(),
        &mut |_| {},
        &stop,
    )
    .expect("keeps the start");
    assert_eq!(o.stop, StopReason::Cancelled);
    assert_eq!(o.x, x0.to_vec());
    assert_eq!(o.evaluations, 5);
}
