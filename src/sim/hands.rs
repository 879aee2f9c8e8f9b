//! The 6-DOF flight's controls at an instant: the pilot model's stick and pedals flying a procedure, or a
//! pilot's own from the cockpit ([`crate::control::cockpit`]) with what the trainer's assist adds to them.

use super::state::STICK;
use super::{Simulator, State};
use crate::control::pilot::smooth_clamp;
use crate::control::{Assist, Cockpit, Form};
use crate::real::Real;
use crate::sim::SixDof;

/// Half-width of the smooth stops of the head and the pedals, in their units' share of the range.
const STOP_ROUNDING: f64 = 0.02;

/// What the pilot's hands set at one instant: the head's tilt [rad] and the pedal (−1 to 1), the shares of the
/// engine's power, of the pre-rotator's drive and of the brakes' friction (0 to 1), and the attitude commanded.
pub(super) struct Hands<T> {
    pub head: (T, T),
    pub pedal: T,
    pub throttle: f64,
    pub clutch: f64,
    pub brake: f64,
    /// The disc's pitch to the horizon the stick commands, where the pilot model holds it [rad].
    pub command: Option<T>,
}

impl SixDof {
    /// The head's tilt from the pilot model's stick states, inside its stops [rad].
    pub(super) fn head_tilt<T: Real>(&self, s: &State<T>) -> (T, T) {
        let h = &self.head;
        let (lo, hi) = (h.pitch_min_deg.to_radians(), h.pitch_max_deg.to_radians());
        let roll = h.roll_max_deg.to_radians();
        (
            smooth_clamp(s[STICK], lo, hi, STOP_ROUNDING * (hi - lo)),
            smooth_clamp(s[STICK + 1], -roll, roll, STOP_ROUNDING * 2.0 * roll),
        )
    }

    fn pedal<T: Real>(s: &State<T>) -> T {
        smooth_clamp(s[STICK + 2], -1.0, 1.0, STOP_ROUNDING * 2.0)
    }

    /// The head's tilt [rad] and the pedal for a pilot's stick and pedal positions (−1 to 1): the stick's travel
    /// spans the head's stops.
    fn head_for<T: Real>(&self, c: &Cockpit) -> ((T, T), T) {
        let h = &self.head;
        let (lo, hi) = (h.pitch_min_deg.to_radians(), h.pitch_max_deg.to_radians());
        let pitch = lo + 0.5 * (c.stick_pitch + 1.0) * (hi - lo);
        let roll = c.stick_roll * h.roll_max_deg.to_radians();
        ((T::from(pitch), T::from(roll)), T::from(c.pedal))
    }
}

impl<T: Real> Simulator<'_, T> {
    /// The controls at `t` in state `s`: a pilot's own from the cockpit (with what the assist adds), else the
    /// pilot model's stick and pedal with full throttle, and the pre-rotator and brakes on until the setup's
    /// times.
    pub(super) fn hands(&self, m: &SixDof, t: f64, s: &State<T>) -> Hands<T> {
        let Form::Cockpit(history) = &self.procedure.form else {
            let on_until = |end: f64| if t < end { 1.0 } else { 0.0 };
            return Hands {
                head: m.head_tilt(s),
                pedal: SixDof::pedal(s),
                throttle: 1.0,
                clutch: on_until(self.setup.prerotator_off_s),
                brake: on_until(self.setup.brakes_off_s),
                command: None,
            };
        };
        let c = history.at(t);
        let ((pitch, roll), pedal) = m.head_for(&c);
        let assist = m.trainer.assist;
        let (roll, pedal) = if assist.lateral() {
            // The pilot model's roll and pedals, the student's added, inside the stops.
            let stop = m.head.roll_max_deg.to_radians();
            (
                smooth_clamp(s[STICK + 1] + roll, -stop, stop, STOP_ROUNDING * 2.0 * stop),
                smooth_clamp(s[STICK + 2] + pedal, -1.0, 1.0, STOP_ROUNDING * 2.0),
            )
        } else {
            (roll, pedal)
        };
        // Commanding the attitude, the stick's travel spans the same angles as the disc's pitch to the horizon,
        // and the pilot model's stick is the head's.
        let (pitch, command) = match assist {
            Assist::Attitude => (m.head_tilt(s).0, Some(pitch)),
            _ => (pitch, None),
        };
        let failed = m
            .trainer
            .engine_failure_s
            .into_iter()
            .chain(self.engine_failed_at())
            .any(|at| t >= at);
        Hands {
            head: (pitch, roll),
            pedal,
            throttle: if failed { 0.0 } else { c.throttle },
            clutch: c.prerotator,
            brake: c.brake,
            command,
        }
    }
}
