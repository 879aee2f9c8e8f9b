//! Control procedures: the parametric curves φ_R(t), θ₀(t) of the paper's two takeoffs or free-form curves
//! ([`free_form`]), or a pilot's own controls ([`cockpit`]); the propeller-pitch schedule, and the constraints
//! on the design parameters.

pub mod cockpit;
pub mod free_form;
pub mod pilot;

pub use cockpit::{Assist, Cockpit, CockpitHistory, TrainerSpec};
pub use free_form::Knots;

use crate::bounds::{Bound, Bounded};
use crate::optim::LinearConstraint;
use crate::real::Real;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// The two takeoffs of the paper (§3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Takeoff {
    /// Run along the runway with the pre-rotated rotor: φ_R = F1 min(t / D1, 1), θ₀ = F2.
    Classic,
    /// Rotor energy lifts the aircraft: φ_R = 0 until D1 then a ramp to F1 over D2; θ₀ = F2 until D3 then a ramp
    /// to F3 over D4.
    Jump,
}

impl Takeoff {
    pub fn key(self) -> &'static str {
        match self {
            Takeoff::Classic => "classic",
            Takeoff::Jump => "jump",
        }
    }

    /// Names of the design parameters, in the order of a parameter vector.
    pub fn parameter_names(self) -> &'static [&'static str] {
        match self {
            Takeoff::Classic => &["D1", "F1", "F2"],
            Takeoff::Jump => &["D1", "D2", "D3", "D4", "F1", "F2", "F3"],
        }
    }

    /// What a design parameter sets, in the pilot's terms.
    pub fn describe(self, name: &str) -> &'static str {
        match (self, name) {
            (Takeoff::Classic, "D1") => "time to pull the rotor back to its final tilt",
            (Takeoff::Classic, "F1") => "final rotor shaft tilt",
            (Takeoff::Classic, "F2") => "blade collective, held",
            (Takeoff::Jump, "D1") => "time the rotor is held level",
            (Takeoff::Jump, "D2") => "time to tilt the rotor back",
            (Takeoff::Jump, "D3") => "time the jump collective is held",
            (Takeoff::Jump, "D4") => "time to go to the flight collective",
            (Takeoff::Jump, "F1") => "final rotor shaft tilt",
            (Takeoff::Jump, "F2") => "jump collective",
            (Takeoff::Jump, "F3") => "flight collective",
            _ => "",
        }
    }

    /// Unit of a design parameter: D are durations [s], F angles [deg].
    pub fn unit(name: &str) -> &'static str {
        if name.starts_with('D') { "s" } else { "deg" }
    }
}

/// The shortest ramp of a control curve [s].
pub const MIN_RAMP_S: f64 = 0.01;

/// The value at `t` of the polyline through (`times[k]`, `values[k]`): linear between its points, held before the
/// first and past the last. Exactly at a point its derivatives are those of the segment after it, as the
/// integrator's are at a kink on a step boundary. `times` increase; both have the same length, at least one.
pub fn polyline<V: Copy, T: Real + From<V>>(times: &[f64], values: &[V], t: T) -> T {
    let k = times.partition_point(|&q| q <= t.re());
    if k == 0 {
        T::from(values[0])
    } else if k == times.len() {
        T::from(values[k - 1])
    } else {
        let (t0, t1) = (times[k - 1], times[k]);
        let (v0, v1) = (T::from(values[k - 1]), T::from(values[k]));
        (t - t0) * (v1 - v0) / (t1 - t0) + v0
    }
}

/// A piecewise-linear function of time, constant beyond its first and last points.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    times: Vec<f64>,
    values: Vec<f64>,
}

impl Schedule {
    /// `points` are (time, value) with strictly increasing times; at least one point.
    pub fn new(points: Vec<(f64, f64)>) -> Option<Schedule> {
        let increasing = points.windows(2).all(|w| w[1].0 > w[0].0);
        let (times, values) = points.into_iter().unzip();
        let schedule = Schedule { times, values };
        (!schedule.times.is_empty() && increasing).then_some(schedule)
    }

    /// The same value at every time.
    pub fn constant(value: f64) -> Schedule {
        Schedule {
            times: vec![0.0],
            values: vec![value],
        }
    }

    /// The times where the schedule has kinks.
    pub fn knots(&self) -> impl Iterator<Item = f64> + '_ {
        self.times.iter().copied()
    }

    pub fn value<T: Real>(&self, t: T) -> T {
        polyline(&self.times, &self.values, t)
    }
}

/// Limits of the controls (preset `[limits]`): λ₁, λ₂, φ_Rmax, θ₀max of the paper.
#[derive(Debug, Clone, Copy, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// λ₁: largest rate of change of φ_R [deg/s].
    pub phi_r_rate_deg_s: f64,
    /// λ₂: largest rate of change of θ₀ [deg/s] (jump takeoff).
    pub theta0_rate_deg_s: f64,
    pub phi_r_max_deg: f64,
    pub theta0_max_deg: f64,
}

impl Bounded for Limits {
    fn bounds(&self) -> Vec<Bound> {
        vec![
            Bound::new(
                "phi_r_rate_deg_s",
                self.phi_r_rate_deg_s,
                1e-3,
                1000.0,
                "deg/s",
            ),
            Bound::new(
                "theta0_rate_deg_s",
                self.theta0_rate_deg_s,
                1e-3,
                1000.0,
                "deg/s",
            ),
            Bound::new("phi_r_max_deg", self.phi_r_max_deg, -30.0, 45.0, "deg"),
            Bound::new("theta0_max_deg", self.theta0_max_deg, -10.0, 30.0, "deg"),
        ]
    }
}

/// The control settings at one instant [rad].
#[derive(Debug, Clone, Copy, Default)]
pub struct Controls<T = f64> {
    pub phi_r: T,
    pub theta0: T,
    pub theta_p: T,
}

/// How a procedure's values draw its φ_R and θ₀ curves.
#[derive(Debug, Clone, PartialEq)]
pub enum Form {
    /// The paper's curves of a takeoff; the values in the order of `Takeoff::parameter_names` (D in s, F in deg).
    Paper(Takeoff),
    /// Linear between knots; the values φ_R at every knot, then θ₀ at every knot [deg].
    Free(Knots),
    /// A pilot's hands on the controls (the trainer, `simulate --pilot`); no values. The stick sets the rotor
    /// head itself (6 DOF), so the procedure commands no φ_R.
    Cockpit(Arc<CockpitHistory>),
}

/// A procedure: its curves for one parameter vector, and the propeller-pitch schedule [deg].
#[derive(Debug, Clone)]
pub struct Procedure<T = f64> {
    pub form: Form,
    pub values: Vec<T>,
    pub prop_pitch: Schedule,
}

/// Fraction of a linear ramp that starts at `start` and lasts `duration`. Exactly at either end its derivatives
/// are those of the side where that end comes later (held at the start, ramping at the end), as the
/// integrator's are at a kink on a step boundary.
fn ramp<T: Real>(t: T, start: T, duration: T) -> T {
    let s = (t - start) / duration;
    if s.re() <= 0.0 {
        T::from(0.0)
    } else if s.re() > 1.0 {
        T::from(1.0)
    } else {
        s
    }
}

impl<T: Real> Procedure<T> {
    /// The times where a control curve has a kink (the ends of the ramps, the knots and the propeller
    /// schedule's points), sorted: the integrator steps exactly onto them so that moving a kink moves the
    /// solution smoothly.
    pub fn kinks(&self) -> Vec<T> {
        let mut times = self.ramp_ends();
        times.extend(self.fixed_kinks().into_iter().map(T::from));
        times.sort_by(|a, b| a.re().total_cmp(&b.re()));
        times
    }

    /// The kinks that the parameters place: the ends of the ramps.
    pub fn ramp_ends(&self) -> Vec<T> {
        let v = &self.values;
        match self.form {
            Form::Paper(Takeoff::Classic) => vec![v[0]],
            Form::Paper(Takeoff::Jump) => vec![v[0], v[0] + v[1], v[2], v[2] + v[3]],
            Form::Free(_) | Form::Cockpit(_) => Vec::new(),
        }
    }

    /// The kinks that stay where they are: the knots and the propeller schedule's points [s].
    pub fn fixed_kinks(&self) -> Vec<f64> {
        let knots = match &self.form {
            Form::Free(knots) => knots.times(),
            Form::Cockpit(history) => history.times(),
            Form::Paper(_) => &[],
        };
        knots
            .iter()
            .copied()
            .chain(self.prop_pitch.knots())
            .collect()
    }

    pub fn controls(&self, t: T) -> Controls<T> {
        let v = &self.values;
        let (phi_r, theta0) = match &self.form {
            Form::Paper(Takeoff::Classic) => (v[1] * ramp(t, T::from(0.0), v[0]), v[2]),
            Form::Paper(Takeoff::Jump) => (
                v[4] * ramp(t, v[0], v[1]),
                v[5] + (v[6] - v[5]) * ramp(t, v[2], v[3]),
            ),
            Form::Free(knots) => {
                let (phi_r, theta0) = v.split_at(knots.len());
                (
                    polyline(knots.times(), phi_r, t),
                    polyline(knots.times(), theta0, t),
                )
            }
            Form::Cockpit(history) => (T::from(0.0), T::from(history.at(t.re()).collective_deg)),
        };
        Controls {
            phi_r: phi_r.to_radians(),
            theta0: theta0.to_radians(),
            theta_p: self.prop_pitch.value(t).to_radians(),
        }
    }
}

/// The two parametric control curves of a procedure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Curve {
    /// φ_R(t), rotor shaft tilt [deg].
    PhiR,
    /// θ₀(t), blade collective [deg].
    Theta0,
}

/// A corner of a control curve placed by design parameters: at time `offset + values[time_param]` (when the
/// time is a parameter) and value `values[value_param]`. It is what a user drags to change those parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Handle {
    pub curve: Curve,
    pub time_param: Option<usize>,
    /// The time the parameter is counted from (the end of the phase before a ramp) [s].
    pub offset: f64,
    pub value_param: Option<usize>,
    /// Whether the handle ends a ramp that starts at `offset` (its slope is rate-limited), rather than a hold.
    pub ends_ramp: bool,
}

impl Handle {
    /// The handle's time, `None` when no parameter sets it (a constant collective can be grabbed anywhere).
    pub fn time(&self, values: &[f64]) -> Option<f64> {
        self.time_param.map(|i| self.offset + values[i])
    }

    /// The handle's value [deg]; a handle that only moves in time sits where the curve is there (0 before a
    /// ramp).
    pub fn value(&self, values: &[f64]) -> f64 {
        self.value_param.map_or(0.0, |j| values[j])
    }

    /// Sets the parameters so that the handle moves to (`time`, `value`).
    pub fn move_to(&self, values: &mut [f64], time: f64, value: f64) {
        if let Some(i) = self.time_param {
            values[i] = time - self.offset;
        }
        if let Some(j) = self.value_param {
            values[j] = value;
        }
    }

    pub fn params(&self) -> impl Iterator<Item = usize> {
        self.time_param.into_iter().chain(self.value_param)
    }
}

impl Takeoff {
    /// The handles of the curves for a parameter vector: the end of each ramp, the start of a held phase.
    pub fn handles(self, values: &[f64]) -> Vec<Handle> {
        let hold = |curve, time_param, value_param| Handle {
            curve,
            time_param,
            offset: 0.0,
            value_param,
            ends_ramp: false,
        };
        let ramp = |curve, time_param, offset, value_param| Handle {
            curve,
            time_param: Some(time_param),
            offset,
            value_param: Some(value_param),
            ends_ramp: true,
        };
        match self {
            Takeoff::Classic => vec![
                ramp(Curve::PhiR, 0, 0.0, 1),
                hold(Curve::Theta0, None, Some(2)),
            ],
            Takeoff::Jump => vec![
                hold(Curve::PhiR, Some(0), None),
                ramp(Curve::PhiR, 1, values[0], 4),
                hold(Curve::Theta0, Some(2), Some(5)),
                ramp(Curve::Theta0, 3, values[2], 6),
            ],
        }
    }

    /// The physical range of design parameter `name`: durations from 0 to 600 s (a ramp's from `MIN_RAMP_S`,
    /// since the ramp's rate is its angle over it), angles within ±45°.
    pub fn span(self, name: &str) -> (f64, f64) {
        if Takeoff::unit(name) != "s" {
            return (-45.0, 45.0);
        }
        let names = self.parameter_names();
        let values = vec![1.0; names.len()];
        let ramp = self
            .handles(&values)
            .iter()
            .filter(|h| h.ends_ramp)
            .filter_map(|h| h.time_param)
            .any(|i| names.get(i) == Some(&name));
        (if ramp { MIN_RAMP_S } else { 0.0 }, 600.0)
    }

    /// Whether the parameter with index `param` shapes `curve`.
    pub fn shapes(self, curve: Curve, param: usize) -> bool {
        let values = vec![0.0; self.parameter_names().len()];
        self.handles(&values)
            .iter()
            .any(|h| h.curve == curve && h.params().any(|p| p == param))
    }
}

/// The paper's constraints (2)-(5) and (7)-(11) that couple parameters or cap them, as linear inequalities.
/// The simple lower bounds (D1 > 1 and so on) are the parameters' boxes in the preset.
pub fn constraints(takeoff: Takeoff, limits: &Limits) -> Vec<LinearConstraint> {
    let names = takeoff.parameter_names();
    let mut out = Vec::new();
    let mut add = |name: String, terms: &[(&str, f64)], bound: f64| {
        let mut a = vec![0.0; names.len()];
        for &(p, c) in terms {
            if let Some(i) = names.iter().position(|n| *n == p) {
                a[i] += c;
            }
        }
        out.push(LinearConstraint {
            name,
            coefficients: a,
            bound,
        });
    };
    let l1 = limits.phi_r_rate_deg_s;
    let ramp = match takeoff {
        Takeoff::Classic => "D1",
        Takeoff::Jump => "D2",
    };
    add(
        format!("F1/{ramp} <= lambda1"),
        &[("F1", 1.0), (ramp, -l1)],
        0.0,
    );
    add(
        format!("-F1/{ramp} <= lambda1"),
        &[("F1", -1.0), (ramp, -l1)],
        0.0,
    );
    add(
        "F1 <= phi_r_max".into(),
        &[("F1", 1.0)],
        limits.phi_r_max_deg,
    );
    add(
        "F2 <= theta0_max".into(),
        &[("F2", 1.0)],
        limits.theta0_max_deg,
    );
    if takeoff == Takeoff::Jump {
        let l2 = limits.theta0_rate_deg_s;
        add(
            "(F2-F3)/D4 <= lambda2".into(),
            &[("F2", 1.0), ("F3", -1.0), ("D4", -l2)],
            0.0,
        );
        add(
            "(F3-F2)/D4 <= lambda2".into(),
            &[("F2", -1.0), ("F3", 1.0), ("D4", -l2)],
            0.0,
        );
        add(
            "F3 <= theta0_max".into(),
            &[("F3", 1.0)],
            limits.theta0_max_deg,
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> Limits {
        Limits {
            phi_r_rate_deg_s: 10.0,
            theta0_rate_deg_s: 5.0,
            phi_r_max_deg: 20.0,
            theta0_max_deg: 10.0,
        }
    }

    #[test]
    fn classic_curves_follow_the_paper() {
        let p = Procedure {
            form: Form::Paper(Takeoff::Classic),
            values: vec![4.0, 12.0, 2.0],
            prop_pitch: Schedule::new(vec![(0.0, 18.0)]).unwrap(),
        };
        assert!((p.controls(2.0).phi_r.to_degrees() - 6.0).abs() < 1e-12);
        assert!((p.controls(9.0).phi_r.to_degrees() - 12.0).abs() < 1e-12);
        assert!((p.controls(9.0).theta0.to_degrees() - 2.0).abs() < 1e-12);
        assert!((p.controls(50.0).theta_p.to_degrees() - 18.0).abs() < 1e-12);
    }

    #[test]
    fn jump_curves_hold_then_ramp() {
        let p = Procedure {
            form: Form::Paper(Takeoff::Jump),
            values: vec![1.0, 2.0, 0.5, 3.0, 10.0, 9.0, 3.0],
            prop_pitch: Schedule::new(vec![(0.0, 0.0), (1.0, 18.0)]).unwrap(),
        };
        let deg = |t: f64| {
            let c = p.controls(t);
            (
                c.phi_r.to_degrees(),
                c.theta0.to_degrees(),
                c.theta_p.to_degrees(),
            )
        };
        assert_eq!(deg(0.5).0, 0.0);
        assert!((deg(2.0).0 - 5.0).abs() < 1e-12);
        assert!((deg(0.4).1 - 9.0).abs() < 1e-12);
        assert!((deg(2.0).1 - 6.0).abs() < 1e-12);
        assert!((deg(0.5).2 - 9.0).abs() < 1e-12);
    }

    #[test]
    fn handles_sit_on_the_curves_and_move_their_parameters() {
        let prop_pitch = Schedule::new(vec![(0.0, 18.0)]).unwrap();
        for (takeoff, values) in [
            (Takeoff::Classic, vec![4.0, 12.0, 2.0]),
            (Takeoff::Jump, vec![1.0, 2.0, 0.5, 3.0, 10.0, 9.0, 3.0]),
        ] {
            let p = Procedure {
                form: Form::Paper(takeoff),
                values: values.clone(),
                prop_pitch: prop_pitch.clone(),
            };
            for h in takeoff.handles(&values) {
                let t = h.time(&values).unwrap_or(7.0);
                let c = p.controls(t);
                let on_curve = match h.curve {
                    Curve::PhiR => c.phi_r,
                    Curve::Theta0 => c.theta0,
                };
                assert!((on_curve.to_degrees() - h.value(&values)).abs() < 1e-12);
                let mut moved = values.clone();
                h.move_to(&mut moved, t + 0.5, h.value(&values) + 1.0);
                let again = takeoff.handles(&moved);
                let same = again.iter().find(|g| g.params().eq(h.params())).unwrap();
                if h.time_param.is_some() {
                    assert!((same.time(&moved).unwrap() - (t + 0.5)).abs() < 1e-12);
                }
                if h.value_param.is_some() {
                    assert!((same.value(&moved) - (h.value(&values) + 1.0)).abs() < 1e-12);
                }
            }
        }
        assert!(Takeoff::Jump.shapes(Curve::PhiR, 1));
        assert!(!Takeoff::Jump.shapes(Curve::Theta0, 1));
        assert!(Takeoff::Classic.shapes(Curve::Theta0, 2));
    }

    #[test]
    fn rate_constraint_is_violated_exactly_past_lambda() {
        let c = constraints(Takeoff::Classic, &limits());
        let rate = &c[0];
        assert!(rate.slack(&[2.0, 19.9, 1.0]) < 0.0);
        assert!(rate.slack(&[2.0, 20.1, 1.0]) > 0.0);
        let jump = constraints(Takeoff::Jump, &limits());
        let l2 = jump.iter().find(|c| c.name.starts_with("(F2-F3)")).unwrap();
        // F2 - F3 = 6 over D4 = 1 s exceeds λ₂ = 5 deg/s.
        assert!(l2.slack(&[0.0, 1.0, 0.0, 1.0, 5.0, 9.0, 3.0]) > 0.0);
        assert!(l2.slack(&[0.0, 1.0, 0.0, 2.0, 5.0, 9.0, 3.0]) < 0.0);
    }

    #[test]
    fn schedules_reject_unordered_points() {
        assert!(Schedule::new(vec![]).is_none());
        assert!(Schedule::new(vec![(1.0, 0.0), (1.0, 2.0)]).is_none());
    }
}
