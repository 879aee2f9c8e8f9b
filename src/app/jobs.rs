//! Simulate and Optimize on a background thread: the study's run events become updates on a channel that the
//! window reads each frame, so the window never waits for the physics; Stop raises the optimizer's cancel flag.

use super::flow_pictures::FlowHistory;
use crate::error::panic_message;
use crate::flow::PlaneField;
use crate::optim::{Event, IterationRecord};
use crate::output::{FileJournal, JOURNAL};
use crate::sim::{Sample, Trajectory};
use crate::study::{
    Cancel, Evaluation, Fidelity, FidelityPlan, FlightId, Journal, Limit, Optimization, Pareto,
    RunEvent, Study, TaskState,
};
use crate::viz::{Recording, Target};
use std::panic::AssertUnwindSafe;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::thread;
use std::time::{Duration, Instant};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Simulate,
    Optimize,
    /// Optimize with the BET model, then draw the Pareto front of H(X) against the limit on so many points.
    Front(Limit, usize),
    /// Optimize with the BET model, then the free form on so many knots from the optimum: the bound.
    FreeForm(usize),
}

/// What a finished run produced.
pub enum Finished {
    Simulation(Evaluation),
    Optimization(Box<Optimization>, Beyond),
}

/// What a run drew from its optimum besides it, when asked: the free form's bound, the Pareto front.
#[derive(Default)]
pub struct Beyond {
    pub free: Option<FreeForm>,
    pub front: Option<Box<Pareto>>,
}

impl Beyond {
    /// Whether the run drew nothing past its optimum.
    pub fn is_empty(&self) -> bool {
        self.free.is_none() && self.front.is_none()
    }

    /// The status line of the finished optimization `o` that drew this, run with `plan` in `took` seconds.
    pub fn status(&self, o: &Optimization, plan: FidelityPlan, took: f64) -> String {
        match (&self.front, &self.free) {
            (Some(f), _) => format!(
                "drew the Pareto front against {} on {} points in {took:.2} s",
                f.limit.key().replace('_', " "),
                f.points.len()
            ),
            (None, Some(f)) => format!(
                "the free form on {} knots reaches {:.3} m at X (the optimum {:.1} % of it) in {took:.2} s",
                f.study.parameters.len() / 2,
                f.optimization.optimized.objective_m,
                100.0 * o.optimized.objective_m / f.optimization.optimized.objective_m
            ),
            (None, None) => format!(
                "optimized ({}) in {took:.2} s: {}",
                plan.name(),
                o.outcome.stop.describe()
            ),
        }
    }
}

/// The free-form optimization from an optimum, with its study (the optimized study's free-form twin).
pub struct FreeForm {
    pub study: Arc<Study>,
    pub optimization: Box<Optimization>,
}

enum Update {
    /// The speed on the planes through the hub at a flight time (a flight in the flow).
    FlowPlanes(f64, Vec<PlaneField>),
    /// The position of the flight being flown [m].
    Distance(f64),
    /// A sample of the simulation being flown, for the playback to follow.
    Sample(Box<Sample>),
    Stage {
        fidelity: Fidelity,
        index: usize,
        count: usize,
    },
    Evaluated,
    /// How the flights of the batch under way stand.
    Tasks(Vec<TaskState>),
    Iteration(IterationRecord),
    /// So many of the Pareto front's optimizations are done, of so many.
    FrontSolved(usize, usize),
    /// The run goes on past its optimization with this.
    Phase(&'static str),
    Notice(String),
    Done(Result<Finished, String>),
}

/// How far a run has got.
#[derive(Debug, Clone, Default)]
pub struct Progress {
    pub distance_m: f64,
    pub evaluations: usize,
    /// The optimizer's iterations so far (the start point is iteration 0), numbered on through the stages of a
    /// multi-fidelity study.
    pub iterations: Vec<IterationRecord>,
    /// The optimization's stage under way.
    pub stage: Option<Stage>,
    /// The newest planes of the flow and their flight time, for a flight flown in it.
    pub flow: Option<(f64, Vec<PlaneField>)>,
    /// The planes at each flight time the flow sent them, for the playback and the results (a simulation in
    /// the flow).
    pub flow_history: FlowHistory,
    /// The simulation under way so far, a sample every `LIVE_SPACING_S` (the playback follows it).
    pub live: Option<Trajectory>,
    /// How each flight of the optimizer's batch under way stands (queued on a cluster, running, done).
    pub tasks: Vec<TaskState>,
    /// When the batch under way began (none between batches).
    batch_since: Option<Instant>,
    /// The Pareto front's optimizations done and their number, once its optimum is found.
    pub front_solved: Option<(usize, usize)>,
    /// What the run is doing past its optimization (the free form), for the run bar.
    pub phase: Option<&'static str>,
}

/// A batch is drawn once it has been under way this long: a local BET batch (milliseconds) never is, so the run
/// bar does not flicker.
pub const BATCH_SHOWN_AFTER: Duration = Duration::from_millis(500);

impl Progress {
    /// Whether a batch is under way.
    pub fn in_batch(&self) -> bool {
        self.batch_since.is_some()
    }

    /// The batch under way, once it has lasted long enough to be worth drawing.
    pub fn slow_batch(&self) -> Option<&[TaskState]> {
        self.batch_since
            .filter(|t| t.elapsed() >= BATCH_SHOWN_AFTER)
            .map(|_| self.tasks.as_slice())
    }
}

/// The live flight keeps a sample this far apart at most, so its memory is bounded by the flight's time limit
/// rather than its step count [s].
const LIVE_SPACING_S: f64 = 0.02;

/// A stage of an optimization under way.
#[derive(Debug, Clone)]
pub struct Stage {
    pub fidelity: Fidelity,
    pub index: usize,
    pub count: usize,
    started: Instant,
    /// The run's iterations and evaluations before this stage.
    iterations_before: usize,
    evaluations_before: usize,
}

/// A run in progress.
pub struct Job {
    pub kind: Kind,
    pub study: Arc<Study>,
    pub plan: FidelityPlan,
    pub progress: Progress,
    pub notices: Vec<String>,
    started: Instant,
    cancel: Arc<AtomicBool>,
    updates: mpsc::Receiver<Update>,
}

impl Job {
    /// Starts `kind` on `study`, streaming to `record` as well when it is set. `ctx` is woken when there is news.
    /// Starts a run; an optimization keeps its flights in `journal` (a folder, `resume` to go on with the
    /// flights already there) until it ends.
    pub fn start(
        kind: Kind,
        study: Arc<Study>,
        plan: FidelityPlan,
        record: Option<Target>,
        journal: Option<RunJournal>,
        ctx: &egui::Context,
    ) -> Job {
        let (tx, updates) = mpsc::channel();
        let cancel = Arc::new(AtomicBool::new(false));
        let (run_study, run_cancel, ctx) = (study.clone(), cancel.clone(), ctx.clone());
        // A panic in the run is an error line in the window, not a dead window.
        let spawned = thread::Builder::new().name("run".into()).spawn(move || {
            let send = |u: Update| {
                let _ = tx.send(u);
                ctx.request_repaint();
            };
            let done = std::panic::catch_unwind(AssertUnwindSafe(|| {
                let how = How {
                    plan,
                    record: record.as_ref(),
                    journal: journal.as_ref(),
                };
                run(kind, &run_study, how, &run_cancel, &send)
            }));
            send(Update::Done(match done {
                Ok(result) => result.map_err(|e| e.to_string()),
                Err(payload) => Err(panic_message(payload.as_ref())),
            }));
        });
        // A thread that cannot start leaves the channel closed: the run is reported as failed.
        let notices = spawned
            .err()
            .map(|e| format!("cannot start the run: {e}"))
            .into_iter()
            .collect();
        Job {
            kind,
            study,
            plan,
            progress: Progress::default(),
            notices,
            started: Instant::now(),
            cancel,
            updates,
        }
    }

    /// Asks the run to stop: an optimization ends at its next batch of flights and keeps its best point.
    pub fn stop(&self) {
        self.cancel.store(true, Ordering::Relaxed);
    }

    pub fn is_stopping(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }

    /// Reads what the run sent; returns its result once it has finished.
    pub fn poll(&mut self) -> Option<Result<Finished, String>> {
        loop {
            match self.updates.try_recv() {
                Ok(Update::Distance(x)) => self.progress.distance_m = x,
                Ok(Update::Sample(sample)) => {
                    let live = self.progress.live.get_or_insert_with(|| Trajectory {
                        samples: Vec::new(),
                        liftoff: None,
                        target: None,
                    });
                    live.samples.push(*sample);
                }
                Ok(Update::FlowPlanes(t, planes)) => {
                    if self.kind == Kind::Simulate {
                        self.progress.flow_history.push((t, planes.clone()));
                    }
                    self.progress.flow = Some((t, planes));
                }
                Ok(Update::Stage {
                    fidelity,
                    index,
                    count,
                }) => {
                    self.progress.stage = Some(Stage {
                        fidelity,
                        index,
                        count,
                        started: Instant::now(),
                        iterations_before: self.progress.iterations.len(),
                        evaluations_before: self.progress.evaluations,
                    })
                }
                Ok(Update::Evaluated) => self.progress.evaluations += 1,
                Ok(Update::Tasks(states)) => {
                    let open = states.iter().any(|s| *s != TaskState::Done);
                    let p = &mut self.progress;
                    p.batch_since = open.then(|| p.batch_since.unwrap_or_else(Instant::now));
                    p.tasks = states;
                }
                Ok(Update::Iteration(mut it)) => {
                    it.iteration += self
                        .progress
                        .stage
                        .as_ref()
                        .map_or(0, |s| s.iterations_before);
                    self.progress.iterations.push(it)
                }
                Ok(Update::Phase(phase)) => self.progress.phase = Some(phase),
                Ok(Update::FrontSolved(done, of)) => self.progress.front_solved = Some((done, of)),
                Ok(Update::Notice(n)) => self.notices.push(n),
                Ok(Update::Done(result)) => return Some(result),
                Err(mpsc::TryRecvError::Empty) => return None,
                Err(mpsc::TryRecvError::Disconnected) => {
                    return Some(Err("the run stopped unexpectedly".into()));
                }
            }
        }
    }

    /// The fraction done and the time left, estimated from the rate so far. A flight's progress is its distance
    /// to the target; an optimization's is the larger share of its iteration and simulation budgets in the
    /// stage under way (whose flights cost what the next ones will), so its estimate is an upper bound for that
    /// stage (it usually converges well before); a front's is its optimizations done.
    pub fn estimate(&self) -> (f32, Option<Duration>) {
        let (fraction, elapsed) = match (self.kind, &self.progress.stage) {
            (Kind::Front(..), _) if let Some((done, of)) = self.progress.front_solved => {
                (done as f64 / of as f64, self.elapsed())
            }
            (Kind::Simulate, _) | (Kind::Optimize | Kind::Front(..) | Kind::FreeForm(_), None) => (
                self.progress.distance_m / self.study.setup.target_distance_m,
                self.elapsed(),
            ),
            (Kind::Optimize | Kind::Front(..) | Kind::FreeForm(_), Some(stage)) => {
                let (max_iterations, max_evaluations) =
                    self.study.stage_budget(self.plan, stage.index);
                let iterations = self.progress.iterations.len() - stage.iterations_before;
                let evaluations = self.progress.evaluations - stage.evaluations_before;
                let done = (iterations.saturating_sub(1) as f64 / max_iterations as f64)
                    .max(evaluations as f64 / max_evaluations as f64);
                (done, stage.started.elapsed())
            }
        };
        let fraction = fraction.clamp(0.0, 1.0);
        let left = (fraction > 0.0).then(|| elapsed.mul_f64((1.0 - fraction) / fraction));
        (fraction as f32, left)
    }
}

/// Where an optimization keeps its flights while it runs: a folder for its journal, and whether to go on with
/// the flights one there holds.
#[derive(Debug, Clone)]
pub struct RunJournal {
    pub dir: PathBuf,
    pub resume: bool,
}

/// How a run is made: its plan, its recording, its journal.
struct How<'a> {
    plan: FidelityPlan,
    record: Option<&'a Target>,
    journal: Option<&'a RunJournal>,
}

fn run(
    kind: Kind,
    study: &Study,
    how: How,
    cancel: &AtomicBool,
    send: &dyn Fn(Update),
) -> crate::Result<Finished> {
    let (plan, record) = (how.plan, how.record);
    let warn = |m: String| send(Update::Notice(m));
    let focus = match kind {
        Kind::Simulate => FlightId::SIMULATION,
        Kind::Optimize | Kind::Front(..) | Kind::FreeForm(_) => FlightId::OPTIMIZED,
    };
    let mut recording = Recording::open(record, study, focus, &warn)?;
    let result = {
        let mut tee = Recording::sink(&mut recording);
        let mut last_live = f64::NEG_INFINITY;
        let mut sink = |e: &RunEvent| {
            match e {
                RunEvent::Sample { sample, .. } => {
                    send(Update::Distance(sample.distance()));
                    if kind == Kind::Simulate && sample.t >= last_live + LIVE_SPACING_S {
                        last_live = sample.t;
                        send(Update::Sample(Box::new(**sample)));
                    }
                }
                RunEvent::FlowPlanes { t, planes, .. } => {
                    send(Update::FlowPlanes(*t, planes.to_vec()))
                }
                &RunEvent::StageStarted {
                    fidelity,
                    index,
                    count,
                } => send(Update::Stage {
                    fidelity,
                    index,
                    count,
                }),
                RunEvent::Optimizer(Event::Evaluation(_)) => send(Update::Evaluated),
                RunEvent::Tasks { states } => send(Update::Tasks(states.to_vec())),
                RunEvent::Optimizer(Event::Iteration(it)) => send(Update::Iteration((*it).clone())),
                _ => {}
            }
            tee(e);
        };
        match kind {
            Kind::Simulate => {
                let params = study.parameter_values();
                study
                    .fly(
                        FlightId::SIMULATION,
                        &params,
                        plan.last(),
                        &mut sink,
                        cancel,
                    )
                    .map(Finished::Simulation)
            }
            // The study's [cluster] table says where the optimizer's batches fly.
            Kind::Optimize => study
                .check_start()
                .and_then(|()| crate::slurm::executor_for(study))
                .and_then(|executor| {
                    let cancel = Cancel::stop_only(cancel);
                    let journal = match how.journal {
                        Some(j) => Some(open_journal(j, study, plan)?),
                        None => None,
                    };
                    if let Some(n) = journal.as_ref().map(FileJournal::len).filter(|&n| n > 0) {
                        warn(format!("resumed: {n} finished flights recalled, not flown"));
                    }
                    let kept = journal.as_ref().map(|j| j as &dyn Journal);
                    let run = study.optimize_on(plan, &mut sink, cancel, kept, executor.as_ref());
                    // A run that ended while the window lived needs no resuming: its journal goes.
                    if let (Some(journal), Some(j)) = (journal, how.journal) {
                        journal.finish()?;
                        let _ = std::fs::remove_file(j.dir.join(JOURNAL));
                    }
                    run
                })
                .map(|o| Finished::Optimization(Box::new(o), Beyond::default())),
            // The front's optimizations each start where the one before ended: its points are told as they are
            // solved, their flights to nobody.
            Kind::Front(limit, count) => study
                .check_start()
                .and_then(|()| study.check_trade(limit, count))
                .and_then(|()| {
                    let cancel = Cancel::stop_only(cancel);
                    let optimum = study.optimize(FidelityPlan::Bet, &mut sink, cancel)?;
                    let front = study.pareto(
                        limit,
                        count,
                        &optimum.optimized.params,
                        &mut |_: &RunEvent| {},
                        cancel,
                        &mut |done, of| send(Update::FrontSolved(done, of)),
                    )?;
                    let beyond = Beyond {
                        front: Some(Box::new(front)),
                        ..Beyond::default()
                    };
                    Ok(Finished::Optimization(Box::new(optimum), beyond))
                }),
            // The free form's iterations go on in the run bar from the optimization's.
            Kind::FreeForm(knots) => study.check_start().and_then(|()| {
                let cancel = Cancel::stop_only(cancel);
                let optimum = study.optimize(FidelityPlan::Bet, &mut sink, cancel)?;
                let start = &optimum.optimized.params;
                let free = study.free_form(study.knots_to_target(start, knots)?, start);
                send(Update::Phase("free form"));
                let bound = free.optimize(FidelityPlan::Bet, &mut sink, cancel)?;
                let beyond = Beyond {
                    free: Some(FreeForm {
                        study: Arc::new(free),
                        optimization: Box::new(bound),
                    }),
                    ..Beyond::default()
                };
                Ok(Finished::Optimization(Box::new(optimum), beyond))
            }),
        }
    };
    Recording::close(recording, result, &warn)
}

/// The journal of a run in the window, its folder made.
fn open_journal(j: &RunJournal, study: &Study, plan: FidelityPlan) -> crate::Result<FileJournal> {
    std::fs::create_dir_all(&j.dir).map_err(|e| {
        crate::Error::run(format!(
            "cannot keep the run's journal in {}: {e}",
            j.dir.display()
        ))
    })?;
    FileJournal::open(&j.dir, study, plan, j.resume)
}

/// The flights a journal in `dir` holds (a run cut short), if there is one.
pub fn interrupted_flights(dir: &Path) -> Option<usize> {
    let text = crate::files::read_input(&dir.join(JOURNAL), "journal", JOURNAL_LIMIT).ok()?;
    Some(text.lines().count().saturating_sub(1))
}

/// The largest journal the window looks into [bytes] (a line is some hundred bytes; a run some thousand).
const JOURNAL_LIMIT: u64 = 64 << 20;
