//! Flight simulation: the equations of motion — the paper's 3-DOF force balance ([`point_mass`]) or the 6-DOF
//! rigid body ([`six_dof`]), each with the rotor speed and inflow as states — integrated by classical
//! Runge-Kutta at a fixed step. This file is the integrator: it knows the state vector's layout ([`state`]) and
//! the gear's contacts, not what the forces are.
//!
//! Everything that could make H(X) jump in the parameters is kept continuous: the gear is a spring and damper
//! (liftoff is the moment its force reaches zero, not a switch), friction fades smoothly through zero speed, the
//! step never changes, and the target crossing and liftoff are located inside a step by cubic Hermite
//! interpolation with the exact state derivatives at both ends.

mod contacts;
mod hands;
mod point_mass;
pub mod six_dof;
pub mod state;
mod trajectory;

pub use contacts::ContactState;
pub use six_dof::SixDof;
pub use trajectory::{BodySample, Crossing, Sample, Trajectory};

use crate::control::{Form, Procedure};
use crate::error::{Error, Result};
use crate::model::Aircraft;
use crate::model::aero::{Aerodynamics, StepEnd};
use crate::model::runway::Runway;
use crate::model::wind::Wind;
use crate::real::Real;
use state::{OMEGA, VX, VZ, X, Z};
use std::cell::Cell;
use std::f64::consts::PI;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// The state vector ([`state`] names its entries).
pub type State<T = f64> = [T; state::LEN];

/// The equations of motion a flight is integrated with (a study's `[dynamics] model`).
#[derive(Debug, Clone)]
pub enum Dynamics {
    /// The paper's force balance: a point mass in the runway's vertical plane, the fuselage level.
    ThreeDof,
    /// The rigid body with its gear, tail, teeter and pilot.
    SixDof(Arc<SixDof>),
}

impl Dynamics {
    /// How many of the state vector's entries move: the paper's six, or all of them.
    pub fn states(&self) -> usize {
        match self {
            Dynamics::ThreeDof => state::PAPER,
            Dynamics::SixDof(_) => state::LEN,
        }
    }
}

/// Most integration steps of a flight: a bound on a run's time (some 40 s of BET flight).
pub const MAX_STEPS: usize = 2_000_000;
/// Most samples a trajectory keeps: a longer flight keeps every k-th step, so that memory stays bounded.
pub const MAX_SAMPLES: usize = 100_000;

/// Rotor speed below which the rotor is taken as stopped and the run as failed [rpm].
const ROTOR_STOPPED_RPM: f64 = 30.0;

/// How the flight starts and what the run is for (from the study preset).
#[derive(Debug, Clone)]
pub struct FlightSetup {
    pub initial_rotor_rpm: f64,
    /// The pre-rotator drives the rotor until this time [s].
    pub prerotator_off_s: f64,
    /// The brakes hold the aircraft until this time [s].
    pub brakes_off_s: f64,
    pub target_distance_m: f64,
    pub time_step_s: f64,
    pub max_time_s: f64,
    /// How long to go on after the target crossing [s]; `None` stops at the crossing.
    pub after_target_s: Option<f64>,
    /// Aerodynamics off (rotor, propeller, drag): for energy checks.
    pub aerodynamics: bool,
    /// The wind over the runway (shared: a turbulence field is large), and the runway.
    pub wind: Arc<Wind>,
    pub runway: Runway,
    pub dynamics: Dynamics,
}

/// Integrates one aircraft flying one procedure; the rotor's loads come from an [`Aerodynamics`] backend.
pub struct Simulator<'a, T = f64> {
    pub aircraft: &'a Aircraft,
    pub setup: &'a FlightSetup,
    pub procedure: &'a Procedure<T>,
    /// When set, the flight ends with an error at the next step (a superseded preview, a stopped run).
    pub stop: Option<&'a AtomicBool>,
    /// When the engine failed at the height a trainer's scenario sets, in the flight being flown: a latch the
    /// integrator sets at the end of the step that reaches it, and keeps in the [`Flight`] between calls.
    engine_failed_at: Cell<Option<f64>>,
}

impl<'a, T> Simulator<'a, T> {
    pub fn new(
        aircraft: &'a Aircraft,
        setup: &'a FlightSetup,
        procedure: &'a Procedure<T>,
        stop: Option<&'a AtomicBool>,
    ) -> Simulator<'a, T> {
        Simulator {
            aircraft,
            setup,
            procedure,
            stop,
            engine_failed_at: Cell::new(None),
        }
    }

    /// When the engine failed by the trainer's height, so far.
    pub(crate) fn engine_failed_at(&self) -> Option<f64> {
        self.engine_failed_at.get()
    }

    /// The height at which the trainer's scenario fails the engine, for a flight from the cockpit.
    fn engine_failure_height(&self) -> Option<f64> {
        match (&self.procedure.form, &self.setup.dynamics) {
            (Form::Cockpit(_), Dynamics::SixDof(m)) => m.trainer.engine_failure_height_m,
            _ => None,
        }
    }
}

impl<T: Real> Simulator<'_, T> {
    pub fn initial_state(&self, aero: &impl Aerodynamics<T>) -> State<T> {
        match &self.setup.dynamics {
            Dynamics::ThreeDof => self.point_mass_initial_state(aero),
            Dynamics::SixDof(model) => self.six_dof_initial_state(model, aero),
        }
    }

    /// Where the flight is in state `s` at time `t`: what a backend that follows the flight (a flow) advances
    /// to after each step, and starts from.
    pub fn step_end(&self, t: f64, s: &State<T>) -> StepEnd<T> {
        match &self.setup.dynamics {
            Dynamics::ThreeDof => self.point_mass_step_end(t, s),
            Dynamics::SixDof(model) => self.six_dof_step_end(model, t, s),
        }
    }

    /// State derivative and the sample of everything at (t, s).
    pub fn derivative(
        &self,
        aero: &impl Aerodynamics<T>,
        t: T,
        s: &State<T>,
    ) -> (State<T>, Sample<T>) {
        match &self.setup.dynamics {
            Dynamics::ThreeDof => self.point_mass_derivative(aero, t, s),
            Dynamics::SixDof(model) => self.six_dof_derivative(model, aero, t, s),
        }
    }

    /// Times where the controls or the forcing have a kink or a jump, each with whether the parameters move it.
    fn kinks(&self) -> Vec<(T, bool)> {
        // From the cockpit the pilot's hands work the pre-rotator and brakes, not the setup's times.
        let setup = match (&self.procedure.form, &self.setup.dynamics) {
            (Form::Cockpit(_), Dynamics::SixDof(m)) => {
                m.trainer.engine_failure_s.into_iter().collect()
            }
            (Form::Cockpit(_), Dynamics::ThreeDof) => vec![],
            _ => vec![self.setup.prerotator_off_s, self.setup.brakes_off_s],
        };
        let mut times: Vec<(T, bool)> = self
            .procedure
            .ramp_ends()
            .into_iter()
            .map(|k| (k, true))
            .collect();
        times.extend(
            self.procedure
                .fixed_kinks()
                .into_iter()
                .chain(setup)
                .map(|k| (T::from(k), false)),
        );
        times.sort_by(|a, b| a.0.re().total_cmp(&b.0.re()));
        times
    }

    /// One classical Runge-Kutta step of length h from (t, y) with y' = f there.
    fn rk4_step(
        &self,
        aero: &impl Aerodynamics<T>,
        t: T,
        y: &State<T>,
        f: &State<T>,
        h: T,
    ) -> State<T> {
        let n = self.setup.dynamics.states();
        let k2 = self
            .derivative(aero, t + h * 0.5, &axpy(n, y, h * 0.5, f))
            .0;
        let k3 = self
            .derivative(aero, t + h * 0.5, &axpy(n, y, h * 0.5, &k2))
            .0;
        let k4 = self.derivative(aero, t + h, &axpy(n, y, h, &k3)).0;
        let mut y1 = *y;
        for i in 0..n {
            y1[i] += h / 6.0 * (f[i] + k2[i] * 2.0 + k3[i] * 2.0 + k4[i]);
        }
        y1
    }

    /// Flies the procedure from the setup's start until the target distance (and beyond, as the setup says) or
    /// the time limit, whichever comes first.
    pub fn run<A: Aerodynamics<T>>(&self, aero: &mut A) -> Result<Trajectory<T>> {
        let y0 = self.initial_state(aero);
        self.run_from(aero, y0, |_, _| {})
    }

    /// As `run` from the state `y0`, handing every sample to `observe` as it is computed (progress, live plots)
    /// with the aerodynamics as they are after its step.
    pub fn run_from<A: Aerodynamics<T>>(
        &self,
        aero: &mut A,
        y0: State<T>,
        mut observe: impl FnMut(&Sample<T>, &A),
    ) -> Result<Trajectory<T>> {
        let mut flight = self.start(aero, y0, &mut observe);
        self.fly(aero, &mut flight, None, observe)?;
        Ok(flight.into_trajectory())
    }

    /// A flight at its start in state `y0`, its first sample handed to `observe`.
    pub fn start<A: Aerodynamics<T>>(
        &self,
        aero: &mut A,
        y0: State<T>,
        mut observe: impl FnMut(&Sample<T>, &A),
    ) -> Flight<T> {
        let (f, sample) = self.derivative(aero, T::from(0.0), &y0);
        observe(&sample, aero);
        Flight {
            step: 0,
            y: y0,
            f,
            last: None,
            samples: vec![sample],
            liftoff: None,
            target: None,
            kinks_passed: 0,
            engine_failed_at: None,
            ended: false,
        }
    }

    /// Flies `flight` on until it ends (the target, the horizon after it, the time limit) or, given `pause`,
    /// until that comes first; every sample goes to `observe`.
    pub fn fly<A: Aerodynamics<T>>(
        &self,
        aero: &mut A,
        flight: &mut Flight<T>,
        pause: Option<Pause>,
        mut observe: impl FnMut(&Sample<T>, &A),
    ) -> Result<()> {
        let sc = self.setup;
        let dt = sc.time_step_s;
        let steps = (sc.max_time_s / dt).ceil() as usize;
        let every = steps.div_ceil(MAX_SAMPLES).max(1);
        let mut kinks = self
            .kinks()
            .into_iter()
            .skip(flight.kinks_passed)
            .peekable();
        let (mut y, mut f) = (flight.y, flight.f);
        let mut t = flight.step as f64 * dt;
        self.engine_failed_at.set(flight.engine_failed_at);
        let failure_height = self.engine_failure_height();
        for step in flight.step + 1..=steps {
            if flight.ended {
                break;
            }
            if self.stop.is_some_and(|s| s.load(Ordering::Relaxed)) {
                return Err(Error::run("the flight was stopped"));
            }
            let t1 = step as f64 * dt;
            // A kink of the forcing inside the step would cost RK4 its order and make H(X) wiggle as the kink
            // moves across the step grid: integrate up to the kink and on from it.
            let (mut ts, mut ys, mut fs) = (T::from(t), y, f);
            while let Some((k, moving)) = kinks.next_if(|k| k.0.re() < t1) {
                flight.kinks_passed += 1;
                if k.re() > ts.re() {
                    ys = self.rk4_step(aero, ts, &ys, &fs, k - ts);
                    ts = k;
                    fs = self.derivative(aero, ts, &ys).0;
                } else if moving && k.re() == ts.re() {
                    // A kink the parameters place on the step's start moves the step after it all the same: a
                    // substep of zero length (a value of zero, derivatives of the kink's) carries the derivatives,
                    // those on the side where the kink comes later. The plain flight takes it too, so that the
                    // two stay equal bit for bit.
                    ys = axpy(self.setup.dynamics.states(), &ys, k - ts, &fs);
                    ts = k;
                    fs = self.derivative(aero, ts, &ys).0;
                }
            }
            let mut y1 = self.rk4_step(aero, ts, &ys, &fs, -ts + t1);
            // The gear's force has a corner where the wheels leave the runway and a jump where they meet it:
            // a step across either would lose RK4's order there and make H(X) wiggle as the event moves along
            // the step grid. Such a step is flown again in two, to the event and on from it.
            if let Some(s) = self.contact_event(aero, (ts, &ys, &fs), (t1, &y1)) {
                let te = ts + s * (-ts + t1);
                let ym = self.rk4_step(aero, ts, &ys, &fs, te - ts);
                let fm = self.derivative(aero, te, &ym).0;
                y1 = self.rk4_step(aero, te, &ym, &fm, -te + t1);
            }
            if let Some(i) = y1.iter().position(|v| !v.is_finite()) {
                return Err(Error::run(format!(
                    "the simulation diverged at t = {t1:.3} s (state {} is not finite); reduce the \
                     time step (now {dt} s: simulation.time_step_s, in the flow flow_time_step_s)",
                    state::NAMES[i]
                )));
            }
            if y1[OMEGA].re() * 30.0 / PI < ROTOR_STOPPED_RPM {
                return Err(Error::run(format!(
                    "the rotor stopped at t = {t1:.2} s (below {ROTOR_STOPPED_RPM} rpm)"
                )));
            }
            // The trainer's engine failure at a height: from the end of the step that reaches it.
            if let Some(h) = failure_height
                && flight.engine_failed_at.is_none()
                && y1[Z].re() >= h
            {
                flight.engine_failed_at = Some(t1);
                self.engine_failed_at.set(Some(t1));
            }
            aero.after_step(&|| self.step_end(t1, &y1))
                .map_err(Error::run)?;
            let sample;
            let f0 = f;
            (f, sample) = self.derivative(aero, T::from(t1), &y1);
            let (start, end) = ((&y, &f0), (&y1, &f));
            if flight.liftoff.is_none() && y[Z].re() < 0.0 && y1[Z].re() >= 0.0 {
                // The wheels' height crosses zero upward: locate it with its rate.
                let s = crossing_fraction(y[Z], f0[Z], y1[Z], f[Z], dt, 0.0);
                flight.liftoff = Some(self.crossing(t, dt, start, end, s));
            }
            if flight.target.is_none() && y1[X].re() >= sc.target_distance_m {
                let s = crossing_fraction(y[X], f0[X], y1[X], f[X], dt, sc.target_distance_m);
                flight.target = Some(Crossing {
                    x: T::from(sc.target_distance_m),
                    ..self.crossing(t, dt, start, end, s)
                });
            }
            if step % every == 0 {
                flight.samples.push(sample);
                flight.last = None;
            } else {
                flight.last = Some(sample);
            }
            observe(&sample, aero);
            (t, y) = (t1, y1);
            (flight.step, flight.y, flight.f) = (step, y, f);
            if let Some(c) = flight.target {
                match sc.after_target_s {
                    None => flight.ended = true,
                    Some(extra) if t >= c.t.re() + extra => flight.ended = true,
                    _ => {}
                }
            }
            match pause {
                Some(Pause::AtTarget) if flight.target.is_some() => return Ok(()),
                Some(Pause::At(time)) if t >= time => return Ok(()),
                _ => {}
            }
        }
        flight.ended = true;
        Ok(())
    }
}

/// Where [`Simulator::fly`] is to stop before the flight's end.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pause {
    /// Once the target distance is crossed (at the step that crosses it).
    AtTarget,
    /// At the first step at or after this time [s].
    At(f64),
}

/// A flight under way: everything its next step starts from, and the samples so far. A flight in dual numbers
/// can go on in plain ones from here ([`Flight::values`]), bit for bit as the plain flight would: a gradient
/// need be carried only as far as something asks for it.
#[derive(Debug, Clone)]
pub struct Flight<T = f64> {
    /// The steps flown, the state after the last and its derivative.
    step: usize,
    y: State<T>,
    f: State<T>,
    /// The last step's sample, where the decimation did not keep it.
    last: Option<Sample<T>>,
    samples: Vec<Sample<T>>,
    liftoff: Option<Crossing<T>>,
    target: Option<Crossing<T>>,
    /// How many of the procedure's kinks are behind.
    kinks_passed: usize,
    /// When the engine failed at the trainer's height, if it has.
    engine_failed_at: Option<f64>,
    ended: bool,
}

impl<T: Real> Flight<T> {
    /// Whether it has ended (no step is left to fly).
    pub fn ended(&self) -> bool {
        self.ended
    }

    /// The samples so far.
    pub fn samples(&self) -> &[Sample<T>] {
        &self.samples
    }

    pub fn liftoff(&self) -> Option<Crossing<T>> {
        self.liftoff
    }

    pub fn target(&self) -> Option<Crossing<T>> {
        self.target
    }

    /// The flight from here on in plain numbers, with none of the samples so far.
    pub fn values(&self) -> Flight {
        let crossing = |c: Crossing<T>| Crossing {
            t: c.t.re(),
            x: c.x.re(),
            z: c.z.re(),
            airspeed: c.airspeed.re(),
        };
        Flight {
            step: self.step,
            y: self.y.map(Real::re),
            f: self.f.map(Real::re),
            last: None,
            samples: Vec::new(),
            liftoff: self.liftoff.map(crossing),
            target: self.target.map(crossing),
            kinks_passed: self.kinks_passed,
            engine_failed_at: self.engine_failed_at,
            ended: self.ended,
        }
    }

    /// The flown trajectory (the last step kept whatever the decimation).
    pub fn into_trajectory(mut self) -> Trajectory<T> {
        self.samples.extend(self.last);
        Trajectory {
            samples: self.samples,
            liftoff: self.liftoff,
            target: self.target,
        }
    }
}

impl<T: Real> Simulator<'_, T> {
    /// Where the flight is at fraction `s` of the step of length `dt` from (t, y) with derivative f to (y1, f1):
    /// position by cubic Hermite interpolation, velocity by linear interpolation, airspeed from it.
    fn crossing(
        &self,
        t: f64,
        dt: f64,
        (y, f): (&State<T>, &State<T>),
        (y1, f1): (&State<T>, &State<T>),
        s: T,
    ) -> Crossing<T> {
        let x = hermite(y[X], f[X], y1[X], f1[X], dt, s);
        let z = hermite(y[Z], f[Z], y1[Z], f1[Z], dt, s);
        let v = [y[VX] + s * (y1[VX] - y[VX]), y[VZ] + s * (y1[VZ] - y[VZ])];
        let height = z.max(T::from(0.0)) + self.aircraft.rotor.spec.hub_height_m;
        let [wx, wz] = self.setup.wind.at(x, height);
        Crossing {
            t: s * dt + t,
            x,
            z,
            airspeed: (v[0] - wx).hypot(v[1] - wz),
        }
    }
}

/// y + h k over the first `n` entries of the state (the rest are at rest under 3 DOF's constraint).
fn axpy<T: Real>(n: usize, y: &State<T>, h: T, k: &State<T>) -> State<T> {
    let mut out = *y;
    for i in 0..n {
        out[i] += h * k[i];
    }
    out
}

/// Cubic Hermite interpolation on a step of length `dt` at fraction `s`, from values and derivatives at both ends.
fn hermite<T: Real>(p0: T, d0: T, p1: T, d1: T, dt: f64, s: T) -> T {
    let s2 = s * s;
    let s3 = s2 * s;
    (s3 * 2.0 - s2 * 3.0 + 1.0) * p0
        + (s3 - s2 * 2.0 + s) * dt * d0
        + (-(s3 * 2.0) + s2 * 3.0) * p1
        + (s3 - s2) * dt * d1
}

/// The fraction of the step where the Hermite cubic crosses `level` ([`hermite_root`] on the values). With
/// derivatives, the crossing's follow from the implicit function theorem.
fn crossing_fraction<T: Real>(p0: T, d0: T, p1: T, d1: T, dt: f64, level: f64) -> T {
    let s = hermite_root(p0.re(), d0.re(), p1.re(), d1.re(), dt, level);
    if T::DERIVATIVES == 0 {
        return T::from(s);
    }
    // d/ds of the cubic at s.
    let (a, b, c, d) = (p0.re(), d0.re() * dt, p1.re(), d1.re() * dt);
    let slope = (6.0 * s * s - 6.0 * s) * (a - c)
        + (3.0 * s * s - 4.0 * s + 1.0) * b
        + (3.0 * s * s - 2.0 * s) * d;
    if slope == 0.0 || !slope.is_finite() {
        return T::from(s);
    }
    let at = T::from(s);
    at - hermite(p0, d0, p1, d1, dt, at).perturbation() / slope
}

/// The fraction s ∈ [0, 1] of the step where the Hermite cubic takes `level` (bracketed by the end values):
/// bisection refined by Newton, to round-off.
fn hermite_root(p0: f64, d0: f64, p1: f64, d1: f64, dt: f64, level: f64) -> f64 {
    let g = |s: f64| hermite(p0, d0, p1, d1, dt, s) - level;
    let (mut lo, mut hi) = (0.0, 1.0);
    let rising = g(1.0) >= g(0.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if (g(mid) < 0.0) == rising {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_reproduces_cubics_and_finds_their_roots() {
        // p(t) = t³ - 2t + 1 on [0.5, 1.5]: a cubic is interpolated exactly.
        let p = |t: f64| t * t * t - 2.0 * t + 1.0;
        let dp = |t: f64| 3.0 * t * t - 2.0;
        let (t0, dt) = (0.5, 1.0);
        for s in [0.0, 0.3, 0.77, 1.0] {
            let h = hermite(p(t0), dp(t0), p(t0 + dt), dp(t0 + dt), dt, s);
            assert!((h - p(t0 + s * dt)).abs() < 1e-12);
        }
        // Root of p = 0.5 between 0.5 and 1.5 (p(0.5) = 0.125, p(1.5) = 1.375, rising past the minimum).
        let level = 0.5;
        let s = hermite_root(p(1.0), dp(1.0), p(1.5), dp(1.5), 0.5, level);
        assert!((p(1.0 + 0.5 * s) - level).abs() < 1e-12);
    }
}
