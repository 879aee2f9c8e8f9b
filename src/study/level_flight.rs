//! Steady level flight of the 6-DOF aircraft, hands off the pilot: at each airspeed the attitude, the head's
//! tilt (the stick), the pedal, the propeller pitch, the rotor speed, its inflow and its teeter for which every
//! rate of the rigid body and of the rotor vanishes, flying straight with the ball centred (no sideslip: the
//! bank carries the rotor's side force, as a pilot flies it). The operating point [`super::modes`] linearizes
//! about.
//!
//! The aircraft flies out of ground effect in still air; the pilot model is not flown (its states are the
//! stick's positions, held), so the trim is the airframe's own.

use super::trim::TrimPoint;
use crate::control::{Form, Procedure, Schedule, Takeoff};
use crate::error::{Error, Result};
use crate::model::Aircraft;
use crate::model::aero::BetFlight;
use crate::model::runway::Runway;
use crate::model::vector::Attitude;
use crate::model::wind::Wind;
use crate::sim::state::{ATTITUDE, INFLOW, OMEGA, RATES, STICK, TEETER, VX, VY, VZ, Z};
use crate::sim::{Dynamics, FlightSetup, Simulator, SixDof, State, state};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Height of the trimmed flight: out of ground effect [m].
const HEIGHT_M: f64 = 1000.0;
/// The rates that vanish in trim (state indices): the centre of gravity's acceleration, the body's angular
/// acceleration, the rotor speed's, the inflow's and the teeter's rates (and, the eleventh equation, the
/// sideslip).
const BALANCED: [usize; 10] = [
    VX,
    VY,
    VZ,
    RATES,
    RATES + 1,
    RATES + 2,
    OMEGA,
    INFLOW,
    TEETER,
    TEETER + 1,
];

/// One trimmed 6-DOF flight condition.
#[derive(Debug, Clone)]
pub struct LevelFlight {
    pub airspeed_mps: f64,
    /// The state of the trimmed flight (the pilot's delay and integral states at zero).
    pub state: State,
    /// The propeller's blade pitch [rad].
    pub prop_pitch: f64,
}

impl LevelFlight {
    pub fn pitch_deg(&self) -> f64 {
        self.unknowns()[0].to_degrees()
    }
    /// Bank, right wing down positive [deg].
    pub fn bank_deg(&self) -> f64 {
        self.unknowns()[1].to_degrees()
    }
    pub fn rotor_rpm(&self) -> f64 {
        self.state[OMEGA] * 30.0 / PI
    }
    /// Longitudinal (back) and lateral (right) teeter [deg].
    pub fn teeter_deg(&self) -> [f64; 2] {
        [self.state[TEETER], self.state[TEETER + 1]].map(f64::to_degrees)
    }
    /// The head's tilt back and right [deg] and the pedal (−1 … 1), as the stick holds them.
    pub fn stick(&self) -> [f64; 3] {
        [
            self.state[STICK].to_degrees(),
            self.state[STICK + 1].to_degrees(),
            self.state[STICK + 2],
        ]
    }
    pub fn prop_pitch_deg(&self) -> f64 {
        self.prop_pitch.to_degrees()
    }

    fn unknowns(&self) -> [f64; 11] {
        let s = &self.state;
        let [roll, pitch, yaw] = Attitude(attitude(s)).euler();
        [
            pitch,
            roll,
            yaw,
            s[OMEGA],
            s[INFLOW],
            s[TEETER],
            s[TEETER + 1],
            s[STICK],
            s[STICK + 1],
            s[STICK + 2],
            self.prop_pitch,
        ]
    }
}

fn attitude(s: &State) -> [f64; 4] {
    [0, 1, 2, 3].map(|i| s[ATTITUDE + i])
}

/// The 6-DOF model flying hands off at one airspeed, out of ground effect in still air.
pub struct HandsOff<'a> {
    aircraft: &'a Aircraft,
    setup: FlightSetup,
    pub airspeed_mps: f64,
}

impl<'a> HandsOff<'a> {
    pub fn new(aircraft: &'a Aircraft, model: SixDof, airspeed_mps: f64) -> HandsOff<'a> {
        let setup = FlightSetup {
            initial_rotor_rpm: 0.0,
            prerotator_off_s: 0.0,
            brakes_off_s: 0.0,
            target_distance_m: f64::INFINITY,
            time_step_s: 0.01,
            max_time_s: 1.0,
            after_target_s: None,
            aerodynamics: true,
            wind: Arc::new(Wind::calm()),
            runway: Runway::default(),
            dynamics: Dynamics::SixDof(Arc::new(model)),
        };
        HandsOff {
            aircraft,
            setup,
            airspeed_mps,
        }
    }

    /// The state's rates with the propeller at `prop_pitch` [rad] and the collective at the aircraft's flight
    /// collective. The stick is where the state has it: the rates of the pilot model's entries (which the
    /// procedure's φ_R = 0 would drive) are not the hands-off flight's, and its callers leave them out.
    pub fn rates(&self, s: &State, prop_pitch: f64) -> State {
        let procedure = Procedure {
            form: Form::Paper(Takeoff::Classic),
            values: vec![1.0, 0.0, self.aircraft.flight_collective_deg],
            prop_pitch: Schedule::constant(prop_pitch.to_degrees()),
        };
        let sim = Simulator::new(self.aircraft, &self.setup, &procedure, None);
        sim.derivative(&BetFlight::new(&self.aircraft.rotor), 0.0, s)
            .0
    }

    /// The state of the unknowns `u`: pitch, bank and heading, rotor speed, inflow, the two teeter angles, head
    /// pitch and roll, pedal, and the propeller's pitch (not a state: the rates take it).
    /// The flight is along the runway, level.
    fn state_of(&self, u: &[f64; 11]) -> State {
        let mut s = [0.0; state::LEN];
        s[Z] = HEIGHT_M;
        s[ATTITUDE..ATTITUDE + 4].copy_from_slice(&Attitude::from_euler(u[1], u[0], u[2]).0);
        s[VX] = self.airspeed_mps;
        (s[OMEGA], s[INFLOW], s[TEETER], s[TEETER + 1]) = (u[3], u[4], u[5], u[6]);
        (s[STICK], s[STICK + 1], s[STICK + 2]) = (u[7], u[8], u[9]);
        s
    }

    /// The balanced rates at `u`, each scaled to a size of one where it matters: accelerations in g, angular
    /// accelerations in rad/s², the rotor's in its own rate per second.
    fn residual(&self, u: &[f64; 11]) -> [f64; 11] {
        let s = self.state_of(u);
        let d = self.rates(&s, u[10]);
        let scale = [9.81, 9.81, 9.81, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
        let sideslip = Attitude(attitude(&s)).to_body([s[VX], s[VY], s[VZ]])[1] / self.airspeed_mps;
        std::array::from_fn(|i| {
            if i < BALANCED.len() {
                d[BALANCED[i]] / scale[i]
            } else {
                sideslip
            }
        })
    }

    /// Newton's method from `guess`, damped so that no step turns an angle by more than 0.1 rad or the rotor
    /// speed by more than a fifth, and backtracking where a step would not lower the residual.
    fn solve(&self, guess: [f64; 11]) -> Result<LevelFlight> {
        let mut u = guess;
        let mut worst = f64::INFINITY;
        for _ in 0..60 {
            let r = self.residual(&u);
            worst = r.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            if !worst.is_finite() {
                break;
            }
            if worst < 1e-10 {
                return Ok(LevelFlight {
                    airspeed_mps: self.airspeed_mps,
                    state: self.state_of(&u),
                    prop_pitch: u[10],
                });
            }
            let steps = [
                1e-6,
                1e-6,
                1e-6,
                1e-5 * u[3],
                1e-5,
                1e-6,
                1e-6,
                1e-6,
                1e-6,
                1e-5,
                1e-6,
            ];
            let mut jacobian = DMatrix::zeros(11, 11);
            for (j, h) in steps.iter().enumerate() {
                let mut up = u;
                up[j] += h;
                let rp = self.residual(&up);
                for i in 0..11 {
                    jacobian[(i, j)] = (rp[i] - r[i]) / h;
                }
            }
            let Some(step) = jacobian.lu().solve(&DVector::from_row_slice(&r)) else {
                break;
            };
            let turn = [0, 1, 2, 5, 6, 7, 8, 10]
                .iter()
                .fold(0.0f64, |a, &i| a.max(step[i].abs()));
            let mut damping = 1.0f64
                .min(0.1 / turn.max(1e-300))
                .min(0.2 * u[3] / step[3].abs().max(1e-300));
            // Backtracking: the step is halved until the residual falls (at most ten times).
            let size = |r: &[f64; 11]| r.iter().map(|x| x * x).sum::<f64>();
            let now = size(&r);
            let mut next = u;
            for _ in 0..10 {
                next = std::array::from_fn(|i| u[i] - damping * step[i]);
                if size(&self.residual(&next)) < now {
                    break;
                }
                damping *= 0.5;
            }
            u = next;
        }
        let power = self
            .aircraft
            .propeller
            .loads(u[10], self.airspeed_mps)
            .shaft_power;
        let full = self.aircraft.propeller.engine_power_kw();
        if power >= 0.999e3 * full {
            return Err(Error::run(format!(
                "no level flight at {} m/s: the engine's full {full} kW does not hold it",
                self.airspeed_mps
            )));
        }
        let r = self.residual(&u);
        let k = (0..r.len())
            .max_by(|&i, &j| r[i].abs().total_cmp(&r[j].abs()))
            .unwrap_or(0);
        let balance = BALANCED.get(k).map_or("sideslip", |&i| state::NAMES[i]);
        Err(Error::run(format!(
            "no hands-off level flight found at {} m/s (largest residual {worst:.2e}, in the {balance}'s balance; \
             the head or the pedal may be at its stop)",
            self.airspeed_mps
        )))
    }
}

/// The 6-DOF trim at `point`'s airspeed, started from the 3-DOF trim there (its rotor speed, its disc angle as
/// the head's tilt with the fuselage level, its propeller thrust) or from `previous`, a neighbouring 6-DOF trim.
pub fn level_flight(
    aircraft: &Aircraft,
    model: &SixDof,
    point: &TrimPoint,
    previous: Option<&LevelFlight>,
) -> Result<LevelFlight> {
    let hands_off = HandsOff::new(aircraft, model.clone(), point.airspeed_mps);
    let guess = match previous {
        Some(p) => p.unknowns(),
        None => [
            0.0,
            0.0,
            0.0,
            point.rotor_rpm * PI / 30.0,
            point.rotor.induced_velocity,
            point.rotor.flap_a1,
            point.rotor.flap_b1,
            point.disc_aoa_deg.to_radians(),
            0.0,
            0.0,
            prop_pitch_for(aircraft, point.prop_thrust_n, point.airspeed_mps),
        ],
    };
    hands_off.solve(guess)
}

/// The blade pitch at which the propeller gives `thrust` at `airspeed` [rad]: the first crossing of a scan
/// from −10° to 45° by degrees, refined by bisection, or the pitch of most thrust where it gives no more (its
/// thrust falls past the pitch where the engine's power runs out).
fn prop_pitch_for(aircraft: &Aircraft, thrust: f64, airspeed: f64) -> f64 {
    let at = |deg: f64| aircraft.propeller.loads(deg.to_radians(), airspeed).thrust;
    let scan: Vec<f64> = (-10..=45).map(f64::from).collect();
    let Some(w) = scan
        .windows(2)
        .find(|w| at(w[0]) < thrust && at(w[1]) >= thrust)
    else {
        let best = scan
            .iter()
            .copied()
            .max_by(|a, b| at(*a).total_cmp(&at(*b)))
            .unwrap_or(0.0);
        return best.to_radians();
    };
    let (mut lo, mut hi) = (w[0], w[1]);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if at(mid) < thrust {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (0.5 * (lo + hi)).to_radians()
}

/// The 6-DOF trim at each speed that trims in 3 DOF (`points`), each started from the last found; why not
/// where there is none. Raising `stop` ends it with an error before the next airspeed.
pub fn level_flight_sweep(
    aircraft: &Aircraft,
    model: &SixDof,
    points: &[std::result::Result<TrimPoint, String>],
    stop: &AtomicBool,
) -> Result<Vec<std::result::Result<LevelFlight, String>>> {
    let mut previous: Option<LevelFlight> = None;
    points
        .iter()
        .map(|p| {
            if stop.load(Ordering::Relaxed) {
                return Err(Error::run("the trim was stopped"));
            }
            let point = match p {
                Ok(point) => point,
                Err(why) => return Ok(Err(format!("no level flight in 3 DOF: {why}"))),
            };
            Ok(
                match level_flight(aircraft, model, point, previous.as_ref()) {
                    Ok(f) => {
                        previous = Some(f.clone());
                        Ok(f)
                    }
                    Err(e) => Err(e.to_string()),
                },
            )
        })
        .collect()
}
