use gyrolab::study::{Cancel, FidelityPlan, Model, RunEvent};
use std::path::Path;
use std::sync::atomic::AtomicBool;
#[test]
fn probe() {
    let knots: usize = std::env::var("KNOTS")
        .map(|v| v.parse().unwrap())
        .unwrap_or(16);
    let model = if std::env::var("SIX").is_ok() {
        Model::SixDof
    } else {
        Model::ThreeDof
    };
    let preset = std::env::var("PRESET").unwrap_or("classic".into());
    let mut paper = gyrolab::load_study(Path::new(&format!("presets/{preset}.toml"))).unwrap();
    paper.set_dynamics(model).unwrap();
    let stop = AtomicBool::new(false);
    let t = std::time::Instant::now();
    let r = paper
        .optimize(
            FidelityPlan::Bet,
            &mut |_: &RunEvent| {},
            Cancel::stop_only(&stop),
        )
        .unwrap();
    println!(
        "paper {:.4} m in {:?}, {} flights",
        r.optimized.objective_m,
        t.elapsed(),
        r.outcome.evaluations
    );
    let best = r.optimized.params.clone();
    let free = paper.free_form(paper.knots_to_target(&best, knots).unwrap(), &best);
    println!(
        "start free {:.4}",
        free.evaluate(&free.parameter_values()).unwrap().objective_m
    );
    let t = std::time::Instant::now();
    let f = free
        .optimize(
            FidelityPlan::Bet,
            &mut |_: &RunEvent| {},
            Cancel::stop_only(&stop),
        )
        .unwrap();
    println!(
        "free {:.4} m in {:?}, {} flights, {} iterations, stop {:?}",
        f.optimized.objective_m,
        t.elapsed(),
        f.outcome.evaluations,
        f.outcome.iterations.len(),
        f.outcome.stop
    );
    println!(
        "x {:?}",
        f.optimized
            .params
            .iter()
            .map(|v| (v * 100.0).round() / 100.0)
            .collect::<Vec<_>>()
    );
    for m in &f.optimized.margins {
        println!("  {:?}", m);
    }
}
