//! `trim`: steady level autorotation over a speed range; trim.csv, a row for every speed asked for. With
//! `--modes`, the 6-DOF aircraft's hands-off trim at each of them (trim_6dof.csv) and its modes (modes.csv).

use super::aircraft_with_conditions;
use super::signals::Signals;
use crate::control::pilot::PilotSpec;
use crate::error::{Error, Result};
use crate::files::write_atomic;
use crate::model::Aircraft;
use crate::output::{ResultSet, level_flight_csv, modes_csv, trim_csv};
use crate::sim::SixDof;
use crate::study::level_flight::{HandsOff, level_flight_sweep};
use crate::study::modes::{linearize, modes};
use crate::study::trim::{TrimPoint, minimum_level_speed, trim_sweep};
use std::path::Path;

/// Trims at LO, LO + STEP, ... up to HI (their count was checked when `--speeds` was read). Fails only when no
/// speed trims.
pub fn run(
    preset: &Path,
    out: &Path,
    ((lo, hi, step), with_modes): ((f64, f64, f64), bool),
    conditions: &[(String, String)],
    signals: &Signals,
) -> Result<()> {
    let (ac, _) = aircraft_with_conditions(preset, conditions)?;
    // The 6-DOF model is checked before anything is flown: a preset without its tables says so at once.
    let six_dof = with_modes
        .then(|| SixDof::new(&ac, PilotSpec::default()))
        .transpose()
        .map_err(|e| {
            Error::in_file(
                preset,
                None,
                format!("the 6-DOF model of `{}`: {e}", ac.name),
            )
        })?;
    let n = ((hi - lo) / step + 1e-9).floor() as usize + 1;
    let files: &[&str] = if with_modes {
        &["trim.csv", "trim_6dof.csv", "modes.csv"]
    } else {
        &["trim.csv"]
    };
    let set = ResultSet::open(out, "trim", files)?;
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
    if let Some(model) = &six_dof {
        write_modes(&ac, model, (&speeds, &points), set.staging(), signals)?;
    }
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

/// trim_6dof.csv and modes.csv into `dir`, from the 3-DOF trims `points` at `speeds`.
fn write_modes(
    ac: &Aircraft,
    model: &SixDof,
    (speeds, points): (&[f64], &[std::result::Result<TrimPoint, String>]),
    dir: &Path,
    signals: &Signals,
) -> Result<()> {
    let flights = signals.check(level_flight_sweep(
        ac,
        model,
        points,
        signals.cancel().abort,
    ))?;
    let all: Vec<_> = flights
        .iter()
        .flatten()
        .filter_map(|f| {
            let hands_off = HandsOff::new(ac, model.clone(), f.airspeed_mps);
            match modes(&linearize(&hands_off, f), f) {
                Ok(m) => Some((f.airspeed_mps, m)),
                Err(why) => {
                    eprintln!("no modes at {} m/s: {why}", f.airspeed_mps);
                    None
                }
            }
        })
        .collect();
    write_atomic(
        &dir.join("trim_6dof.csv"),
        level_flight_csv(speeds, &flights).as_bytes(),
    )?;
    write_atomic(&dir.join("modes.csv"), modes_csv(&all).as_bytes())?;
    eprintln!(
        "trimmed {} of {} airspeeds hands off in 6 DOF, {} with their modes",
        flights.iter().flatten().count(),
        speeds.len(),
        all.len()
    );
    Ok(())
}
