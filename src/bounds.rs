//! The ranges a preset's numbers must lie in, declared next to the specs they bound: each spec lists its keys
//! with their values and ranges, and the preset reader checks them all in one place, naming the file, the line
//! and the key of any value outside.

/// A value read from a preset and the range it must lie in.
#[derive(Debug, Clone, PartialEq)]
pub struct Bound {
    /// The key, dotted below the spec's table (e.g. `radius_m`, `fuselage.length_m`).
    pub key: String,
    pub value: f64,
    pub min: f64,
    pub max: f64,
    pub unit: &'static str,
}

impl Bound {
    pub fn new(
        key: impl Into<String>,
        value: f64,
        min: f64,
        max: f64,
        unit: &'static str,
    ) -> Bound {
        Bound {
            key: key.into(),
            value,
            min,
            max,
            unit,
        }
    }

    /// min ≤ value ≤ max (NaN is outside).
    pub fn holds(&self) -> bool {
        self.value >= self.min && self.value <= self.max
    }
}

/// A spec whose numbers have ranges.
pub trait Bounded {
    fn bounds(&self) -> Vec<Bound>;
}

/// A number given as text (a `--condition` or `--cluster` value): finite, or a message that quotes it.
pub fn parse_finite(value: &str) -> Result<f64, String> {
    value
        .trim()
        .parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("`{value}` is not a finite number"))
}

/// The first value of `spec` outside its range, as the message for the command-line option that set it.
pub fn check_option(option: &str, spec: &impl Bounded) -> Result<(), String> {
    match spec.bounds().into_iter().find(|b| !b.holds()) {
        Some(b) => Err(format!(
            "{option} {}: {} is outside the allowed range [{}, {}] {}",
            b.key, b.value, b.min, b.max, b.unit
        )),
        None => Ok(()),
    }
}
