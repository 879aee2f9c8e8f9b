//! Free-form procedures: the gradient a flight on the tape gives (reverse mode, the integrator's discrete
//! adjoint) against the dual numbers' (forward mode) and against differences of plain flights; the free-form
//! optimum on the command line, its curves flown again from free_form.csv, and bad control histories.

mod common;

use common::{assert_bad_input, gyrolab, read_json, scratch, simulate, stderr};
use gyrolab::Fidelity;
use gyrolab::optim::Value;
use gyrolab::study::{Differentiation, Model, Study};
use std::path::Path;

/// The preset's free-form twin on `knots` knots, from its start procedure.
fn free(preset: &str, model: Model, knots: usize) -> Study {
    let mut paper =
        gyrolab::load_study(Path::new(&format!("presets/{preset}.toml"))).expect("preset loads");
    paper.set_dynamics(model).expect("the model flies");
    let start = paper.parameter_values();
    let knots = paper.knots_to_target(&start, knots).expect("knots");
    paper.free_form(knots, &start)
}

/// H(X) and the margins, then their gradients' rows.
fn rows(v: &Value) -> Vec<Vec<f64>> {
    v.gradient.clone().expect("a gradient")
}

/// The largest difference between two gradients' entries, relative to each row's largest magnitude.
fn worst(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    let mut worst = 0.0f64;
    for (ra, rb) in a.iter().zip(b) {
        let scale = rb.iter().fold(0.0f64, |m, g| m.max(g.abs())).max(1e-12);
        for (x, y) in ra.iter().zip(rb) {
            worst = worst.max((x - y).abs() / scale);
        }
    }
    worst
}

/// On 4 knots (8 parameters, as many as a dual number carries), the tape's gradients of H(X) and of every
/// margin are the dual numbers' to 1e-8 of each row's largest entry (the same slopes, summed in another order),
/// in both models, and the values are the plain flight's bit for bit.
#[test]
fn the_tapes_gradient_is_the_dual_numbers() {
    for (preset, model) in [
        ("classic", Model::SixDof),
        ("classic", Model::ThreeDof),
        ("jump", Model::ThreeDof),
    ] {
        let study = free(preset, model, 4);
        let x = study.parameter_values();
        assert_eq!(x.len(), 8);
        let forward = study
            .value_and_gradient_by(Differentiation::Forward, &x, None)
            .expect("flies");
        let reverse = study
            .value_and_gradient_by(Differentiation::Reverse, &x, None)
            .expect("flies");
        let plain = study.value(&x, Fidelity::Bet, None).expect("flies");
        assert_eq!(reverse.objective, plain.objective, "{preset} {model:?}");
        assert_eq!(reverse.margins, plain.margins, "{preset} {model:?}");
        assert_eq!(forward.objective, plain.objective, "{preset} {model:?}");
        let e = worst(&rows(&reverse), &rows(&forward));
        println!("{preset} {model:?}: tape against dual numbers {e:.2e}");
        assert!(e < 1e-8, "{preset} {model:?}: {e:.2e}");
    }
}

/// On 16 knots (32 parameters, past what dual numbers carry), H(X)'s gradient on the tape against central
/// differences of 1e-4° (error O(h²) and the flights' round-off over h, some 1e-8 m/deg): within 5e-4 of its
/// largest entry, in 6 DOF.
#[test]
fn the_tapes_gradient_agrees_with_central_differences() {
    let study = free("classic", Model::SixDof, 16);
    let x = study.parameter_values();
    let reverse = study.value_and_gradient(&x, None).expect("flies");
    let g = &rows(&reverse)[0];
    let h = 1e-4;
    let fd: Vec<f64> = (0..x.len())
        .map(|i| {
            let at = |d: f64| {
                let mut y = x.clone();
                y[i] += d;
                study
                    .value(&y, Fidelity::Bet, None)
                    .expect("flies")
                    .objective
            };
            (at(h) - at(-h)) / (2.0 * h)
        })
        .collect();
    let e = worst(std::slice::from_ref(g), std::slice::from_ref(&fd));
    println!("tape against differences {e:.2e}; gradient {g:?}");
    assert!(e < 5e-4, "{e:.2e}: {g:?} against {fd:?}");
}

/// `optimize --procedure free` on the classic in 3 DOF (8 knots): the free form starts at the paper form's
/// optimum sampled at the knots and can only gain on it (its linear pieces cut the ramp's corner, a few mm);
/// its curves hold the rate limits and the caps; and free_form.csv flown by `simulate --procedure` gives its
/// H(X) bit for bit.
#[test]
fn the_free_form_optimum_flies_again_from_its_file() {
    let dir = scratch("free-form-optimum");
    let out = dir.join("o");
    let o = gyrolab(&[
        "--headless",
        "optimize",
        "presets/classic.toml",
        "--out",
        out.to_str().unwrap(),
        "--dynamics",
        "3dof",
        "--procedure",
        "free",
        "--knots",
        "8",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let result = read_json(&out.join("result.json"));
    let free = &result["free_form"];
    let (bound, paper) = (
        free["objective_m"].as_f64().unwrap(),
        free["paper_optimum_m"].as_f64().unwrap(),
    );
    assert_eq!(free["knots"], 8);
    assert_eq!(paper, result["optimized"]["objective_m"].as_f64().unwrap());
    assert!(
        bound > free["initial"]["objective_m"].as_f64().unwrap(),
        "the free form gains on its start"
    );
    assert!(
        bound > paper,
        "{bound} m against the paper form's {paper} m"
    );
    assert!((free["paper_share"].as_f64().unwrap() - paper / bound).abs() < 1e-15);
    assert_eq!(free["optimized"]["feasible"], true);
    let phi_r: Vec<f64> = serde_json::from_value(free["params"]["phi_r_deg"].clone()).unwrap();
    let t: Vec<f64> = serde_json::from_value(free["params"]["knots_s"].clone()).unwrap();
    for k in 1..t.len() {
        let rate = (phi_r[k] - phi_r[k - 1]).abs() / (t[k] - t[k - 1]);
        assert!(rate <= 20.0 + 1e-9, "φ_R's rate {rate} deg/s past λ₁");
    }
    assert!(phi_r.iter().all(|&p| p <= 20.0 + 1e-9), "φ_R past φ_Rmax");
    // Flown again from free_form.csv, whole and as one design point with its gradient (what an outside
    // optimizer calls): the same H(X) bit for bit, and a derivative per knot value.
    let curves = out.join("free_form.csv");
    let fly = |name: &str, extra: &[&str]| -> serde_json::Value {
        let folder = dir.join(name);
        let mut args = vec![
            "--dynamics",
            "3dof",
            "--procedure",
            curves.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let o = simulate(std::path::Path::new("presets/classic.toml"), &folder, &args);
        assert!(o.status.success(), "{}", stderr(&o));
        let file = if extra.is_empty() {
            "summary.json"
        } else {
            "point.json"
        };
        read_json(&folder.join(file))
    };
    let summary = fly("s", &[]);
    assert_eq!(
        summary["objective_m"].as_f64().unwrap(),
        bound,
        "bit for bit"
    );
    let p = fly("p", &["--point", "gradient"]);
    assert_eq!(p["objective_m"].as_f64().unwrap(), bound);
    assert_eq!(p["gradient"][0].as_array().unwrap().len(), 16);
}

/// A control history with a bad value is refused naming the file, the line and the column (exit 2), and the
/// options that make no sense together are refused before anything flies.
#[test]
fn bad_histories_and_options_are_refused() {
    let dir = scratch("free-form-bad");
    let csv = dir.join("h.csv");
    std::fs::write(&csv, "t_s,phi_r_deg,theta0_deg\n0,0,3\n1,nan,3\n").unwrap();
    let history = csv.to_str().unwrap();
    let study = std::path::Path::new("presets/classic.toml");
    let o = simulate(study, &dir.join("o"), &["--procedure", history]);
    assert_bad_input(&o, &["h.csv:3:2", "phi_r_deg"]);
    assert!(!dir.join("o").join("summary.json").exists());
    let o = simulate(study, &dir.join("o"), &["--procedure", "no/such.csv"]);
    assert_bad_input(&o, &["no/such.csv"]);
    let out = dir.join("o").to_str().unwrap().to_string();
    for (args, says) in [
        (vec!["--knots", "8"], "--procedure free"),
        (vec!["--procedure", "free", "--knots", "1"], "--knots 1"),
        (
            vec!["--procedure", "free", "--fidelity", "multi"],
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
}
