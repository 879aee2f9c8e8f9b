//! `simulate`: one flight of the preset's procedure (or of a control history); summary.json and trajectory.csv (and the recording, and
//! with `--fields` the flow at the field times).

use super::cli::RunArgs;
use super::signals::Signals;
use super::{ControlFile, flying, print_simulation, warn};
use crate::error::Result;
use crate::output::{SIMULATION_FILES, write_simulation};
use crate::study::{Fidelity, FlightId, RunEvent, Sink};
use crate::viz::Recording;

/// Flies the preset's procedure, or the control history in the file `procedure`.
pub fn run(
    args: &RunArgs,
    fidelity: Fidelity,
    controls: Option<ControlFile>,
    signals: &Signals,
) -> Result<()> {
    let (study, mut writer) = args.study(fidelity)?;
    let study = flying(study, controls)?;
    let (set, mut recording) =
        args.open_outputs(&study, "simulate", SIMULATION_FILES, FlightId::SIMULATION)?;
    let params = study.parameter_values();
    let run = {
        let mut record_event = Recording::sink(&mut recording);
        let mut sink = |e: &RunEvent| {
            writer.event(e);
            record_event(e);
        };
        let stop = signals.cancel().abort;
        study.fly(FlightId::SIMULATION, &params, fidelity, &mut sink, stop)
    };
    let eval = Recording::close(recording, signals.check(run), &warn)?;
    writer.finish()?;
    write_simulation(set.staging(), &study, &eval, fidelity)?;
    signals.check(set.publish())?;
    print_simulation(&eval);
    Ok(())
}
