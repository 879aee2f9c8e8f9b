//! A student pilot for the trainer's tests: flies the classic takeoff by what they see of the flight.

use gyrolab::control::{Assist, Cockpit};
use gyrolab::sim::{Sample, state};
use gyrolab::study::Study;

/// A student flying the classic takeoff by what they see at each frame: brakes off and the pre-rotator out at
/// once, full throttle, the collective at 3°, the disc eased back to 16° to the horizon over 4 s and held there,
/// wings level and on the centre line (the pilot model's gains, without its delay), whatever the study's assist
/// adds.
pub fn student(study: &Study, seen: Option<&Sample>) -> Cockpit {
    let head = study.aircraft.head.expect("a 6-DOF aircraft");
    let (lo, hi) = (
        head.pitch_min_deg.to_radians(),
        head.pitch_max_deg.to_radians(),
    );
    let deg = 1f64.to_radians();
    let (t, [roll, pitch, yaw], [p, q, r], lateral, drift) =
        seen.map_or((0.0, [0.0; 3], [0.0; 3], 0.0, 0.0), |s| {
            (
                s.t,
                s.body.euler,
                s.body.rates,
                s.lateral(),
                s.state[state::VY],
            )
        });
    let disc = 16.0 * deg * (t / 4.0).min(1.0);
    // Commanding the attitude, the stick asks for the disc's pitch itself; else it sets the head's tilt.
    let head_pitch = match study.trainer.assist {
        Assist::Attitude => disc,
        _ => disc - pitch - 0.3 * q,
    };
    let head_roll = -0.3 * roll - 0.15 * p;
    let heading = 3.0 * deg * lateral + 6.0 * deg * drift;
    Cockpit {
        stick_pitch: (2.0 * (head_pitch - lo) / (hi - lo) - 1.0).clamp(-1.0, 1.0),
        stick_roll: (head_roll / head.roll_max_deg.to_radians()).clamp(-1.0, 1.0),
        pedal: (0.006 * (heading - yaw) / deg - 0.002 * r / deg).clamp(-1.0, 1.0),
        throttle: 1.0,
        collective_deg: 3.0,
        prerotator: 0.0,
        brake: 0.0,
    }
}
