//! `simulate --point`: the preset's procedure flown as one design point (as a sweep or the optimizer flies it)
//! into DIR/point.json: what each task of a cluster's job array runs.

use super::cli::RunArgs;
use super::signals::Signals;
use super::{ControlFile, flying};
use crate::error::Result;
use crate::output::{POINT_FILE, Point, ResultSet, write_point};
use crate::study::{Ask, Fidelity, Flight, fly_here};

/// Flies the preset's procedure, or the control history in the file `procedure`, as one point.
pub fn run(
    args: &RunArgs,
    fidelity: Fidelity,
    ask: Ask,
    controls: Option<ControlFile>,
    signals: &Signals,
) -> Result<()> {
    let (study, _) = args.study(fidelity)?;
    let study = flying(study, controls)?;
    let set = ResultSet::open(&args.out, "simulate", &[POINT_FILE])?;
    let params = study.parameter_values();
    let flight = Flight {
        study: &study,
        params: &params,
    };
    let value = fly_here(&flight, fidelity, ask, Some(signals.cancel().abort));
    // A flight a signal cut short is no value of its point: nothing is published.
    signals.check(Ok(()))?;
    write_point(
        set.staging(),
        &Point::new(&study, fidelity, ask, &params, &value),
    )?;
    signals.check(set.publish())?;
    match &value {
        Ok(v) => eprintln!("H at target {:.3} m", v.objective),
        Err(e) => eprintln!("the flight failed: {e}"),
    }
    Ok(())
}
