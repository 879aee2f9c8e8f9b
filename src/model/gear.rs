//! The landing gear. In the paper's 3-DOF model it is one vertical spring and damper at the wheels' contact
//! point with rolling and braking friction; in 6 DOF each contact — the nose wheel, the two main wheels and the
//! tail — is a spring and damper at its own point, with the tyre's rolling and side forces.

use super::vector::Vec3;
use crate::bounds::{Bound, Bounded};
use crate::real::Real;
use serde::Deserialize;

/// Landing gear: a vertical spring and damper at the wheels, rolling and braking friction (preset `[gear]`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearSpec {
    /// The points where the wheels and the tail meet the ground (6 DOF).
    #[serde(default)]
    pub wheels: Option<WheelsSpec>,
    pub stiffness_n_per_m: f64,
    pub damping_ns_per_m: f64,
    pub rolling_friction: f64,
    pub brake_friction: f64,
}

impl Bounded for GearSpec {
    fn bounds(&self) -> Vec<Bound> {
        vec![
            Bound::new("stiffness_n_per_m", self.stiffness_n_per_m, 1e3, 1e7, "N/m"),
            Bound::new("damping_ns_per_m", self.damping_ns_per_m, 0.0, 1e6, "N s/m"),
            Bound::new("rolling_friction", self.rolling_friction, 0.0, 1.0, ""),
            Bound::new("brake_friction", self.brake_friction, 0.0, 2.0, ""),
        ]
    }
}

/// Speed below which friction fades linearly-smoothly to zero [m/s]: avoids a discontinuous sign at rest.
const FRICTION_SPEED: f64 = 0.2;

/// A contact's spring and damper, along the runway's normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spring {
    pub stiffness_n_per_m: f64,
    pub damping_ns_per_m: f64,
}

impl Spring {
    /// What the spring and damper would push with at height `z` rising at `vz` [N] (negative: they would pull,
    /// and the contact leaves the ground); linear, so that the push of (vz, az) is its rate.
    pub fn push<T: Real>(&self, z: T, vz: T) -> T {
        z * -self.stiffness_n_per_m - vz * self.damping_ns_per_m
    }

    /// Whether the ground pushes: the contact below the runway and the spring and damper pushing. The force is
    /// continuous where the push reaches zero (a liftoff) and jumps where the contact meets the runway sinking
    /// (a touchdown): the flight steps to both (`sim`).
    pub fn touches(&self, z: f64, vz: f64) -> bool {
        z < 0.0 && self.push(z, vz) > 0.0
    }

    /// The ground's push [N]: never negative, the ground does not pull.
    pub fn normal_force<T: Real>(&self, z: T, vz: T) -> T {
        if self.touches(z.re(), vz.re()) {
            self.push(z, vz)
        } else {
            T::from(0.0)
        }
    }
}

impl GearSpec {
    /// The lumped gear's spring and damper at the wheels (3 DOF).
    pub fn spring(&self) -> Spring {
        Spring {
            stiffness_n_per_m: self.stiffness_n_per_m,
            damping_ns_per_m: self.damping_ns_per_m,
        }
    }

    /// Horizontal friction for the normal force and the ground speed [N], with the runway surface's (rolling,
    /// braking) coefficients where there is one, else the gear's own.
    pub fn friction<T: Real>(
        &self,
        normal: T,
        vx: T,
        brakes: bool,
        surface: Option<(f64, f64)>,
    ) -> T {
        let (rolling, braking) = surface.unwrap_or((self.rolling_friction, self.brake_friction));
        let mu = if brakes { braking } else { rolling };
        normal * -mu * (vx / FRICTION_SPEED).tanh()
    }
}

/// Where the gear touches the ground, from the rotor hub (aircraft preset `[gear.wheels]`): the contact points
/// of the unloaded tyres, so the main wheels' lie `rotor.hub_height_m` below the hub.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelsSpec {
    /// The main wheels: ahead of the hub, and half the track [m].
    pub main_from_hub_m: [f64; 2],
    /// The nose wheel, ahead of the hub [m] (on the main wheels' ground plane: the aircraft sits level).
    pub nose_from_hub_m: f64,
    /// The tail contact (tail wheel, skid or the V-tail's tips): ahead of the hub (negative: behind), up [m].
    pub tail_from_hub_m: [f64; 2],
    /// Nose-wheel steering at full pedal [deg] (steered through the pedals, linearly).
    pub nose_steering_deg: f64,
    /// Tyre side force per unit load and radian of slip angle, below saturation (cornering coefficient).
    pub cornering_per_rad: f64,
    /// The largest side force per unit load (side friction).
    pub side_friction: f64,
}

impl Bounded for WheelsSpec {
    fn bounds(&self) -> Vec<Bound> {
        let [x, half_track] = self.main_from_hub_m;
        vec![
            Bound::new("wheels.main_from_hub_m", x, -5.0, 5.0, "m"),
            Bound::new("wheels.main_from_hub_m", half_track, 0.2, 5.0, "m"),
            Bound::new(
                "wheels.nose_from_hub_m",
                self.nose_from_hub_m,
                x + 0.2,
                10.0,
                "m",
            ),
            Bound::new(
                "wheels.tail_from_hub_m",
                self.tail_from_hub_m[0],
                -15.0,
                x - 0.2,
                "m",
            ),
            Bound::new(
                "wheels.tail_from_hub_m",
                self.tail_from_hub_m[1],
                -10.0,
                10.0,
                "m",
            ),
            Bound::new(
                "wheels.nose_steering_deg",
                self.nose_steering_deg,
                0.0,
                60.0,
                "deg",
            ),
            Bound::new(
                "wheels.cornering_per_rad",
                self.cornering_per_rad,
                0.1,
                50.0,
                "1/rad",
            ),
            Bound::new("wheels.side_friction", self.side_friction, 0.05, 2.0, ""),
        ]
    }
}

/// Speed below which a tyre's slip angle is measured against this speed instead [m/s]: keeps the side force's
/// slope finite at rest. At 2 m/s the braked aircraft at rest crept sideways at the 0.025 s step (the tyres' side
/// forces the flight's stiffest part there); at 4 m/s it sits still up to that step.
const SLIP_SPEED: f64 = 4.0;

/// One contact of the 6-DOF gear.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Body frame, from the reference point (the main wheels' contact midpoint) [m].
    pub point: [f64; 3],
    pub spring: Spring,
    /// A wheel rolls (with rolling friction and a side force); the tail skid slides.
    pub rolling: bool,
    pub braked: bool,
    pub steered: bool,
}

impl GearSpec {
    /// The 6-DOF contacts for the centre of gravity `cg` (from the hub: ahead, up) and the hub's height above
    /// the ground: each wheel's spring and damper a share of the gear's that the weight compresses all three
    /// alike, so that the aircraft sits level on them as in the 3-DOF model; the tail as stiff as the mains
    /// together; the points are `w`'s (the gear's `[gear.wheels]`). An error where the centre of gravity is
    /// not over the wheels.
    pub fn contacts(
        &self,
        w: &WheelsSpec,
        cg: [f64; 2],
        hub_height_m: f64,
    ) -> Result<[Contact; 4], String> {
        let [main_x, half_track] = w.main_from_hub_m;
        let nose_share = (cg[0] - main_x) / (w.nose_from_hub_m - main_x);
        if !(0.0..1.0).contains(&nose_share) {
            return Err(format!(
                "the centre of gravity ({:.2} m ahead of the hub) is not between the main wheels ({main_x:.2} m) \
                 and the nose wheel ({:.2} m): the aircraft would not stand on its wheels",
                cg[0], w.nose_from_hub_m
            ));
        }
        let from_reference = |x: f64, y: f64, z: f64| [x - main_x, y, z + hub_height_m];
        let (k, c) = (self.stiffness_n_per_m, self.damping_ns_per_m);
        let wheel = |point, share: f64, braked, steered| Contact {
            point,
            spring: Spring {
                stiffness_n_per_m: k * share,
                damping_ns_per_m: c * share,
            },
            rolling: true,
            braked,
            steered,
        };
        let main = 0.5 * (1.0 - nose_share);
        Ok([
            wheel(
                from_reference(w.nose_from_hub_m, 0.0, -hub_height_m),
                nose_share,
                false,
                true,
            ),
            wheel(
                from_reference(main_x, half_track, -hub_height_m),
                main,
                true,
                false,
            ),
            wheel(
                from_reference(main_x, -half_track, -hub_height_m),
                main,
                true,
                false,
            ),
            Contact {
                point: from_reference(w.tail_from_hub_m[0], 0.0, w.tail_from_hub_m[1]),
                spring: self.spring(),
                rolling: false,
                braked: false,
                steered: false,
            },
        ])
    }
}

/// What moves a contact: its height above the runway and its velocity (runway frame), the wheel's heading on the
/// runway (unit, horizontal) and the friction it meets.
#[derive(Debug, Clone, Copy)]
pub struct ContactMotion<T> {
    pub height: T,
    pub velocity: Vec3<T>,
    pub heading: [T; 2],
}

impl Contact {
    /// The ground's force on this contact (runway frame) [N] and its normal part. `friction` is the (rolling,
    /// braking) pair in force, `brake` how hard the brakes are on (0 to 1: the braked wheels' friction between
    /// the two); a sliding contact takes the braking coefficient.
    pub fn force<T: Real>(
        &self,
        m: &ContactMotion<T>,
        brake: f64,
        (rolling, braking): (f64, f64),
        wheels: &WheelsSpec,
    ) -> (Vec3<T>, T) {
        if !self.spring.touches(m.height.re(), m.velocity[2].re()) {
            return ([T::from(0.0); 3], T::from(0.0));
        }
        let normal = self.spring.push(m.height, m.velocity[2]);
        let [hx, hy] = m.heading;
        let along = m.velocity[0] * hx + m.velocity[1] * hy;
        let across = -(m.velocity[0] * hy) + m.velocity[1] * hx;
        let (fa, fc) = if self.rolling {
            let mu = if self.braked {
                rolling * (1.0 - brake) + braking * brake
            } else {
                rolling
            };
            let side = wheels.side_friction;
            let slip_speed = (along * along + SLIP_SPEED * SLIP_SPEED).sqrt();
            (
                normal * -mu * (along / FRICTION_SPEED).tanh(),
                normal * -side * (across * (wheels.cornering_per_rad / side) / slip_speed).tanh(),
            )
        } else {
            // A skid slides against its speed over the ground, whichever way.
            let speed = (along * along + across * across + FRICTION_SPEED * FRICTION_SPEED).sqrt();
            let k = normal * -braking / speed;
            (k * along, k * across)
        };
        let force = [fa * hx - fc * hy, fa * hy + fc * hx, normal];
        (force, normal)
    }
}

/// The unit heading on the runway of a body axis `x` given in the runway frame, turned right by `steer` [rad].
pub fn heading<T: Real>(x: Vec3<T>, steer: T) -> [T; 2] {
    let n = (x[0] * x[0] + x[1] * x[1]).sqrt();
    let (hx, hy) = (x[0] / n, x[1] / n);
    let (s, c) = steer.sin_cos();
    // Turning right is turning about -z.
    [hx * c + hy * s, hy * c - hx * s]
}
