//! The command line's grammar (clap): the options of the DESIGN.md contract.

use super::args::{parse_assignment, parse_axis, parse_condition, parse_limit, parse_range};
use crate::study::{Ask, Axis, ExecutorKind, Fidelity, FidelityPlan, Limit, Model};
use crate::viz::Target;
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "gyrolab",
    version,
    about = "Simulate and optimize the takeoff of a light gyroplane",
    after_help = "Examples:\n  gyrolab                                   the window on the last preset\n  \
                  gyrolab --headless simulate presets/classic.toml --out out\n  \
                  gyrolab --headless optimize presets/jump.toml --out out --condition headwind_mps=5\n\n\
                  Exit status: 0 done, 2 bad input (file, line, key), 1 a failed run, 130/143 stopped.\n\
                  Every option, file and preset key: docs/reference.md."
)]
pub struct Cli {
    /// Run a study without a window.
    #[arg(long)]
    pub headless: bool,
    /// The preset the window opens (default: the last one, else presets/classic.toml).
    pub preset: Option<PathBuf>,
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Where a run is recorded for the Rerun viewer.
#[derive(Args, Default)]
pub struct Record {
    /// Also record the run to FILE for the Rerun viewer (`rerun FILE`).
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<PathBuf>,
    /// Also stream the run to a Rerun viewer: the one running, else one spawned from `rerun` on PATH.
    #[arg(long, conflicts_with = "rrd")]
    pub viewer: bool,
}

impl Record {
    pub fn target(&self) -> Option<Target> {
        match (&self.rrd, self.viewer) {
            (Some(path), _) => Some(Target::File(path.clone())),
            (None, true) => Some(Target::Viewer),
            (None, false) => None,
        }
    }
}

/// The day's conditions over the preset's `[conditions]`.
#[derive(Args, Default)]
pub struct ConditionArgs {
    /// Override a condition of the day, e.g. --condition headwind_mps=5, --condition elevation_m=1500,
    /// --condition surface=long_grass, --condition gust.headwind_mps=3 (keys of the preset's [conditions]).
    #[arg(long = "condition", value_name = "KEY=VALUE", value_parser = parse_condition, allow_hyphen_values = true)]
    pub condition: Vec<(String, String)>,
}

/// The equations of motion, over the preset's `[dynamics] model`.
#[derive(Args, Default, Clone, Copy)]
pub struct DynamicsArgs {
    /// 6dof: the rigid body flown by the pilot model; 3dof: the paper's force balance (default: the preset's
    /// [dynamics] model).
    #[arg(long, value_enum)]
    pub dynamics: Option<Model>,
}

/// What `simulate` and `optimize` take.
/// Where the batches of flights of an optimization or a sweep are flown.
#[derive(Args, Clone, Default)]
pub struct ExecutorArgs {
    /// local: this machine's cores (the default, or the preset's [cluster] executor); slurm: a job array per
    /// batch of flights.
    #[arg(long, value_enum)]
    pub executor: Option<ExecutorKind>,
    /// Override a key of the preset's [cluster] table: partition, time_limit_min, cpus_per_flight, shared_dir,
    /// retries, program (--cluster partition=short).
    #[arg(long = "cluster", value_name = "KEY=VALUE", value_parser = parse_condition, allow_hyphen_values = true)]
    pub cluster: Vec<(String, String)>,
}

#[derive(Args)]
pub struct RunArgs {
    /// The study preset (TOML), e.g. presets/classic.toml.
    pub preset: PathBuf,
    /// The output folder: created if need be, its files published together with manifest.json last.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Override a design parameter's start value, e.g. --set D1=3.5.
    #[arg(long = "set", value_parser = parse_assignment, allow_hyphen_values = true)]
    pub set: Vec<(String, f64)>,
    #[command(flatten)]
    pub conditions: ConditionArgs,
    #[command(flatten)]
    pub dynamics: DynamicsArgs,
    #[command(flatten)]
    pub record: Record,
    /// With the flow solver: write the flow of each flight into DIR/FLIGHT at the flight times of the preset's
    /// [fields] table or --field-times (flow_tT.vtr for ParaView; the speed on the symmetry and the horizontal
    /// plane through the hub as PNG, 0-40 m/s).
    #[arg(long, value_name = "DIR")]
    pub fields: Option<PathBuf>,
    /// The flight times of --fields [s], e.g. --field-times 0,10,17.5.
    #[arg(
        long,
        value_name = "T,...",
        value_delimiter = ',',
        requires = "fields",
        allow_hyphen_values = true
    )]
    pub field_times: Option<Vec<f64>>,
}

/// The form of the procedures an optimization moves.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ProcedureForm {
    /// The preset's takeoff, as the paper draws it.
    Paper,
    /// The paper form first, then free-form curves from its optimum.
    Free,
}

#[derive(Subcommand)]
pub enum Command {
    /// Fly the preset's procedure once: DIR/summary.json, DIR/trajectory.csv.
    #[command(
        after_help = "Examples:\n  gyrolab --headless simulate presets/classic.toml --out out --dynamics 3dof --set D1=3.5\n  \
                      gyrolab --headless simulate presets/classic.toml --out out --procedure out/free_form.csv\n  \
                      gyrolab --headless simulate presets/classic.toml --out out --pilot pilot.csv"
    )]
    Simulate {
        #[command(flatten)]
        run: RunArgs,
        /// The rotor's aerodynamics: bet, blade elements (milliseconds a flight); cfd, the flow solver coupled
        /// to the flight (minutes).
        #[arg(long, value_enum, default_value = "bet")]
        fidelity: Fidelity,
        /// Fly the procedure as one design point, as a sweep (objective: to the target) or the optimizer (value:
        /// on to the safety horizon where the study enforces its limits) flies it, into DIR/point.json alone:
        /// what a cluster's task runs. A flight that fails is a point too (its error in the file).
        #[arg(long, value_enum, conflicts_with_all = ["fields", "rrd", "viewer"])]
        point: Option<Ask>,
        /// Fly a control history instead of the preset's procedure: a CSV with the columns t_s, phi_r_deg,
        /// theta0_deg [s, deg, deg], the controls linear between rows and held past the last (free_form.csv
        /// of an optimization is one).
        #[arg(long, value_name = "FILE.csv", conflicts_with = "set")]
        procedure: Option<PathBuf>,
        /// Fly a pilot's own controls from the cockpit (6 DOF; the trainer's pilot.csv): the columns t_s,
        /// stick_pitch, stick_roll, pedal, throttle, collective_deg, prerotator, brake (README, "Fly it
        /// yourself"), linear between rows and held past the last.
        #[arg(long, value_name = "FILE.csv", conflicts_with_all = ["set", "procedure", "point"])]
        pilot: Option<PathBuf>,
    },
    /// Maximize H at the target distance over the design parameters: DIR/result.json and the initial and optimized
    /// trajectories.
    #[command(
        after_help = "Examples:\n  gyrolab --headless optimize presets/classic.toml --out out --fidelity multi\n  \
                      gyrolab --headless optimize presets/classic.toml --out out --procedure free --knots 32\n  \
                      gyrolab --headless optimize presets/classic.toml --out out --pareto rotor_floor --points 12"
    )]
    Optimize {
        #[command(flatten)]
        run: RunArgs,
        /// multi: optimize with the BET model, then in the flow through the BET model corrected to match it (a
        /// dozen flights in the flow); bet-then-cfd: the BET model, then every flight in the flow.
        #[arg(long, value_enum, default_value = "bet")]
        fidelity: FidelityPlan,
        /// Go on with the run this folder's journal.gyrolab kept (cut short): its finished flights are not flown
        /// again, and the result is the uninterrupted run's.
        #[arg(long)]
        resume: bool,
        #[command(flatten)]
        executor: ExecutorArgs,
        /// paper: the preset's takeoff form; free: then φ_R(t) and θ₀(t) free between --knots knots from the
        /// paper form's optimum (the bound on any procedure; DIR/free_form.csv, result.json free_form).
        #[arg(long, value_enum, default_value = "paper")]
        procedure: ProcedureForm,
        /// The knots of each free-form curve, evenly spaced over the flight to X [default: 32].
        #[arg(long, value_name = "N")]
        knots: Option<usize>,
        /// Then the Pareto front of H(X) against this limit's margin, from the optimum to the safest procedure
        /// found (DIR/pareto.csv, result.json pareto): rotor_floor, touchdown, overspeed, teeter, ground_run
        /// (the metres saved), height_after_target, and in 6 DOF load_factor, bank, tail_strike, pitch_rate.
        /// With the BET model, on this machine's cores.
        #[arg(long, value_name = "MARGIN", value_parser = parse_limit)]
        pareto: Option<Limit>,
        /// The points of the --pareto front, its two ends included.
        #[arg(long, value_name = "N", requires = "pareto", default_value_t = 10)]
        points: usize,
    },
    /// H at the target distance over a grid of one or two parameters: DIR/sweep.csv.
    #[command(
        after_help = "Example: gyrolab --headless sweep presets/classic.toml --out out --param D1=1:8:15 \
                            --param F1=10:20:11"
    )]
    Sweep {
        /// The study preset (TOML).
        preset: PathBuf,
        /// The output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// A swept parameter, NAME=LO:HI:N (once or twice).
        #[arg(long = "param", value_parser = parse_axis, required = true, allow_hyphen_values = true)]
        param: Vec<Axis>,
        /// The value of a parameter that is not swept, e.g. --set D1=3.5.
        #[arg(long = "set", value_parser = parse_assignment, allow_hyphen_values = true)]
        set: Vec<(String, f64)>,
        #[command(flatten)]
        conditions: ConditionArgs,
        #[command(flatten)]
        dynamics: DynamicsArgs,
        #[command(flatten)]
        executor: ExecutorArgs,
    },
    /// Steady level autorotating flight over a speed range: DIR/trim.csv.
    #[command(
        after_help = "Example: gyrolab --headless trim presets/classic.toml --out out --speeds 12:45:1 --modes"
    )]
    Trim {
        /// The study preset (TOML), or an aircraft preset.
        preset: PathBuf,
        /// The output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// The airspeeds, LO:HI:STEP [m/s].
        #[arg(long, value_parser = parse_range)]
        speeds: (f64, f64, f64),
        /// Also trim the 6-DOF aircraft hands off (DIR/trim_6dof.csv) and write its modes of motion about each
        /// trim (DIR/modes.csv).
        #[arg(long)]
        modes: bool,
        #[command(flatten)]
        conditions: ConditionArgs,
    },
    /// The rotor's loads held at one condition, as JSON on stdout.
    #[command(
        after_help = "Example: gyrolab --headless rotor presets/aircraft/g600.toml --rpm 380 --collective 3 \
                            --shaft 8 --airspeed 25 --height 50"
    )]
    Rotor {
        /// An aircraft preset, or a study preset (its aircraft).
        preset: PathBuf,
        /// Rotor speed [rpm].
        #[arg(long)]
        rpm: f64,
        /// Blade collective [deg].
        #[arg(long, allow_negative_numbers = true)]
        collective: f64,
        /// Shaft tilt back from the vertical [deg].
        #[arg(long, allow_negative_numbers = true)]
        shaft: f64,
        /// Horizontal airspeed [m/s].
        #[arg(long)]
        airspeed: f64,
        /// Hub height above the ground [m].
        #[arg(long)]
        height: f64,
        /// bet: blade elements with momentum inflow; cfd: the rotor held in the flow solver until its loads
        /// settle.
        #[arg(long, value_enum, default_value = "bet")]
        fidelity: Fidelity,
        /// With --fidelity cfd: write the flow into DIR (flow.vtr for ParaView; the speed on the symmetry and
        /// the horizontal plane through the hub as PNG).
        #[arg(long, value_name = "DIR")]
        fields: Option<PathBuf>,
        #[command(flatten)]
        conditions: ConditionArgs,
    },
}
