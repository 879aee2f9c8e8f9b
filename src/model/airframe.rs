//! Fuselage drag, the landing gear and the pre-rotator.

use crate::bounds::{Bound, Bounded};
use crate::real::Real;
use serde::Deserialize;

/// Fuselage, tail and gear drag (aircraft preset `[airframe]`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AirframeSpec {
    /// Equivalent flat-plate drag area f = D / q [m²].
    pub drag_area_m2: f64,
    pub fuselage: FuselageSpec,
}

/// The fuselage pod as the flow solver sees it: an ellipsoid, level, on the symmetry plane.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuselageSpec {
    pub length_m: f64,
    pub width_m: f64,
    pub height_m: f64,
    /// Its centre from the rotor hub: ahead, up [m].
    pub centre_from_hub_m: [f64; 2],
}

impl Bounded for AirframeSpec {
    fn bounds(&self) -> Vec<Bound> {
        let body = &self.fuselage;
        let mut bounds = vec![Bound::new(
            "drag_area_m2",
            self.drag_area_m2,
            0.0,
            20.0,
            "m^2",
        )];
        for (key, v) in [
            ("length_m", body.length_m),
            ("width_m", body.width_m),
            ("height_m", body.height_m),
        ] {
            bounds.push(Bound::new(format!("fuselage.{key}"), v, 0.1, 20.0, "m"));
        }
        for v in body.centre_from_hub_m {
            bounds.push(Bound::new(
                "fuselage.centre_from_hub_m",
                v,
                -20.0,
                20.0,
                "m",
            ));
        }
        bounds
    }
}

impl AirframeSpec {
    /// Drag force (x, z) for the velocity (x, z) in still air [N].
    pub fn drag<T: Real>(&self, density: f64, velocity: [T; 2]) -> [T; 2] {
        let speed = velocity[0].hypot(velocity[1]);
        let k = speed * (-0.5 * density * self.drag_area_m2);
        [k * velocity[0], k * velocity[1]]
    }
}

/// Landing gear: a vertical spring and damper at the wheels, rolling and braking friction (preset `[gear]`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GearSpec {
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

impl GearSpec {
    /// Vertical ground reaction for the wheels' height `z` and vertical speed `vz` [N]. Never negative: the ground
    /// pushes, it does not pull.
    pub fn normal_force<T: Real>(&self, z: T, vz: T) -> T {
        if self.in_contact(z.re(), vz.re()) {
            self.push(z, vz)
        } else {
            T::from(0.0)
        }
    }

    /// What the spring and damper would push with at height `z` and vertical speed `vz` [N] (negative: they
    /// would pull, and the wheels leave the ground).
    pub fn push<T: Real>(&self, z: T, vz: T) -> T {
        z * -self.stiffness_n_per_m - vz * self.damping_ns_per_m
    }

    /// Whether the ground pushes: the wheels below the runway and the spring and damper pushing. The force is
    /// continuous where the push reaches zero (a liftoff) and jumps where the wheels meet the runway sinking (a
    /// touchdown): the flight steps to both (`sim`).
    pub fn in_contact(&self, z: f64, vz: f64) -> bool {
        z < 0.0 && self.push(z, vz) > 0.0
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

/// The pre-rotator: an engine-driven clutch that spins the rotor up on the ground (preset `[prerotator]`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrerotatorSpec {
    pub max_torque_nm: f64,
}

impl Bounded for PrerotatorSpec {
    fn bounds(&self) -> Vec<Bound> {
        vec![Bound::new(
            "max_torque_nm",
            self.max_torque_nm,
            0.0,
            1e5,
            "N m",
        )]
    }
}

impl PrerotatorSpec {
    /// Drive torque while engaged: a governor that holds `target` [rad/s], saturating at the maximum torque at a
    /// 5 % speed deficit.
    pub fn torque<T: Real>(&self, omega: T, target: f64) -> T {
        let gain = self.max_torque_nm / (0.05 * target.max(1.0));
        ((-omega + target) * gain).clamp(0.0, self.max_torque_nm)
    }
}
