//! `rotor`: the rotor's loads held at one condition, by the BET model or averaged in the flow solver, as JSON.

use super::aircraft_with_conditions;
use super::signals::Signals;
use crate::error::{Error, Result};
use crate::model::rotor::RotorCondition;
use crate::output::{ResultSet, write_rotor_fields};
use crate::study::Fidelity;
use crate::vbm::HeldRotor;
use serde_json::{Value, json};
use std::f64::consts::PI;
use std::path::Path;

/// The rotor held at one condition (`rotor` command).
pub struct RotorQuery {
    pub rpm: f64,
    pub collective_deg: f64,
    pub shaft_deg: f64,
    pub airspeed_mps: f64,
    pub height_m: f64,
}

/// Prints the loads as JSON on stdout.
pub fn run(
    preset: &Path,
    q: &RotorQuery,
    fidelity: Fidelity,
    fields: Option<&Path>,
    conditions: &[(String, String)],
    signals: &Signals,
) -> Result<()> {
    let loads = rotor(preset, q, fidelity, fields, conditions, signals)?;
    let text = serde_json::to_string_pretty(&loads)
        .map_err(|e| Error::run(format!("cannot encode the loads: {e}")))?;
    println!("{text}");
    Ok(())
}

fn rotor(
    preset: &Path,
    q: &RotorQuery,
    fidelity: Fidelity,
    fields: Option<&Path>,
    conditions: &[(String, String)],
    signals: &Signals,
) -> Result<Value> {
    if fields.is_some() && fidelity != Fidelity::Cfd {
        return Err(Error::input(
            "--fields needs --fidelity cfd: the BET model has no flow field",
        ));
    }
    let checks = [
        ("--rpm", q.rpm, 1.0, 2000.0),
        ("--collective", q.collective_deg, -20.0, 30.0),
        ("--shaft", q.shaft_deg, -45.0, 90.0),
        ("--airspeed", q.airspeed_mps, 0.0, 150.0),
        ("--height", q.height_m, 0.0, 1e5),
    ];
    for (flag, v, lo, hi) in checks {
        if !(v >= lo && v <= hi) {
            return Err(Error::input(format!("{flag} {v}: outside [{lo}, {hi}]")));
        }
    }
    let (ac, settings) = aircraft_with_conditions(preset, conditions)?;
    let cond = RotorCondition {
        omega: q.rpm * PI / 30.0,
        collective: q.collective_deg.to_radians(),
        shaft_tilt: q.shaft_deg.to_radians(),
        velocity: [q.airspeed_mps, 0.0],
        height: q.height_m,
    };
    let (bet, induced) = ac.rotor.steady(&cond);
    let (l, flow) = match fidelity {
        Fidelity::Bet => (bet, Value::Null),
        Fidelity::Cfd => {
            let mut case =
                HeldRotor::new(&ac.rotor, &ac.air, &cond, &settings).map_err(Error::input)?;
            let crossing = case.crossing_time(induced);
            let (settle, average) = (1.3 * crossing, 0.7 * crossing);
            let set = fields
                .map(|dir| ResultSet::open(dir, "rotor", &[]))
                .transpose()?;
            let stop = signals.cancel().abort;
            let loads = signals.check(
                case.averaged(cond.omega, cond.collective, settle, average, stop)
                    .map_err(Error::run),
            )?;
            let speed_scale = match set {
                Some(set) => {
                    let top = write_rotor_fields(set.staging(), &case.flow)?;
                    signals.check(set.publish())?;
                    Some(top)
                }
                None => None,
            };
            let g = case.flow.grid();
            let flow = json!({
                "picture_speed_range_mps": speed_scale.map(|top| [0.0, top]),
                "cells": g.n,
                "cell_size_m": g.smallest_cell(),
                "settle_time_s": settle,
                "averaged_over_s": average,
                "turbulence": format!("Smagorinsky LES, C_s = {}", settings.smagorinsky),
            });
            (loads, flow)
        }
    };
    Ok(json!({
        "thrust_n": l.thrust,
        "h_force_n": l.h_force,
        "side_force_n": l.side_force,
        "torque_nm": l.torque,
        "induced_velocity_mps": l.induced_velocity,
        "flap_a1_deg": l.flap_a1.to_degrees(),
        "flap_b1_deg": l.flap_b1.to_degrees(),
        "disc_area_m2": ac.rotor.disc_area(),
        "air_density_kgm3": ac.air.density,
        "fidelity": fidelity,
        "flow": flow,
    }))
}
