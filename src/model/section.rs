//! A blade section in its air: the forces per unit span of a blade element from the velocities it meets, and
//! how they follow the velocity through the disc. The BET rotor and the flow solver's virtual blades both use it.

use super::airfoil::Airfoil;
use super::atmosphere::Air;
use super::inflow_angle::inflow_angle;
use crate::real::Real;

/// A blade section: its tables, chord and air.
#[derive(Debug, Clone, Copy)]
pub struct Section<'a> {
    pub airfoil: &'a Airfoil,
    /// ½ ρ c [kg/m²].
    pub half_rho_c: f64,
    /// Reynolds number per unit speed, ρ c / μ [s/m].
    pub re_per_speed: f64,
    /// The air, for its compressibility where it is not sea level's (`Air::lift_factor`).
    pub air: Air,
}

/// What a blade element feels.
#[derive(Debug, Clone, Copy)]
pub struct ElementForces<T = f64> {
    pub alpha: T,
    /// Speed of the air over the section in its plane [m/s].
    pub speed: T,
    /// Lift (zero outboard of the tip-loss radius), its slope, and drag coefficients.
    pub cl: T,
    /// Values only, as the tables' (they size the flap solve's Newton steps).
    pub cl_alpha: f64,
    pub cd: T,
    /// Force per unit span along the shaft (thrust) and against the rotation [N/m].
    pub normal: T,
    pub retarding: T,
    /// dc_d/dα [1/rad].
    pub cd_alpha: f64,
}

impl Section<'_> {
    /// The element at pitch `theta` [rad] in the in-plane velocity `ut` (along the chord, towards the leading
    /// edge) and `up` (through the disc, down) [m/s]: lift is normal to the local relative wind, drag along it.
    /// `lifting` is false outboard of the tip-loss radius, where only drag acts.
    #[inline(always)]
    pub fn forces<T: Real>(&self, theta: T, ut: T, up: T, lifting: bool) -> ElementForces<T> {
        let speed = (ut * ut + up * up).sqrt();
        let alpha = theta - inflow_angle(up, ut);
        let k = self.airfoil.coefficients(alpha, speed * self.re_per_speed);
        let (cl, cl_alpha) = match (lifting, self.air.lift_factor(speed)) {
            (false, _) => (T::from(0.0), 0.0),
            (true, None) => (k.cl, k.cl_alpha),
            (true, Some(compressibility)) => {
                (k.cl * compressibility, k.cl_alpha * compressibility.re())
            }
        };
        let q = speed * self.half_rho_c;
        ElementForces {
            alpha,
            speed,
            cl,
            cl_alpha,
            cd: k.cd,
            normal: q * (cl * ut - k.cd * up),
            retarding: q * (cl * up + k.cd * ut),
            cd_alpha: k.cd_alpha,
        }
    }

    /// ∂(normal force)/∂up and ∂(retarding force)/∂up of an element: how the flap moment (for the Newton
    /// iterations of the flap balance) and the loads follow the flap. Values only: they size the Newton step
    /// and carry the loads to its end, so a flight in dual numbers leaves out the derivatives of those sizes,
    /// as small as the steps are (a flight's flap moves little between evaluations): 2e-4 of H(X)'s gradient
    /// against central differences (`tests/flight_gradient.rs`), at half the cost.
    #[inline(always)]
    pub fn slopes<T: Real>(&self, e: &ElementForces<T>, ut: T, up: T) -> (f64, f64) {
        let (ut, up, speed, cl, cd) = (ut.re(), up.re(), e.speed.re(), e.cl.re(), e.cd.re());
        let k = self.half_rho_c / speed.max(1e-9);
        let (uu, tu, tt) = (up * up, ut * up, ut * ut);
        let v2 = speed * speed;
        (
            k * (-e.cl_alpha * tt + (cl + e.cd_alpha) * tu - cd * (uu + v2)),
            k * (cl * (uu + v2) + (cd - e.cl_alpha) * tu - e.cd_alpha * tt),
        )
    }
}
