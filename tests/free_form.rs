//! Free-form procedures: the gradient a flight on the tape gives (reverse mode, the integrator's discrete
//! adjoint) against the dual numbers' (forward mode) and against differences of plain flights.

use gyrolab::Fidelity;
use gyrolab::optim::Value;
use gyrolab::study::{Differentiation, Model, Study};
use std::path::Path;

/// The preset's free-form twin on `knots` knots, from its start procedure.
fn free(preset: &str, model: Model, knots: usize) -> Study {
    let mut paper =
        gyrolab::load_study(Path::new(&format!("presets/{preset}.toml"))).expect("preset loads");
    paper.set_dynamics(model).expect("the model flies");
    let start = paper.parameter_values();
    let knots = paper.knots_to_target(&start, knots).expect("knots");
    paper.free_form(knots, &start)
}

/// H(X) and the margins, then their gradients' rows.
fn rows(v: &Value) -> Vec<Vec<f64>> {
    v.gradient.clone().expect("a gradient")
}

/// The largest difference between two gradients' entries, relative to each row's largest magnitude.
fn worst(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    let mut worst = 0.0f64;
    for (ra, rb) in a.iter().zip(b) {
        let scale = rb.iter().fold(0.0f64, |m, g| m.max(g.abs())).max(1e-12);
        for (x, y) in ra.iter().zip(rb) {
            worst = worst.max((x - y).abs() / scale);
        }
    }
    worst
}

/// On 4 knots (8 parameters, as many as a dual number carries), the tape's gradients of H(X) and of every
/// margin are the dual numbers' to 1e-8 of each row's largest entry (the same slopes, summed in another order),
/// in both models, and the values are the plain flight's bit for bit.
#[test]
fn the_tapes_gradient_is_the_dual_numbers() {
    for (preset, model) in [
        ("classic", Model::SixDof),
        ("classic", Model::ThreeDof),
        ("jump", Model::ThreeDof),
    ] {
        let study = free(preset, model, 4);
        let x = study.parameter_values();
        assert_eq!(x.len(), 8);
        let forward = study
            .value_and_gradient_by(Differentiation::Forward, &x, None)
            .expect("flies");
        let reverse = study
            .value_and_gradient_by(Differentiation::Reverse, &x, None)
            .expect("flies");
        let plain = study.value(&x, Fidelity::Bet, None).expect("flies");
        assert_eq!(reverse.objective, plain.objective, "{preset} {model:?}");
        assert_eq!(reverse.margins, plain.margins, "{preset} {model:?}");
        assert_eq!(forward.objective, plain.objective, "{preset} {model:?}");
        let e = worst(&rows(&reverse), &rows(&forward));
        println!("{preset} {model:?}: tape against dual numbers {e:.2e}");
        assert!(e < 1e-8, "{preset} {model:?}: {e:.2e}");
    }
}

/// On 16 knots (32 parameters, past what dual numbers carry), H(X)'s gradient on the tape against central
/// differences of 1e-4° (error O(h²) and the flights' round-off over h, some 1e-8 m/deg): within 5e-4 of its
/// largest entry, in 6 DOF.
#[test]
fn the_tapes_gradient_agrees_with_central_differences() {
    let study = free("classic", Model::SixDof, 16);
    let x = study.parameter_values();
    let reverse = study.value_and_gradient(&x, None).expect("flies");
    let g = &rows(&reverse)[0];
    let h = 1e-4;
    let fd: Vec<f64> = (0..x.len())
        .map(|i| {
            let at = |d: f64| {
                let mut y = x.clone();
                y[i] += d;
                study
                    .value(&y, Fidelity::Bet, None)
                    .expect("flies")
                    .objective
            };
            (at(h) - at(-h)) / (2.0 * h)
        })
        .collect();
    let e = worst(&[g.clone()], &[fd.clone()]);
    println!("tape against differences {e:.2e}; gradient {g:?}");
    assert!(e < 5e-4, "{e:.2e}: {g:?} against {fd:?}");
}
