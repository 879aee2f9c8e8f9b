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

/// The margins and H(X), value and gradient, of the flight flown whole in dual numbers to the horizon after the
/// target; and whether the rotor's lowest speed after liftoff comes after the target crossing.
fn whole_dual_flight<const N: usize>(
    study: &gyrolab::study::Study,
    x: &[f64],
) -> (Vec<gyrolab::real::Dual<N>>, bool) {
    use gyrolab::real::Dual;
    let setup = gyrolab::sim::FlightSetup {
        after_target_s: Some(study.safety.horizon_s),
        ..study.setup.clone()
    };
    let procedure = study.procedure_of((0..N).map(|i| Dual::<N>::input(x[i], i)).collect());
    let simulator = gyrolab::sim::Simulator::new(&study.aircraft, &setup, &procedure, None);
    let flight = simulator
        .run(&mut gyrolab::model::aero::BetFlight::new(
            &study.aircraft.rotor,
        ))
        .expect("flies");
    let objective = flight
        .height_at_target(setup.target_distance_m, setup.max_time_s)
        .expect("reaches the target");
    let (liftoff, target) = (
        flight.liftoff.expect("lifts off").t.re,
        flight.target.expect("reaches").t.re,
    );
    let lowest = flight
        .samples
        .iter()
        .filter(|s| s.t > liftoff)
        .min_by(|a, b| a.rotor_rpm().re.total_cmp(&b.rotor_rpm().re))
        .expect("samples after liftoff");
    let margins = study.safety_limits().margins(&flight);
    (
        std::iter::once(objective)
            .chain(margins.iter().map(|m| m.margin))
            .collect(),
        lowest.t > target,
    )
}

/// The optimizer's flight carries its dual numbers past the target only as far as a margin needs them (the
/// horizon is flown in plain numbers): its values and gradients are those of the flight flown whole in dual
/// numbers, bit for bit. At the start points the rotor's lowest speed comes before the target; at the jump's
/// optimum with the safety limits (the rotor floor active) it comes after, and the dual numbers are carried to it.
#[test]
fn the_gradient_carried_as_far_as_needed_is_the_whole_dual_flights() {
    let jump_optimum = [
        2.8921455, 1.9824851, 4.0572663, 5.3543786, 20.0, 6.2010024, 5.7802647,
    ];
    let mut carried_past_target = false;
    for (preset, points) in [
        ("presets/classic.toml", vec![None]),
        ("presets/jump.toml", vec![None, Some(jump_optimum.to_vec())]),
    ] {
        let study = gyrolab::load_study(Path::new(preset)).expect("preset loads");
        for point in points {
            let x = point.unwrap_or_else(|| study.parameter_values());
            let value = study.value_and_gradient(&x, None).expect("flies");
            let (whole, after) = match x.len() {
                3 => {
                    let (w, a) = whole_dual_flight::<3>(&study, &x);
                    (
                        w.iter().map(|d| (d.re, d.du.to_vec())).collect::<Vec<_>>(),
                        a,
                    )
                }
                7 => {
                    let (w, a) = whole_dual_flight::<7>(&study, &x);
                    (w.iter().map(|d| (d.re, d.du.to_vec())).collect(), a)
                }
                n => panic!("{preset}: {n} parameters"),
            };
            carried_past_target |= after;
            let gradient = value.gradient.expect("a gradient");
            let values: Vec<f64> = std::iter::once(value.objective)
                .chain(value.margins)
                .collect();
            assert_eq!(values.len(), whole.len(), "{preset}");
            for (k, (v, g)) in values.iter().zip(&gradient).enumerate() {
                assert_eq!(
                    v.to_bits(),
                    whole[k].0.to_bits(),
                    "{preset} at {x:?}: value {k}"
                );
                let bits = |d: &[f64]| d.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(g),
                    bits(&whole[k].1),
                    "{preset} at {x:?}: gradient {k}"
                );
            }
        }
    }
    assert!(
        carried_past_target,
        "a case whose margin needs the dual numbers past the target"
    );
}
