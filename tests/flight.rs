//! Whole flights in the paper's 3-DOF model: the two takeoffs of the paper, energy balances, and the smoothness of
//! the objective H(X) (the 6-DOF model's are in `six_dof.rs`).

use gyrolab::control::{Form, Procedure, Schedule, Takeoff};
use gyrolab::sim::{FlightSetup, Simulator, State, state};
use gyrolab::study::{Fidelity, Model, Study};
use std::path::Path;

/// The preset `name` in the paper's model, whose numbers these tests hold.
fn study(name: &str) -> Study {
    let mut s =
        gyrolab::load_study(Path::new(&format!("presets/{name}.toml"))).expect("preset loads");
    s.set_dynamics(Model::ThreeDof)
        .expect("3 DOF flies any aircraft");
    s
}

/// Classic takeoff from the preset's start procedure: a ground run, a liftoff a gyroplane pilot recognizes, and a
/// climb that has the aircraft above the runway at X = 200 m.
#[test]
fn classic_takeoff_runs_lifts_off_and_climbs() {
    let s = study("classic");
    let e = s.evaluate(&s.parameter_values()).expect("flies");
    let t = &e.trajectory;
    let lift = t.liftoff.expect("lifts off");
    assert!(
        lift.x > 30.0 && lift.x < 200.0,
        "ground run {:.1} m",
        lift.x
    );
    let at_liftoff = t.samples.iter().find(|p| p.t >= lift.t).unwrap();
    let (speed, rpm) = (at_liftoff.airspeed(), at_liftoff.rotor_rpm());
    assert!(
        (12.0..35.0).contains(&speed),
        "liftoff speed {speed:.1} m/s"
    );
    assert!(
        (250.0..420.0).contains(&rpm),
        "liftoff rotor speed {rpm:.0} rpm"
    );
    assert!(e.objective_m > 0.0, "H(200 m) = {}", e.objective_m);
    // Climbing at the target: the height keeps growing past X.
    let after = t.samples.last().unwrap();
    assert!(after.height() > e.objective_m && after.state[3] > 0.0);
    // The rotor spins up from the 200 rpm pre-rotation in autorotation, and it never needed the drive.
    assert!(t.max_rotor_rpm() > 300.0 && t.samples.iter().all(|p| p.drive_torque == 0.0));
    assert!(e.feasible);
}

/// Jump takeoff: off the ground within the first second on the rotor's stored energy, rotor speed decaying
/// during the jump, then recovering toward autorotation as the propeller builds speed.
#[test]
fn jump_takeoff_leaves_on_rotor_energy_then_recovers() {
    let s = study("jump");
    let e = s.evaluate(&s.parameter_values()).expect("flies");
    let t = &e.trajectory;
    let lift = t.liftoff.expect("lifts off");
    assert!(
        lift.t < 1.0 && lift.x < 2.0,
        "jump liftoff at t = {:.2} s, x = {:.2} m",
        lift.t,
        lift.x
    );
    let rpm: Vec<f64> = t.samples.iter().map(|p| p.rotor_rpm()).collect();
    let (i_min, min) = rpm
        .iter()
        .enumerate()
        .fold((0, f64::MAX), |a, (i, &r)| if r < a.1 { (i, r) } else { a });
    assert!(
        min < rpm[0] - 100.0,
        "the jump spends rotor energy: {:.0} -> {min:.0} rpm",
        rpm[0]
    );
    assert!(
        *rpm.last().unwrap() > min + 40.0,
        "autorotation recovers the rotor speed"
    );
    assert!(
        t.samples[i_min].height() > 0.0,
        "the rotor speed bottoms out in the air"
    );
    assert!(e.objective_m > 0.0, "H(100 m) = {}", e.objective_m);
}

/// With the aerodynamics off and an undamped, frictionless gear the aircraft is a mass on a spring in gravity:
/// kinetic + potential + spring energy is constant. The spring's onset at touchdown is a kink that costs RK4 its
/// order there, so the step is 2 ms: drift below 1e-5 of the total.
#[test]
fn energy_is_conserved_with_aerodynamics_off() {
    let mut s = study("classic");
    s.aircraft.gear.damping_ns_per_m = 0.0;
    s.aircraft.gear.rolling_friction = 0.0;
    let run = FlightSetup {
        aerodynamics: false,
        time_step_s: 0.002,
        max_time_s: 8.0,
        target_distance_m: 1e6,
        ..s.setup.clone()
    };
    let procedure = s.procedure(&s.parameter_values());
    let sim = Simulator::new(&s.aircraft, &run, &procedure, None);
    let ac = &s.aircraft;
    let energy = |y: &State| {
        let spring = 0.5 * ac.gear.stiffness_n_per_m * (-y[1]).max(0.0).powi(2);
        0.5 * ac.mass_kg * (y[2] * y[2] + y[3] * y[3]) + ac.weight() * y[1] + spring
    };
    // Dropped from 2 m while rolling forward at 10 m/s: it bounces on the gear for ever.
    let mut y0 = [0.0; state::LEN];
    (y0[state::Z], y0[state::VX], y0[state::OMEGA]) = (2.0, 10.0, 20.0);
    y0[state::ATTITUDE] = 1.0;
    let t = sim
        .run_from(
            &mut gyrolab::model::aero::BetFlight::new(&s.aircraft.rotor),
            y0,
            |_, _| {},
        )
        .expect("runs");
    let e0 = energy(&y0);
    let worst = t
        .samples
        .iter()
        .map(|p| (energy(&p.state) - e0).abs())
        .fold(0.0, f64::max);
    let bounces = t
        .samples
        .windows(2)
        .filter(|w| w[0].gear_force == 0.0 && w[1].gear_force > 0.0)
        .count();
    assert!(
        bounces >= 2,
        "the test must exercise the gear ({bounces} contacts)"
    );
    assert!(worst < 1e-5 * e0, "energy drift {worst} J of {e0} J");
}

/// Rotor spin-down on the ground with the brakes on: the kinetic energy the rotor loses, ½ I (Ω₀² - Ω₁²), is the
/// work of the aerodynamic torque, -∫ Q Ω dt (trapezoid over the recorded samples), to 0.1 %.
#[test]
fn rotor_spin_down_matches_the_energy_balance() {
    let s = study("classic");
    let run = FlightSetup {
        initial_rotor_rpm: 400.0,
        brakes_off_s: 1e9,
        time_step_s: 0.01,
        max_time_s: 6.0,
        target_distance_m: 1e6,
        after_target_s: None,
        ..s.setup.clone()
    };
    let procedure = Procedure {
        form: Form::Paper(Takeoff::Classic),
        values: vec![1.0, 0.0, 0.0],
        prop_pitch: Schedule::new(vec![(0.0, 0.0)]).unwrap(),
    };
    let sim = Simulator::new(&s.aircraft, &run, &procedure, None);
    let t = sim
        .run(&mut gyrolab::model::aero::BetFlight::new(&s.aircraft.rotor))
        .expect("runs");
    let inertia = s.aircraft.rotor.spec.inertia_kgm2;
    let (first, last) = (&t.samples[0], t.samples.last().unwrap());
    let lost = 0.5 * inertia * (first.state[4].powi(2) - last.state[4].powi(2));
    let work: f64 = t
        .samples
        .windows(2)
        .map(|w| {
            0.5 * (w[1].t - w[0].t)
                * (w[0].rotor.torque * w[0].state[4] + w[1].rotor.torque * w[1].state[4])
        })
        .sum();
    assert!(
        last.rotor_rpm() < 360.0,
        "the rotor slows down: {:.0} rpm",
        last.rotor_rpm()
    );
    assert!(
        (lost + work).abs() < 1e-3 * lost,
        "lost {lost:.0} J, torque work {work:.0} J"
    );
    assert!(t.samples.iter().all(|p| p.on_ground()));
}

/// The objective is smooth in every parameter: over a fine sweep the third differences of H (which remove any
/// quadratic trend) stay at the level of numerical noise, and no step appears. Measured noise is printed for the
/// optimizer's finite-difference step (run with --nocapture).
#[test]
fn objective_is_smooth_in_every_parameter() {
    for name in ["classic", "jump"] {
        let s = study(name);
        let x0 = s.parameter_values();
        for (i, p) in s.parameters.iter().enumerate() {
            let h = 1e-3 * (p.max - p.min);
            let values: Vec<f64> = (0..21)
                .map(|k| {
                    let mut x = x0.clone();
                    x[i] = (x0[i] + (k as f64 - 10.0) * h).clamp(p.min, p.max);
                    s.objective(&x, Fidelity::Bet, None).expect("flies")
                })
                .collect();
            let third: Vec<f64> = values
                .windows(4)
                .map(|w| w[3] - 3.0 * w[2] + 3.0 * w[1] - w[0])
                .collect();
            // Noise estimate (Moré & Wild): the third differences of white noise ε have rms ε sqrt(20).
            let rms = (third.iter().map(|d| d * d).sum::<f64>() / third.len() as f64).sqrt();
            let noise = rms / 20f64.sqrt();
            let span = values.iter().cloned().fold(f64::MIN, f64::max)
                - values.iter().cloned().fold(f64::MAX, f64::min);
            eprintln!(
                "{name} {}: H varies {span:.3e} m over the sweep, noise {noise:.2e} m",
                p.name
            );
            assert!(noise < 1e-4, "{name} {}: noise {noise:.2e} m", p.name);
            let worst = third.iter().map(|d| d.abs()).fold(0.0, f64::max);
            assert!(
                worst < 1e-3,
                "{name} {}: a step of {worst:.2e} m in H",
                p.name
            );
        }
    }
}

/// The presets' start procedures and their BET optima (safety limits on), as `(preset, parameters set)`.
fn start_and_optima() -> [(&'static str, Vec<(&'static str, f64)>); 4] {
    [
        ("classic", vec![]),
        (
            "classic",
            vec![
                ("D1", 5.421677203557959),
                ("F1", 20.0),
                ("F2", 4.563695654101687),
            ],
        ),
        ("jump", vec![]),
        (
            "jump",
            vec![
                ("D1", 2.892145504605295),
                ("D2", 1.9824851281707447),
                ("D3", 4.0572665247773125),
                ("D4", 5.354378788728191),
                ("F1", 20.000000000000025),
                ("F2", 6.201002451058849),
                ("F3", 5.780264713966203),
            ],
        ),
    ]
}

/// H(X) of both presets' start procedures and of their optima is converged in the time step: flown at the
/// preset's step and at an eighth of it, within 0.3 mm (measured: 0.002 and 0.22 mm for the classic at its
/// 0.1 s, 0.03 and 0.16 mm for the jump at its 0.04 s). The step the gear lets go in (or touches down in) is
/// flown in two, to the event and on from it (`sim`); before, a step across the liftoff's corner left the jump's
/// start 5.5 mm from its converged H(X) at 0.04 s and made H(X) wiggle as the liftoff moved along the step grid.
#[test]
fn h_is_converged_in_the_time_step() {
    for (name, set) in start_and_optima() {
        let at = |refine: f64| {
            let mut s = study(name);
            s.setup.time_step_s /= refine;
            bet_height_of(&s, &set)
        };
        let (h, fine) = (at(1.0), at(8.0));
        eprintln!(
            "{name} {set:?}: H {h:.6} m, {:+.3} mm from an eighth of the step",
            1e3 * (h - fine)
        );
        assert!((h - fine).abs() < 3e-4, "{name}: {h} against {fine}");
    }
}

/// Regression: H(X) of both presets' starts and optima as this solver flies them, to a micrometre, so that a
/// change meant to be only faster shows if it moves them. What the earlier speed work kept: the batched rotor pass
/// gave the element-by-element pass's H(X) to 2.4e-12 m, the warm-started flap solve was within 1 mm of the
/// cold one; the liftoff's split step then moved the jump's start by -5.4 mm (the time-step error it removed)
/// and the classic's, at twice the step, by under 0.2 mm.
#[test]
fn h_stays_where_it_was() {
    let heights = [
        0.5045311080738119,
        3.3889349383891423,
        2.9066360057313503,
        15.227136871029654,
    ];
    for ((name, set), before) in start_and_optima().into_iter().zip(heights) {
        let h = bet_height_of(&study(name), &set);
        eprintln!(
            "{name} {set:?}: H {h:.9} m, {:+.2e} m from before",
            h - before
        );
        assert!((h - before).abs() < 1e-6, "{name}: {h} against {before}");
    }
}

/// H(X) of study `s` flown by the BET with the parameters `set` overridden.
fn bet_height_of(s: &Study, set: &[(&str, f64)]) -> f64 {
    let mut s = s.clone();
    let overrides: Vec<(String, f64)> = set.iter().map(|&(n, v)| (n.to_string(), v)).collect();
    s.set_parameters(&overrides).unwrap();
    s.objective(&s.parameter_values(), Fidelity::Bet, None)
        .unwrap()
}

/// The local executor flies a batch into ordered slots, each the value the study gives that point alone, and
/// tells each flight once as it lands; a flight that fails is its slot's error, not the batch's.
#[test]
fn the_local_executor_puts_each_flight_in_its_slot() {
    use gyrolab::study::{Ask, Executor, Flight, Local, Progress, TaskState};
    let s = study("classic");
    let mut points: Vec<Vec<f64>> = (0..6)
        .map(|k| {
            let mut p = s.parameter_values();
            p[0] = 3.0 + 0.5 * k as f64;
            p
        })
        .collect();
    // The last flight is of a study whose flights end after 2 s, short of X: it fails.
    points.push(s.parameter_values());
    let mut short = s.clone();
    short.setup.max_time_s = 2.0;
    let of = |k: usize| if k + 1 < points.len() { &s } else { &short };
    let flights: Vec<Flight> = points
        .iter()
        .enumerate()
        .map(|(k, params)| Flight {
            study: of(k),
            params,
        })
        .collect();
    let mut told = vec![0; points.len()];
    let mut states = Vec::new();
    let values = Local
        .fly(
            &flights,
            Fidelity::Bet,
            Ask::Value,
            None,
            &mut |p| match p {
                Progress::Finished { slot, .. } => told[slot] += 1,
                Progress::States(s) => states = s.to_vec(),
            },
        )
        .expect("the batch flies");
    assert_eq!(values.len(), points.len());
    for (k, (p, v)) in points.iter().zip(&values).enumerate() {
        let alone = of(k)
            .value(p, Fidelity::Bet, None)
            .map_err(|e| e.to_string());
        assert_eq!(v, &alone, "the slot of {p:?}");
    }
    assert!(values.last().unwrap().is_err(), "{:?}", values.last());
    assert!(told.iter().all(|&n| n == 1), "{told:?}");
    assert!(states.iter().all(|s| *s == TaskState::Done), "{states:?}");
}

/// A study read by another path (relative, absolute: the window and a cluster's task) is the same study to the
/// checks that compare flights flown elsewhere.
#[test]
fn a_study_read_by_another_path_has_the_same_flight_checksum() {
    let relative = study("classic");
    let mut absolute =
        gyrolab::load_study(&std::fs::canonicalize("presets/classic.toml").unwrap()).unwrap();
    absolute.set_dynamics(Model::ThreeDof).unwrap();
    assert_ne!(relative.path, absolute.path);
    assert_eq!(relative.flight_checksum(), absolute.flight_checksum());
}

/// The preview's flight in two (as far as the target, then on to the horizon) is the flight flown whole: the
/// same H(X) and the same samples to the last bit, the part to the target a prefix of the whole, its margins
/// left for the whole flight.
#[test]
fn the_flight_shown_at_the_target_is_the_whole_flights_beginning() {
    for name in ["classic", "jump"] {
        let s = study(name);
        let params = s.parameter_values();
        let whole = s.evaluate(&params).unwrap();
        let mut at_target = None;
        let in_two = s.evaluate_in_two(&params, |e| at_target = Some(e)).unwrap();
        let at_target = at_target.expect("the flight goes on past the target");
        let t = |e: &gyrolab::study::Evaluation| -> Vec<(f64, State)> {
            e.trajectory
                .samples
                .iter()
                .map(|s| (s.t, s.state))
                .collect()
        };
        assert_eq!(
            in_two.objective_m.to_bits(),
            whole.objective_m.to_bits(),
            "{name}"
        );
        assert_eq!(
            at_target.objective_m.to_bits(),
            whole.objective_m.to_bits(),
            "{name}"
        );
        assert_eq!(t(&in_two), t(&whole), "{name}");
        assert_eq!(in_two.margins, whole.margins, "{name}");
        assert!(at_target.margins.is_empty(), "{name}");
        let (part, all) = (t(&at_target), t(&whole));
        let target_t = whole.trajectory.target.unwrap().t;
        assert!(part.len() < all.len(), "{name}: the horizon is flown after");
        // Every sample but the last, which the whole flight's decimation may leave out, is the whole's.
        assert_eq!(part[..part.len() - 1], all[..part.len() - 1], "{name}");
        let last = part.last().unwrap().0;
        assert!(
            last >= target_t && last - target_t <= s.setup.time_step_s,
            "{name}: ends at X"
        );
    }
}
