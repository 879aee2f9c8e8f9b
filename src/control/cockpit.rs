//! The cockpit's controls as a pilot moves them (the trainer, `simulate --pilot FILE.csv`): stick, pedals,
//! throttle, collective, pre-rotator and brakes, recorded over time. A flight from the cockpit has no design
//! parameters: the stick tilts the rotor head directly, where a procedure's flight has the pilot model track φ_R.
//!
//! Each channel is linear between rows and held before the first and past the last, so that a history recorded
//! at every step of a flight and flown again gives that flight bit for bit.

use super::polyline;
use crate::bounds::{Bound, Bounded};
use serde::{Deserialize, Serialize};

/// How a flight from the cockpit is flown (study preset `[trainer]`): what the pilot model still flies for the
/// student, and the scenario's engine failure.
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainerSpec {
    pub assist: Assist,
    /// The engine stops at this flight time [s] (none: it never does): no power from then on, whatever the
    /// throttle.
    pub engine_failure_s: Option<f64>,
    /// Or the first time the wheels reach this height [m], at the end of that step of the flight.
    pub engine_failure_height_m: Option<f64>,
}

/// The axes the pilot model flies with the student.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Assist {
    /// The student flies every axis.
    #[default]
    None,
    /// The pilot model holds the wings level and the centre line (stick roll and pedals), the student's roll
    /// and pedals added to its: the student flies the stick's pitch, the collective and the throttle.
    Lateral,
    /// As `Lateral`, and the stick's pitch commands the disc's pitch to the horizon, which the pilot model
    /// holds (as it flies a procedure's φ_R): the student flies φ_R(t) and θ₀(t), the paper's controls, live.
    Attitude,
}

impl Assist {
    pub const ALL: [Assist; 3] = [Assist::None, Assist::Lateral, Assist::Attitude];

    /// Its name in a preset.
    pub fn key(self) -> &'static str {
        match self {
            Assist::None => "none",
            Assist::Lateral => "lateral",
            Assist::Attitude => "attitude",
        }
    }

    /// Whether the pilot model flies the wings and the centre line.
    pub fn lateral(self) -> bool {
        self != Assist::None
    }
}

impl Bounded for TrainerSpec {
    fn bounds(&self) -> Vec<Bound> {
        let time = self
            .engine_failure_s
            .map(|t| Bound::new("engine_failure_s", t, 0.0, 600.0, "s"));
        let height = self
            .engine_failure_height_m
            .map(|h| Bound::new("engine_failure_height_m", h, 0.0, 1000.0, "m"));
        time.into_iter().chain(height).collect()
    }
}

/// One instant's control positions, each in the unit its name says or normalized: the stick −1 (full forward,
/// full left) to +1 (full back, full right), the pedals −1 (left) to +1 (right), the throttle 0 (idle) to 1
/// (full power), the collective in degrees of blade pitch, the pre-rotator's clutch 0 (out) to 1 (in), the brakes
/// 0 (off) to 1 (full). The default: everything centred, idle and off.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Cockpit {
    pub stick_pitch: f64,
    pub stick_roll: f64,
    pub pedal: f64,
    pub throttle: f64,
    pub collective_deg: f64,
    pub prerotator: f64,
    pub brake: f64,
}

/// The channels' names (pilot.csv's columns after `t_s`), in the order of [`Cockpit::channels`].
pub const CHANNELS: [&str; 7] = [
    "stick_pitch",
    "stick_roll",
    "pedal",
    "throttle",
    "collective_deg",
    "prerotator",
    "brake",
];

/// Each channel's range, in the order of [`CHANNELS`]: the collective's is the blade's physical one, as the
/// preset's `theta0_max_deg` may be set.
pub const RANGES: [(f64, f64); 7] = [
    (-1.0, 1.0),
    (-1.0, 1.0),
    (-1.0, 1.0),
    (0.0, 1.0),
    (-10.0, 30.0),
    (0.0, 1.0),
    (0.0, 1.0),
];

/// Most rows a history holds: an hour at the 6-DOF flight's step of 0.025 s.
pub const MAX_ROWS: usize = 150_000;

impl Cockpit {
    pub fn channels(&self) -> [f64; 7] {
        [
            self.stick_pitch,
            self.stick_roll,
            self.pedal,
            self.throttle,
            self.collective_deg,
            self.prerotator,
            self.brake,
        ]
    }

    pub fn from_channels(c: [f64; 7]) -> Cockpit {
        let [
            stick_pitch,
            stick_roll,
            pedal,
            throttle,
            collective_deg,
            prerotator,
            brake,
        ] = c;
        Cockpit {
            stick_pitch,
            stick_roll,
            pedal,
            throttle,
            collective_deg,
            prerotator,
            brake,
        }
    }

    /// The first channel outside its range (or not finite), with what is wrong.
    pub fn check(&self) -> Result<(), (usize, String)> {
        for (k, (v, (lo, hi))) in self.channels().into_iter().zip(RANGES).enumerate() {
            if !v.is_finite() {
                return Err((k, format!("`{v}` is not a finite number")));
            }
            if !(lo..=hi).contains(&v) {
                return Err((k, format!("{v} is outside {lo}..{hi}")));
            }
        }
        Ok(())
    }
}

/// The controls over time: a row per instant, times from 0 s and increasing.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CockpitHistory {
    times: Vec<f64>,
    /// Channel by channel, in the order of [`CHANNELS`].
    channels: [Vec<f64>; 7],
}

impl CockpitHistory {
    /// The history starting with `first` at 0 s.
    pub fn starting(first: Cockpit) -> Result<CockpitHistory, String> {
        let mut h = CockpitHistory::default();
        h.push(0.0, first)?;
        Ok(h)
    }

    /// Appends the controls at `t`; an error says why a row cannot follow (time, range, length).
    pub fn push(&mut self, t: f64, c: Cockpit) -> Result<(), String> {
        if self.times.len() == MAX_ROWS {
            return Err(format!("more than {MAX_ROWS} rows"));
        }
        if !t.is_finite() || t < 0.0 {
            return Err(format!("t_s = {t}: the times start from 0 s"));
        }
        if let Some(&before) = self.times.last()
            && t <= before
        {
            return Err(format!("the times must increase ({before} s then {t} s)"));
        }
        c.check()
            .map_err(|(k, m)| format!("`{}`: {m}", CHANNELS[k]))?;
        self.times.push(t);
        for (column, v) in self.channels.iter_mut().zip(c.channels()) {
            column.push(v);
        }
        Ok(())
    }

    pub fn len(&self) -> usize {
        self.times.len()
    }

    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The row `k`.
    pub fn row(&self, k: usize) -> Cockpit {
        Cockpit::from_channels(std::array::from_fn(|c| self.channels[c][k]))
    }

    /// The controls at `t`, linear between rows. The history is not empty.
    pub fn at(&self, t: f64) -> Cockpit {
        Cockpit::from_channels(std::array::from_fn(|c| {
            polyline(&self.times, &self.channels[c], t)
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn idle() -> Cockpit {
        Cockpit {
            stick_pitch: 0.0,
            stick_roll: 0.0,
            pedal: 0.0,
            throttle: 1.0,
            collective_deg: 3.0,
            prerotator: 1.0,
            brake: 1.0,
        }
    }

    #[test]
    fn a_history_is_linear_between_rows_and_held_past_them() {
        let mut h = CockpitHistory::starting(idle()).unwrap();
        h.push(
            2.0,
            Cockpit {
                stick_pitch: 1.0,
                brake: 0.0,
                ..idle()
            },
        )
        .unwrap();
        assert_eq!(h.at(1.0).stick_pitch, 0.5);
        assert_eq!(h.at(1.0).brake, 0.5);
        assert_eq!(h.at(9.0).stick_pitch, 1.0);
        assert_eq!(h.at(2.0), h.row(1));
    }

    #[test]
    fn rows_out_of_order_or_out_of_range_are_refused() {
        let mut h = CockpitHistory::starting(idle()).unwrap();
        assert!(h.push(0.0, idle()).unwrap_err().contains("increase"));
        let e = h
            .push(
                1.0,
                Cockpit {
                    throttle: 1.5,
                    ..idle()
                },
            )
            .unwrap_err();
        assert!(e.contains("`throttle`") && e.contains("outside"), "{e}");
        let e = h
            .push(
                1.0,
                Cockpit {
                    pedal: f64::NAN,
                    ..idle()
                },
            )
            .unwrap_err();
        assert!(e.contains("`pedal`"), "{e}");
        assert_eq!(h.len(), 1);
    }
}
