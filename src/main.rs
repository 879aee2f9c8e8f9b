//! gyrolab command line: the GUI by default, `--headless` subcommands for scripts and CI.

use clap::{Parser, Subcommand};
use gyrolab::headless::{self, Fidelity, RotorQuery};
use gyrolab::{Error, Result};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "gyrolab",
    version,
    about = "Simulate and optimize the takeoff of a light gyroplane"
)]
struct Cli {
    /// Run a study without a window.
    #[arg(long)]
    headless: bool,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Fly the preset's procedure once: DIR/summary.json, DIR/trajectory.csv.
    Simulate {
        preset: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// Override a design parameter's start value, e.g. --set D1=3.5.
        #[arg(long = "set", value_parser = headless::parse_assignment)]
        set: Vec<(String, f64)>,
        #[arg(long, value_enum, default_value = "bet")]
        fidelity: Fidelity,
    },
    /// Steady level autorotating flight over a speed range: DIR/trim.csv.
    Trim {
        preset: PathBuf,
        #[arg(long)]
        out: PathBuf,
        /// LO:HI:STEP in m/s.
        #[arg(long, value_parser = headless::parse_range)]
        speeds: (f64, f64, f64),
    },
    /// The rotor's loads held at one condition, as JSON on stdout.
    Rotor {
        preset: PathBuf,
        #[arg(long)]
        rpm: f64,
        /// Blade collective [deg].
        #[arg(long)]
        collective: f64,
        /// Shaft tilt back from the vertical [deg].
        #[arg(long)]
        shaft: f64,
        /// Horizontal airspeed [m/s].
        #[arg(long)]
        airspeed: f64,
        /// Hub height above the ground [m].
        #[arg(long)]
        height: f64,
        #[arg(long, value_enum, default_value = "bet")]
        fidelity: Fidelity,
    },
}

/// The study run when there is no window to open.
const DEFAULT_PRESET: &str = "presets/classic.toml";
const DEFAULT_OUT: &str = "gyrolab-out/classic";

fn run(cli: Cli) -> Result<()> {
    let Some(command) = cli.command else {
        eprintln!(
            "gyrolab: the workbench window is not part of this build yet; running the default study headless \
             ({DEFAULT_PRESET} -> {DEFAULT_OUT})"
        );
        let eval = headless::simulate(
            DEFAULT_PRESET.as_ref(),
            DEFAULT_OUT.as_ref(),
            &[],
            Fidelity::Bet,
        )?;
        print_simulation(&eval);
        return Ok(());
    };
    if !cli.headless {
        return Err(Error::input(
            "subcommands run without a window: add --headless",
        ));
    }
    match command {
        Command::Simulate {
            preset,
            out,
            set,
            fidelity,
        } => {
            let eval = headless::simulate(&preset, &out, &set, fidelity)?;
            print_simulation(&eval);
        }
        Command::Trim {
            preset,
            out,
            speeds,
        } => {
            let points = headless::trim(&preset, &out, speeds)?;
            eprintln!(
                "trimmed {} airspeeds -> {}",
                points.len(),
                out.join("trim.csv").display()
            );
        }
        Command::Rotor {
            preset,
            rpm,
            collective,
            shaft,
            airspeed,
            height,
            fidelity,
        } => {
            let q = RotorQuery {
                rpm,
                collective_deg: collective,
                shaft_deg: shaft,
                airspeed_mps: airspeed,
                height_m: height,
            };
            let v = headless::rotor(&preset, &q, fidelity)?;
            println!(
                "{}",
                serde_json::to_string_pretty(&v).expect("JSON values serialize")
            );
        }
    }
    Ok(())
}

fn print_simulation(eval: &gyrolab::study::Evaluation) {
    let t = &eval.trajectory;
    let liftoff = t.liftoff.map_or("no liftoff".to_string(), |c| {
        format!("liftoff at t = {:.2} s, x = {:.1} m", c.t, c.x)
    });
    eprintln!(
        "H at target = {:.2} m; {liftoff}; max rotor {:.0} rpm; feasible: {}",
        eval.objective_m,
        t.max_rotor_rpm(),
        eval.feasible
    );
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gyrolab: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
