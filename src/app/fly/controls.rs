//! The cockpit's controls as the student works them from the keyboard or by dragging the on-screen stick: keys
//! move a control at a steady rate while held (a keyboard has no travel of its own), the stick's roll and the
//! pedals spring back to the centre when let go, its pitch, the throttle and the collective stay where they are
//! left, as a trimmed stick and a throttle lever do; P and B switch the pre-rotator's clutch and the brakes.

use crate::control::Cockpit;
use crate::control::cockpit::RANGES;
use egui::{Key, Modifiers};

/// How fast a held key moves its control, per second: the stick and pedals across their whole travel (−1 to 1)
/// in 2 s and 1 s, the throttle from idle to full in 2 s, the collective 2°/s.
const STICK_PITCH_RATE: f64 = 1.0;
const STICK_ROLL_RATE: f64 = 2.0;
const PEDAL_RATE: f64 = 2.0;
const THROTTLE_RATE: f64 = 0.5;
const COLLECTIVE_RATE_DEG: f64 = 2.0;
/// How fast a let-go roll stick and pedals come back to the centre, per second.
const CENTRING_RATE: f64 = 3.0;

/// The keys held (or pressed, for the switches) in one frame.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Keys {
    /// Stick forward, back, left, right: the arrows or W S A D.
    pub forward: bool,
    pub back: bool,
    pub left: bool,
    pub right: bool,
    /// Pedals: Q left, E right.
    pub pedal_left: bool,
    pub pedal_right: bool,
    /// Page Up / Page Down: the throttle; with Shift, the collective.
    pub throttle_up: bool,
    pub throttle_down: bool,
    pub collective_up: bool,
    pub collective_down: bool,
    /// P and B, pressed this frame: the pre-rotator's clutch and the brakes switched.
    pub prerotator: bool,
    pub brake: bool,
}

impl Keys {
    /// The keys as this frame's input has them (none while a text field has the keyboard). The switches are
    /// consumed, so that nothing else takes them.
    pub fn read(ctx: &egui::Context) -> Keys {
        if ctx.text_edit_focused() {
            return Keys::default();
        }
        ctx.input_mut(|i| {
            let down = |a: Key, b: Key| i.key_down(a) || i.key_down(b);
            let shift = i.modifiers.shift;
            let (up, page_down) = (i.key_down(Key::PageUp), i.key_down(Key::PageDown));
            let mut keys = Keys {
                forward: down(Key::ArrowUp, Key::W),
                back: down(Key::ArrowDown, Key::S),
                left: down(Key::ArrowLeft, Key::A),
                right: down(Key::ArrowRight, Key::D),
                pedal_left: i.key_down(Key::Q),
                pedal_right: i.key_down(Key::E),
                throttle_up: up && !shift,
                throttle_down: page_down && !shift,
                collective_up: up && shift,
                collective_down: page_down && shift,
                ..Keys::default()
            };
            keys.prerotator = i.consume_key(Modifiers::NONE, Key::P);
            keys.brake = i.consume_key(Modifiers::NONE, Key::B);
            keys
        })
    }
}

/// The controls after `dt` seconds with `keys` held: each inside its range.
pub fn moved(c: Cockpit, keys: &Keys, dt: f64) -> Cockpit {
    let axis = |plus: bool, minus: bool| f64::from(u8::from(plus)) - f64::from(u8::from(minus));
    let centring = |v: f64, push: f64, rate: f64| {
        if push != 0.0 {
            v + push * rate * dt
        } else {
            v - v.signum() * (CENTRING_RATE * dt).min(v.abs())
        }
    };
    let toggled = |v: f64, pressed: bool| if pressed { 1.0 - v.round() } else { v };
    let channels = [
        c.stick_pitch + axis(keys.back, keys.forward) * STICK_PITCH_RATE * dt,
        centring(c.stick_roll, axis(keys.right, keys.left), STICK_ROLL_RATE),
        centring(c.pedal, axis(keys.pedal_right, keys.pedal_left), PEDAL_RATE),
        c.throttle + axis(keys.throttle_up, keys.throttle_down) * THROTTLE_RATE * dt,
        c.collective_deg
            + axis(keys.collective_up, keys.collective_down) * COLLECTIVE_RATE_DEG * dt,
        toggled(c.prerotator, keys.prerotator),
        toggled(c.brake, keys.brake),
    ];
    let mut out = [0.0; 7];
    for (k, (v, (lo, hi))) in channels.into_iter().zip(RANGES).enumerate() {
        out[k] = v.clamp(lo, hi);
    }
    Cockpit::from_channels(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn centred() -> Cockpit {
        Cockpit {
            stick_pitch: 0.0,
            stick_roll: 0.0,
            pedal: 0.0,
            throttle: 0.5,
            collective_deg: 3.0,
            prerotator: 1.0,
            brake: 1.0,
        }
    }

    #[test]
    fn held_keys_move_their_controls_at_their_rates_and_stay_in_range() {
        let back = Keys {
            back: true,
            right: true,
            throttle_up: true,
            ..Keys::default()
        };
        let c = moved(centred(), &back, 0.5);
        assert!((c.stick_pitch - 0.5).abs() < 1e-12);
        assert!((c.stick_roll - 1.0).abs() < 1e-12);
        assert!((c.throttle - 0.75).abs() < 1e-12);
        let far = moved(c, &back, 10.0);
        assert_eq!(
            (far.stick_pitch, far.stick_roll, far.throttle),
            (1.0, 1.0, 1.0)
        );
    }

    #[test]
    fn the_roll_stick_and_pedals_centre_and_the_switches_toggle() {
        let held = Cockpit {
            stick_roll: 0.6,
            pedal: -0.3,
            stick_pitch: 0.4,
            ..centred()
        };
        let switches = Keys {
            prerotator: true,
            brake: true,
            ..Keys::default()
        };
        let c = moved(held, &switches, 0.1);
        assert!((c.stick_roll - 0.3).abs() < 1e-12);
        assert_eq!(c.pedal, 0.0);
        assert_eq!(c.stick_pitch, 0.4);
        assert_eq!((c.prerotator, c.brake), (0.0, 0.0));
        let back = moved(c, &switches, 0.1);
        assert_eq!((back.prerotator, back.brake), (1.0, 1.0));
    }
}
