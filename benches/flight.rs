//! Speed of the BET flight model: one takeoff of each preset to its target distance in 3 and 6 DOF (and to the safety horizon
//! past it, plain and with its gradient in dual numbers), one rotor load evaluation (cold, and warm as in a
//! flight), the free-form procedure's gradient on the tape as its knots grow (target: 64 knots under 4 plain
//! flights), and the preset's loading before a process flies.
//! Run with `cargo bench --bench flight`.

use criterion::{Criterion, criterion_group, criterion_main};
use gyrolab::model::rotor::RotorCondition;
use gyrolab::study::{Differentiation, Fidelity, Model};
use std::f64::consts::PI;
use std::hint::black_box;
use std::path::Path;

/// One takeoff of each preset's start procedure to its target distance (the optimizer's unit of work), in the
/// paper's 3-DOF model and in 6 DOF.
fn takeoffs(c: &mut Criterion) {
    for (name, label, model) in [
        ("classic", "classic takeoff to 200 m (BET)", Model::ThreeDof),
        ("jump", "jump takeoff to 100 m (BET)", Model::ThreeDof),
        (
            "classic",
            "6-DOF classic takeoff to 200 m (BET)",
            Model::SixDof,
        ),
        ("jump", "6-DOF jump takeoff to 100 m (BET)", Model::SixDof),
    ] {
        let mut study =
            gyrolab::load_study(Path::new(&format!("presets/{name}.toml"))).expect("preset loads");
        study.set_dynamics(model).expect("6-DOF tables");
        let params = study.parameter_values();
        c.bench_function(label, |b| {
            b.iter(|| {
                black_box(
                    study
                        .objective(black_box(&params), Fidelity::Bet, None)
                        .expect("flies"),
                )
            })
        });
        // What the optimizer flies: to the safety horizon past X, plain and with its gradient.
        c.bench_function(&format!("{label}, to the safety horizon"), |b| {
            b.iter(|| {
                black_box(
                    study
                        .value(black_box(&params), Fidelity::Bet, None)
                        .expect("flies"),
                )
            })
        });
        c.bench_function(
            &format!("{label}, to the safety horizon, with its gradient (dual numbers)"),
            |b| {
                b.iter(|| {
                    black_box(
                        study
                            .value_and_gradient(black_box(&params), None)
                            .expect("flies"),
                    )
                })
            },
        );
    }
}

/// The classic's free-form twin to the safety horizon, plain and with its gradient: in dual numbers on 4 knots
/// (8 parameters), on the tape (reverse mode) on 4 to 64 knots (8 to 128 parameters).
fn free_form_gradients(c: &mut Criterion) {
    for model in [Model::SixDof, Model::ThreeDof] {
        let mut paper =
            gyrolab::load_study(Path::new("presets/classic.toml")).expect("preset loads");
        paper.set_dynamics(model).expect("6-DOF tables");
        let start = paper.parameter_values();
        for knots in [4, 16, 32, 64] {
            let study = paper.free_form(paper.knots_to_target(&start, knots).unwrap(), &start);
            let x = study.parameter_values();
            let label = format!("free-form classic {model:?}, {knots} knots");
            if knots == 4 {
                c.bench_function(&format!("{label}, plain"), |b| {
                    b.iter(|| black_box(study.value(&x, Fidelity::Bet, None).expect("flies")))
                });
                c.bench_function(&format!("{label}, gradient (dual numbers)"), |b| {
                    b.iter(|| {
                        black_box(
                            study
                                .value_and_gradient_by(Differentiation::Forward, &x, None)
                                .expect("flies"),
                        )
                    })
                });
            }
            c.bench_function(&format!("{label}, gradient (tape)"), |b| {
                b.iter(|| {
                    black_box(
                        study
                            .value_and_gradient_by(Differentiation::Reverse, &x, None)
                            .expect("flies"),
                    )
                })
            });
        }
    }
}

fn rotor_loads(c: &mut Criterion) {
    let study = gyrolab::load_study(Path::new("presets/classic.toml")).expect("preset loads");
    let rotor = &study.aircraft.rotor;
    let cond = RotorCondition {
        omega: 350.0 * PI / 30.0,
        collective: 3f64.to_radians(),
        shaft_tilt: 12f64.to_radians(),
        velocity: [20.0, 0.0],
        height: 4.0,
    };
    c.bench_function("rotor loads (BET, flap solved from linear theory)", |b| {
        b.iter(|| black_box(rotor.loads(black_box(&cond), black_box(2.0))))
    });
    // In a flight each evaluation starts from the flap of the one before, a fraction of a step away.
    let nearby = rotor.loads(
        &RotorCondition {
            omega: cond.omega * 1.001,
            ..cond
        },
        2.0,
    );
    let flap = [nearby.flap_a1, nearby.flap_b1];
    c.bench_function("rotor loads (BET, flap solved from the step before)", |b| {
        b.iter(|| black_box(rotor.loads_from(black_box(&cond), black_box(2.0), black_box(flap))))
    });
}

/// What a process does before it flies: the preset and its aircraft read, the polars read and tabulated.
fn start_up(c: &mut Criterion) {
    c.bench_function(
        "the classic preset loaded (polars read, tables built)",
        |b| {
            b.iter(|| {
                black_box(gyrolab::load_study(black_box(Path::new(
                    "presets/classic.toml",
                ))))
            })
        },
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(30);
    targets = takeoffs, free_form_gradients, rotor_loads, start_up
}
criterion_main!(benches);
