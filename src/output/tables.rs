//! The tables of the sweep and trim commands as CSV (trim --modes: the 6-DOF trim's and its modes' too), and a
//! pilot's controls (the trainer's pilot.csv).

use crate::control::CockpitHistory;
use crate::control::cockpit::CHANNELS;
use crate::study::level_flight::LevelFlight;
use crate::study::modes::Mode;
use crate::study::trim::TrimPoint;
use crate::study::{Pareto, Study, SweepPoint};
use std::fmt::Write as _;

/// sweep.csv: the swept parameters (named in `swept`), `objective_m`, `feasible`, `error` (why a flight failed;
/// its `objective_m` is then `NaN`).
pub fn sweep_csv(study: &Study, swept: &[&str], points: &[SweepPoint]) -> String {
    let index: Vec<usize> = swept
        .iter()
        .filter_map(|name| study.parameters.iter().position(|p| p.name == *name))
        .collect();
    let mut csv = String::new();
    for name in swept {
        csv.push_str(name);
        csv.push(',');
    }
    csv.push_str("objective_m,feasible,error\n");
    for p in points {
        for &i in &index {
            let _ = write!(csv, "{},", p.params[i]);
        }
        let _ = match &p.objective {
            Ok(h) => writeln!(csv, "{h},{},", p.feasible),
            Err(e) => writeln!(csv, "NaN,{},\"{}\"", p.feasible, e.replace('"', "'")),
        };
    }
    csv
}

/// pareto.csv: a front's points from the study's optimum to the safest procedure, each with the margin it was
/// held to (empty at the ends), the margin it kept and the traded quantity's worst value (in the limit's unit,
/// named in the columns: `margin_rpm`...), H(X), the ground run, whether every limit held, whether another point
/// beats it, how its optimization ended and which sweep it came from, and its parameters (a free form's knot
/// values).
pub fn pareto_csv(study: &Study, p: &Pareto) -> String {
    let unit = match p.limit.unit() {
        "deg/s" => "dps",
        u => u,
    };
    let mut csv = format!(
        "point,required_margin_{unit},margin_{unit},worst_{unit},objective_m,ground_run_m,safe,dominated,\
         iterations,evaluations,stop,solved_from"
    );
    for q in &study.parameters {
        let _ = write!(csv, ",{}", q.name);
    }
    csv.push('\n');
    for (k, q) in p.points.iter().enumerate() {
        let e = &q.evaluation;
        let optional = |v: Option<f64>| v.map_or(String::new(), |v| v.to_string());
        let _ = write!(
            csv,
            "{k},{},{},{},{},{},{},{},{},{},\"{}\",{}",
            optional(q.required_margin),
            q.margin,
            q.worst,
            e.objective_m,
            optional(e.trajectory.liftoff.map(|c| c.x)),
            e.safe(),
            q.dominated,
            q.iterations,
            q.evaluations,
            q.stop,
            q.sweep.map_or("", |s| s.key())
        );
        for v in &e.params {
            let _ = write!(csv, ",{v}");
        }
        csv.push('\n');
    }
    csv
}

/// trim.csv: steady level autorotating flight at each airspeed asked for; where there is none, `trimmed` is
/// false, the values are empty and `reason` says why.
pub fn trim_csv(speeds: &[f64], points: &[Result<TrimPoint, String>]) -> String {
    let mut csv = String::from(
        "airspeed_mps,rotor_rpm,disc_aoa_deg,collective_deg,prop_thrust_n,power_kw,trimmed,reason\n",
    );
    for (v, p) in speeds.iter().zip(points) {
        let _ = match p {
            Ok(p) => writeln!(
                csv,
                "{:.3},{:.3},{:.4},{:.3},{:.2},{:.4},true,",
                p.airspeed_mps,
                p.rotor_rpm,
                p.disc_aoa_deg,
                p.collective_deg,
                p.prop_thrust_n,
                p.power_kw
            ),
            Err(why) => writeln!(csv, "{v:.3},,,,,,false,\"{}\"", why.replace('"', "'")),
        };
    }
    csv
}

/// trim_6dof.csv: the 6-DOF aircraft's hands-off level flight at each airspeed asked for: its attitude, the
/// stick's and pedal's positions, the rotor; `trimmed` false and `reason` where there is none.
pub fn level_flight_csv(speeds: &[f64], flights: &[Result<LevelFlight, String>]) -> String {
    let mut csv = String::from(
        "airspeed_mps,pitch_deg,bank_deg,head_pitch_deg,head_roll_deg,pedal,rotor_rpm,teeter_long_deg,\
         teeter_lat_deg,prop_pitch_deg,trimmed,reason\n",
    );
    for (v, f) in speeds.iter().zip(flights) {
        let _ = match f {
            Ok(f) => {
                let [head_pitch, head_roll, pedal] = f.stick();
                let [long, lat] = f.teeter_deg();
                writeln!(
                    csv,
                    "{:.3},{:.4},{:.4},{head_pitch:.4},{head_roll:.4},{pedal:.5},{:.3},{long:.4},{lat:.4},{:.4},true,",
                    f.airspeed_mps,
                    f.pitch_deg(),
                    f.bank_deg(),
                    f.rotor_rpm(),
                    f.prop_pitch_deg()
                )
            }
            Err(why) => writeln!(csv, "{v:.3},,,,,,,,,,false,\"{}\"", why.replace('"', "'")),
        };
    }
    csv
}

/// modes.csv: every mode of every trimmed airspeed, slowest first (`period_s` empty for a real root).
pub fn modes_csv(modes: &[(f64, Vec<Mode>)]) -> String {
    let mut csv = String::from("airspeed_mps,mode,real,imag,frequency_rad_s,damping,period_s\n");
    for (speed, list) in modes {
        for m in list {
            let period = m.period().map(|p| format!("{p:.4}")).unwrap_or_default();
            let _ = writeln!(
                csv,
                "{speed:.3},{},{:.6},{:.6},{:.6},{:.5},{period}",
                m.name,
                m.eigenvalue.re,
                m.eigenvalue.im,
                m.frequency(),
                m.damping()
            );
        }
    }
    csv
}

/// pilot.csv: `t_s` and every cockpit channel at each row, every number as Rust prints it shortest, so that it
/// reads back to the same bits (`simulate --pilot` flies it again bit for bit).
pub fn pilot_csv(history: &CockpitHistory) -> String {
    let mut csv = format!("t_s,{}\n", CHANNELS.join(","));
    for (k, t) in history.times().iter().enumerate() {
        let _ = write!(csv, "{t}");
        for v in history.row(k).channels() {
            let _ = write!(csv, ",{v}");
        }
        csv.push('\n');
    }
    csv
}
