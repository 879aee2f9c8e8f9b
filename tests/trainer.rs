//! Flying from the cockpit: a pilot's controls flown step by step as the trainer flies them, replayed from
//! pilot.csv bit for bit (in process and on the command line), bad pilot files refused, and a procedure fitted
//! to a flight flown from one recovering it.

mod common;

use common::student::student;
use common::{assert_bad_input, read_json, scratch, simulate, stderr};
use gyrolab::control::{Assist, Cockpit, CockpitHistory};
use gyrolab::sim::Trajectory;
use gyrolab::study::Study;
use gyrolab::study::trainer::PilotFlight;
use std::path::PathBuf;

fn classic_path() -> PathBuf {
    PathBuf::from("presets/classic.toml")
}

fn classic() -> Study {
    gyrolab::load_study(&classic_path()).expect("preset loads")
}

/// The student's flight flown as the trainer flies it: on at 60 frames a second, each frame's controls (from
/// the last step seen) held for the steps it covers.
fn fly_as_the_trainer(study: &Study) -> PilotFlight {
    let mut flight = PilotFlight::new(study, student(study, None)).expect("a 6-DOF study");
    let mut frame = 0;
    while !flight.ended() && frame < 60 * 60 {
        frame += 1;
        let controls = student(study, flight.samples().last());
        flight
            .advance(frame as f64 / 60.0, controls)
            .expect("rows in range");
    }
    flight
}

/// The controls at every sample of a flight the pilot model flew: the stick where its head was, its
/// collective, full throttle, pre-rotator and brakes off (the classic's start has them off at once).
fn cockpit_of(study: &Study, flight: &Trajectory) -> CockpitHistory {
    let head = study.aircraft.head.expect("a 6-DOF aircraft");
    let (lo, hi) = (
        head.pitch_min_deg.to_radians(),
        head.pitch_max_deg.to_radians(),
    );
    let mut history = CockpitHistory::default();
    for s in &flight.samples {
        let [pitch, roll, pedal] = s.body.stick;
        let c = Cockpit {
            stick_pitch: 2.0 * (pitch - lo) / (hi - lo) - 1.0,
            stick_roll: roll / head.roll_max_deg.to_radians(),
            pedal,
            throttle: 1.0,
            collective_deg: s.controls.theta0.to_degrees(),
            prerotator: 0.0,
            brake: 0.0,
        };
        history.push(s.t, c).expect("in range");
    }
    history
}

/// A student's flight flown frame by frame, as the trainer flies it, lifts off and passes X with every limit
/// held, whatever the assist (commanding the attitude, as high as the pilot model flying the same curves); its
/// recorded controls flown again whole (in process, and by `simulate --pilot`
/// from pilot.csv) give the same flight bit for bit: every sample's state, and H(X).
#[test]
fn a_students_flight_flies_again_bit_for_bit_from_its_controls() {
    let mut study = classic();
    let mut last = None;
    for assist in [Assist::None, Assist::Lateral, Assist::Attitude] {
        study.trainer.assist = assist;
        let live = fly_as_the_trainer(&study);
        let score = live.score();
        let h = score.height_at_target_m.expect("past X");
        assert!(score.safe(), "{assist:?}: {score:?}");
        assert!(live.ended() && score.failure.is_none());
        assert!(h > 0.5, "{assist:?}: H(X) = {h} m");
        let history = live.history().clone();
        assert_eq!(history.len(), live.samples().len());
        let again = study
            .from_cockpit(history.clone())
            .expect("6 DOF")
            .evaluate(&[])
            .expect("flies");
        let replayed = &again.trajectory.samples;
        assert!(replayed.len() >= live.samples().len());
        for (a, b) in live.samples().iter().zip(replayed) {
            assert_eq!(a.t.to_bits(), b.t.to_bits());
            assert!(
                a.state
                    .iter()
                    .zip(&b.state)
                    .all(|(x, y)| x.to_bits() == y.to_bits()),
                "{assist:?}: the replay left the flight at t = {} s",
                a.t
            );
        }
        assert_eq!(again.objective_m.to_bits(), h.to_bits());
        eprintln!("{assist:?}: H(X) = {h:.4} m");
        if assist == Assist::Attitude {
            // Commanding the attitude, the student flies the start procedure's own curves (φ_R to 16° over
            // 4 s, θ₀ at 3°), sampled at the frames: the pilot model's flight of that procedure, to 5 mm.
            let start = study.evaluate(&study.parameter_values()).expect("flies");
            assert!(
                (h - start.objective_m).abs() < 5e-3,
                "{h} against {} m",
                start.objective_m
            );
        }
        last = Some((history, h));
    }
    // On the command line, with the preset's own assist (the last one above).
    let (history, h) = last.expect("three flights");
    assert_eq!(classic().trainer.assist, Assist::Attitude);
    let dir = scratch("trainer-replay");
    let pilot = dir.join("pilot.csv");
    std::fs::write(&pilot, gyrolab::output::pilot_csv(&history)).unwrap();
    let out = dir.join("out");
    let o = simulate(&classic_path(), &out, &["--pilot", pilot.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = read_json(&out.join("summary.json"));
    assert_eq!(
        summary["objective_m"].as_f64().unwrap().to_bits(),
        h.to_bits()
    );
    assert_eq!(summary["params"]["pilot_rows"], history.len());
    assert_eq!(summary["dynamics"], "6dof");
}

/// Fitting the paper's classic form to the disc pitch and collective of a flight flown from a procedure (the
/// pilot model's stick positions flown from the cockpit) recovers the procedure: D1 within 0.4 s (the disc
/// flies behind its command by the pilot's delay and lag and the pitch loop's response: the fit finds 4.29 s
/// for 4 s), F1 within 0.3° (15.84° for 16°: the disc's pitch to the horizon settles a little below), F2 to
/// round-off (the collective is the procedure's own).
#[test]
fn a_procedure_fitted_to_a_flight_flown_from_one_recovers_it() {
    // The pilot model's own stick and pedals are flown, with no assist adding its.
    let mut study = classic();
    study.trainer.assist = Assist::None;
    let start = study.parameter_values();
    let flown = study.evaluate(&start).expect("flies");
    let history = cockpit_of(&study, &flown.trajectory);
    let from_cockpit = study
        .from_cockpit(history)
        .expect("6 DOF")
        .evaluate(&[])
        .expect("flies");
    // The same controls, the stick linear between samples: the same takeoff to the centimetre.
    assert!(
        (from_cockpit.objective_m - flown.objective_m).abs() < 0.02,
        "{} against {} m",
        from_cockpit.objective_m,
        flown.objective_m
    );
    let fitted = study.fit_procedure(&from_cockpit.trajectory).expect("fits");
    let names = ["D1", "F1", "F2"];
    let tolerance = [0.4, 0.3, 1e-6];
    for k in 0..3 {
        assert!(
            (fitted[k] - start[k]).abs() < tolerance[k],
            "{}: fitted {} against {}",
            names[k],
            fitted[k],
            start[k]
        );
    }
    eprintln!("fitted {fitted:?} against {start:?}");
}

/// Bad pilot files are refused with the file, the line and the column; a 3-DOF study has no stick to fly.
#[test]
fn bad_pilot_files_are_refused_with_their_line_and_column() {
    let dir = scratch("trainer-bad");
    let out = dir.join("out");
    let header = "t_s,stick_pitch,stick_roll,pedal,throttle,collective_deg,prerotator,brake";
    let row = "0,0,0,0,1,3,0,0";
    let huge = format!("{header}\n{}", "0,0,0,0,1,3,0,0\n".repeat(3_000_000));
    for (name, text, says) in [
        (
            "missing",
            "t_s,stick_pitch\n0,0\n".to_string(),
            vec!["missing.csv:1", "no column `stick_roll`"],
        ),
        (
            "order",
            format!("{header}\n{row}\n0,0,0,0,1,3,0,0\n"),
            vec!["order.csv:3:1", "must increase"],
        ),
        (
            "nan",
            format!("{header}\n0,0,NaN,0,1,3,0,0\n"),
            vec!["nan.csv:2:3", "`stick_roll`"],
        ),
        (
            "range",
            format!("{header}\n0,0,0,0,1.5,3,0,0\n"),
            vec!["range.csv:2:5", "`throttle`", "outside"],
        ),
        ("empty", format!("{header}\n"), vec!["empty.csv", "no rows"]),
        ("huge", huge, vec!["huge.csv", "more than"]),
    ] {
        let path = dir.join(format!("{name}.csv"));
        std::fs::write(&path, text).unwrap();
        let o = simulate(&classic_path(), &out, &["--pilot", path.to_str().unwrap()]);
        assert_bad_input(&o, &says);
    }
    let pilot = dir.join("ok.csv");
    std::fs::write(&pilot, format!("{header}\n{row}\n")).unwrap();
    let o = simulate(
        &classic_path(),
        &out,
        &["--pilot", pilot.to_str().unwrap(), "--dynamics", "3dof"],
    );
    assert_bad_input(&o, &["6-DOF", "--dynamics 6dof"]);
}

/// A `[trainer]` engine failure stops the propeller's thrust at its time and not before: the student's takeoff
/// then falls short of the powered one; one at a height stops it from the step that reaches the height, in the
/// flight and in its replay alike.
#[test]
fn the_engine_fails_when_the_scenario_says() {
    let mut study = classic();
    let powered = fly_as_the_trainer(&study).score();
    study.trainer.engine_failure_s = Some(8.0);
    let failed = fly_as_the_trainer(&study);
    for s in failed.samples() {
        let thrust = s.propeller.thrust;
        if s.t >= 8.0 {
            assert!(thrust.abs() < 1e-6, "thrust {thrust} N at {} s", s.t);
        } else {
            assert!(thrust > 1000.0, "thrust {thrust} N at {} s", s.t);
        }
    }
    let ran = |s: &gyrolab::study::trainer::Score| s.distance_m;
    assert!(ran(&failed.score()) < ran(&powered), "{:?}", failed.score());

    // At a height: from the end of the first step whose wheels are 3 m up, and the same when flown again.
    study.trainer.engine_failure_s = None;
    study.trainer.engine_failure_height_m = Some(3.0);
    let failed = fly_as_the_trainer(&study);
    let samples = failed.samples();
    let at = samples
        .iter()
        .position(|s| s.height() >= 3.0)
        .expect("3 m up");
    for (k, s) in samples.iter().enumerate() {
        let thrust = s.propeller.thrust;
        if k >= at {
            assert!(thrust.abs() < 1e-6, "thrust {thrust} N at {} s", s.t);
        } else {
            assert!(thrust > 1000.0, "thrust {thrust} N at {} s", s.t);
        }
    }
    let again = study
        .from_cockpit(failed.history().clone())
        .expect("6 DOF")
        .evaluate(&[])
        .expect("flies");
    for (a, b) in samples.iter().zip(&again.trajectory.samples) {
        assert!(
            a.state
                .iter()
                .zip(&b.state)
                .all(|(x, y)| x.to_bits() == y.to_bits())
        );
    }
}
