//! The JSON of the result files: summary.json of a simulation, result.json of an optimization (DESIGN.md
//! contract, plus what a user needs to judge the result).

use super::results::PARETO_FILE;
use crate::control::Form;
use crate::optim::{FEASIBLE_SLACK, StateMargin};
use crate::sim::{Sample, Trajectory};
use crate::study::{Evaluation, Fidelity, Margin, Model, Optimization, Pareto, Study};
use crate::vbm::GridReport;
use serde_json::{Map, Value, json};

/// The summary.json object of a simulated procedure.
pub fn summary_json(study: &Study, eval: &Evaluation, fidelity: Fidelity) -> Value {
    let traj = &eval.trajectory;
    let constraints: Vec<Value> = eval
        .constraint_slack
        .iter()
        .map(|(name, slack)| json!({"constraint": name, "slack": slack, "holds": *slack <= FEASIBLE_SLACK}))
        .collect();
    json!({
        "study": study.name,
        "scenario": study.takeoff,
        "aircraft": study.aircraft.name,
        "objective_m": eval.objective_m,
        "target_distance_m": study.setup.target_distance_m,
        "target_time_s": traj.target.map(|c| c.t),
        "liftoff_time_s": traj.liftoff.map(|c| c.t),
        "liftoff_distance_m": traj.liftoff.map(|c| c.x),
        "ground_run_m": traj.liftoff.map(|c| c.x),
        "liftoff_airspeed_mps": traj.liftoff.map(|c| c.airspeed),
        "max_rotor_rpm": traj.max_rotor_rpm(),
        "min_rotor_rpm": traj.min_rotor_rpm(),
        "touchdown_time_s": traj.touchdown_time(),
        "final_time_s": traj.final_time(),
        "fidelity": fidelity.key(),
        "params": params_json(study, &eval.params),
        "feasible": eval.feasible,
        "constraints": constraints,
        "conditions": conditions_json(study),
        "safety": safety_json(study, &eval.margins, None),
        "flow_grid": eval.flow_grid.as_deref().map(flow_grid_json),
    })
    .as_object()
    .cloned()
    .map(|mut fields| {
        fields.extend(dynamics_json(study, traj));
        Value::Object(fields)
    })
    .unwrap_or_default()
}

/// The dynamics a flight was flown with and, in 6 DOF, what its attitude and its wheels did.
fn dynamics_json(study: &Study, traj: &Trajectory) -> Map<String, Value> {
    let mut fields = Map::new();
    fields.insert("dynamics".into(), json!(study.dynamics.model.key()));
    if study.dynamics.model == Model::SixDof {
        let body = json!({
            "nose_wheel_liftoff_s": traj.nose_wheel_liftoff_time(),
            "pitch_at_liftoff_deg": traj.pitch_at_liftoff().map(f64::to_degrees),
            "max_bank_deg": traj.max_abs(|s| s.body.euler[0]).to_degrees(),
            "max_lateral_deviation_m": traj.max_abs(Sample::lateral),
            "min_load_factor": traj.min_load_factor(),
        });
        fields.extend(body.as_object().cloned().unwrap_or_default());
    }
    fields
}

/// How finely a flight's flow resolved its rotor.
fn flow_grid_json(g: &GridReport) -> Value {
    json!({
        "cells": g.cells,
        "disc_cells_per_radius": g.disc_cells_per_radius,
        "disc_cells_across": g.disc_cells_across,
        "smallest_cell_m": g.smallest_cell_m,
    })
}

/// The safety limits of a flight: the horizon they were watched over, whether the optimizer had to respect
/// them, and each limit with its bound, the flight's worst value and the margin (with the optimizer's
/// multiplier where there is one: the objective gained per unit of margin given up).
fn safety_json(study: &Study, margins: &[Margin], state: Option<&[StateMargin]>) -> Value {
    let limits: Vec<Value> = margins
        .iter()
        .map(|m| {
            let mut v = json!({
                "limit": m.limit,
                "what": m.limit.describe(),
                "unit": m.limit.unit(),
                "bound": m.bound,
                "worst": m.worst,
                "margin": m.margin,
                "holds": m.holds(),
            });
            let held = state.and_then(|s| s.iter().find(|s| s.name == m.limit.key()));
            if let (Some(map), Some(s)) = (v.as_object_mut(), held) {
                map.insert("multiplier".into(), json!(s.multiplier));
            }
            v
        })
        .collect();
    json!({
        "horizon_s": study.safety.horizon_s,
        "enforced": study.safety.enforce,
        "holds": margins.iter().all(Margin::holds),
        "limits": limits,
    })
}

/// The study's conditions, with the air and the engine power they make.
fn conditions_json(study: &Study) -> Value {
    study
        .conditions
        .json(study.aircraft.propeller.engine_power_kw())
}

/// A parameter vector as a JSON object name → value.
/// The design parameters by name; a free form's as its curves (`knots_s`, `phi_r_deg`, `theta0_deg`), a pilot's
/// flight as its history's rows and length (`pilot_rows`, `pilot_until_s`); but for a list that has none of them (the finite-difference steps of analytic gradients).
fn params_json(study: &Study, values: &[f64]) -> Value {
    match &study.form {
        Form::Free(knots) if values.len() == 2 * knots.len() => {
            let (phi_r, theta0) = values.split_at(knots.len());
            json!({"knots_s": knots.times(), "phi_r_deg": phi_r, "theta0_deg": theta0})
        }
        // No parameters: the history's extent says what was flown.
        Form::Cockpit(history) => {
            json!({"pilot_rows": history.len(), "pilot_until_s": history.times().last()})
        }
        _ => study
            .parameters
            .iter()
            .zip(values)
            .map(|(p, v)| (p.name.clone(), json!(v)))
            .collect::<Map<String, Value>>()
            .into(),
    }
}

/// The result.json object of an optimization (DESIGN.md contract, plus the gradient, the active constraints and
/// the finite-difference settings that a user needs to judge the optimum): its last stage's result, with every
/// stage's in `stages` and the totals over them.
pub fn result_json(study: &Study, r: &Optimization) -> Value {
    let stages: Vec<&Optimization> = r.stages();
    let mut fields = stage_json(study, r)
        .as_object()
        .cloned()
        .unwrap_or_default();
    fields.insert("plan".into(), json!(r.plan().key()));
    fields.insert("evaluations_total".into(), json!(r.evaluations_total()));
    fields.insert(
        "wall_time_s".into(),
        json!(stages.iter().map(|s| s.wall_time_s).sum::<f64>()),
    );
    fields.insert("threads".into(), json!(rayon::current_num_threads()));
    fields.insert(
        "stages".into(),
        stages.iter().map(|s| stage_json(study, s)).collect(),
    );
    Value::Object(fields)
}

/// result.json's `free_form`: the free-form optimization from the paper form's optimum (its stage, with the
/// curves as `params`), its H(X), its knots, and the share of it the paper form's optimum `paper_m` reaches.
pub fn free_form_json(study: &Study, f: &Optimization, paper_m: f64) -> Value {
    let mut fields = stage_json(study, f)
        .as_object()
        .cloned()
        .unwrap_or_default();
    fields.insert("objective_m".into(), json!(f.optimized.objective_m));
    fields.insert("knots".into(), json!(study.parameters.len() / 2));
    fields.insert("params".into(), params_json(study, &f.optimized.params));
    fields.insert("paper_optimum_m".into(), json!(paper_m));
    fields.insert(
        "paper_share".into(),
        json!(paper_m / f.optimized.objective_m),
    );
    fields.insert("wall_time_s".into(), json!(f.wall_time_s));
    Value::Object(fields)
}

/// result.json's `pareto`: the limit traded, each point's required and kept margin, H(X), safety and
/// parameters, from the optimum to the safest procedure (as pareto.csv).
pub fn pareto_json(study: &Study, p: &Pareto) -> Value {
    let points: Vec<Value> = p
        .points
        .iter()
        .map(|q| {
            json!({
                "required_margin": q.required_margin,
                "margin": q.margin,
                "worst": q.worst,
                "objective_m": q.evaluation.objective_m,
                "ground_run_m": q.evaluation.trajectory.liftoff.map(|c| c.x),
                "safe": q.evaluation.safe(),
                "dominated": q.dominated,
                "iterations": q.iterations,
                "evaluations": q.evaluations,
                "stop_description": q.stop,
                "solved_from": q.sweep.map(|s| s.key()),
                "params": params_json(study, &q.evaluation.params),
            })
        })
        .collect();
    json!({
        "limit": p.limit,
        "what": p.limit.describe(),
        "unit": p.limit.unit(),
        "ground_run_reference_m": p.ground_run_reference_m,
        "file": PARETO_FILE,
        "flights": p.flights,
        "points": points,
    })
}

/// One stage of an optimization: its fidelity, the study's start and its optimum flown at that fidelity, and
/// its iterations from the point it started at.
fn stage_json(study: &Study, r: &Optimization) -> Value {
    let o = &r.outcome;
    let end = |e: &Evaluation, state: Option<&[StateMargin]>| {
        let mut v = json!({
            "params": params_json(study, &e.params),
            "objective_m": e.objective_m,
            "feasible": e.feasible,
            "liftoff_time_s": e.trajectory.liftoff.map(|c| c.t),
            "liftoff_distance_m": e.trajectory.liftoff.map(|c| c.x),
            "ground_run_m": e.trajectory.liftoff.map(|c| c.x),
            "liftoff_airspeed_mps": e.trajectory.liftoff.map(|c| c.airspeed),
            "max_rotor_rpm": e.trajectory.max_rotor_rpm(),
            "min_rotor_rpm": e.trajectory.min_rotor_rpm(),
            "touchdown_time_s": e.trajectory.touchdown_time(),
            "safety": safety_json(study, &e.margins, state),
        });
        if let Some(fields) = v.as_object_mut() {
            fields.extend(dynamics_json(study, &e.trajectory));
        }
        v
    };
    let iterations: Vec<Value> = o
        .iterations
        .iter()
        .map(|it| {
            json!({
                "iteration": it.iteration,
                "objective_m": it.value,
                "params": params_json(study, &it.x),
                "evaluations": it.evaluations,
                "projected_gradient": it.projected_gradient,
                "margins": it.margins,
            })
        })
        .collect();
    json!({
        "study": study.name,
        "scenario": study.takeoff,
        "target_distance_m": study.setup.target_distance_m,
        "fidelity": r.fidelity.key(),
        "dynamics": study.dynamics.model.key(),
        // The fidelity whose model, corrected to match these flights, was optimized in their place.
        "surrogate": r.surrogate.map(Fidelity::key),
        "conditions": conditions_json(study),
        "initial": end(&r.initial, None),
        "optimized": end(&r.optimized, Some(&o.state)),
        "improvement_m": r.optimized.objective_m - r.initial.objective_m,
        "iterations": iterations,
        "evaluations_total": o.evaluations,
        "stop_reason": o.stop,
        "stop_description": o.stop.describe(),
        "wall_time_s": r.wall_time_s,
        "gradient_m_per_unit": o.gradient.as_ref().map(|g| params_json(study, g)),
        "active_constraints": o.active,
        "state_constraints": o.state,
        "gradient_source": o.gradient_source,
        "noise_m": o.noise,
        "fd_steps": params_json(study, &o.fd_steps),
        "robust": r.robust,
        "flow_grid": r.optimized.flow_grid.as_deref().map(flow_grid_json),
    })
}
