//! The air the aircraft flies in: ISA sea level by default, editable in the aircraft preset.

use serde::Deserialize;

#[derive(Debug, Clone, Copy, Deserialize)]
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

/// Standard gravity [m/s²].
pub const GRAVITY: f64 = 9.80665;
