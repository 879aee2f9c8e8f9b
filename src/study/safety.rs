//! The takeoff's safety limits as margins of a flown flight (≥ 0 holds): the rotor speed never below the
//! aircraft's floor after liftoff, no touchdown after liftoff, no rotor overspeed, the teeter angle inside its
//! stop, optionally a height kept after the target and a ground run inside the runway available, and in 6 DOF the load factor's floor after liftoff, the
//! bank and pitch rate inside their limits and no tail strike. They are read over the whole flight and a horizon
//! after the target crossing: a procedure that is high at X but lets the rotor decay or sinks back later is
//! caught there. Each margin is a minimum or maximum over the flight's steps of a quantity continuous in the
//! procedure, so the optimizer can difference it like the objective.

use crate::bounds::{Bound, Bounded};
use crate::model::envelope::Envelope;
use crate::optim::StateConstraint;
use crate::real::Real;
use crate::sim::{Crossing, Sample, Trajectory};
use serde::{Deserialize, Serialize};

/// Seconds after liftoff before the touchdown check starts: the rotation into the climb, when the wheels are
/// still centimetres up.
pub const CLIMB_OUT_S: f64 = 1.0;

/// A study's `[safety]` table.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Safety {
    /// How long after the target crossing the limits are watched [s].
    pub horizon_s: f64,
    /// A height the wheels must keep from the target crossing to the horizon's end [m] (none: not checked).
    pub min_height_m: Option<f64>,
    /// The runway available: the wheels must leave it within this distance of the start [m] (none: not
    /// checked).
    pub max_ground_run_m: Option<f64>,
    /// Whether the optimizer must respect the limits (otherwise they are only reported).
    pub enforce: bool,
}

impl Default for Safety {
    fn default() -> Self {
        Safety {
            horizon_s: 10.0,
            min_height_m: None,
            max_ground_run_m: None,
            enforce: true,
        }
    }
}

impl Bounded for Safety {
    fn bounds(&self) -> Vec<Bound> {
        let mut b = vec![Bound::new("horizon_s", self.horizon_s, 0.0, 600.0, "s")];
        if let Some(h) = self.min_height_m {
            b.push(Bound::new("min_height_m", h, 0.0, 1000.0, "m"));
        }
        if let Some(g) = self.max_ground_run_m {
            b.push(Bound::new("max_ground_run_m", g, 1.0, 10_000.0, "m"));
        }
        b
    }
}

/// What a limit is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// The lowest rotor speed after liftoff over the floor [rpm].
    RotorFloor,
    /// The lowest wheel height from `CLIMB_OUT_S` after liftoff [m]: negative is the gear compressed by a
    /// touchdown.
    Touchdown,
    /// The overspeed limit over the highest rotor speed [rpm].
    Overspeed,
    /// The teeter stop over the largest teeter angle [deg].
    Teeter,
    /// The lowest wheel height after the target over the height to keep [m].
    HeightAfterTarget,
    /// The runway available over the ground run (the distance to liftoff) [m].
    GroundRun,
    /// The lowest load factor after liftoff over the floor (6 DOF).
    LoadFactor,
    /// The bank limit over the largest bank [deg] (6 DOF).
    Bank,
    /// The tail contact's lowest height above the runway [m] (6 DOF): negative, the tail struck it.
    TailStrike,
    /// The pitch-rate limit over the largest pitch rate [deg/s] (6 DOF).
    PitchRate,
}

impl Limit {
    pub const ALL: [Limit; 10] = [
        Limit::RotorFloor,
        Limit::Touchdown,
        Limit::Overspeed,
        Limit::Teeter,
        Limit::HeightAfterTarget,
        Limit::GroundRun,
        Limit::LoadFactor,
        Limit::Bank,
        Limit::TailStrike,
        Limit::PitchRate,
    ];

    /// The limit whose key is `key`.
    pub fn from_key(key: &str) -> Option<Limit> {
        Limit::ALL.into_iter().find(|l| l.key() == key)
    }

    pub fn key(self) -> &'static str {
        match self {
            Limit::RotorFloor => "rotor_floor",
            Limit::Touchdown => "touchdown",
            Limit::Overspeed => "overspeed",
            Limit::Teeter => "teeter",
            Limit::HeightAfterTarget => "height_after_target",
            Limit::GroundRun => "ground_run",
            Limit::LoadFactor => "load_factor",
            Limit::Bank => "bank",
            Limit::TailStrike => "tail_strike",
            Limit::PitchRate => "pitch_rate",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            Limit::RotorFloor | Limit::Overspeed => "rpm",
            Limit::Touchdown | Limit::HeightAfterTarget | Limit::GroundRun | Limit::TailStrike => {
                "m"
            }
            Limit::Teeter | Limit::Bank => "deg",
            Limit::LoadFactor => "g",
            Limit::PitchRate => "deg/s",
        }
    }

    /// What the margin measures, for people.
    pub fn describe(self) -> &'static str {
        match self {
            Limit::RotorFloor => "lowest rotor speed after liftoff, above the floor",
            Limit::Touchdown => "lowest wheel height after the climb-out, above the runway",
            Limit::Overspeed => "highest rotor speed, below the overspeed limit",
            Limit::Teeter => "largest teeter angle, inside the stop",
            Limit::HeightAfterTarget => {
                "lowest wheel height after the target, above the height to keep"
            }
            Limit::GroundRun => "ground run, inside the runway available",
            Limit::LoadFactor => "lowest load factor after liftoff, above the floor",
            Limit::Bank => "largest bank, inside the limit",
            Limit::TailStrike => "lowest height of the tail contact, above the runway",
            Limit::PitchRate => "largest pitch rate, inside the limit",
        }
    }

    /// The smallest violation that matters, as the optimizer weighs it.
    pub fn scale(self) -> f64 {
        match self {
            Limit::RotorFloor | Limit::Overspeed => 10.0,
            Limit::Touchdown | Limit::HeightAfterTarget | Limit::TailStrike => 0.1,
            Limit::GroundRun => 1.0,
            Limit::Teeter | Limit::Bank | Limit::PitchRate => 1.0,
            Limit::LoadFactor => 0.05,
        }
    }
}

/// One limit in one flight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Margin<T = f64> {
    pub limit: Limit,
    /// The limit's value (the floor, the stop…).
    pub bound: f64,
    /// The flight's worst value of the quantity.
    pub worst: T,
    /// How far inside the limit the worst value stays (negative: broken).
    pub margin: T,
}

/// A limit holds within this fraction of its scale (0.1 rpm, 1 mm, 0.01 deg): the optimizer meets an active limit
/// to its tolerance, from either side, and the margins carry no more precision than that.
pub const HOLD_TOLERANCE: f64 = 1e-2;

impl Margin {
    /// The limit holds, to `HOLD_TOLERANCE`.
    pub fn holds(&self) -> bool {
        holds(self.limit, self.margin)
    }
}

/// A margin of `limit` holds, to `HOLD_TOLERANCE`.
pub fn holds(limit: Limit, margin: f64) -> bool {
    margin >= -HOLD_TOLERANCE * limit.scale()
}

/// The limits the flights of a study are held to: the aircraft's envelope and the study's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafetyLimits {
    pub envelope: Envelope,
    pub safety: Safety,
    /// The flights have attitude and a tail: the 6-DOF limits are in force.
    pub six_dof: bool,
}

impl SafetyLimits {
    /// The limits in force, in their order.
    pub fn in_force(&self) -> Vec<Limit> {
        let mut limits = vec![
            Limit::RotorFloor,
            Limit::Touchdown,
            Limit::Overspeed,
            Limit::Teeter,
        ];
        if self.safety.min_height_m.is_some() {
            limits.push(Limit::HeightAfterTarget);
        }
        if self.safety.max_ground_run_m.is_some() {
            limits.push(Limit::GroundRun);
        }
        if self.six_dof {
            limits.extend([
                Limit::LoadFactor,
                Limit::Bank,
                Limit::TailStrike,
                Limit::PitchRate,
            ]);
        }
        limits
    }

    /// The state constraints of the optimization (none when the limits are only reported).
    pub fn state_constraints(&self) -> Vec<StateConstraint> {
        if !self.safety.enforce {
            return Vec::new();
        }
        self.in_force()
            .into_iter()
            .map(|l| StateConstraint {
                name: l.key().to_string(),
                scale: l.scale(),
            })
            .collect()
    }

    /// Every limit's margin in `flight`, read up to the horizon after its target crossing (to its end if it
    /// has none).
    pub fn margins<T: Real>(&self, flight: &Trajectory<T>) -> Vec<Margin<T>> {
        let mut watched = Watched::default();
        watched.extend(&flight.samples, |v| v);
        self.margins_of(&watched, flight.liftoff, flight.target.map(|c| c.t))
    }

    /// Every limit's margin over the `watched` quantities of a flight that lifted off at `lifted_off` and crossed
    /// the target at time `target_at`.
    pub fn margins_of<T: Real>(
        &self,
        watched: &Watched<T>,
        lifted_off: Option<Crossing<T>>,
        target_at: Option<T>,
    ) -> Vec<Margin<T>> {
        let liftoff_at = lifted_off.map(|c| c.t);
        let end = target_at.map_or(T::from(f64::INFINITY), |t| t + self.safety.horizon_s);
        let liftoff = liftoff_at.unwrap_or(T::from(f64::INFINITY));
        let start = T::from(f64::NEG_INFINITY);
        let series = |values: &Vec<T>| Series {
            times: &watched.times,
            values: values.clone(),
        };
        let rpm = || series(&watched.rpm);
        let height = series(&watched.height);
        let e = &self.envelope;
        self.in_force()
            .into_iter()
            .map(|limit| {
                let (bound, worst, margin) = match limit {
                    Limit::RotorFloor => {
                        let w = rpm().lowest_between(liftoff, end);
                        (e.rotor_floor_rpm, w, w - e.rotor_floor_rpm)
                    }
                    // Never off the ground, never back on it: the margin of a flight that just lifts off is
                    // its hop's height, near zero too.
                    Limit::Touchdown if liftoff_at.is_none() => {
                        (0.0, T::from(f64::NAN), T::from(0.0))
                    }
                    Limit::Touchdown => {
                        let w = height.lowest_between(liftoff + CLIMB_OUT_S, end);
                        (0.0, w, w)
                    }
                    Limit::Overspeed => {
                        let w = rpm().highest_between(start, end);
                        (e.rotor_max_rpm, w, -w + e.rotor_max_rpm)
                    }
                    Limit::Teeter => {
                        let w = series(&watched.teeter).highest_between(start, end);
                        (e.teeter_stop_deg, w, -w + e.teeter_stop_deg)
                    }
                    Limit::HeightAfterTarget => {
                        let h = self.safety.min_height_m.unwrap_or(0.0);
                        let from = target_at.unwrap_or(T::from(f64::INFINITY));
                        let w = height.lowest_between(from, end);
                        (h, w, w - h)
                    }
                    // Still on the runway: the run so far, which joins the run of a flight that just lifts off
                    // there.
                    Limit::GroundRun => {
                        let g = self.safety.max_ground_run_m.unwrap_or(f64::INFINITY);
                        let w = lifted_off.map_or_else(|| watched.last_distance(), |c| c.x);
                        (g, w, -w + g)
                    }
                    Limit::LoadFactor if liftoff_at.is_none() => {
                        (e.min_load_factor, T::from(f64::NAN), T::from(0.0))
                    }
                    Limit::LoadFactor => {
                        let w = series(&watched.load_factor).lowest_between(liftoff, end);
                        (e.min_load_factor, w, w - e.min_load_factor)
                    }
                    Limit::Bank => {
                        let w = series(&watched.bank).highest_between(start, end);
                        (e.max_bank_deg, w, -w + e.max_bank_deg)
                    }
                    Limit::TailStrike => {
                        let w = series(&watched.tail).lowest_between(start, end);
                        (0.0, w, w)
                    }
                    Limit::PitchRate => {
                        let w = series(&watched.pitch_rate).highest_between(start, end);
                        (e.max_pitch_rate_dps, w, -w + e.max_pitch_rate_dps)
                    }
                };
                Margin {
                    limit,
                    bound,
                    worst,
                    margin,
                }
            })
            .collect()
    }
}

/// The teeter angle max |β| = √(a₁² + b₁²) [deg].
fn teeter_deg<T: Real>(s: &Sample<T>) -> T {
    s.rotor.flap_a1.hypot(s.rotor.flap_b1).to_degrees()
}

/// The quantities the limits watch, sample by sample.
#[derive(Debug, Clone, Default)]
pub struct Watched<T> {
    times: Vec<f64>,
    distance: Vec<T>,
    rpm: Vec<T>,
    height: Vec<T>,
    teeter: Vec<T>,
    load_factor: Vec<T>,
    /// |bank| [deg], |pitch rate| [deg/s], the tail contact's height [m].
    bank: Vec<T>,
    pitch_rate: Vec<T>,
    tail: Vec<T>,
}

impl<T: Real> Watched<T> {
    /// Adds the quantities of `samples`, each made a `T` by `number` (a flight flown on in plain numbers
    /// after one in dual numbers).
    pub fn extend<S: Real>(&mut self, samples: &[Sample<S>], number: impl Fn(S) -> T) {
        for s in samples {
            self.times.push(s.t);
            self.distance.push(number(s.distance()));
            self.rpm.push(number(s.rotor_rpm()));
            self.height.push(number(s.height()));
            self.teeter.push(number(teeter_deg(s)));
            let b = &s.body;
            self.load_factor.push(number(b.load_factor));
            self.bank
                .push(number(b.euler[0].hypot(S::from(0.0)).to_degrees()));
            self.pitch_rate
                .push(number(b.rates[1].hypot(S::from(0.0)).to_degrees()));
            self.tail.push(number(b.tail_height));
        }
    }

    /// The distance run by the last sample (none: zero) [m].
    fn last_distance(&self) -> T {
        self.distance.last().copied().unwrap_or(T::from(0.0))
    }

    /// The time of the last sample (none: minus infinity).
    pub fn last_time(&self) -> f64 {
        self.times.last().copied().unwrap_or(f64::NEG_INFINITY)
    }
}

/// A quantity over the watched samples, as times and values.
struct Series<'a, T> {
    times: &'a [f64],
    values: Vec<T>,
}

impl<T: Real> Series<'_, T> {
    /// The value at time `t` by linear interpolation between the samples around it (the nearest end's outside
    /// them).
    fn at(&self, t: T) -> T {
        let (ts, v) = (&self.times, &self.values);
        match ts.iter().position(|&s| s >= t.re()) {
            Some(0) => v[0],
            Some(i) => v[i - 1] + (t - ts[i - 1]) / (ts[i] - ts[i - 1]) * (v[i] - v[i - 1]),
            None => v.last().copied().unwrap_or(T::from(f64::NAN)),
        }
    }

    /// The lowest value between times `from` and `to`, as a smooth function of the procedure: the values at the
    /// ends are interpolated between the samples around them, and a minimum between samples is the vertex of
    /// the parabola through the lowest sample and its neighbours (a plain minimum over samples would jump as
    /// the minimum moves from one step to the next). A window that starts after the flight's last sample is
    /// judged by that sample: a flight that never lifted off by where it ended, which joins the flight that
    /// just did.
    fn lowest_between(&self, from: T, to: T) -> T {
        let (t, v) = (&self.times, &self.values);
        let (from_s, to_s) = (from.re(), to.re());
        let inside: Vec<usize> = (0..t.len())
            .filter(|&i| t[i] > from_s && t[i] < to_s)
            .collect();
        let ends = self.at(from).min(self.at(to));
        let Some(&i) = inside
            .iter()
            .min_by(|&&a, &&b| v[a].re().total_cmp(&v[b].re()))
        else {
            return ends;
        };
        let between = if i > 0 && i + 1 < v.len() && t[i - 1] >= from_s && t[i + 1] <= to_s {
            parabola_vertex(v[i - 1], v[i], v[i + 1])
        } else {
            v[i]
        };
        ends.min(between)
    }

    fn highest_between(mut self, from: T, to: T) -> T {
        self.values.iter_mut().for_each(|v| *v = -*v);
        -self.lowest_between(from, to)
    }
}

/// The lowest value of the parabola through three equally spaced values whose middle one is the lowest.
fn parabola_vertex<T: Real>(before: T, middle: T, after: T) -> T {
    let curvature = before - middle * 2.0 + after;
    if curvature.re() > 0.0 {
        middle - (after - before).powi(2) / (curvature * 8.0)
    } else {
        middle
    }
}
