//! A flight as it was flown: the samples of every step, and the liftoff and target crossings located inside
//! their steps.

use super::State;
use crate::control::Controls;
use crate::error::{Error, Result};
use crate::model::propeller::PropellerLoads;
use crate::model::rotor::{RotorCondition, RotorLoads};
use crate::real::Real;
use std::f64::consts::PI;

/// Everything recorded at one instant.
#[derive(Debug, Clone, Copy)]
pub struct Sample<T = f64> {
    pub t: f64,
    pub state: State<T>,
    /// φ_R, θ₀, θ_P [rad].
    pub controls: Controls<T>,
    /// The rotor's condition (what its loads were computed at).
    pub condition: RotorCondition<T>,
    pub rotor: RotorLoads<T>,
    pub propeller: PropellerLoads<T>,
    pub gear_force: T,
    pub drive_torque: T,
}

impl<T: Real> Sample<T> {
    /// Distance along the runway from the start [m].
    pub fn distance(&self) -> T {
        self.state[0]
    }
    /// Height of the wheels' contact point above the runway; negative while the gear is compressed by the weight
    /// that the rotor does not yet carry.
    pub fn height(&self) -> T {
        self.state[1]
    }
    pub fn rotor_rpm(&self) -> T {
        self.state[4] * 30.0 / PI
    }
    pub fn on_ground(&self) -> bool {
        self.gear_force.re() > 0.0
    }
    /// Speed relative to the air at the hub [m/s].
    pub fn airspeed(&self) -> T {
        self.condition.velocity[0].hypot(self.condition.velocity[1])
    }
}

/// A point located inside a step: time, distance and height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossing<T = f64> {
    pub t: T,
    pub x: T,
    pub z: T,
    /// Speed relative to the air there [m/s].
    pub airspeed: T,
}

/// A finished flight.
#[derive(Debug, Clone)]
pub struct Trajectory<T = f64> {
    pub samples: Vec<Sample<T>>,
    /// First time the wheels leave the runway.
    pub liftoff: Option<Crossing<T>>,
    /// Where x reaches the target distance (`None` if the time limit came first).
    pub target: Option<Crossing<T>>,
}

impl<T: Real> Trajectory<T> {
    /// H at the target distance [m]: the wheels' height there, negative (minus the gear's compression) if they
    /// are still on the runway. The objective thus keeps a slope towards liftoff instead of a flat zero, and it is
    /// continuous through liftoff, where the gear spring lets go smoothly. A flight that stopped short of the
    /// target (at the time limit `max_time_s`) has none: the error says where it was.
    pub fn height_at_target(&self, target_m: f64, max_time_s: f64) -> Result<T> {
        self.target.map(|c| c.z).ok_or_else(|| {
            let (x, z) = self
                .samples
                .last()
                .map_or((0.0, 0.0), |s| (s.state[0].re(), s.height().re()));
            let where_ = if self.liftoff.is_some() {
                format!("{z:.1} m up")
            } else {
                "still on the runway".into()
            };
            Error::run(format!(
                "the flight stopped short of the target at {target_m} m: at the time limit \
                 (simulation.max_time_s = {max_time_s} s) it was at x = {x:.1} m, {where_}"
            ))
        })
    }
}

impl Trajectory {
    /// The first time the wheels are back on the runway after liftoff (a landing, hard or not).
    pub fn touchdown_time(&self) -> Option<f64> {
        let liftoff = self.liftoff?;
        self.samples
            .iter()
            .find(|s| s.t > liftoff.t && s.on_ground())
            .map(|s| s.t)
    }
    pub fn max_rotor_rpm(&self) -> f64 {
        self.samples
            .iter()
            .map(Sample::rotor_rpm)
            .fold(f64::NEG_INFINITY, f64::max)
    }
    pub fn min_rotor_rpm(&self) -> f64 {
        self.samples
            .iter()
            .map(Sample::rotor_rpm)
            .fold(f64::INFINITY, f64::min)
    }
    pub fn final_time(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.t)
    }

    /// The samples around time `t` and where `t` lies between them (0 at the first, 1 at the second), for
    /// drawing the flight at any time; `t` outside the flight is held at its ends.
    pub fn bracket(&self, t: f64) -> Option<(&Sample, &Sample, f64)> {
        let first = self.samples.first()?;
        let after = self.samples.partition_point(|s| s.t <= t);
        if after == 0 {
            return Some((first, first, 0.0));
        }
        let a = &self.samples[after - 1];
        let Some(b) = self.samples.get(after) else {
            return Some((a, a, 0.0));
        };
        Some((a, b, ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0)))
    }

    /// The sample nearest before time `t` (the first one before the flight starts).
    pub fn sample_at(&self, t: f64) -> Option<&Sample> {
        self.bracket(t).map(|(a, _, _)| a)
    }
}
