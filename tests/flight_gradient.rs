//! The gradient of a BET flight flown in dual numbers against finite differences of plain flights, and its
//! values against the plain flight's.

use gyrolab::Fidelity;
use std::path::Path;

/// Compares the gradients of H(X) and the margins at the preset's start moved by `shift` box widths
/// against differences of step `rel` box widths, central or (`forward`) one-sided; returns the worst relative
/// disagreement of H(X)'s gradient and of the margins', each entry's relative to the largest magnitude of its
/// gradient row.
fn worst(preset: &str, shift: f64, rel: f64, forward: bool) -> (f64, f64) {
    let study = gyrolab::load_study(Path::new(preset)).expect("preset loads");
    let problem = study.problem();
    let mut x = study.parameter_values();
    for (i, v) in x.iter_mut().enumerate() {
        *v += shift * (problem.upper[i] - problem.lower[i]);
    }
    let dual = study.value_and_gradient(&x, None).expect("flies");
    let plain = study.value(&x, Fidelity::Bet, None).expect("flies");
    assert_eq!(
        dual.objective, plain.objective,
        "{preset}: the value is the plain flight's"
    );
    assert_eq!(
        dual.margins, plain.margins,
        "{preset}: the margins are the plain flight's"
    );
    let gradient = dual.gradient.expect("a gradient");
    assert_eq!(gradient.len(), 1 + plain.margins.len());
    let entries = |v: &gyrolab::optim::Value| -> Vec<f64> {
        std::iter::once(v.objective)
            .chain(v.margins.iter().copied())
            .collect()
    };
    let mut differences = vec![vec![0.0; x.len()]; gradient.len()];
    for i in 0..x.len() {
        let h = rel * (problem.upper[i] - problem.lower[i]);
        let at = |d: f64| {
            let mut y = x.clone();
            y[i] += d;
            entries(&study.value(&y, Fidelity::Bet, None).expect("flies"))
        };
        let (up, down) = if forward {
            (at(h), entries(&plain))
        } else {
            (at(h), at(-h))
        };
        let span = if forward { h } else { 2.0 * h };
        for k in 0..gradient.len() {
            differences[k][i] = (up[k] - down[k]) / span;
        }
    }
    let mut worst = (0.0f64, 0.0f64);
    for (k, (row, fd)) in gradient.iter().zip(&differences).enumerate() {
        let scale = row.iter().fold(0.0f64, |m, g| m.max(g.abs())).max(1e-9);
        for i in 0..x.len() {
            let e = (row[i] - fd[i]).abs() / scale;
            if e > 1e-4 {
                println!(
                    "{preset} shift {shift} entry {k} {}: dual {:+.6e} differences {:+.6e}",
                    problem.names[i], row[i], fd[i]
                );
            }
            if k == 0 {
                worst.0 = worst.0.max(e);
            } else {
                worst.1 = worst.1.max(e);
            }
        }
    }
    worst
}

/// Off the step grid every kink lies inside a step and H(X) is smooth: central differences (step 1e-4 of the
/// box, error O(h²) and noise / h of some 1e-6) agree with the dual flight's gradient to 2e-4 of its largest
/// component (the flap solve's Newton slopes are carried as values: `Section::slopes`; with them in dual
/// numbers too, a few parts in 10⁵). A margin is the lowest point of a parabola through the worst samples, whose
/// slope turns a little wherever the worst sample changes, and whose gradients are small (1e-2 m per degree for the
/// touchdown margin): within 1e-2 of each row's largest.
#[test]
fn flight_gradients_agree_with_central_differences() {
    for preset in ["presets/classic.toml", "presets/jump.toml"] {
        let (h, margins) = worst(preset, 0.0123, 1e-4, false);
        assert!(
            h < 5e-4,
            "{preset}: H(X), worst relative disagreement {h:.2e}"
        );
        assert!(margins < 1e-2, "{preset}: margins, worst {margins:.2e}");
    }
}

/// The presets' own start points put ramp ends on step boundaries (4 s, 2 s, 4 s on steps of 0.1 and
/// 0.04 s), where H(X) has a corner of a fraction of a percent in those parameters: the dual flight's gradient
/// is the one on the side where the kink comes later, as a forward difference sees it.
#[test]
fn on_the_step_grid_the_gradient_is_the_later_kinks() {
    for preset in ["presets/classic.toml", "presets/jump.toml"] {
        let (h, margins) = worst(preset, 0.0, 1e-5, true);
        assert!(
            h < 1e-3,
            "{preset}: H(X), worst relative disagreement {h:.2e}"
        );
        assert!(margins < 1e-2, "{preset}: margins, worst {margins:.2e}");
    }
}
