//! `trim --modes`: the 6-DOF aircraft's hands-off level flight and its modes. The trim balances every rate; the
//! linear model predicts the nonlinear flight's response to a small disturbance; each aircraft's modes are
//! found and named over the speed range; the command writes its tables.

mod common;

use common::{aircraft_text, assert_bad_input, gyrolab, scratch, stderr};
use gyrolab::control::pilot::PilotSpec;
use gyrolab::model::Aircraft;
use gyrolab::sim::state::{self, PILOT_DELAY, PILOT_INTEGRAL, STICK};
use gyrolab::sim::{SixDof, State};
use gyrolab::study::level_flight::{HandsOff, LevelFlight, level_flight};
use gyrolab::study::modes::{self, Mode, N, coordinates, linearize, state_of};
use gyrolab::study::trim::trim;
use std::f64::consts::PI;
use std::path::Path;

fn aircraft(name: &str) -> Aircraft {
    gyrolab::preset::load_aircraft(Path::new(&format!("presets/aircraft/{name}.toml")))
        .expect("preset loads")
}

fn trimmed(ac: &Aircraft, speed: f64) -> (HandsOff<'_>, LevelFlight) {
    let model = SixDof::new(ac, PilotSpec::default()).expect("6-DOF tables");
    let point = trim(ac, speed, (350.0 * PI / 30.0, 0.1)).expect("3-DOF trim");
    let flight = level_flight(ac, &model, &point, None).expect("6-DOF trim");
    (HandsOff::new(ac, model, speed), flight)
}

/// The hands-off rates with the stick held: the pilot's states do not move.
fn stick_fixed(model: &HandsOff, s: &State, prop_pitch: f64) -> State {
    let mut d = model.rates(s, prop_pitch);
    for i in (PILOT_DELAY..PILOT_DELAY + 3)
        .chain(STICK..STICK + 3)
        .chain(PILOT_INTEGRAL..PILOT_INTEGRAL + 2)
    {
        d[i] = 0.0;
    }
    d
}

fn rk4<const M: usize>(y: [f64; M], h: f64, f: impl Fn(&[f64; M]) -> [f64; M]) -> [f64; M] {
    let at = |y: &[f64; M], k: &[f64; M], c: f64| std::array::from_fn(|i| y[i] + c * k[i]);
    let k1 = f(&y);
    let k2 = f(&at(&y, &k1, 0.5 * h));
    let k3 = f(&at(&y, &k2, 0.5 * h));
    let k4 = f(&at(&y, &k3, h));
    std::array::from_fn(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Every rate that trim balances is zero to 1e-8 (in g for the accelerations), and the rotor turns within 3 %
/// of the 3-DOF trim's speed: the same rotor carries the same weight, less what the fuselage and the tail
/// carry at their attitude.
#[test]
fn hands_off_trim_balances_every_rate() {
    for name in ["g600", "cavalon", "bensen_b8m"] {
        let ac = aircraft(name);
        let (model, flight) = trimmed(&ac, 30.0);
        let d = model.rates(&flight.state, flight.prop_pitch);
        use state::{INFLOW, OMEGA, RATES, TEETER, VX, VY, VZ};
        for i in [VX, VY, VZ] {
            assert!(
                d[i].abs() / 9.81 < 1e-8,
                "{name}: {} rate {}",
                state::NAMES[i],
                d[i]
            );
        }
        for i in [
            RATES,
            RATES + 1,
            RATES + 2,
            OMEGA,
            INFLOW,
            TEETER,
            TEETER + 1,
        ] {
            assert!(
                d[i].abs() < 1e-8,
                "{name}: {} rate {}",
                state::NAMES[i],
                d[i]
            );
        }
        let point = trim(&ac, 30.0, (350.0 * PI / 30.0, 0.1)).expect("3-DOF trim");
        let ratio = flight.rotor_rpm() / point.rotor_rpm;
        assert!(
            (ratio - 1.0).abs() < 0.03,
            "{name}: rotor speed {ratio} of the 3-DOF trim's"
        );
    }
}

/// A small disturbance from trim (a heave of w and a roll rate p) flown for 3 s by the nonlinear hands-off
/// model and by the linear one from the same start: their difference is second order in the disturbance (it
/// falls fourfold, to within 30 %, when the disturbance halves: A is the nonlinear model's slope) and under 1 %
/// of a disturbance of 0.04 m/s and 0.125°/s (at 0.3 m/s and 1°/s it is 4 %: the phugoid grows it out of the
/// linear range in 3 s). RK4 at 5 ms on both, so the difference is the linearization's alone.
#[test]
fn the_linear_model_predicts_the_nonlinear_flight() {
    let ac = aircraft("g600");
    let (model, flight) = trimmed(&ac, 30.0);
    let a = linearize(&model, &flight);
    let z0 = coordinates(&flight.state);
    let difference = |size: f64| {
        let mut disturbance = [0.0; N];
        (disturbance[2], disturbance[5]) = (0.3 * size, 1f64.to_radians() * size);
        let mut s = state_of(
            &flight.state,
            &std::array::from_fn(|i| z0[i] + disturbance[i]),
        );
        let mut z = disturbance;
        let (mut worst, mut moved) = (0.0f64, 0.0f64);
        for _ in 0..600 {
            s = rk4(s, 0.005, |y| stick_fixed(&model, y, flight.prop_pitch));
            z = rk4(z, 0.005, |y| {
                std::array::from_fn(|i| (0..N).map(|j| a[(i, j)] * y[j]).sum())
            });
            let nonlinear = coordinates(&s);
            for i in [2, 5] {
                worst = worst.max((nonlinear[i] - z0[i] - z[i]).abs() / disturbance[i]);
            }
            moved = moved.max((z[3] / disturbance[5]).abs());
        }
        assert!(moved > 0.1, "the disturbance must move the flight");
        worst
    };
    let (full, half) = (difference(0.25), difference(0.125));
    assert!(
        (full / half - 2.0).abs() < 0.6,
        "relative difference {full} at full size, {half} at half: not second order"
    );
    assert!(
        half < 0.01,
        "linear and nonlinear differ by {half} of the disturbance"
    );
}

fn names(m: &[Mode]) -> Vec<&str> {
    m.iter().map(|m| m.name).collect()
}

/// Over the speed range each aircraft has its rigid body's modes, each named once (the short period's two real
/// roots where it is overdamped), and every root of the full model is listed: twelve coordinates, each real
/// root once and each pair once. At 30 m/s all six are apart; faster, the rotor's cross-coupling merges the roll
/// subsidence with a teeter or a pitch root into one oscillation, listed under one name (Padfield's roll/flap
/// mode), so the roll subsidence is asked for at 30 m/s only.
#[test]
fn every_mode_is_found_and_named_once() {
    let six = [
        "phugoid",
        "short_period",
        "rotor_speed",
        "dutch_roll",
        "spiral",
        "roll_subsidence",
    ];
    for name in ["g600", "cavalon"] {
        let ac = aircraft(name);
        for v in [30.0, 35.0, 40.0] {
            let (model, flight) = trimmed(&ac, v);
            let found = modes::modes(&linearize(&model, &flight), &flight).expect("modes");
            let roots: usize = found
                .iter()
                .map(|m| if m.period().is_some() { 2 } else { 1 })
                .sum();
            assert_eq!(roots, N, "{name} at {v} m/s: {:?}", names(&found));
            let asked = if v == 30.0 { &six[..] } else { &six[..5] };
            for mode in asked {
                assert!(
                    found.iter().any(|m| m.name == *mode),
                    "{name} at {v} m/s has no {mode}: {found:?}"
                );
            }
            for mode in names(&found) {
                let n = found.iter().filter(|m| m.name == mode).count();
                assert!(
                    n == 1 || (mode == "short_period" && n == 2),
                    "{name} at {v} m/s: {n} × {mode}"
                );
            }
            let phugoid = found.iter().find(|m| m.name == "phugoid").expect("found");
            let short = found
                .iter()
                .filter(|m| m.name == "short_period")
                .map(Mode::frequency);
            assert!(
                short.fold(f64::INFINITY, f64::min) > phugoid.frequency(),
                "{name} at {v} m/s: the short period is faster than the phugoid"
            );
        }
    }
}

/// `trim --modes` writes trim.csv, trim_6dof.csv and modes.csv with their columns; an aircraft without the
/// 6-DOF tables is bad input naming what is missing.
#[test]
fn trim_modes_writes_its_tables() {
    let dir = scratch("trim_modes");
    let out = dir.join("out");
    let out = out.to_str().expect("path");
    let trim_args = |preset: &str| {
        gyrolab(&[
            "--headless",
            "trim",
            preset,
            "--out",
            out,
            "--speeds",
            "25:35:5",
            "--modes",
        ])
    };
    let run = trim_args("presets/aircraft/g600.toml");
    assert!(run.status.success(), "{}", stderr(&run));
    let dir_out = Path::new(out);
    let modes = std::fs::read_to_string(dir_out.join("modes.csv")).expect("modes.csv");
    assert!(modes.starts_with("airspeed_mps,mode,real,imag,frequency_rad_s,damping,period_s\n"));
    assert_eq!(modes.lines().filter(|l| l.contains(",phugoid,")).count(), 3);
    let level = std::fs::read_to_string(dir_out.join("trim_6dof.csv")).expect("trim_6dof.csv");
    assert_eq!(level.lines().filter(|l| l.contains(",true,")).count(), 3);
    assert!(dir_out.join("trim.csv").exists());
    // Without its [tail] table the aircraft cannot fly 6 DOF: bad input, before anything is written.
    let text = aircraft_text();
    let cut = text.find("[tail]").expect("the preset has a tail");
    let bare = dir.join("no_tail.toml");
    std::fs::write(&bare, &text[..cut]).expect("written");
    let _ = std::fs::remove_dir_all(out);
    assert_bad_input(
        &trim_args(bare.to_str().expect("path")),
        &["no_tail.toml", "[tail]"],
    );
    assert!(!dir_out.exists(), "nothing is written for bad input");
}
