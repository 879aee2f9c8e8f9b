//! The main rotor by blade element theory, integrated numerically over azimuth and radius.
//!
//! Two-bladed teetering rotor, rectangular untwisted blades, no cyclic. At every element the velocities come from
//! the hub velocity in the disc frame, the rotor speed, the induced velocity and the teetering flap motion
//! β(ψ) = -a₁ cos ψ - b₁ sin ψ; the section coefficients come from the airfoil tables at the element's angle of
//! attack (any value: reverse flow and stall included) and Reynolds number. Lift and drag are resolved with the
//! element's own inflow angle.
//!
//! A teetering rotor's flap natural frequency is exactly Ω, so inertia and centrifugal moments cancel for the
//! first harmonic and the flap harmonics are those for which the first-harmonic aerodynamic flap moment vanishes:
//! two equations in (a₁, b₁), solved by Newton's method with the Jacobian assembled in the same pass.
//!
//! Frames: earth x forward along the runway, z up. The shaft is tilted back by φ from the vertical; the disc frame
//! has x_d forward in the disc plane and z_d along the shaft. Azimuth ψ = 0 points aft, the rotor turns
//! counter-clockwise seen from above, so the advancing blade is on the right (ψ = 90°).
//!
//! The pass over the disc that the flap solve and the disc map both walk is in [`pass`]; the section's forces are
//! in [`super::section`], which the virtual blades share.

mod pass;
pub mod teeter;

use super::airfoil::Airfoil;
use super::atmosphere::Air;
use super::disc_map::DiscMap;
use super::quadrature::gauss_legendre;
use super::roots;
use super::section::Section;
use crate::bounds::{Bound, Bounded};
use crate::real::Real;
use serde::Deserialize;
use std::f64::consts::PI;

/// Azimuth stations of the numerical integration (uniform: exact for trigonometric polynomials below this order).
const AZIMUTH_STATIONS: usize = 12;
/// Gauss stations over the lifting span and over the tip-loss zone.
const LIFTING_STATIONS: usize = 8;
const TIP_STATIONS: usize = 2;
/// Newton steps of the flap solve from the linear-theory guess; one from a warm start (the solution of the step
/// before, in a flight). A fixed count keeps the loads a smooth function of the inputs. Each step is one pass over
/// the disc: the loads come from the last pass, carried to the last step's flap to first order (the step is
/// small there, so the error is of its square).
const COLD_FLAP_STEPS: usize = 2;

/// An azimuth station: (sin ψ, cos ψ).
type Azimuth = (f64, f64);
/// A radial station: (r [m], quadrature weight × N_b / N_ψ, inside the lifting span).
type Station = (f64, f64, bool);

/// Blade geometry and mass properties of the main rotor (aircraft preset `[rotor]`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RotorSpec {
    pub blades: usize,
    pub radius_m: f64,
    pub chord_m: f64,
    /// Radius where the aerofoil starts [m].
    pub root_cutout_m: f64,
    /// Prandtl/Wheatley tip-loss factor B: lift acts inboard of B R only.
    pub tip_loss_factor: f64,
    /// Polar moment of inertia of the rotor about the shaft [kg m²].
    pub inertia_kgm2: f64,
    /// Height of the hub above the wheels' contact point [m] (ground effect).
    pub hub_height_m: f64,
    /// XFOIL polar files of the blade section (relative to the aircraft preset).
    pub polars: Vec<String>,
    /// Name of the blade section.
    pub airfoil: String,
}

impl Bounded for RotorSpec {
    /// The blade count is not a range: the model is a two-bladed teetering rotor (checked by the preset).
    fn bounds(&self) -> Vec<Bound> {
        vec![
            Bound::new("radius_m", self.radius_m, 1.0, 10.0, "m"),
            Bound::new("chord_m", self.chord_m, 0.02, 1.0, "m"),
            Bound::new(
                "root_cutout_m",
                self.root_cutout_m,
                0.0,
                0.5 * self.radius_m,
                "m",
            ),
            Bound::new("tip_loss_factor", self.tip_loss_factor, 0.9, 1.0, ""),
            Bound::new("inertia_kgm2", self.inertia_kgm2, 1.0, 5000.0, "kg m^2"),
            Bound::new("hub_height_m", self.hub_height_m, 0.5, 5.0, "m"),
        ]
    }
}

/// The flight condition of the rotor at one instant.
#[derive(Debug, Clone, Copy)]
pub struct RotorCondition<T = f64> {
    /// Rotor speed [rad/s].
    pub omega: T,
    /// Blade collective pitch [rad].
    pub collective: T,
    /// Shaft tilt back from the vertical [rad] (the fuselage is level).
    pub shaft_tilt: T,
    /// Hub velocity relative to the air, earth frame (x forward, z up) [m/s].
    pub velocity: [T; 2],
    /// Hub height above the ground [m].
    pub height: T,
}

/// Time-averaged rotor loads at one instant.
#[derive(Debug, Clone, Copy, Default)]
pub struct RotorLoads<T = f64> {
    /// Along the shaft, up [N].
    pub thrust: T,
    /// In the disc plane, rearward [N].
    pub h_force: T,
    /// In the disc plane, to the left [N].
    pub side_force: T,
    /// Aerodynamic torque about the shaft, positive when it drives the rotor [N m].
    pub torque: T,
    /// Longitudinal flap (positive: disc tilted back) and lateral flap [rad].
    pub flap_a1: T,
    pub flap_b1: T,
    /// Induced velocity at the disc after ground effect [m/s].
    pub induced_velocity: T,
    /// Rotor force in the earth frame (x, z) [N].
    pub force: [T; 2],
}

/// The rotor model: geometry, section tables and the integration stations.
#[derive(Debug, Clone)]
pub struct BetRotor {
    pub spec: RotorSpec,
    pub airfoil: Airfoil,
    air: Air,
    /// (r, weight × N_b / N_ψ, lifting) for every radial station.
    stations: Vec<Station>,
    azimuth: Vec<Azimuth>,
    /// Zero-lift angle of the section [rad], for the linear-theory first guess of the flap solve.
    zero_lift_angle: f64,
}

/// Disc-frame kinematics shared by the load pass and the inflow equation.
#[derive(Debug, Clone, Copy)]
struct DiscVelocity<T> {
    /// Hub velocity in the disc plane, forward [m/s].
    u: T,
    /// Hub velocity along the shaft, up [m/s] (air flows down through the disc when positive).
    w: T,
    /// Airspeed [m/s].
    speed: T,
    /// (sin φ, cos φ) of the shaft tilt, for the loads' way back to the earth frame.
    tilt: (T, T),
    /// The hub's roll and pitch rates about the pass's x (forward) and y (left) axes [rad/s], where the shaft
    /// turns (the 6-DOF flight): they move each blade element through the air as its flapping does.
    rates: Option<[T; 2]>,
}

impl BetRotor {
    /// The same rotor in other air.
    pub fn with_air(&self, air: Air) -> BetRotor {
        BetRotor::new(self.spec.clone(), self.airfoil.clone(), air)
    }

    pub fn new(spec: RotorSpec, airfoil: Airfoil, air: Air) -> BetRotor {
        let n_b = spec.blades as f64;
        let scale = n_b / AZIMUTH_STATIONS as f64;
        let edge = spec.tip_loss_factor * spec.radius_m;
        let mut stations: Vec<Station> = gauss_legendre(LIFTING_STATIONS, spec.root_cutout_m, edge)
            .into_iter()
            .map(|(r, w)| (r, w * scale, true))
            .collect();
        if spec.tip_loss_factor < 1.0 {
            stations.extend(
                gauss_legendre(TIP_STATIONS, edge, spec.radius_m)
                    .into_iter()
                    .map(|(r, w)| (r, w * scale, false)),
            );
        }
        let azimuth = (0..AZIMUTH_STATIONS)
            .map(|k| (2.0 * PI * k as f64 / AZIMUTH_STATIONS as f64).sin_cos())
            .collect();
        // At the Reynolds number of three-quarter radius at 350 rpm: the guess needs no more.
        let re = air.density * 0.75 * spec.radius_m * 36.7 * spec.chord_m / air.viscosity;
        let k = airfoil.coefficients(0.0, re);
        let zero_lift_angle = -k.cl / k.cl_alpha.max(1.0);
        BetRotor {
            spec,
            airfoil,
            air,
            stations,
            azimuth,
            zero_lift_angle,
        }
    }

    /// The blade section at this rotor's chord in its air.
    pub fn section(&self) -> Section<'_> {
        Section {
            airfoil: &self.airfoil,
            half_rho_c: 0.5 * self.air.density * self.spec.chord_m,
            re_per_speed: self.air.density * self.spec.chord_m / self.air.viscosity,
            air: self.air,
        }
    }

    pub fn disc_area(&self) -> f64 {
        PI * self.spec.radius_m * self.spec.radius_m
    }

    fn disc_velocity<T: Real>(c: &RotorCondition<T>) -> DiscVelocity<T> {
        let (s, co) = c.shaft_tilt.sin_cos();
        let [vx, vz] = c.velocity;
        DiscVelocity {
            u: vx * co + vz * s,
            w: -vx * s + vz * co,
            speed: vx.hypot(vz),
            tilt: (s, co),
            rates: None,
        }
    }

    /// Cheeseman & Bennett's ground-effect factor on the induced velocity, forward-flight form:
    /// v_IGE / v_OGE = 1 - (R / 4z)² / (1 + (V / v)²), with z clamped at R / 2 (the formula is singular at R / 4).
    pub fn ground_factor<T: Real>(&self, height: T, airspeed: T, induced: T) -> T {
        let r = self.spec.radius_m;
        let z = height.max(T::from(0.5 * r));
        let g = (T::from(r) / (z * 4.0)).powi(2);
        let v2 = induced * induced;
        -(g * v2 / (v2 + airspeed * airspeed + 1e-12)) + 1.0
    }

    /// Glauert's momentum thrust for an (out-of-ground-effect) induced velocity `v`: 2 ρ A v V', with V' the
    /// resultant speed of the flow through the disc.
    fn momentum_thrust<T: Real>(&self, d: &DiscVelocity<T>, v: T) -> T {
        v * (2.0 * self.air.density * self.disc_area()) * d.u.hypot(d.w + v)
    }

    /// Apparent mass of the air that the uniform inflow mode accelerates: (8/3) ρ R³ (Pitt & Peters).
    fn apparent_mass(&self) -> f64 {
        8.0 / 3.0 * self.air.density * self.spec.radius_m.powi(3)
    }

    /// Rate of the induced-velocity state: m_a dv/dt = T_BET - T_momentum(v) (Pitt-Peters uniform mode).
    pub fn inflow_rate<T: Real>(
        &self,
        c: &RotorCondition<T>,
        inflow: T,
        loads: &RotorLoads<T>,
    ) -> T {
        let d = Self::disc_velocity(c);
        (loads.thrust - self.momentum_thrust(&d, inflow)) / self.apparent_mass()
    }

    /// Loads for the induced-velocity state `inflow` (out of ground effect; the ground factor is applied here),
    /// the flap solved from linear theory's first guess.
    pub fn loads<T: Real>(&self, c: &RotorCondition<T>, inflow: T) -> RotorLoads<T> {
        let d = Self::disc_velocity(c);
        let v_disc = inflow * self.ground_factor(c.height, d.speed, inflow);
        // First guess from linear theory, a₁ = 2μ (4/3 θ_eff - λ) / (1 - μ²/2), b₁ = 0 (no coning on a teetering
        // rotor): Newton then converges in two steps.
        let omega_r = (c.omega * self.spec.radius_m).max(T::from(1e-6));
        let (mu, lambda) = (d.u / omega_r, (d.w + v_disc) / omega_r);
        let guess = mu * 2.0 * ((c.collective - self.zero_lift_angle) * (4.0 / 3.0) - lambda)
            / (-(mu * 0.5 * mu) + 1.0);
        self.solve_flap(
            c,
            &d,
            v_disc,
            [guess.clamp(-0.5, 0.5), T::from(0.0)],
            COLD_FLAP_STEPS,
        )
    }

    /// As `loads`, the flap solved from `flap` (the solution of a nearby condition) in one Newton step.
    pub fn loads_from<T: Real>(
        &self,
        c: &RotorCondition<T>,
        inflow: T,
        flap: [T; 2],
    ) -> RotorLoads<T> {
        let d = Self::disc_velocity(c);
        let v_disc = inflow * self.ground_factor(c.height, d.speed, inflow);
        self.solve_flap(c, &d, v_disc, flap, 1)
    }

    /// The first-harmonic flap moment left at the loads' flap harmonics, |(⟨M cos ψ⟩, ⟨M sin ψ⟩)| of one blade
    /// [N m]: how well the flap solve converged (one more pass over the disc).
    pub fn flap_residual(&self, c: &RotorCondition, loads: &RotorLoads) -> f64 {
        let pass = self.pass(
            c,
            &Self::disc_velocity(c),
            loads.induced_velocity,
            [loads.flap_a1, loads.flap_b1],
        );
        pass.flap_moment[0].hypot(pass.flap_moment[1]) / self.spec.blades as f64
    }

    /// `steps` Newton steps of the flap balance from `flap`, each one pass; the loads of the last pass carried to
    /// its step's result.
    fn solve_flap<T: Real>(
        &self,
        c: &RotorCondition<T>,
        d: &DiscVelocity<T>,
        v_disc: T,
        mut flap: [T; 2],
        steps: usize,
    ) -> RotorLoads<T> {
        let mut disc = [T::from(0.0); 4];
        for _ in 0..steps {
            let pass = self.pass(c, d, v_disc, flap);
            let [[j11, j12], [j21, j22]] = pass.jacobian;
            let det = j11 * j22 - j12 * j21;
            let [r1, r2] = pass.flap_moment;
            // Teetering stops limit the flapping; keep Newton inside a physical range.
            let next = if det.abs() < 1e-30 || !det.is_finite() {
                flap
            } else {
                [
                    (flap[0] - (r1 * j22 - r2 * j12) / det).clamp(-0.5, 0.5),
                    (flap[1] - (r1 * -j21 + r2 * j11) / det).clamp(-0.5, 0.5),
                ]
            };
            let step = [next[0] - flap[0], next[1] - flap[1]];
            for (load, (&value, slope)) in disc.iter_mut().zip(pass.loads.iter().zip(&pass.slopes))
            {
                *load = value + step[0] * slope[0] + step[1] * slope[1];
            }
            flap = next;
        }
        let [thrust, forward, side, torque] = disc;
        let (s, co) = d.tilt;
        // Disc frame → earth frame: shaft axis (-sin φ, cos φ), forward disc axis (cos φ, sin φ).
        let fx = -(thrust * s) + forward * co;
        let fz = thrust * co + forward * s;
        RotorLoads {
            thrust,
            h_force: -forward,
            side_force: side,
            torque,
            flap_a1: flap[0],
            flap_b1: flap[1],
            induced_velocity: v_disc,
            force: [fx, fz],
        }
    }

    /// Steady loads: the induced velocity in equilibrium with the blade-element thrust (the `rotor` command,
    /// trim and the tests). Returns the loads and the out-of-ground-effect induced velocity.
    pub fn steady(&self, c: &RotorCondition) -> (RotorLoads, f64) {
        let d = Self::disc_velocity(c);
        let residual = |v: f64| {
            let l = self.loads(c, v);
            (l.thrust - self.momentum_thrust(&d, v), l)
        };
        // Bracket the root from v = 0, then regula falsi (Illinois) to machine-level accuracy.
        let (f0, l0) = residual(0.0);
        if f0 == 0.0 {
            return (l0, 0.0);
        }
        let v_h = (f0.abs() / (2.0 * self.air.density * self.disc_area()))
            .sqrt()
            .max(0.1);
        let f = |v: f64| residual(v).0;
        let (a, b) = roots::bracket(f, 0.0, f0, f0.signum() * v_h);
        let v = roots::illinois(f, a, b, 1e-10 * (1.0 + v_h));
        (self.loads(c, v), v)
    }

    /// The out-of-ground-effect induced velocity of `steady`. With derivatives, the root's follow from the
    /// implicit function theorem (the residual's slope in v by central differences).
    pub fn steady_inflow<T: Real>(&self, c: &RotorCondition<T>) -> T {
        let plain = RotorCondition {
            omega: c.omega.re(),
            collective: c.collective.re(),
            shaft_tilt: c.shaft_tilt.re(),
            velocity: c.velocity.map(Real::re),
            height: c.height.re(),
        };
        let (loads, v) = self.steady(&plain);
        if T::DERIVATIVES == 0 {
            return T::from(v);
        }
        // The flap solved from its converged harmonics: a step of round-off size, whose derivatives are those
        // of the solution (`section::Section::slopes`).
        let flap = [loads.flap_a1, loads.flap_b1];
        let h = 1e-6 * (1.0 + v.abs());
        let slope = (self.thrust_excess(&plain, v + h, flap)
            - self.thrust_excess(&plain, v - h, flap))
            / (2.0 * h);
        let flap = flap.map(T::from);
        T::from(v) - self.thrust_excess(c, T::from(v), flap).perturbation() / slope
    }

    /// Blade-element thrust less momentum theory's for the induced velocity `v`, the flap solved from `flap`:
    /// zero in steady inflow.
    fn thrust_excess<T: Real>(&self, c: &RotorCondition<T>, v: T, flap: [T; 2]) -> T {
        self.loads_from(c, v, flap).thrust - self.momentum_thrust(&Self::disc_velocity(c), v)
    }

    /// The blade-element state over the disc for loads already solved (their flap harmonics and induced
    /// velocity), on a polar grid finer than the integration's: what the disc-loading and inflow fields show.
    pub fn disc_map(
        &self,
        c: &RotorCondition,
        loads: &RotorLoads,
        azimuths: usize,
        radii: usize,
    ) -> DiscMap {
        let (root, tip) = (self.spec.root_cutout_m, self.spec.radius_m);
        let edge = self.spec.tip_loss_factor * tip;
        let radius: Vec<f64> = (0..radii)
            .map(|j| root + (tip - root) * (j as f64 + 0.5) / radii as f64)
            .collect();
        let stations: Vec<Station> = radius.iter().map(|&r| (r, 0.0, r <= edge)).collect();
        let azimuth: Vec<Azimuth> = (0..azimuths)
            .map(|k| (2.0 * PI * k as f64 / azimuths as f64).sin_cos())
            .collect();
        let mut map = DiscMap {
            radius_m: tip,
            root_cutout_m: root,
            azimuths,
            radii: radius.clone(),
            loading: vec![0.0; azimuths * radii],
            inflow: vec![0.0; azimuths * radii],
            alpha: vec![0.0; azimuths * radii],
        };
        let n_b = self.spec.blades as f64;
        self.pass_over(
            c,
            &Self::disc_velocity(c),
            loads.induced_velocity,
            [loads.flap_a1, loads.flap_b1],
            (&azimuth, &stations),
            |i, j, e| {
                let k = i * radii + j;
                map.loading[k] = n_b * e.normal_force / (2.0 * PI * radius[j]);
                map.inflow[k] = e.up;
                map.alpha[k] = e.alpha;
            },
        );
        map
    }
}
