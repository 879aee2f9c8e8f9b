//! A flight at any instant of the playback: the samples around it interpolated, so the aircraft moves smoothly
//! between the integrator's steps, and the rotor's and propeller's azimuths integrated from their speeds.

use crate::sim::{Sample, Trajectory};

/// What the playback draws of a flight at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub t: f64,
    /// The wheels' contact point: along the runway, and above it (negative while the gear is compressed) [m].
    pub x: f64,
    pub z: f64,
    pub rotor_rpm: f64,
    /// Rotor shaft tilt (as commanded) and blade collective [rad].
    pub phi_r: f64,
    /// The disc's pitch to the horizon, as flown [rad].
    pub disc_pitch: f64,
    pub theta0: f64,
    pub airspeed: f64,
    /// [N]
    pub rotor_thrust: f64,
    pub propeller_thrust: f64,
    pub gear_force: f64,
    /// The rotor's turning since the start [rad].
    pub rotor_azimuth: f64,
    /// Pitch (nose up), roll (right wing down) and yaw (nose right) [rad], and the distance left of the centre
    /// line [m]: zero in 3 DOF.
    pub pitch: f64,
    pub roll: f64,
    pub yaw: f64,
    pub lateral: f64,
    /// The head's tilt back from the body's vertical (the stick's pitch) and the disc's teeter back from the
    /// shaft [rad].
    pub head_pitch: f64,
    pub teeter: f64,
}

impl Pose {
    /// The flight at time `t` (held at its ends); none for a flight without samples.
    pub fn at(trajectory: &Trajectory, t: f64) -> Option<Pose> {
        let (a, b, f) = trajectory.bracket(t)?;
        let mix = |q: fn(&Sample) -> f64| q(a) + f * (q(b) - q(a));
        Some(Pose {
            t: a.t + f * (b.t - a.t),
            x: mix(Sample::distance),
            z: mix(Sample::height),
            rotor_rpm: mix(Sample::rotor_rpm),
            phi_r: mix(|s| s.controls.phi_r),
            disc_pitch: mix(|s| s.condition.shaft_tilt),
            theta0: mix(|s| s.controls.theta0),
            airspeed: mix(Sample::airspeed),
            rotor_thrust: mix(|s| s.rotor.thrust),
            propeller_thrust: mix(|s| s.propeller.thrust),
            gear_force: mix(|s| s.gear_force),
            rotor_azimuth: azimuth(trajectory, t),
            pitch: mix(|s| s.body.euler[1]),
            roll: mix(|s| s.body.euler[0]),
            yaw: mix(|s| s.body.euler[2]),
            lateral: mix(Sample::lateral),
            head_pitch: mix(|s| s.body.stick[0]),
            teeter: mix(|s| s.body.teeter[0]),
        })
    }
}

/// ∫Ω dt from the start to `t` by the trapezoidal rule over the samples (not wrapped: the playback slows it).
fn azimuth(trajectory: &Trajectory, t: f64) -> f64 {
    let omega = |s: &Sample| s.state[crate::sim::state::OMEGA];
    let mut psi = 0.0;
    for w in trajectory.samples.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if b.t <= t {
            psi += 0.5 * (omega(a) + omega(b)) * (b.t - a.t);
        } else {
            if a.t < t {
                psi += omega(a) * (t - a.t);
            }
            break;
        }
    }
    psi
}
