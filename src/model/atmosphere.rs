//! The air the aircraft flies in: the International Standard Atmosphere (ICAO Doc 7488, the troposphere) at the
//! field's pressure altitude, at the day's temperature; Sutherland's law for the viscosity; and the engine's
//! power lapse with density.

use crate::bounds::{Bound, Bounded};
use crate::real::Real;
use serde::Deserialize;

/// Standard gravity [m/s²].
pub const GRAVITY: f64 = 9.80665;
/// ISA sea level: pressure [Pa], temperature [K], temperature lapse in the troposphere [K/m].
pub const SEA_LEVEL_PRESSURE: f64 = 101_325.0;
pub const SEA_LEVEL_TEMPERATURE: f64 = 288.15;
const LAPSE: f64 = 0.0065;
/// The specific gas constant of dry air [J/(kg K)] and its ratio of specific heats.
const GAS_CONSTANT: f64 = 287.052_87;
const GAMMA: f64 = 1.4;
/// Sutherland's law for air: μ = μ_ref (T / T_ref)^1.5 (T_ref + S) / (T + S).
const SUTHERLAND_REF: (f64, f64) = (1.716e-5, 273.15);
const SUTHERLAND_S: f64 = 110.4;

#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Air {
    /// Density [kg/m³].
    pub density: f64,
    /// Dynamic viscosity [Pa s].
    pub viscosity: f64,
    /// Speed of sound [m/s].
    pub speed_of_sound: f64,
}

impl Default for Air {
    /// ISA sea level.
    fn default() -> Self {
        Air {
            density: 1.225,
            viscosity: 1.789e-5,
            speed_of_sound: 340.3,
        }
    }
}

impl Bounded for Air {
    fn bounds(&self) -> Vec<Bound> {
        vec![
            Bound::new("density", self.density, 0.3, 1.5, "kg/m^3"),
            Bound::new("viscosity", self.viscosity, 1e-6, 1e-4, "Pa s"),
            Bound::new("speed_of_sound", self.speed_of_sound, 200.0, 400.0, "m/s"),
        ]
    }
}

impl Air {
    /// The Prandtl–Glauert factor on lift at `speed` [m/s] in this air, relative to ISA sea level, where the
    /// polars' Mach numbers were taken: √(1 − M₀²) / √(1 − M²) (Mach held below 0.9); `None` in sea-level air.
    #[inline(always)]
    pub fn lift_factor<T: Real>(&self, speed: T) -> Option<T> {
        let sea_level = Air::default().speed_of_sound;
        if self.speed_of_sound == sea_level {
            return None;
        }
        let beta = |a: f64| (-(speed / a).min(T::from(0.9)).powi(2) + 1.0).sqrt();
        Some(beta(sea_level) / beta(self.speed_of_sound))
    }
}

/// The air at a field: its pressure altitude and the temperature there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Atmosphere {
    /// Pressure altitude of the field [m].
    pub elevation_m: f64,
    /// Outside air temperature [°C].
    pub temperature_c: f64,
}

impl Atmosphere {
    /// ISA sea level, 15 °C.
    pub const STANDARD: Atmosphere = Atmosphere {
        elevation_m: 0.0,
        temperature_c: 15.0,
    };

    /// The standard day at `elevation_m`: ISA's temperature there.
    pub fn standard_at(elevation_m: f64) -> Atmosphere {
        Atmosphere {
            elevation_m,
            temperature_c: isa_temperature(elevation_m) - 273.15,
        }
    }

    /// Static pressure: ISA's at the pressure altitude [Pa].
    pub fn pressure(&self) -> f64 {
        let ratio = isa_temperature(self.elevation_m) / SEA_LEVEL_TEMPERATURE;
        SEA_LEVEL_PRESSURE * ratio.powf(GRAVITY / (GAS_CONSTANT * LAPSE))
    }

    /// Temperature [K].
    pub fn temperature(&self) -> f64 {
        self.temperature_c + 273.15
    }

    /// Density, viscosity and speed of sound.
    pub fn air(&self) -> Air {
        let t = self.temperature();
        let (mu_ref, t_ref) = SUTHERLAND_REF;
        Air {
            density: self.pressure() / (GAS_CONSTANT * t),
            viscosity: mu_ref * (t / t_ref).powf(1.5) * (t_ref + SUTHERLAND_S) / (t + SUTHERLAND_S),
            speed_of_sound: (GAMMA * GAS_CONSTANT * t).sqrt(),
        }
    }

    /// The altitude of the standard atmosphere with this density [m] (troposphere).
    pub fn density_altitude(&self) -> f64 {
        let sigma = self.air().density / standard_sea_level_density();
        let exponent = GRAVITY / (GAS_CONSTANT * LAPSE) - 1.0;
        SEA_LEVEL_TEMPERATURE / LAPSE * (1.0 - sigma.powf(1.0 / exponent))
    }
}

/// ISA temperature at pressure altitude `h` [K] (troposphere: 11 km and below).
fn isa_temperature(h: f64) -> f64 {
    SEA_LEVEL_TEMPERATURE - LAPSE * h
}

/// ISA sea-level density [kg/m³], from the same constants.
pub fn standard_sea_level_density() -> f64 {
    SEA_LEVEL_PRESSURE / (GAS_CONSTANT * SEA_LEVEL_TEMPERATURE)
}

/// The power a piston engine gives at `density` over its sea-level power. A normally aspirated engine loses power
/// with the density ratio σ as P / P₀ = 1.132 σ − 0.132 (Gagg and Ferrar, NACA TN 503, 1934; the law of most
/// light-aircraft performance tables). A turbocharged one holds its sea-level power up to the density of its
/// critical altitude, and loses it by the same law beyond, relative to that density.
pub fn engine_power_ratio(density: f64, critical_density: Option<f64>) -> f64 {
    let gagg_ferrar = |sigma: f64| (1.132 * sigma - 0.132).max(0.0);
    match critical_density {
        Some(critical) if density >= critical => 1.0,
        Some(critical) => gagg_ferrar(density / critical),
        None => gagg_ferrar(density / standard_sea_level_density()),
    }
}
