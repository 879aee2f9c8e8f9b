//! The Pareto front of H(X) against a safety margin (`optimize --pareto`): its points on the command line, flown
//! again from pareto.csv, and against an exhaustive grid of the same problem.

mod common;

use common::{assert_bad_input, gyrolab, read_json, scratch, simulate, stderr};
use gyrolab::study::{Cancel, Limit, Model, RunEvent, Study};
use gyrolab::{Fidelity, FidelityPlan};
use rayon::prelude::*;
use std::path::Path;
use std::sync::atomic::AtomicBool;

/// pareto.csv as rows of named text fields.
fn rows(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).expect("pareto.csv");
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    (header, rows)
}

/// The classic's front against the rotor-speed floor in 3 DOF on 10 points: from the optimum (bit for bit
/// result.json's) to the safest end (its height at X held at a tenth of the optimum's), each point holding the
/// level it was asked to, the margin rising and H(X) falling point by point, every limit held, none beaten by
/// another; each point's parameters fly again with `simulate --set` to the same H(X) bit for bit; result.json
/// carries the same front.
#[test]
fn the_classic_front_against_the_rotor_floor_runs_from_the_optimum_to_the_safest_end() {
    let dir = scratch("pareto-classic");
    let out = dir.join("o");
    let o = gyrolab(&[
        "--headless",
        "optimize",
        "presets/classic.toml",
        "--out",
        out.to_str().unwrap(),
        "--dynamics",
        "3dof",
        "--pareto",
        "rotor_floor",
        "--points",
        "10",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (header, rows) = rows(&out.join("pareto.csv"));
    assert_eq!(
        header[..12],
        [
            "point",
            "required_margin_rpm",
            "margin_rpm",
            "worst_rpm",
            "objective_m",
            "ground_run_m",
            "safe",
            "dominated",
            "iterations",
            "evaluations",
            "stop",
            "solved_from"
        ]
    );
    assert_eq!(header[12..], ["D1", "F1", "F2"]);
    assert_eq!(rows.len(), 10);
    let num = |r: &[String], i: usize| r[i].parse::<f64>().unwrap();
    let result = read_json(&out.join("result.json"));
    let optimum = result["optimized"]["objective_m"].as_f64().unwrap();
    assert_eq!(num(&rows[0], 4), optimum, "the front starts at the optimum");
    assert!(rows[0][1].is_empty() && rows[9][1].is_empty());
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r[6], "true", "point {k} holds every limit");
        assert_eq!(r[7], "false", "point {k} is beaten by another");
        if !r[1].is_empty() {
            // Held to the level, to the limits' hold tolerance (0.1 rpm), by the better of the two sweeps.
            assert!(num(r, 2) >= num(r, 1) - 0.1, "point {k}: {r:?}");
            assert!(["safe_end", "optimum"].contains(&r[11].as_str()), "{r:?}");
        }
        if k > 0 {
            let before = &rows[k - 1];
            assert!(num(r, 2) > num(before, 2), "the margin rises at {k}");
            assert!(num(r, 4) < num(before, 4), "H(X) falls at {k}");
        }
    }
    let safest = num(&rows[9], 4);
    assert!(safest >= 0.1 * optimum - 1e-3, "{safest} m at X");
    assert!(num(&rows[9], 2) > num(&rows[0], 2) + 20.0, "{:?}", rows[9]);
    let front = &result["pareto"];
    assert_eq!(front["limit"], "rotor_floor");
    assert_eq!(front["points"].as_array().unwrap().len(), 10);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(
            front["points"][k]["objective_m"].as_f64().unwrap(),
            num(r, 4)
        );
    }
    for k in [3, 9] {
        let r = &rows[k];
        let set: Vec<String> = (0..3)
            .map(|i| format!("{}={}", header[12 + i], r[12 + i]))
            .collect();
        let mut args = vec!["--dynamics", "3dof"];
        for s in &set {
            args.extend(["--set", s.as_str()]);
        }
        let folder = dir.join(format!("s{k}"));
        let s = simulate(Path::new("presets/classic.toml"), &folder, &args);
        assert!(s.status.success(), "{}", stderr(&s));
        let summary = read_json(&folder.join("summary.json"));
        assert_eq!(summary["objective_m"].as_f64().unwrap(), num(r, 4));
    }
}

/// The classic's paper form in 3 DOF is D1, F1, F2, and on the front F1 sits at φ_Rmax (the rotor tilted back
/// as far as allowed): over that slice, an exhaustive grid of D1 and F2 (0.1 s by 0.1°, 3 600 flights) gives the
/// best H(X) among its safe flights that keep each point's margin. No grid flight may beat a front point by
/// more than 5 mm (the optimizer's point is the best there is), and the grid's best must come within 2 cm of
/// each front point (no point is better than the grid's neighbouring flights can be). On 2026-12-22 the grid's
/// best stayed under every point, by 1 to 17 mm.
#[test]
fn the_front_is_the_best_an_exhaustive_grid_finds() {
    let mut study = gyrolab::load_study(Path::new("presets/classic.toml")).expect("preset");
    study.set_dynamics(Model::ThreeDof).expect("3 DOF");
    let never = AtomicBool::new(false);
    let optimum = study
        .optimize(
            FidelityPlan::Bet,
            &mut |_: &RunEvent| {},
            Cancel::stop_only(&never),
        )
        .expect("optimum");
    let front = study
        .pareto(
            Limit::RotorFloor,
            6,
            &optimum.optimized.params,
            &mut |_: &RunEvent| {},
            Cancel::stop_only(&never),
            &mut |_, _| {},
        )
        .expect("front");
    let phi_r_max = study.limits.phi_r_max_deg;
    for p in &front.points {
        assert!((p.evaluation.params[1] - phi_r_max).abs() < 1e-6);
    }
    let grid: Vec<(f64, f64, f64)> = (0..60)
        .flat_map(|i| (0..60).map(move |j| (1.0 + 0.1 * i as f64, -1.0 + 0.1 * j as f64)))
        .collect::<Vec<_>>()
        .par_iter()
        .filter_map(|&(d1, f2)| flown(&study, &[d1, phi_r_max, f2]))
        .collect();
    let best_keeping = |margin: f64| {
        grid.iter()
            .filter(|g| g.1 >= margin)
            .map(|g| g.0)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    for p in &front.points {
        let (h, m) = (p.evaluation.objective_m, p.margin);
        let grid_best = best_keeping(m);
        assert!(
            grid_best <= h + 0.005,
            "a grid flight keeps {m:.2} rpm at {grid_best:.4} m, the front's point {h:.4} m"
        );
        assert!(
            h - grid_best < 0.02,
            "the grid's best keeping {m:.2} rpm is {grid_best:.4} m, the front's point {h:.4} m"
        );
    }
}

/// H(X) and the rotor floor's margin of a flight that holds every limit (none if one breaks or it fails).
fn flown(study: &Study, params: &[f64]) -> Option<(f64, f64, f64)> {
    let v = study.value(params, Fidelity::Bet, None).ok()?;
    let limits = study.safety_limits().in_force();
    let holds = limits
        .iter()
        .zip(&v.margins)
        .all(|(l, m)| gyrolab::study::safety::holds(*l, *m));
    let i = limits.iter().position(|l| *l == Limit::RotorFloor)?;
    holds.then_some((v.objective, v.margins[i], params[0]))
}

/// Bad fronts are refused before anything flies: an unknown margin, a 6-DOF limit in 3 DOF, too few points,
/// --points without --pareto, another fidelity; a front from an optimum that breaks a limit fails saying so.
#[test]
fn bad_fronts_are_refused() {
    let dir = scratch("pareto-bad");
    let out = dir.join("o").to_str().unwrap().to_string();
    for (args, says) in [
        (vec!["--pareto", "courage"], "not a limit"),
        (
            vec!["--pareto", "load_factor", "--dynamics", "3dof"],
            "not a limit of this study",
        ),
        (
            vec!["--pareto", "rotor_floor", "--points", "1"],
            "--points 1",
        ),
        (vec!["--points", "5"], "--pareto"),
        (
            vec!["--pareto", "rotor_floor", "--fidelity", "multi"],
            "BET model",
        ),
    ] {
        let mut all = vec![
            "--headless",
            "optimize",
            "presets/classic.toml",
            "--out",
            &out,
        ];
        all.extend(args);
        assert_bad_input(&gyrolab(&all), &[says]);
    }
    assert!(!dir.join("o").join("result.json").exists());
    // The 6-DOF jump's optimum breaks limits: no front starts there (a failed run, exit 1, saying which).
    let o = gyrolab(&[
        "--headless",
        "optimize",
        "presets/jump.toml",
        "--out",
        &out,
        "--dynamics",
        "6dof",
        "--pareto",
        "rotor_floor",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("the optimum breaks"), "{}", stderr(&o));
    assert!(!dir.join("o").join("result.json").exists());
}

/// `[safety] max_ground_run_m` is a limit like the others, and the front's ground-run levels are that limit:
/// the classic's 3-DOF optimum held to a runway 2.5 m shorter than its own ground run lifts off within it, at
/// an H(X) between the front's two points around that level (to 5 mm: each is an optimizer's result).
#[test]
fn the_runway_available_holds_the_ground_run_as_the_front_does() {
    let mut study = gyrolab::load_study(Path::new("presets/classic.toml")).expect("preset");
    study.set_dynamics(Model::ThreeDof).expect("3 DOF");
    let never = AtomicBool::new(false);
    let cancel = Cancel::stop_only(&never);
    let optimum = study
        .optimize(FidelityPlan::Bet, &mut |_: &RunEvent| {}, cancel)
        .expect("optimum");
    let front = study
        .pareto(
            Limit::GroundRun,
            10,
            &optimum.optimized.params,
            &mut |_: &RunEvent| {},
            cancel,
            &mut |_, _| {},
        )
        .expect("front");
    let own = front
        .ground_run_reference_m
        .expect("traded against its own run");
    let saved = 2.5;
    study.safety.max_ground_run_m = Some(own - saved);
    let held = study
        .optimize(FidelityPlan::Bet, &mut |_: &RunEvent| {}, cancel)
        .expect("held to the runway");
    let e = &held.optimized;
    let run = e.trajectory.liftoff.expect("lifts off").x;
    assert!(
        run <= own - saved + 0.01,
        "{run} m on a {} m runway",
        own - saved
    );
    assert!(
        e.margins
            .iter()
            .any(|m| m.limit == Limit::GroundRun && m.holds())
    );
    let k = front
        .points
        .iter()
        .position(|p| p.margin >= saved)
        .expect("the front reaches the level");
    let (above, below) = (&front.points[k - 1], &front.points[k]);
    let h = e.objective_m;
    let (hi, lo) = (above.evaluation.objective_m, below.evaluation.objective_m);
    assert!(
        h <= hi + 0.005 && h >= lo - 0.005,
        "{h} m, the front {hi} m at {} m saved and {lo} m at {} m",
        above.margin,
        below.margin
    );
}
