//! The propeller: a blade element at three-quarter radius coupled to axial momentum theory, calibrated so that
//! full pitch gives the aircraft's static thrust, and capped by the engine's power.
//!
//! The blade element carries the dependence on pitch and airspeed (the section's angle of attack falls as the
//! advance ratio grows, and it stalls at high pitch and low speed); the cap is the thrust for which the shaft power
//! κ T (V + v) + P₀ (momentum theory with induced-power factor κ and the element's profile power) equals the
//! engine's power. The propeller turns at constant speed and pushes along the fuselage axis (horizontal).

use super::airfoil::Airfoil;
use super::atmosphere::{Air, Atmosphere, engine_power_ratio};
use super::inflow_angle::inflow_angle;
use crate::bounds::{Bound, Bounded};
use crate::error::{Error, Result};
use crate::real::Real;
use serde::Deserialize;
use std::f64::consts::PI;

/// Propeller and engine (aircraft preset `[propeller]`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PropellerSpec {
    pub blades: usize,
    pub diameter_m: f64,
    pub chord_m: f64,
    pub rpm: f64,
    /// Static thrust at full pitch [N] (the paper's 2943 N).
    pub static_thrust_n: f64,
    /// Blade pitch at three-quarter radius that gives the static thrust [deg].
    pub full_pitch_deg: f64,
    /// The engine's power at sea level [kW].
    pub engine_power_kw: f64,
    /// A turbocharged engine's critical (pressure) altitude, to which it holds its sea-level power [m]; none
    /// for a normally aspirated engine.
    #[serde(default)]
    pub critical_altitude_m: Option<f64>,
    /// Induced power over ideal momentum power (1.1 to 1.2 for propellers).
    pub induced_power_factor: f64,
    /// The propeller's hub from the rotor hub: ahead, up [m] (where the flow solver puts its slipstream).
    pub centre_from_hub_m: [f64; 2],
    pub polars: Vec<String>,
    pub airfoil: String,
}

impl Bounded for PropellerSpec {
    fn bounds(&self) -> Vec<Bound> {
        let mut bounds = vec![
            Bound::new("blades", self.blades as f64, 2.0, 8.0, ""),
            Bound::new("diameter_m", self.diameter_m, 0.5, 4.0, "m"),
            Bound::new("chord_m", self.chord_m, 0.01, 0.5, "m"),
            Bound::new("rpm", self.rpm, 300.0, 6000.0, "rpm"),
            Bound::new("static_thrust_n", self.static_thrust_n, 10.0, 20_000.0, "N"),
            Bound::new("full_pitch_deg", self.full_pitch_deg, 1.0, 45.0, "deg"),
            Bound::new("engine_power_kw", self.engine_power_kw, 1.0, 1000.0, "kW"),
            Bound::new(
                "induced_power_factor",
                self.induced_power_factor,
                1.0,
                2.0,
                "",
            ),
        ];
        if let Some(h) = self.critical_altitude_m {
            bounds.push(Bound::new("critical_altitude_m", h, 0.0, 10_000.0, "m"));
        }
        for v in self.centre_from_hub_m {
            bounds.push(Bound::new("centre_from_hub_m", v, -20.0, 20.0, "m"));
        }
        bounds
    }
}

/// Propeller thrust and the power it takes.
#[derive(Debug, Clone, Copy, Default)]
pub struct PropellerLoads<T = f64> {
    pub thrust: T,
    pub shaft_power: T,
}

#[derive(Debug, Clone)]
pub struct Propeller {
    pub spec: PropellerSpec,
    airfoil: Airfoil,
    air: Air,
    /// Effective blade area N_b c (span) that makes full pitch give the static thrust [m²].
    blade_area: f64,
    /// The engine's power in this air [W].
    power_w: f64,
}

/// The blade element's state at one induced velocity.
struct Element<T> {
    thrust: T,
    /// d(thrust)/d(induced velocity) [N s/m], a value only (it sizes Newton steps).
    thrust_slope: f64,
    profile_power: T,
}

impl Propeller {
    pub fn new(spec: PropellerSpec, airfoil: Airfoil, air: Air) -> Result<Propeller> {
        let power_w = spec.engine_power_kw * 1e3;
        let mut p = Propeller {
            spec,
            airfoil,
            air,
            blade_area: 1.0,
            power_w,
        };
        // Static calibration: at V = 0 momentum theory fixes v = sqrt(T / 2ρA) for the required thrust, and the
        // element with unit area at that inflow gives the thrust per unit area.
        let t = p.spec.static_thrust_n;
        let v = (t / (2.0 * air.density * p.disc_area())).sqrt();
        let unit = p.element(p.spec.full_pitch_deg.to_radians(), 0.0, v).thrust;
        if unit.is_nan() || unit <= 0.0 {
            return Err(Error::input(format!(
                "propeller: full pitch {}° gives no thrust at the static inflow: the section is stalled or at \
                 negative angle of attack",
                p.spec.full_pitch_deg
            )));
        }
        p.blade_area = t / unit;
        Ok(p)
    }

    /// The same propeller in other air (its static thrust was set in the preset's): the engine loses power with
    /// the density as `engine_power_ratio` says.
    pub fn with_air(&self, air: Air) -> Propeller {
        let critical = self
            .spec
            .critical_altitude_m
            .map(|h| Atmosphere::standard_at(h).air().density);
        Propeller {
            air,
            power_w: self.spec.engine_power_kw * 1e3 * engine_power_ratio(air.density, critical),
            ..self.clone()
        }
    }

    /// The engine's power in this air [kW].
    pub fn engine_power_kw(&self) -> f64 {
        self.power_w / 1e3
    }

    pub fn disc_area(&self) -> f64 {
        PI * 0.25 * self.spec.diameter_m * self.spec.diameter_m
    }

    /// The propeller's speed [rad/s].
    pub fn omega(&self) -> f64 {
        self.spec.rpm * PI / 30.0
    }

    fn element<T: Real>(&self, pitch: T, airspeed: T, induced: T) -> Element<T> {
        let rho = self.air.density;
        let r = 0.375 * self.spec.diameter_m;
        let ut = self.omega() * r;
        let up = airspeed + induced;
        let w = (up * up + ut * ut).sqrt();
        let phi = inflow_angle(up, T::from(ut));
        let re = w * rho * self.spec.chord_m / self.air.viscosity;
        let mut k = self.airfoil.coefficients(pitch - phi, re);
        if let Some(factor) = self.air.lift_factor(w) {
            k.cl = k.cl * factor;
            k.cl_alpha *= factor.re();
        }
        // ½ ρ w² A (c_l cos φ - c_d sin φ) with cos φ = ut / w, sin φ = up / w.
        let half_rho_a = 0.5 * rho * self.blade_area;
        let thrust = w * half_rho_a * (k.cl * ut - k.cd * up);
        // d/d(up): the speed grows with up and the angle of attack falls (dα/dup = -ut / w²).
        let (cl, cd, up, w_value) = (k.cl.re(), k.cd.re(), up.re(), w.re());
        let inv_w = 1.0 / w_value.max(1e-9);
        let thrust_slope = half_rho_a
            * ((-k.cl_alpha * ut * ut + cl * ut * up + k.cd_alpha * ut * up - cd * up * up)
                * inv_w
                - cd * w_value);
        Element {
            thrust,
            thrust_slope,
            profile_power: w * half_rho_a * k.cd * ut * ut,
        }
    }

    /// Thrust and shaft power at blade pitch `pitch` [rad] and forward airspeed `airspeed` [m/s], at full
    /// throttle.
    pub fn loads<T: Real>(&self, pitch: T, airspeed: T) -> PropellerLoads<T> {
        self.throttled_loads(pitch, airspeed, 1.0)
    }

    /// `loads` with the engine's power capped at the share `throttle` (0 to 1) of what it has.
    pub fn throttled_loads<T: Real>(
        &self,
        pitch: T,
        airspeed: T,
        throttle: f64,
    ) -> PropellerLoads<T> {
        let rho = self.air.density;
        let area = self.disc_area();
        let v_axial = airspeed.max(T::from(0.0));
        let e = self.induced(pitch, v_axial);
        let p_max = self.power_w * throttle;
        // Shaft power κ T (V + v(T)) + P₀, with v(T) = -V/2 + sqrt(V²/4 + T / 2ρA) (momentum theory).
        let kappa = self.spec.induced_power_factor;
        let two_rho_a = 2.0 * rho * area;
        let half_v = v_axial * 0.5;
        let induced_power = |t: T| t * kappa * (half_v + (half_v * half_v + t / two_rho_a).sqrt());
        let thrust = e.thrust.max(T::from(0.0));
        let shaft_power = induced_power(thrust) + e.profile_power;
        if shaft_power.re() <= p_max {
            return PropellerLoads {
                thrust: e.thrust,
                shaft_power,
            };
        }
        // Power cap: the thrust whose shaft power is the engine's. With u = sqrt(V²/4 + T / 2ρA) the induced
        // power is κ 2ρA (u - V/2)(u + V/2)², increasing and convex in u ≥ V/2: Newton from the thrust asked
        // for (above the root) descends to it monotonically.
        let available = (-e.profile_power + p_max).max(T::from(0.0)) / (kappa * two_rho_a);
        let residual = |u: T| (u - half_v) * (u + half_v) * (u + half_v) - available;
        let slope = |u: T| (u + half_v) * (u * 3.0 - half_v);
        let (hv, target) = (half_v.re(), available.re());
        let mut u = (hv * hv + thrust.re() / two_rho_a).sqrt();
        for _ in 0..60 {
            let f = (u - hv) * (u + hv) * (u + hv) - target;
            let slope = (u + hv) * (3.0 * u - hv);
            let next = (u - f / slope.max(1e-300)).max(hv);
            // Stops where Newton no longer descends (round-off), NaN included.
            if next >= u || next.is_nan() {
                break;
            }
            u = next;
        }
        // The root's derivatives, by the implicit function theorem.
        let u = if T::DERIVATIVES == 0 {
            T::from(u)
        } else {
            let root = T::from(u);
            root - residual(root).perturbation() / slope(root)
        };
        PropellerLoads {
            thrust: (u * u - half_v * half_v) * two_rho_a,
            shaft_power: T::from(p_max),
        }
    }

    /// The element at the induced velocity where its thrust meets momentum theory, 2ρA v (V + v): Newton's
    /// method on the element's own slope from momentum theory's guess, then on the secant through the last two
    /// points, kept inside a bracket that it narrows
    /// (bisection, or doubling while there is no upper end yet, where a step would leave it). With derivatives,
    /// the root's follow from the implicit function theorem, the residual's slope in v by central differences
    /// (the element's own slope interpolates the tables' and is not quite the derivative of their lookup).
    fn induced<T: Real>(&self, pitch: T, v_axial: T) -> Element<T> {
        let (v, e) = self.induced_velocity(pitch.re(), v_axial.re());
        if T::DERIVATIVES == 0 {
            return Element {
                thrust: T::from(e.thrust),
                thrust_slope: e.thrust_slope,
                profile_power: T::from(e.profile_power),
            };
        }
        if v == 0.0 {
            return self.element(pitch, v_axial, T::from(0.0));
        }
        let residual = |v: f64| self.momentum_excess(pitch.re(), v_axial.re(), v).0;
        let h = 1e-6 * (1.0 + v);
        let slope = (residual(v + h) - residual(v - h)) / (2.0 * h);
        let (at_root, _) = self.momentum_excess(pitch, v_axial, T::from(v));
        self.element(pitch, v_axial, T::from(v) - at_root.perturbation() / slope)
    }

    /// The element's thrust less momentum theory's, 2ρA v (V + v), at the induced velocity `v`, and the element.
    fn momentum_excess<T: Real>(&self, pitch: T, v_axial: T, v: T) -> (T, Element<T>) {
        let two_rho_a = 2.0 * self.air.density * self.disc_area();
        let e = self.element(pitch, v_axial, v);
        (e.thrust - (v_axial + v) * (v * two_rho_a), e)
    }

    /// The induced velocity of `induced` and the element there, in plain numbers.
    fn induced_velocity(&self, pitch: f64, v_axial: f64) -> (f64, Element<f64>) {
        let two_rho_a = 2.0 * self.air.density * self.disc_area();
        let g = |v: f64| {
            let (residual, e) = self.momentum_excess(pitch, v_axial, v);
            let slope = e.thrust_slope - two_rho_a * (v_axial + 2.0 * v);
            (residual, slope, e)
        };
        let (g0, _, e0) = g(0.0);
        if g0 <= 0.0 {
            return (0.0, e0);
        }
        // g(0) > 0 and g falls to -∞ with v: the root lies above 0.
        let (mut lo, mut hi) = (0.0, f64::INFINITY);
        let mut v = (g0 / two_rho_a + 0.25 * v_axial * v_axial).sqrt() - 0.5 * v_axial;
        let mut e = e0;
        let mut at = v;
        let mut before: Option<(f64, f64)> = None;
        for _ in 0..200 {
            let (gv, slope, ev) = g(v);
            e = ev;
            at = v;
            if gv > 0.0 {
                lo = v;
            } else {
                hi = v;
            }
            // The element's slope interpolates the tables' and is a few per cent off the derivative of their
            // lookup, which leaves Newton linear: the secant through the last two points is the slope of what
            // is solved, and converges superlinearly.
            let secant = before
                .map(|(v0, g0)| (gv - g0) / (v - v0))
                .filter(|s| s.is_finite() && *s < 0.0);
            before = Some((v, gv));
            let newton = v - gv / secant.unwrap_or(slope);
            let next = if newton > lo && newton < hi {
                newton
            } else if hi.is_finite() {
                0.5 * (lo + hi)
            } else {
                2.0 * lo.max(1.0)
            };
            if (next - v).abs() <= 1e-12 * (1.0 + v) || hi - lo <= 1e-12 * (1.0 + v) {
                break;
            }
            v = next;
        }
        (at, e)
    }
}
