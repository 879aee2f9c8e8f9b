//! The 6-DOF model: the rigid body against mechanics (torque-free motion, the intermediate-axis instability,
//! free fall), the gear at rest against the static split of the weight, the rotor's teeter against its flap
//! balance and the gyroscopic lag of theory, the 3-DOF limit, and whole takeoffs.

mod common;

use common::{aircraft_text, assert_bad_input, scratch, simulate, write_study};
use gyrolab::model::rigid_body::{BodySpec, Inertia};
use gyrolab::model::vector::Attitude;
use gyrolab::sim::state::{ATTITUDE, RATES, VZ, Z};
use gyrolab::sim::{Dynamics, FlightSetup, Simulator, SixDof};
use gyrolab::study::{Model, Study};
use std::path::Path;
use std::sync::Arc;

fn study(name: &str, model: Model) -> Study {
    let mut s =
        gyrolab::load_study(Path::new(&format!("presets/{name}.toml"))).expect("preset loads");
    s.set_dynamics(model)
        .expect("the aircraft has its 6-DOF tables");
    s
}

fn six_dof(s: &Study) -> Arc<SixDof> {
    match &s.setup.dynamics {
        Dynamics::SixDof(m) => m.clone(),
        Dynamics::ThreeDof => panic!("a 6-DOF study"),
    }
}

fn body(ixx: f64, iyy: f64, izz: f64, ixz: f64) -> Inertia {
    Inertia::new(&BodySpec {
        ixx_kgm2: ixx,
        iyy_kgm2: iyy,
        izz_kgm2: izz,
        ixz_kgm2: ixz,
        cg_from_hub_m: [0.0, 0.0],
        propeller_inertia_kgm2: 0.0,
        propeller_turning: 1.0,
    })
    .expect("a body's inertia")
}

/// Euler's equations and the quaternion's kinematics by RK4: (attitude, rates) after `steps` of `dt`.
fn spin(inertia: &Inertia, omega0: [f64; 3], dt: f64, steps: usize) -> Vec<(Attitude, [f64; 3])> {
    let rate = |q: &[f64; 4], w: &[f64; 3]| {
        let a = inertia.angular_acceleration(*w, [0.0; 3], [0.0; 3]);
        (Attitude(*q).rate(*w), a)
    };
    let (mut q, mut w) = (Attitude::<f64>::level().0, omega0);
    let mut out = vec![(Attitude(q), w)];
    for _ in 0..steps {
        let step = |q: &[f64; 4], w: &[f64; 3], dq: &[f64; 4], dw: &[f64; 3], h: f64| {
            (
                std::array::from_fn::<f64, 4, _>(|i| q[i] + h * dq[i]),
                std::array::from_fn::<f64, 3, _>(|i| w[i] + h * dw[i]),
            )
        };
        let k1 = rate(&q, &w);
        let (q2, w2) = step(&q, &w, &k1.0, &k1.1, dt / 2.0);
        let k2 = rate(&q2, &w2);
        let (q3, w3) = step(&q, &w, &k2.0, &k2.1, dt / 2.0);
        let k3 = rate(&q3, &w3);
        let (q4, w4) = step(&q, &w, &k3.0, &k3.1, dt);
        let k4 = rate(&q4, &w4);
        q = std::array::from_fn(|i| {
            q[i] + dt / 6.0 * (k1.0[i] + 2.0 * k2.0[i] + 2.0 * k3.0[i] + k4.0[i])
        });
        w = std::array::from_fn(|i| {
            w[i] + dt / 6.0 * (k1.1[i] + 2.0 * k2.1[i] + 2.0 * k3.1[i] + k4.1[i])
        });
        q = Attitude(q).normalized().0;
        out.push((Attitude(q), w));
    }
    out
}

/// Torque-free motion of a body with a product of inertia: the angular momentum in the runway frame and the
/// kinetic energy stay what they were (RK4 at 1 ms over 20 s: to 1e-9 relative).
#[test]
fn torque_free_motion_conserves_angular_momentum_and_energy() {
    let inertia = body(200.0, 730.0, 640.0, -40.0);
    let motion = spin(&inertia, [0.7, -0.3, 1.1], 1e-3, 20_000);
    let momentum = |(q, w): &(Attitude, [f64; 3])| q.to_runway(inertia.apply(*w));
    let (h0, e0) = (momentum(&motion[0]), inertia.energy(motion[0].1));
    for m in &motion {
        let h = momentum(m);
        let drift =
            ((h[0] - h0[0]).powi(2) + (h[1] - h0[1]).powi(2) + (h[2] - h0[2]).powi(2)).sqrt();
        assert!(
            drift < 1e-9 * 1000.0,
            "angular momentum drifted by {drift:e}"
        );
        assert!((inertia.energy(m.1) / e0 - 1.0).abs() < 1e-9);
    }
    // The rates do move: the body tumbles (the check is not of a body at rest).
    let w_end = motion.last().unwrap().1;
    assert!((w_end[0] - 0.7).abs() > 0.01);
}

/// The tennis-racket theorem: a spin about the axis of the intermediate moment grows a small disturbance until the
/// body flips; about the smallest and the largest axes the disturbance stays small.
#[test]
fn spin_about_the_intermediate_axis_is_unstable() {
    let inertia = body(100.0, 300.0, 350.0, 0.0);
    let worst = |omega0: [f64; 3], axis: usize| {
        spin(&inertia, omega0, 1e-3, 30_000)
            .iter()
            .map(|(_, w)| {
                (0..3)
                    .filter(|&i| i != axis)
                    .map(|i| w[i].abs())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max)
    };
    let disturbance = 1e-3;
    let about_x = worst([2.0, disturbance, disturbance], 0);
    let about_y = worst([disturbance, 2.0, disturbance], 1);
    let about_z = worst([disturbance, disturbance, 2.0], 2);
    assert!(
        about_x < 10.0 * disturbance,
        "about the smallest axis: {about_x}"
    );
    assert!(
        about_z < 10.0 * disturbance,
        "about the largest axis: {about_z}"
    );
    assert!(
        about_y > 0.5,
        "about the intermediate axis the spin flips: {about_y}"
    );
}

/// Gravity alone: lifted clear of the runway with the aerodynamics off, the aircraft falls as a stone,
/// z(t) = z₀ − g t²/2, and keeps its attitude.
#[test]
fn gravity_alone_is_a_free_fall() {
    let s = study("classic", Model::SixDof);
    let setup = FlightSetup {
        aerodynamics: false,
        max_time_s: 1.0,
        target_distance_m: 1e6,
        after_target_s: None,
        ..s.setup.clone()
    };
    let procedure = s.procedure(&s.parameter_values());
    let sim = Simulator::new(&s.aircraft, &setup, &procedure, None);
    let aero = gyrolab::model::aero::BetFlight::new(&s.aircraft.rotor);
    let mut y0 = sim.initial_state(&aero);
    let z0 = 20.0;
    y0[Z] = z0;
    let mut aero = aero;
    let t = sim.run_from(&mut aero, y0, |_, _| {}).expect("falls");
    let g = gyrolab::model::atmosphere::GRAVITY;
    for p in &t.samples {
        let expected = z0 - 0.5 * g * p.t * p.t;
        assert!(
            (p.height() - expected).abs() < 1e-9,
            "t {}: z {} against {expected}",
            p.t,
            p.height()
        );
        assert!((p.state[VZ] + g * p.t).abs() < 1e-9);
        assert_eq!(p.state[ATTITUDE], 1.0);
        assert_eq!(p.state[RATES + 1], 0.0);
    }
}

/// At rest on the gear: dropped from a few centimetres with the nose up and a wing down, the aircraft settles
/// level on its three wheels with the loads the centre of gravity's position gives them: W a/(a + b) on the nose
/// wheel with a, b the centre of gravity's distances from the main axle and the nose wheel, the rest shared by the
/// mains (to 0.5 %). Every aircraft.
#[test]
fn at_rest_the_wheels_carry_the_static_split_of_the_weight() {
    for aircraft in ["g600", "cavalon", "bensen_b8m"] {
        let mut s = study("classic", Model::ThreeDof);
        s.aircraft =
            gyrolab::preset::load_aircraft(Path::new(&format!("presets/aircraft/{aircraft}.toml")))
                .expect("aircraft loads");
        s.set_dynamics(Model::SixDof).expect("6-DOF tables");
        let setup = FlightSetup {
            aerodynamics: false,
            max_time_s: 6.0,
            target_distance_m: 1e6,
            after_target_s: None,
            brakes_off_s: 100.0,
            ..s.setup.clone()
        };
        let procedure = s.procedure(&s.parameter_values());
        let sim = Simulator::new(&s.aircraft, &setup, &procedure, None);
        let mut aero = gyrolab::model::aero::BetFlight::new(&s.aircraft.rotor);
        let mut y0 = sim.initial_state(&aero);
        y0[Z] = 0.03;
        let tilted = Attitude::from_euler(0.02, 0.03, 0.0).0;
        y0[ATTITUDE..ATTITUDE + 4].copy_from_slice(&tilted);
        let t = sim.run_from(&mut aero, y0, |_, _| {}).expect("settles");
        let last = t.samples.last().unwrap();
        let spec = s.aircraft.body.unwrap();
        let wheels = s.aircraft.gear.wheels.unwrap();
        let a = spec.cg_from_hub_m[0] - wheels.main_from_hub_m[0];
        let b = wheels.nose_from_hub_m - spec.cg_from_hub_m[0];
        let w = s.aircraft.weight();
        let expected = [
            w * a / (a + b),
            0.5 * w * b / (a + b),
            0.5 * w * b / (a + b),
            0.0,
        ];
        let loads = last.body.wheel_loads;
        for (i, (got, want)) in loads.iter().zip(expected).enumerate() {
            assert!(
                (got - want).abs() <= 5e-3 * w,
                "{aircraft}: contact {i} carries {got:.1} N against {want:.1} N"
            );
        }
        assert!(
            last.body.euler.iter().all(|a| a.abs() < 1e-3),
            "{aircraft} sits level"
        );
    }
}

/// The teeter as a state relaxes to the 3-DOF model's quasi-steady flap solution (where the first-harmonic flap
/// moment vanishes), and in axial flight a pitch rate q tilts the disc forward against the shaft by Padfield's
/// first-order lag Δa₁ = −16 q / (γ Ω) (Padfield, *Helicopter Flight Dynamics*, 2nd ed., §3.2.1), with the Lock
/// number γ of the same blade over its lifting span, from the root cut-out to the tip-loss edge (∫ r³ dr over
/// it). The lag is linear in q (to 5 % at 0.1 rad/s) and within 3 % of the closed form's when γ takes the lift
/// slope each station has at its own angle of attack and Reynolds number, r³-weighted: 11.3/rad, for the NACA
/// 8-H-12's XFOIL polars are that steep between −2° and 2°, where the blade works here (with the 0–6° secant,
/// 8.35/rad, the closed form lags 35 % more). The rate's own motion of the blade elements tilts the disc
/// sideways by −q / Ω (to 15 %).
#[test]
fn the_teeter_settles_on_the_flap_balance_and_lags_a_pitch_rate() {
    use gyrolab::model::rotor::RotorCondition;
    use gyrolab::model::rotor::teeter::TeeterCondition;
    let s = study("classic", Model::SixDof);
    let rotor = &s.aircraft.rotor;
    let spec = &rotor.spec;
    let omega = 380.0 * std::f64::consts::PI / 30.0;
    for (u, w) in [(25.0, -2.0), (0.0, -8.0)] {
        let quasi = RotorCondition {
            omega,
            collective: 3f64.to_radians(),
            shaft_tilt: 0.0,
            velocity: [u, w],
            height: 50.0,
        };
        let (steady, inflow) = rotor.steady(&quasi);
        let settle = |rates: [f64; 2]| {
            let mut teeter = [0.0, 0.0];
            for _ in 0..20_000 {
                let c = TeeterCondition {
                    omega,
                    collective: quasi.collective,
                    velocity: [u, 0.0, w],
                    rates,
                    height: 50.0,
                    teeter,
                    stop: 0.5,
                };
                let r = rotor.teeter_loads(&c, inflow).teeter_rate;
                teeter = [teeter[0] + 1e-3 * r[0], teeter[1] + 1e-3 * r[1]];
            }
            teeter
        };
        let level = settle([0.0, 0.0]);
        assert!(
            (level[0] - steady.flap_a1).abs() < 1e-5,
            "{} against {}",
            level[0],
            steady.flap_a1
        );
        assert!(
            (level[1] - steady.flap_b1).abs() < 1e-5,
            "{} against {}",
            level[1],
            steady.flap_b1
        );
        if u != 0.0 {
            continue;
        }
        // Nose up at 0.1 rad/s: about the shaft frame's -y axis.
        let q = 0.1;
        let lag = settle([0.0, -q])[0] - level[0];
        let half = settle([0.0, -0.5 * q])[0] - level[0];
        assert!(
            (lag / half - 2.0).abs() < 0.1,
            "linear in the rate: {lag} against twice {half}"
        );
        let re = s.aircraft.air.density * 0.75 * spec.radius_m * omega * spec.chord_m
            / s.aircraft.air.viscosity;
        // The section's secant lift slope over the angles the blade works at (0 to 6 degrees).
        let cl = |alpha: f64| rotor.airfoil.coefficients(alpha.to_radians(), re).cl;
        let slope = (cl(6.0) - cl(0.0)) / 6f64.to_radians();
        let span = spec.tip_loss_factor.powi(4) - (spec.root_cutout_m / spec.radius_m).powi(4);
        let lock = s.aircraft.air.density * slope * spec.chord_m * spec.radius_m.powi(4) * span
            / (0.5 * spec.inertia_kgm2);
        let theory = -16.0 * q / (lock * omega);
        eprintln!(
            "Δa₁ {lag:.5} rad against Padfield's {theory:.5} rad (γ {lock:.2}, a {slope:.2}/rad)"
        );
        // The same closed form with the lift slope each lifting station has at its own angle of attack and
        // Reynolds number, weighted as the damping weights it (r³).
        let map = rotor.disc_map(&quasi, &steady, 1, 60);
        let edge = spec.tip_loss_factor * spec.radius_m;
        let (mut weighted, mut weight) = (0.0, 0.0);
        for (&r, &alpha) in map.radii.iter().zip(&map.alpha) {
            if r <= edge {
                let re =
                    s.aircraft.air.density * r * omega * spec.chord_m / s.aircraft.air.viscosity;
                let cl = |a: f64| rotor.airfoil.coefficients(a, re).cl;
                let h = 0.25f64.to_radians();
                weighted += r.powi(3) * (cl(alpha + h) - cl(alpha - h)) / (2.0 * h);
                weight += r.powi(3);
            }
        }
        let local = weighted / weight;
        let theory_local = theory * slope / local;
        eprintln!(
            "with the local slopes (a {local:.2}/rad, α {:.2}°–{:.2}°): {theory_local:.5} rad",
            map.alpha
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min)
                .to_degrees(),
            map.alpha
                .iter()
                .copied()
                .fold(f64::NEG_INFINITY, f64::max)
                .to_degrees()
        );
        assert!(
            (lag / theory_local - 1.0).abs() < 0.03,
            "{lag} against {theory_local}"
        );
        // The rate moves the elements as a cyclic pitch of q / Ω would: the disc tilts to the left by that
        // much (Padfield's β1s = −q̄ for a teetering rotor), 90° ahead of the lag.
        let side = settle([0.0, -q])[1] - level[1];
        let cross = -q / omega;
        eprintln!("Δb₁ {side:.5} rad against −q/Ω {cross:.5} rad");
        assert!((side / cross - 1.0).abs() < 0.15, "{side} against {cross}");
    }
}

/// The 3-DOF limit: 6 DOF with its attitude locked level, no tail and a pilot without delay at 50 rad/s flies the
/// classic start as the 3-DOF model does. What still differs: the teeter's lag behind its flap balance (the
/// 3-DOF model solves the balance), the stick's 20 ms lag, and the hub's height over the compressed gear (the
/// 3-DOF model measures the hub from the uncompressed wheels): H(200 m) within 2 cm and the ground run within
/// 1 m.
#[test]
fn six_dof_with_a_locked_attitude_flies_the_three_dof_flight() {
    let three = study("classic", Model::ThreeDof);
    let mut six = study("classic", Model::SixDof);
    let mut model = (*six_dof(&six)).clone();
    model.locked = true;
    model.surfaces.clear();
    model.pilot.delay_s = 0.0;
    model.pilot.bandwidth_rad_s = 50.0;
    six.setup.dynamics = Dynamics::SixDof(Arc::new(model));
    six.setup.time_step_s = three.setup.time_step_s / 5.0;
    let a = three
        .evaluate(&three.parameter_values())
        .expect("3 DOF flies");
    let b = six.evaluate(&six.parameter_values()).expect("6 DOF flies");
    let (la, lb) = (a.trajectory.liftoff.unwrap(), b.trajectory.liftoff.unwrap());
    eprintln!(
        "3 DOF: H {:.4} m, ground run {:.2} m; locked 6 DOF: H {:.4} m, ground run {:.2} m",
        a.objective_m, la.x, b.objective_m, lb.x
    );
    assert!((a.objective_m - b.objective_m).abs() < 0.02);
    assert!((la.x - lb.x).abs() < 1.0);
}

/// The classic takeoff in 6 DOF: the stick back spins the rotor up, the nose wheel comes up before the mains
/// leave, the aircraft lifts off nose up and climbs through X; in calm air the pilot holds it within 3 m of the
/// centre line and 15° of bank against the propeller's torque.
#[test]
fn the_classic_takeoff_in_six_dof_lifts_the_nose_wheel_first() {
    let s = study("classic", Model::SixDof);
    let e = s.evaluate(&s.parameter_values()).expect("flies");
    let t = &e.trajectory;
    let liftoff = t.liftoff.expect("lifts off");
    let nose = t
        .nose_wheel_liftoff_time()
        .expect("the nose wheel comes up");
    eprintln!(
        "6 DOF classic: H {:.3} m, nose wheel up {nose:.2} s, liftoff {:.2} s at {:.1} m, pitch {:.1} deg",
        e.objective_m,
        liftoff.t,
        liftoff.x,
        t.pitch_at_liftoff().unwrap().to_degrees()
    );
    assert!(nose < liftoff.t);
    assert!(t.pitch_at_liftoff().unwrap() > 0.0);
    assert!(e.objective_m > 0.0);
    eprintln!(
        "lateral {:.3} m, bank {:.2} deg, heading {:.2} deg",
        t.max_abs(|p| p.lateral()),
        t.max_abs(|p| p.body.euler[0]).to_degrees(),
        t.max_abs(|p| p.body.euler[2]).to_degrees()
    );
    assert!(t.max_abs(|p| p.lateral()) < 3.0);
    assert!(t.max_abs(|p| p.body.euler[0]).to_degrees() < 15.0);
}

/// The flow fidelity flies 6 DOF: the classic start on a coarse grid (6 cells per radius, the multi-fidelity
/// tests' grid: some 15 s a flight on two cores), the disc at the aircraft's attitude and teeter, the box following
/// the hub, the airframe's solids pitched and rolled with it. The flight is the BET flight's in kind (the nose wheel
/// first, nose up at liftoff, on the centre line), and the flow changes it as it changes the 3-DOF flight: its
/// lower induced velocity near the ground lengthens the ground run by the same share in both models (3.1 % in
/// 6 DOF, 2.3 % in 3 DOF: within 1.5 % of each other).
#[test]
fn the_flow_flies_the_six_dof_takeoff() {
    use gyrolab::study::{Fidelity, FlightId};
    use std::sync::atomic::AtomicBool;
    let go = AtomicBool::new(false);
    let fly = |model: Model, fidelity: Fidelity| {
        let mut s = study("classic", model);
        s.flow.cells_per_radius = 6;
        s.fly(
            FlightId::SIMULATION,
            &s.parameter_values(),
            fidelity,
            &mut |_: &gyrolab::study::RunEvent| {},
            &go,
        )
        .expect("flies")
    };
    let (bet, cfd) = (
        fly(Model::SixDof, Fidelity::Bet),
        fly(Model::SixDof, Fidelity::Cfd),
    );
    let (tb, tc) = (&bet.trajectory, &cfd.trajectory);
    let (lb, lc) = (
        tb.liftoff.expect("lifts off"),
        tc.liftoff.expect("lifts off"),
    );
    let nose = tc
        .nose_wheel_liftoff_time()
        .expect("the nose wheel comes up");
    let (pb, pc) = (
        tb.pitch_at_liftoff().unwrap().to_degrees(),
        tc.pitch_at_liftoff().unwrap().to_degrees(),
    );
    eprintln!(
        "6 DOF in the flow: H {:.3} m (BET {:.3}), nose wheel {nose:.2} s, liftoff {:.2} s at {:.1} m (BET {:.2} \
         s at {:.1} m), pitch {pc:.2} deg (BET {pb:.2}), lateral {:.2} m, bank {:.2} deg",
        cfd.objective_m,
        bet.objective_m,
        lc.t,
        lc.x,
        lb.t,
        lb.x,
        tc.max_abs(|p| p.lateral()),
        tc.max_abs(|p| p.body.euler[0]).to_degrees(),
    );
    assert!(tc.target.is_some());
    assert!(nose < lc.t);
    assert!((pc - pb).abs() < 1.0);
    assert!((cfd.objective_m - bet.objective_m).abs() < 2.0);
    assert!(tc.max_abs(|p| p.lateral()) < 3.0);
    assert!(tc.max_abs(|p| p.body.euler[0]).to_degrees() < 15.0);
    let three = (
        fly(Model::ThreeDof, Fidelity::Bet),
        fly(Model::ThreeDof, Fidelity::Cfd),
    );
    let ratio = |b: &gyrolab::study::Evaluation, c: &gyrolab::study::Evaluation| {
        c.trajectory.liftoff.unwrap().x / b.trajectory.liftoff.unwrap().x
    };
    let (six, three) = (ratio(&bet, &cfd), ratio(&three.0, &three.1));
    eprintln!("ground run in the flow over the BET's: 6 DOF {six:.4}, 3 DOF {three:.4}");
    assert!((six / three - 1.0).abs() < 0.015);
}

/// The gradient the optimizer flies in dual numbers is the 6-DOF flight's own: against central differences of
/// H(X) at the classic's start (step 1e-4 in each parameter: truncation about 1e-8 m, the flight's round-off
/// noise about 1e-12 m over it), to 1e-4 relative.
#[test]
fn the_six_dof_gradient_is_the_flights_own() {
    let s = study("classic", Model::SixDof);
    let x = s.parameter_values();
    let value = s.value_and_gradient(&x, None).expect("flies");
    let gradient = &value.gradient.expect("a gradient")[0];
    let h = 1e-4;
    for i in 0..x.len() {
        let at = |d: f64| {
            let mut p = x.clone();
            p[i] += d;
            s.value(&p, gyrolab::study::Fidelity::Bet, None)
                .unwrap()
                .objective
        };
        let fd = (at(h) - at(-h)) / (2.0 * h);
        eprintln!("∂H/∂x{i}: dual {:.6e}, differences {fd:.6e}", gradient[i]);
        assert!(
            (gradient[i] - fd).abs() <= 1e-4 * fd.abs().max(1e-3),
            "parameter {i}"
        );
    }
}

/// A crosswind of 5 m/s from either side: the pilot model keeps the takeoff within 3 m of the centre line and
/// 15° of bank up to X, and in the climb beyond it crabs into the wind (the nose to the side the wind comes
/// from; on the ground the fin weathercocks it there too, and the wheels roll it upwind).
#[test]
fn a_crosswind_takeoff_stays_on_the_centre_line() {
    for crosswind in [5.0, -5.0] {
        let mut s = study("classic", Model::SixDof);
        s.set_conditions(&[("crosswind_mps".into(), crosswind.to_string())])
            .expect("a crosswind");
        let e = s.evaluate(&s.parameter_values()).expect("flies");
        let to_x: Vec<_> = e
            .trajectory
            .samples
            .iter()
            .filter(|p| p.distance() <= s.setup.target_distance_m)
            .collect();
        let lateral = to_x.iter().map(|p| p.lateral().abs()).fold(0.0, f64::max);
        let bank = to_x
            .iter()
            .map(|p| p.body.euler[0].abs())
            .fold(0.0, f64::max)
            .to_degrees();
        let heading = e.trajectory.samples.last().unwrap().body.euler[2].to_degrees();
        eprintln!(
            "crosswind {crosswind} m/s: lateral {lateral:.2} m, bank {bank:.1} deg to X; heading in the climb \
             {heading:.1} deg"
        );
        assert!(lateral < 3.0 && bank < 15.0);
        // From the right (positive) the nose turns right (positive yaw).
        assert!(heading * crosswind > 0.0);
    }
}

/// `3dof` is the paper's model as it was: H(X) of both presets' starts bit for bit the numbers the 3-DOF
/// solver gave before the 6-DOF model came (tests/flight.rs holds them to a micrometre, and the optima).
#[test]
fn three_dof_flies_the_papers_numbers_bit_for_bit() {
    for (name, before) in [
        ("classic", 0.5045311080738119),
        ("jump", 2.9066360057313503),
    ] {
        let s = study(name, Model::ThreeDof);
        let h = s
            .evaluate(&s.parameter_values())
            .expect("flies")
            .objective_m;
        eprintln!("{name}: {h:?}");
        assert_eq!(
            h.to_bits(),
            f64::to_bits(before),
            "{name}: {h:?} against {before:?}"
        );
    }
}

/// Bad values in the 6-DOF tables are bad input that names the file, the line and the key; an aircraft without
/// them flown in 6 DOF says which table it lacks; the flow fidelity in 6 DOF says it flies 3 DOF so far.
#[test]
fn bad_six_dof_tables_name_the_file_the_line_and_the_key() {
    let dir = scratch("six-dof-tables");
    let out = dir.join("out");
    let cases: [(&str, String, &str, &[&str]); 6] = [
        (
            "a model that is none",
            aircraft_text(),
            "\n[dynamics]\nmodel = \"7dof\"\n",
            &["study.toml:", "dynamics"],
        ),
        (
            "a pilot's delay below zero",
            aircraft_text(),
            "\n[dynamics]\nmodel = \"6dof\"\n[dynamics.pilot]\ndelay_s = -1\n",
            &["study.toml:", "dynamics.pilot.delay_s"],
        ),
        (
            "an inertia below zero",
            aircraft_text().replace("ixx_kgm2 = 200.0", "ixx_kgm2 = -200.0"),
            "",
            &["aircraft.toml:", "body.ixx_kgm2"],
        ),
        (
            "no body, flown in 6 DOF",
            aircraft_text().replace("[body]", "[unused]"),
            "\n[dynamics]\nmodel = \"6dof\"\n",
            &["aircraft.toml:", "unused"],
        ),
        (
            "a nose wheel behind the mains",
            aircraft_text().replace("nose_from_hub_m = 1.65", "nose_from_hub_m = -1.0"),
            "",
            &["aircraft.toml:", "gear.wheels.nose_from_hub_m"],
        ),
        (
            "a tail without surfaces",
            aircraft_text().replace("surfaces = [", "surfaces = [] \nunused = ["),
            "",
            &["aircraft.toml:", "tail"],
        ),
    ];
    for (what, aircraft, dynamics, needles) in cases {
        let study = write_study(&dir, &aircraft, |s| s + dynamics);
        eprintln!("{what}");
        assert_bad_input(&simulate(&study, &out, &[]), needles);
    }
    // Without the 6-DOF tables the aircraft still flies 3 DOF; in 6 DOF, the default, the message names what it
    // lacks and the way out.
    let bare = aircraft_text();
    let bare = &bare[..bare.find("# Mass properties for the 6-DOF model").unwrap()];
    let study = write_study(&dir, bare, |s| s);
    assert_eq!(
        simulate(&study, &out, &["--dynamics", "3dof"])
            .status
            .code(),
        Some(0)
    );
    for args in [&[][..], &["--dynamics", "6dof"][..]] {
        assert_bad_input(
            &simulate(&study, &out, args),
            &["study.toml", "[body]", "--dynamics 3dof"],
        );
    }
}

/// The wind across the runway beyond the steady crosswind: a side gust and the turbulence's lateral component
/// move the 6-DOF aircraft off the path it flies in calm air (a 4 m/s gust from the right at liftoff by 0.42 m,
/// W₂₀ = 6 m/s turbulence by 0.46 m, which the pilot takes back: far above round-off), and leave the 3-DOF flight, which stays in the runway's vertical plane, as it was to the bit.
#[test]
fn a_side_gust_and_lateral_turbulence_fly_in_six_dof_only() {
    let fly = |model, conditions: &[(&str, &str)]| {
        let mut s = study("classic", model);
        let set: Vec<(String, String)> = conditions
            .iter()
            .map(|(k, v)| (k.to_string(), v.to_string()))
            .collect();
        s.set_conditions(&set).expect("conditions");
        s.evaluate(&s.parameter_values()).expect("flies")
    };
    // The largest distance between two flights' tracks, sample by sample (the same step grid) [m].
    let apart = |a: &gyrolab::study::Evaluation, b: &gyrolab::study::Evaluation| {
        a.trajectory
            .samples
            .iter()
            .zip(&b.trajectory.samples)
            .map(|(p, q)| (p.lateral() - q.lateral()).abs())
            .fold(0.0, f64::max)
    };
    let gust = [
        ("gust.crosswind_mps", "4"),
        ("gust.onset_m", "140"),
        ("gust.length_m", "40"),
    ];
    let calm = fly(Model::SixDof, &[]);
    let gusty = fly(Model::SixDof, &gust);
    let turbulent = fly(Model::SixDof, &[("turbulence.w20_mps", "6")]);
    let (by_gust, by_turbulence) = (apart(&calm, &gusty), apart(&calm, &turbulent));
    eprintln!(
        "6 DOF: the side gust moves the track by {by_gust:.2} m, the turbulence by {by_turbulence:.2} m"
    );
    assert!(by_gust > 0.2 && by_turbulence > 0.2);
    let (calm, gusty) = (fly(Model::ThreeDof, &[]), fly(Model::ThreeDof, &gust));
    assert_eq!(calm.objective_m.to_bits(), gusty.objective_m.to_bits());
    assert_eq!(apart(&calm, &gusty), 0.0);
}
