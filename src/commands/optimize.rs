//! `optimize`: maximizes H(X) from the preset's start procedure with each fidelity of the plan; the
//! trajectories, then result.json (and the recording), with a progress bar on the terminal.

use super::cli::{ExecutorArgs, RunArgs};
use super::progress::progress_bar;
use super::signals::Signals;
use super::{executor_for, report_unsafe, warn};
use crate::error::{Error, Result};
use crate::optim::Event;
use crate::output::{
    FREE_FORM_FILES, FileJournal, JOURNAL, PARETO_FILE, optimization_files, write_optimization,
};
use crate::study::{FidelityPlan, FlightId, Limit, Measure, RunEvent, Sink};
use crate::viz::Recording;

/// What an optimization goes on to from its optimum.
pub struct AfterOptimum {
    /// The free form on this many knots.
    pub free_knots: Option<usize>,
    /// The Pareto front against this limit on this many points (from the free form's optimum where there is
    /// one).
    pub pareto: Option<(Limit, usize)>,
}

/// Optimizes the preset's procedure with `plan`, then goes on as `after` says.
pub fn run(
    args: &RunArgs,
    plan: FidelityPlan,
    resume: bool,
    executor: &ExecutorArgs,
    after: AfterOptimum,
    signals: &Signals,
) -> Result<()> {
    let AfterOptimum { free_knots, pareto } = after;
    let (mut study, mut writer) = args.study(plan.last())?;
    study.check_start()?;
    let option = match (free_knots, pareto) {
        (Some(_), _) => Some("--procedure free"),
        (None, Some(_)) => Some("--pareto"),
        (None, None) => None,
    };
    if let Some(option) = option {
        if plan != FidelityPlan::Bet {
            return Err(Error::input(format!(
                "{option} is optimized with the BET model: leave out --fidelity (or give bet)"
            )));
        }
        if study.robust.is_some() {
            return Err(Error::in_file(
                &study.path,
                None,
                format!(
                    "{option} optimizes in the study's own conditions, not over a [robust] set"
                ),
            ));
        }
    }
    if let Some((limit, count)) = pareto {
        study.check_trade(limit, count)?;
    }
    let executor = executor_for(&mut study, executor)?;
    let mut files = optimization_files(plan.stages());
    if free_knots.is_some() {
        files.extend(FREE_FORM_FILES.iter().map(|f| f.to_string()));
    }
    if pareto.is_some() {
        files.push(PARETO_FILE.to_string());
    }
    let names: Vec<&str> = files.iter().map(String::as_str).collect();
    let (set, mut recording) =
        args.open_outputs(&study, "optimize", &names, FlightId::OPTIMIZED)?;
    // Taken after the folder's lock: one run writes its journal.
    let journal = FileJournal::open(&args.out, &study, plan, resume)?;
    let recalled = journal.len();
    if resume {
        eprintln!("resuming: {recalled} finished flights in {JOURNAL}");
    }
    let bar = progress_bar(
        0,
        "{spinner} {prefix}iteration {pos}/{len} [{bar:20}] {msg} ({elapsed})",
    );
    let run = {
        let (mut best, mut evaluations) = (f64::NAN, 0);
        let mut record_event = Recording::sink(&mut recording);
        let mut sink = |e: &RunEvent| {
            match e {
                RunEvent::StageStarted {
                    fidelity,
                    index,
                    count,
                } => {
                    bar.set_length(study.stage_budget(plan, *index).0 as u64);
                    bar.set_position(0);
                    if *count > 1 {
                        bar.set_prefix(format!(
                            "{} stage {}/{count}: ",
                            fidelity.name(),
                            index + 1
                        ));
                    }
                }
                RunEvent::Optimizer(Event::Evaluation(_)) => evaluations += 1,
                RunEvent::Optimizer(Event::Iteration(it)) => {
                    best = it.value;
                    bar.set_position(it.iteration as u64);
                }
                _ => {}
            }
            bar.set_message(format!("H(X) {best:.3} m, {evaluations} simulations"));
            writer.event(e);
            record_event(e);
        };
        study.optimize_on(
            plan,
            &mut sink,
            signals.cancel(),
            Some(&journal),
            executor.as_ref(),
        )
    };
    let r = Recording::close(recording, signals.check(run), &warn)?;
    journal.finish()?;
    writer.finish()?;
    let free = match free_knots {
        Some(n) => {
            let start = &r.optimized.params;
            let free = study.free_form(study.knots_to_target(start, n)?, start);
            bar.set_prefix(format!("free form on {n} knots: "));
            bar.set_length(free.optimizer.max_iterations as u64);
            let mut sink = |e: &RunEvent| {
                if let RunEvent::Optimizer(Event::Iteration(it)) = e {
                    bar.set_position(it.iteration as u64);
                    bar.set_message(format!("H(X) {:.3} m", it.value));
                }
            };
            let f = free.optimize_on(
                FidelityPlan::Bet,
                &mut sink,
                signals.cancel(),
                None,
                executor.as_ref(),
            );
            Some((free, signals.check(f)?))
        }
        None => None,
    };
    let front = match pareto {
        Some((limit, count)) => {
            let (on, optimum) = match &free {
                Some((s, f)) => (s, &f.optimized.params),
                None => (&study, &r.optimized.params),
            };
            bar.set_prefix(format!(
                "Pareto front against {} on {count} points, optimization ",
                limit.key()
            ));
            bar.set_position(0);
            bar.set_message("");
            let mut done = |solved: usize, of: usize| {
                bar.set_length(of as u64);
                bar.set_position(solved as u64);
            };
            let front = on.pareto(
                limit,
                count,
                optimum,
                &mut |_: &RunEvent| {},
                signals.cancel(),
                &mut done,
            );
            Some((on.clone(), signals.check(front)?))
        }
        None => None,
    };
    bar.finish_and_clear();
    write_optimization(
        set.staging(),
        &study,
        &r,
        free.as_ref().map(|(s, f)| (s, f)),
        front.as_ref().map(|(s, p)| (s, p)),
    )?;
    signals.check(set.publish())?;
    for stage in r.stages() {
        let o = &stage.outcome;
        eprintln!(
            "{}: {} {:.3} m (start) -> {:.3} m in {} iterations, {} evaluations, {:.2} s; \
             stopped: {}",
            stage.fidelity.name(),
            match &stage.robust {
                Some(rb) if rb.measure == Measure::Worst => "worst-case H at target",
                Some(_) => "mean H at target over the cases",
                None => "H at target",
            },
            o.iterations.first().map_or(f64::NAN, |it| it.value),
            o.value,
            o.iterations.len().saturating_sub(1),
            o.evaluations,
            stage.wall_time_s,
            o.stop.describe()
        );
    }
    if r.previous.is_some() {
        eprintln!(
            "the start procedure flown with {}: H at target {:.3} m; the optimum {:.3} m",
            r.fidelity.name(),
            r.initial.objective_m,
            r.optimized.objective_m
        );
    }
    if let Some(rb) = &r.robust {
        eprintln!(
            "robust ({:?} over {} cases, {} flights): {:.3} m -> {:.3} m",
            rb.measure,
            rb.optimized.len(),
            rb.flights,
            rb.initial_m,
            rb.optimized_m
        );
        for (a, b) in rb.initial.iter().zip(&rb.optimized) {
            eprintln!(
                "  {}: H {:.3} -> {:.3} m{}",
                b.name,
                a.objective_m,
                b.objective_m,
                if b.safe == Some(false) {
                    " (unsafe)"
                } else {
                    ""
                }
            );
        }
    }
    for a in &r.outcome.active {
        eprintln!("  active: {} (multiplier {:.4})", a.name, a.multiplier);
    }
    for s in r.outcome.state.iter().filter(|s| s.multiplier > 0.0) {
        eprintln!(
            "  active: {} (margin {:.4}, multiplier {:.4} m per unit)",
            s.name, s.margin, s.multiplier
        );
    }
    report_unsafe(&r.optimized);
    if let Some((_, f)) = &free {
        eprintln!(
            "free form on {} knots: H at target {:.3} m in {} iterations, {} evaluations, {:.2} s \
             (the paper form's optimum reaches {:.1} % of it); stopped: {}",
            f.optimized.params.len() / 2,
            f.optimized.objective_m,
            f.outcome.iterations.len().saturating_sub(1),
            f.outcome.evaluations,
            f.wall_time_s,
            100.0 * r.optimized.objective_m / f.optimized.objective_m,
            f.outcome.stop.describe()
        );
        report_unsafe(&f.optimized);
    }
    if let Some((_, p)) = &front {
        eprintln!(
            "Pareto front against {} ({}), {} points, {} flights:",
            p.limit.key(),
            p.limit.describe(),
            p.points.len(),
            p.flights
        );
        for q in &p.points {
            eprintln!(
                "  margin {:9.3} {:<5} H at target {:7.3} m{}{}",
                q.margin,
                p.limit.unit(),
                q.evaluation.objective_m,
                if q.evaluation.safe() { "" } else { " (unsafe)" },
                if q.dominated { " (dominated)" } else { "" }
            );
        }
        if p.points[0].dominated {
            eprintln!(
                "  the optimum is beaten by a point of the front (as much margin, higher at X): its \
                 optimization ended in a local optimum"
            );
        }
    }
    Ok(())
}
