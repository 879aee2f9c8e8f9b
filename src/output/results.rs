//! The result sets of the commands and of the window's export: every file of a run, the JSON last.

use super::json::{free_form_json, pareto_json, result_json, summary_json};
use super::tables::pareto_csv;
use super::trajectory::trajectory_csv;
use crate::control::Form;
use crate::error::Result;
use crate::files::{write_atomic, write_json};
use crate::study::{Evaluation, Fidelity, FlightId, Optimization, Pareto, Role, Study};
use std::path::Path;

/// The files a simulation publishes.
pub const SIMULATION_FILES: &[&str] = &["summary.json", "trajectory.csv"];

/// The files an optimization with the fidelities `stages` publishes.
pub fn optimization_files(stages: &[Fidelity]) -> Vec<String> {
    let mut files = vec!["result.json".to_string()];
    for (k, &fidelity) in stages.iter().enumerate() {
        for role in [Role::Initial, Role::Optimized] {
            let flight = FlightId::in_stage(role, fidelity, k + 1 < stages.len());
            files.push(format!("trajectory_{flight}.csv"));
        }
    }
    files
}

/// The files of a simulation: trajectory.csv, then summary.json.
pub fn write_simulation(
    out: &Path,
    study: &Study,
    eval: &Evaluation,
    fidelity: Fidelity,
) -> Result<()> {
    write_atomic(
        &out.join("trajectory.csv"),
        trajectory_csv(&eval.trajectory).as_bytes(),
    )?;
    write_json(
        &out.join("summary.json"),
        &summary_json(study, eval, fidelity),
    )
}

/// The files of an optimization: the two trajectories of its result, those of the stages before it (a
/// multi-fidelity study's BET stage: `trajectory_initial_bet.csv`, ...), then result.json.
/// The files a free-form optimization adds.
pub const FREE_FORM_FILES: &[&str] = &["free_form.csv", "trajectory_free_form.csv"];

/// The file a Pareto front adds.
pub const PARETO_FILE: &str = "pareto.csv";

/// Writes an optimization's trajectories and result.json; with `free`, the free-form study and its optimization
/// from this one's optimum, also free_form.csv (the optimum's curves, which `simulate --procedure` flies), its
/// trajectory and result.json's `free_form`; with `front`, the study it was drawn in and the Pareto front,
/// pareto.csv and result.json's `pareto`.
pub fn write_optimization(
    out: &Path,
    study: &Study,
    result: &Optimization,
    free: Option<(&Study, &Optimization)>,
    front: Option<(&Study, &Pareto)>,
) -> Result<()> {
    let stages = result.stages();
    for (k, stage) in stages.iter().enumerate() {
        let earlier = k + 1 < stages.len();
        for (role, eval) in [
            (Role::Initial, &stage.initial),
            (Role::Optimized, &stage.optimized),
        ] {
            let flight = FlightId::in_stage(role, stage.fidelity, earlier);
            write_atomic(
                &out.join(format!("trajectory_{flight}.csv")),
                trajectory_csv(&eval.trajectory).as_bytes(),
            )?;
        }
    }
    let mut json = result_json(study, result);
    if let Some((free_study, f)) = free {
        write_atomic(
            &out.join("free_form.csv"),
            free_form_csv(free_study, &f.optimized.params).as_bytes(),
        )?;
        write_atomic(
            &out.join("trajectory_free_form.csv"),
            trajectory_csv(&f.optimized.trajectory).as_bytes(),
        )?;
        if let Some(fields) = json.as_object_mut() {
            fields.insert(
                "free_form".into(),
                free_form_json(free_study, f, result.optimized.objective_m),
            );
        }
    }
    if let Some((front_study, p)) = front {
        write_atomic(
            &out.join(PARETO_FILE),
            pareto_csv(front_study, p).as_bytes(),
        )?;
        if let Some(fields) = json.as_object_mut() {
            fields.insert("pareto".into(), pareto_json(front_study, p));
        }
    }
    write_json(&out.join("result.json"), &json)
}

/// A free-form procedure's curves as a control history: `t_s`, `phi_r_deg`, `theta0_deg` at each knot, every
/// number as Rust prints it shortest, so that it reads back to the same bits.
fn free_form_csv(study: &Study, values: &[f64]) -> String {
    let Form::Free(knots) = &study.form else {
        return String::new();
    };
    let (phi_r, theta0) = values.split_at(knots.len());
    let mut csv = String::from("t_s,phi_r_deg,theta0_deg\n");
    for ((t, p), q) in knots.times().iter().zip(phi_r).zip(theta0) {
        csv.push_str(&format!("{t},{p},{q}\n"));
    }
    csv
}
