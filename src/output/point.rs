//! point.json: one design point flown as the optimizer or a sweep flies it (`simulate --point`), written by a
//! cluster's task and read back by the executor that sent it. Its numbers go through JSON exactly (shortest
//! round-trip decimals, read back correctly rounded), so a point flown elsewhere is bit for bit the one flown
//! here.

use crate::error::{Error, Result};
use crate::files::{MAX_PRESET_BYTES, read_input, write_json};
use crate::optim::Value;
use crate::study::{Ask, Fidelity, FlightValue, Study};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The file's name in its folder.
pub const POINT_FILE: &str = "point.json";

/// What point.json holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Point {
    /// The program that flew it.
    pub version: String,
    /// The study's [`Study::flight_checksum`].
    pub study: String,
    pub fidelity: Fidelity,
    pub ask: Ask,
    pub params: Vec<f64>,
    /// H(X) and the margins, or why the flight failed.
    pub objective_m: Option<f64>,
    #[serde(default)]
    pub margins: Vec<f64>,
    /// The gradients of H(X) and the margins, where the flight was asked for them (`--point gradient`).
    #[serde(default)]
    pub gradient: Option<Vec<Vec<f64>>>,
    pub error: Option<String>,
}

impl Point {
    pub fn new(
        study: &Study,
        fidelity: Fidelity,
        ask: Ask,
        params: &[f64],
        value: &FlightValue,
    ) -> Point {
        let (objective_m, margins, gradient, error) = match value {
            Ok(v) => (
                Some(v.objective),
                v.margins.clone(),
                v.gradient.clone(),
                None,
            ),
            Err(e) => (None, Vec::new(), None, Some(e.clone())),
        };
        Point {
            version: env!("CARGO_PKG_VERSION").into(),
            study: study.flight_checksum(),
            fidelity,
            ask,
            params: params.to_vec(),
            objective_m,
            margins,
            gradient,
            error,
        }
    }

    /// The flight's value.
    pub fn value(&self) -> FlightValue {
        match (&self.error, self.objective_m) {
            (Some(e), _) => Err(e.clone()),
            (None, Some(objective)) => Ok(Value {
                objective,
                margins: self.margins.clone(),
                gradient: self.gradient.clone(),
            }),
            (None, None) => Err("point.json has neither a value nor an error".into()),
        }
    }
}

/// Writes `DIR/point.json`.
pub fn write_point(dir: &Path, point: &Point) -> Result<()> {
    let json = serde_json::to_value(point).map_err(|e| Error::run(format!("point.json: {e}")))?;
    write_json(&dir.join(POINT_FILE), &json)
}

/// Reads `DIR/point.json` (a small file: at most a preset's size).
pub fn read_point(dir: &Path) -> Result<Point> {
    let path = dir.join(POINT_FILE);
    let text = read_input(&path, "point", MAX_PRESET_BYTES)?;
    serde_json::from_str(&text).map_err(|e| Error::in_file(&path, Some(e.line()), e.to_string()))
}
