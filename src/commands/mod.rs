//! The command line: the window by default, `--headless` subcommands for scripts and CI (the DESIGN.md
//! contract). Each subcommand's file only orchestrates: the study runs, [`crate::output`] writes the files and
//! [`crate::viz`] the recording. Every run writes its files as one set ([`crate::output::ResultSet`]) and ends
//! early, cleaning up, on SIGINT or SIGTERM ([`signals`]).

mod args;
mod cli;
mod optimize;
mod point;
mod progress;
mod rotor;
mod signals;
mod simulate;
mod sweep;
mod trim;

pub use args::{
    MAX_SWEEP_POINTS, MAX_TRIM_SPEEDS, parse_assignment, parse_axis, parse_condition, parse_range,
};
pub use cli::Cli;
pub use rotor::RotorQuery;

use crate::control::free_form::check_knot_count;
use crate::error::{Error, Result};
use crate::files::check_output_file;
use crate::model::Aircraft;
use crate::output::{FieldWriter, ResultSet};
use crate::preset::{Preset, load_any, load_cockpit, load_history, load_study_as};
use crate::study::{
    Conditions, Evaluation, Executor, Fidelity, FlightId, Model, Study, check_times,
};
use crate::vbm::FlowSettings;
use crate::viz::{Recording, Target};
use cli::{Command, ConditionArgs, DynamicsArgs, ExecutorArgs, ProcedureForm, Record, RunArgs};
use signals::Signals;
use std::path::{Path, PathBuf};

/// The study run when there is no window to open.
const DEFAULT_PRESET: &str = "presets/classic.toml";
const DEFAULT_OUT: &str = "gyrolab-out";

/// Runs what the command line asks for.
pub fn run(cli: Cli) -> Result<()> {
    let Some(command) = cli.command else {
        if !cli.headless {
            if !crate::app::display_available() {
                eprintln!(
                    "gyrolab: no display (DISPLAY and WAYLAND_DISPLAY are not set) for the window"
                );
            } else {
                match crate::app::run(cli.preset.clone()) {
                    Ok(()) => return Ok(()),
                    Err(e) => eprintln!("gyrolab: the window could not open: {e}"),
                }
            }
        }
        return run_default_study(cli.preset);
    };
    if cli.preset.is_some() {
        return Err(Error::input(
            "a subcommand takes its preset after it: gyrolab --headless simulate PRESET --out DIR",
        ));
    }
    if !cli.headless {
        return Err(Error::input(
            "subcommands run without a window: add --headless",
        ));
    }
    let signals = Signals::install();
    match command {
        Command::Simulate {
            run,
            fidelity,
            point: None,
            procedure,
            pilot,
        } => {
            let controls = match (&procedure, &pilot) {
                (_, Some(pilot)) => Some(ControlFile::Pilot(pilot)),
                (Some(procedure), None) => Some(ControlFile::Procedure(procedure)),
                (None, None) => None,
            };
            simulate::run(&run, fidelity, controls, &signals)
        }
        Command::Simulate {
            run,
            fidelity,
            point: Some(ask),
            procedure,
            pilot: _,
        } => point::run(
            &run,
            fidelity,
            ask,
            procedure.as_deref().map(ControlFile::Procedure),
            &signals,
        ),
        Command::Optimize {
            run,
            fidelity,
            resume,
            executor,
            procedure,
            knots,
            pareto,
            points,
        } => {
            let after = optimize::AfterOptimum {
                free_knots: free_knots(procedure, knots)?,
                pareto: pareto.map(|limit| (limit, points)),
            };
            optimize::run(&run, fidelity, resume, &executor, after, &signals)
        }
        Command::Sweep {
            preset,
            out,
            param,
            set,
            conditions,
            dynamics,
            executor,
        } => sweep::run(
            &preset,
            &out,
            &param,
            &Overrides {
                set: &set,
                conditions: &conditions.condition,
                dynamics: dynamics.dynamics,
            },
            &executor,
            &signals,
        ),
        Command::Trim {
            preset,
            out,
            speeds,
            modes,
            conditions,
        } => trim::run(
            &preset,
            &out,
            (speeds, modes),
            &conditions.condition,
            &signals,
        ),
        Command::Rotor {
            preset,
            rpm,
            collective,
            shaft,
            airspeed,
            height,
            fidelity,
            fields,
            conditions,
        } => {
            let q = RotorQuery {
                rpm,
                collective_deg: collective,
                shaft_deg: shaft,
                airspeed_mps: airspeed,
                height_m: height,
            };
            rotor::run(
                &preset,
                &q,
                fidelity,
                fields.as_deref(),
                &conditions.condition,
                &signals,
            )
        }
    }
}

/// Simulates `preset` (else the default study) headless into gyrolab-out/NAME.
fn run_default_study(preset: Option<PathBuf>) -> Result<()> {
    let preset = preset.unwrap_or(PathBuf::from(DEFAULT_PRESET));
    let name = preset
        .file_stem()
        .map_or("study".into(), |n| n.to_string_lossy());
    let out = PathBuf::from(DEFAULT_OUT).join(name.as_ref());
    eprintln!(
        "gyrolab: running {} headless -> {}",
        preset.display(),
        out.display()
    );
    let args = RunArgs {
        preset,
        out,
        set: Vec::new(),
        conditions: ConditionArgs::default(),
        dynamics: DynamicsArgs::default(),
        record: Record::default(),
        fields: None,
        field_times: None,
    };
    simulate::run(&args, Fidelity::Bet, None, &Signals::install())
}

impl RunArgs {
    /// The study with the `--set` overrides, and the writer of `--fields` for flights whose last fidelity is
    /// `last` (the study's field times set from `--field-times`); asking for fields of flights without a flow,
    /// or at no times, is an input error.
    fn study(&self, last: Fidelity) -> Result<(Study, FieldWriter)> {
        let mut study = study_with_overrides(
            &self.preset,
            &Overrides {
                set: &self.set,
                conditions: &self.conditions.condition,
                dynamics: self.dynamics.dynamics,
            },
        )?;
        let Some(dir) = &self.fields else {
            return Ok((study, FieldWriter::new(None)?));
        };
        if last != Fidelity::Cfd {
            return Err(Error::input(
                "--fields needs --fidelity cfd (or multi): the BET model has no flow field",
            ));
        }
        if let Some(times) = &self.field_times {
            study.field_times_s = check_times(times, study.setup.max_time_s)
                .map_err(|e| Error::input(format!("--field-times: {e}")))?;
        }
        if study.field_times_s.is_empty() {
            return Err(Error::in_file(
                &study.path,
                None,
                "--fields needs flight times: --field-times, or times_s in the preset's [fields] table",
            ));
        }
        Ok((study, FieldWriter::new(Some(dir))?))
    }

    /// The output folder taken for a run of `command` that publishes `files`, and the recording of the run
    /// opened; both checked before anything flies.
    fn open_outputs(
        &self,
        study: &Study,
        command: &str,
        files: &[&str],
        focus: FlightId,
    ) -> Result<(ResultSet, Option<Recording>)> {
        let target = self.record.target();
        if let Some(Target::File(path)) = &target {
            check_output_file(path, "--rrd")?;
        }
        let set = ResultSet::open(&self.out, command, files)?;
        let recording = Recording::open(target.as_ref(), study, focus, &warn)?;
        Ok((set, recording))
    }
}

/// The aircraft of a preset (an aircraft preset, or a study's) in the air of its conditions with the
/// `--condition` overrides (`trim` and `rotor`), and the flow settings it gives (a study's `[flow]` table, else
/// the defaults).
fn aircraft_with_conditions(
    preset: &Path,
    overrides: &[(String, String)],
) -> Result<(Aircraft, FlowSettings)> {
    match load_any(preset)? {
        Preset::Study(mut study) => {
            study.set_conditions(overrides)?;
            Ok((study.aircraft, study.flow))
        }
        Preset::Aircraft(aircraft) => {
            let mut conditions = Conditions::default();
            for (key, value) in overrides {
                conditions
                    .set(key, value)
                    .map_err(|e| Error::input(format!("--condition {key}={value}: {e}")))?;
            }
            let aircraft = if conditions.is_sea_level_standard() {
                *aircraft
            } else {
                aircraft.with_air(conditions.air())
            };
            Ok((aircraft, FlowSettings::default()))
        }
    }
}

/// What a flying command's options change of its preset's study.
pub struct Overrides<'a> {
    /// `--set`: design parameters' start values.
    pub set: &'a [(String, f64)],
    /// `--condition`: the day's conditions.
    pub conditions: &'a [(String, String)],
    /// `--dynamics`: the equations of motion.
    pub dynamics: Option<Model>,
}

/// The study of a preset with the options' overrides applied.
/// The study flying the control history in the file `procedure` (`simulate --procedure`), else as it is.
/// A file of controls a flight flies instead of the preset's procedure.
#[derive(Debug, Clone, Copy)]
pub enum ControlFile<'a> {
    /// A procedure's curves φ_R(t), θ₀(t) (`--procedure`).
    Procedure(&'a Path),
    /// A pilot's controls from the cockpit (`--pilot`).
    Pilot(&'a Path),
}

fn flying(study: Study, controls: Option<ControlFile>) -> Result<Study> {
    match controls {
        None => Ok(study),
        Some(ControlFile::Procedure(path)) => {
            let h = load_history(path)?;
            Ok(study.with_history(h.knots, &h.phi_r_deg, &h.theta0_deg))
        }
        Some(ControlFile::Pilot(path)) => study.from_cockpit(load_cockpit(path)?),
    }
}

/// The knots of a free-form optimization (`--procedure free`, `--knots N`), none for the paper form.
fn free_knots(form: ProcedureForm, knots: Option<usize>) -> Result<Option<usize>> {
    match (form, knots) {
        (ProcedureForm::Paper, None) => Ok(None),
        (ProcedureForm::Paper, Some(_)) => Err(Error::input(
            "--knots sets the free form's knots: add --procedure free",
        )),
        (ProcedureForm::Free, knots) => {
            let n = knots.unwrap_or(DEFAULT_KNOTS);
            check_knot_count(n).map_err(Error::input)?;
            Ok(Some(n))
        }
    }
}

/// The knots of each free-form curve by default.
const DEFAULT_KNOTS: usize = 32;

fn study_with_overrides(preset: &Path, overrides: &Overrides) -> Result<Study> {
    let mut study = load_study_as(preset, overrides.dynamics)?;
    study.set_parameters(overrides.set)?;
    study.set_conditions(overrides.conditions)?;
    Ok(study)
}

/// The executor the study's `[cluster]` table with the options' overrides chooses (made ready: Slurm answers).
fn executor_for(study: &mut Study, args: &ExecutorArgs) -> Result<Box<dyn Executor>> {
    study.set_cluster(&args.cluster)?;
    if let Some(kind) = args.executor {
        study.cluster.executor = kind;
    }
    crate::slurm::executor_for(study)
}

/// The safety limits a flight breaks, one line each: the objective only
/// looks at H(X), this says when the flight around it is one a pilot would not fly.
fn report_unsafe(eval: &Evaluation) {
    for m in eval.margins.iter().filter(|m| !m.holds()) {
        eprintln!(
            "  unsafe: {} ({}): {:.2} {unit} against {:.2} {unit}, by {:.2} {unit}",
            m.limit.key(),
            m.limit.describe(),
            m.worst,
            m.bound,
            -m.margin,
            unit = m.limit.unit()
        );
    }
}

fn print_simulation(eval: &Evaluation) {
    let t = &eval.trajectory;
    let liftoff = t.liftoff.map_or("no liftoff".to_string(), |c| {
        format!("liftoff at t = {:.2} s, x = {:.1} m", c.t, c.x)
    });
    eprintln!(
        "H at target = {:.2} m; {liftoff}; max rotor {:.0} rpm; feasible: {}; safe: {}",
        eval.objective_m,
        t.max_rotor_rpm(),
        eval.feasible,
        eval.safe()
    );
    report_unsafe(eval);
}

/// A warning on the terminal.
fn warn(message: String) {
    eprintln!("gyrolab: {message}");
}
