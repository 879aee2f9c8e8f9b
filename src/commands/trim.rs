//! `trim`: steady level autorotation over a speed range; trim.csv, a row for every speed asked for.

use super::aircraft_with_conditions;
use super::signals::Signals;
use crate::error::{Error, Result};
use crate::files::write_atomic;
use crate::output::{ResultSet, trim_csv};
use crate::study::trim::{minimum_level_speed, trim_sweep};
use std::path::Path;

/// Trims at LO, LO + STEP, ... up to HI (their count was checked when `--speeds` was read). Fails only when no
/// speed trims.
pub fn run(
    preset: &Path,
    out: &Path,
    (lo, hi, step): (f64, f64, f64),
    conditions: &[(String, String)],
    signals: &Signals,
) -> Result<()> {
    let (ac, _) = aircraft_with_conditions(preset, conditions)?;
    let n = ((hi - lo) / step + 1e-9).floor() as usize + 1;
    let set = ResultSet::open(out, "trim", &["trim.csv"])?;
    let speeds: Vec<f64> = (0..n).map(|i| lo + i as f64 * step).collect();
    let points = signals.check(trim_sweep(&ac, &speeds, signals.cancel().abort))?;
    let trimmed = points.iter().filter(|p| p.is_ok()).count();
    if trimmed == 0 {
        let why = points
            .first()
            .and_then(|p| p.as_ref().err())
            .cloned()
            .unwrap_or_default();
        return Err(Error::run(format!(
            "no airspeed from {lo} to {hi} m/s trims: {why}"
        )));
    }
    write_atomic(
        &set.staging().join("trim.csv"),
        trim_csv(&speeds, &points).as_bytes(),
    )?;
    signals.check(set.publish())?;
    eprintln!(
        "trimmed {trimmed} of {} airspeeds -> {}",
        points.len(),
        out.join("trim.csv").display()
    );
    // The slowest level flight: between the last speed that does not trim and the first that does.
    let first = points.iter().position(|p| p.is_ok());
    if let Some(k) = first.filter(|&k| k > 0)
        && let Ok(p) = &points[k]
    {
        eprintln!(
            "minimum level speed {:.2} m/s (between {} and {} m/s)",
            minimum_level_speed(&ac, speeds[k - 1], p),
            speeds[k - 1],
            speeds[k]
        );
    }
    Ok(())
}
