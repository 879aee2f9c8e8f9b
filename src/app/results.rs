//! What the runs produced: the flights kept for comparison, the latest simulation or optimization with its
//! plots and table, and the export of the results. The comparison of two flights is in [`super::compare`].

use super::flow_pictures::{FlowHistory, FlowPictures, planes_at};
use super::jobs::{Beyond, FreeForm};
use super::plots::{
    self, COLLECTIVE, Figure, GEAR_REACTION, HEIGHT, OBJECTIVE, PATH, PROPELLER_THRUST,
    ROTOR_SPEED, ROTOR_THRUST, Role, SHAFT_TILT, Series,
};
use crate::error::Result;
use crate::flow::PlaneField;
use crate::optim::IterationRecord;
use crate::output::{
    FREE_FORM_FILES, PARETO_FILE, ResultSet, SIMULATION_FILES, optimization_files,
    write_optimization, write_simulation,
};
use crate::study::{Evaluation, Fidelity, Optimization, Pareto, Study};
use egui_plot::{Line, Points};
use std::path::Path;
use std::sync::Arc;

/// Most flights kept for comparison.
const KEPT: usize = 24;

/// A flown procedure, kept for comparison.
pub struct Flight {
    pub name: String,
    pub study: Arc<Study>,
    pub evaluation: Evaluation,
    /// The flow's planes over the flight (a simulation in the flow), for the playback.
    pub flow: Arc<FlowHistory>,
}

/// The latest finished run.
pub enum Latest {
    Simulation {
        study: Arc<Study>,
        evaluation: Evaluation,
        fidelity: Fidelity,
        /// The flow's planes over the flight, for a flight flown in it.
        flow: Arc<FlowHistory>,
    },
    Optimization {
        study: Arc<Study>,
        optimization: Box<Optimization>,
        /// The iterations of all its stages, numbered on from one stage to the next.
        history: Vec<IterationRecord>,
        /// The free form's bound and the Pareto front drawn from its optimum, when asked for.
        beyond: Beyond,
    },
}

#[derive(Default)]
pub struct Results {
    pub flights: Vec<Flight>,
    pub latest: Option<Latest>,
    /// The two flights compared (indices into `flights`).
    pub compare: (usize, usize),
    runs: usize,
    pictures: FlowPictures,
}

impl Results {
    /// A simulation: `flow` is the flow's planes over the flight (empty for a BET flight).
    pub fn add_simulation(
        &mut self,
        study: Arc<Study>,
        evaluation: Evaluation,
        fidelity: Fidelity,
        flow: FlowHistory,
    ) {
        self.runs += 1;
        let name = format!("simulation {} ({})", self.runs, fidelity.name());
        self.add_flown(name, study, evaluation, fidelity, flow);
    }

    /// A flight the student flew in the Fly view (BET).
    pub fn add_pilot_flight(&mut self, study: Arc<Study>, evaluation: Evaluation) {
        self.runs += 1;
        let name = format!("pilot flight {}", self.runs);
        self.add_flown(
            name,
            study,
            evaluation,
            Fidelity::Bet,
            FlowHistory::default(),
        );
    }

    fn add_flown(
        &mut self,
        name: String,
        study: Arc<Study>,
        evaluation: Evaluation,
        fidelity: Fidelity,
        flow: FlowHistory,
    ) {
        let flow = Arc::new(flow);
        self.keep(name, &study, evaluation.clone(), flow.clone());
        let last = self.flights.len() - 1;
        self.compare = (last.saturating_sub(1), last);
        self.latest = Some(Latest::Simulation {
            study,
            evaluation,
            fidelity,
            flow,
        });
    }

    pub fn add_optimization(
        &mut self,
        study: Arc<Study>,
        optimization: Box<Optimization>,
        beyond: Beyond,
    ) {
        self.runs += 1;
        let n = self.runs;
        let mut history = Vec::new();
        let stages = optimization.stages();
        for (k, stage) in stages.iter().enumerate() {
            let fidelity = stage.fidelity.name();
            if k + 1 < stages.len() {
                let name = format!("optimized {n}, {fidelity} stage");
                self.keep(name, &study, stage.optimized.clone(), Arc::default());
            }
            let before = history.len();
            history.extend(stage.outcome.iterations.iter().map(|it| IterationRecord {
                iteration: it.iteration + before,
                ..it.clone()
            }));
        }
        let fidelity = optimization.fidelity.name();
        let start = format!("start {n} ({fidelity})");
        self.keep(start, &study, optimization.initial.clone(), Arc::default());
        let optimized = format!("optimized {n} ({fidelity})");
        self.keep(
            optimized,
            &study,
            optimization.optimized.clone(),
            Arc::default(),
        );
        if let Some(free) = &beyond.free {
            let name = format!("free form {n} ({} knots)", free.study.parameters.len() / 2);
            let bound = free.optimization.optimized.clone();
            self.keep(name, &free.study, bound, Arc::default());
        }
        let last = self.flights.len() - 1;
        self.compare = (last - 1, last);
        self.latest = Some(Latest::Optimization {
            study,
            optimization,
            history,
            beyond,
        });
    }

    /// The latest run's free-form bound, when it drew one for a study with the parameters of `study`.
    pub fn free_form_for(&self, study: &Study) -> Option<&FreeForm> {
        match &self.latest {
            Some(Latest::Optimization {
                study: optimized,
                beyond: Beyond {
                    free: Some(free), ..
                },
                ..
            }) if same_parameters(optimized, study) => Some(free),
            _ => None,
        }
    }

    /// The latest run's Pareto front and the study it was drawn in, when it drew one.
    pub fn front(&self) -> Option<(&Study, &Pareto)> {
        match &self.latest {
            Some(Latest::Optimization {
                study,
                beyond: Beyond {
                    front: Some(front), ..
                },
                ..
            }) => Some((study, front)),
            _ => None,
        }
    }

    /// The latest run's optimization and its iterations, when it was one of a study with the parameters of
    /// `study`.
    fn optimization_for(&self, study: &Study) -> Option<(&Optimization, &[IterationRecord])> {
        match &self.latest {
            Some(Latest::Optimization {
                study: optimized,
                optimization,
                history,
                ..
            }) if same_parameters(optimized, study) => Some((optimization, history)),
            _ => None,
        }
    }

    /// The optimum of the latest run, when it was an optimization of a study with the parameters of `study`.
    pub fn optimum_for(&self, study: &Study) -> Option<Vec<f64>> {
        self.optimization_for(study)
            .map(|(o, _)| o.optimized.params.clone())
    }

    /// The iterations of the latest run, when it was an optimization of a study with the parameters of `study`.
    pub fn history_for(&self, study: &Study) -> Option<&[IterationRecord]> {
        self.optimization_for(study).map(|(_, h)| h)
    }

    fn keep(
        &mut self,
        name: String,
        study: &Arc<Study>,
        evaluation: Evaluation,
        flow: Arc<FlowHistory>,
    ) {
        if self.flights.len() == KEPT {
            self.flights.remove(0);
        }
        self.flights.push(Flight {
            name,
            study: study.clone(),
            evaluation,
            flow,
        });
    }

    /// Writes the latest run's files into `dir`, as the headless command would: summary.json and
    /// trajectory.csv for a simulation; result.json and the two trajectories for an optimization (and
    /// free_form.csv with its trajectory for its bound, pareto.csv for its front).
    pub fn export(&self, dir: &Path) -> Result<()> {
        match &self.latest {
            None => Err(crate::Error::input("there is no result to export yet")),
            Some(Latest::Simulation {
                study,
                evaluation,
                fidelity,
                ..
            }) => {
                let set = ResultSet::open(dir, "export", SIMULATION_FILES)?;
                write_simulation(set.staging(), study, evaluation, *fidelity)?;
                set.publish()
            }
            Some(Latest::Optimization {
                study,
                optimization,
                beyond,
                ..
            }) => {
                let stages: Vec<_> = optimization.stages().iter().map(|s| s.fidelity).collect();
                let mut files = optimization_files(&stages);
                if beyond.free.is_some() {
                    files.extend(FREE_FORM_FILES.iter().map(|f| f.to_string()));
                }
                if beyond.front.is_some() {
                    files.push(PARETO_FILE.to_string());
                }
                let names: Vec<&str> = files.iter().map(String::as_str).collect();
                let set = ResultSet::open(dir, "export", &names)?;
                let free = beyond
                    .free
                    .as_ref()
                    .map(|f| (f.study.as_ref(), f.optimization.as_ref()));
                let front = beyond.front.as_deref().map(|f| (study.as_ref(), f));
                write_optimization(set.staging(), study, optimization, free, front)?;
                set.publish()
            }
        }
    }

    /// The latest run's plots and table; `live` is the objective history of an optimization still running,
    /// `cursor_s` the playback's time. Returns the flight time the user clicked on a plot.
    pub fn ui(
        &mut self,
        ui: &mut egui::Ui,
        live: Option<&[IterationRecord]>,
        cursor_s: f64,
    ) -> Option<f64> {
        let flow = match &self.latest {
            Some(Latest::Simulation { flow, .. }) => flow.clone(),
            _ => Arc::default(),
        };
        let Some(latest) = &self.latest else {
            if let Some(history) = live {
                objective_plot(ui, history, 300.0);
            } else {
                ui.label("Run a simulation (F5) or an optimization (F6) to see its results here.");
            }
            return None;
        };
        let history = match latest {
            Latest::Simulation { .. } => &[][..],
            Latest::Optimization { history, .. } => history,
        };
        let history = live.unwrap_or(history);
        summary_line(ui, latest);
        let h = plots::row_height(ui, 3, 210.0);
        let figures = figures(latest);
        let mut clicked = None;
        ui.columns(2, |cols| {
            for (k, figure) in figures.iter().enumerate() {
                clicked = clicked.or(figure.show(&mut cols[k % 2], h, Some(cursor_s)));
            }
            // A simulation has no objective history; one flown in the flow shows its planes there instead, at the
            // playback's time.
            match planes_at(&flow, cursor_s) {
                Some((t, planes)) => self.pictures.ui(&mut cols[1], planes, *t, h),
                None => objective_plot(&mut cols[1], history, h),
            }
        });
        egui::ScrollArea::vertical()
            .id_salt("results table")
            .show(ui, |ui| table(ui, latest));
        clicked
    }

    /// The speed on the planes through the hub at flight time `t` (0 to 40 m/s, viridis).
    pub fn flow_ui(&mut self, ui: &mut egui::Ui, planes: &[PlaneField], t: f64) {
        self.pictures.ui(ui, planes, t, 300.0);
    }
}

/// Whether the procedures of one study are drafts of the other: the same parameters by name.
pub fn same_parameters(a: &Study, b: &Study) -> bool {
    a.parameters
        .iter()
        .map(|p| &p.name)
        .eq(b.parameters.iter().map(|p| &p.name))
}

fn summary_line(ui: &mut egui::Ui, latest: &Latest) {
    match latest {
        Latest::Simulation {
            study,
            evaluation,
            fidelity,
            ..
        } => {
            ui.heading(format!(
                "Simulation ({}): H({:.0} m) = {:.3} m",
                fidelity.name(),
                study.setup.target_distance_m,
                evaluation.objective_m
            ));
            ui.collapsing("Safety limits", |ui| {
                super::widgets::safety_lines(ui, &evaluation.margins, None)
            });
        }
        Latest::Optimization {
            study,
            optimization: o,
            beyond,
            ..
        } => {
            ui.heading(format!(
                "Optimization ({}): H({:.0} m) {:.3} m to {:.3} m ({:+.3} m)",
                o.fidelity.name(),
                study.setup.target_distance_m,
                o.initial.objective_m,
                o.optimized.objective_m,
                o.optimized.objective_m - o.initial.objective_m
            ));
            if let Some(free) = &beyond.free {
                let f = &free.optimization;
                let bound = f.optimized.objective_m;
                ui.strong(format!(
                    "The paper's {} form reaches {:.0} % of the best possible: the free form on {} knots \
                     reaches {bound:.3} m{} ({} iterations, {:.1} s; dotted in the plots)",
                    study.takeoff.key(),
                    100.0 * o.optimized.objective_m / bound,
                    free.study.parameters.len() / 2,
                    if f.optimized.safe() {
                        ", every limit held"
                    } else {
                        ", breaking a limit"
                    },
                    f.outcome.iterations.len().saturating_sub(1),
                    f.wall_time_s
                ));
            }
            for stage in o.stages() {
                let start = stage.outcome.iterations[0].value;
                ui.label(format!(
                    "{}: from {start:.3} m, {} iterations, {} simulations, {:.2} s; stopped: {}",
                    stage.fidelity.name(),
                    stage.outcome.iterations.len().saturating_sub(1),
                    stage.outcome.evaluations,
                    stage.wall_time_s,
                    stage.outcome.stop.describe()
                ));
            }
            ui.collapsing("Safety limits of the optimum", |ui| {
                super::widgets::safety_lines(ui, &o.optimized.margins, Some(&o.outcome.state))
            });
            if let Some(rb) = &o.robust {
                ui.collapsing(
                    format!(
                        "Robust: {:?} H over {} cases, {:.3} m to {:.3} m",
                        rb.measure,
                        rb.optimized.len(),
                        rb.initial_m,
                        rb.optimized_m
                    ),
                    |ui| {
                        for (a, b) in rb.initial.iter().zip(&rb.optimized) {
                            let safe = match b.safe {
                                Some(false) => " (unsafe)",
                                _ => "",
                            };
                            ui.label(format!(
                                "{}: {:.3} m to {:.3} m{safe}",
                                b.name, a.objective_m, b.objective_m
                            ));
                        }
                    },
                );
            }
        }
    }
}

/// The flights of a run: the simulation, or the start (the reference) and the optimum.
pub fn series(latest: &Latest) -> Vec<Series<'_>> {
    match latest {
        Latest::Simulation { evaluation, .. } => vec![Series {
            name: "simulation",
            trajectory: &evaluation.trajectory,
            role: Role::Main,
        }],
        Latest::Optimization {
            optimization,
            beyond,
            ..
        } => {
            let mut flights = vec![
                Series {
                    name: "start",
                    trajectory: &optimization.initial.trajectory,
                    role: Role::Reference,
                },
                Series {
                    name: "optimized",
                    trajectory: &optimization.optimized.trajectory,
                    role: Role::Main,
                },
            ];
            if let Some(free) = &beyond.free {
                flights.push(Series {
                    name: "free form",
                    trajectory: &free.optimization.optimized.trajectory,
                    role: Role::Bound,
                });
            }
            flights
        }
    }
}

/// The results view's plots of the flights, in reading order (left column, right column).
pub fn figures(latest: &Latest) -> Vec<Figure<'_>> {
    let study = match latest {
        Latest::Simulation { study, .. } | Latest::Optimization { study, .. } => study,
    };
    let flights = series(latest);
    vec![
        Figure::new("results path", "Trajectory z(x)", &[PATH], &flights)
            .with_target(study.setup.target_distance_m),
        Figure::new("results height", "Height H(t)", &[HEIGHT], &flights),
        Figure::new(
            "results rotor",
            "Rotor speed Ω(t)",
            &[ROTOR_SPEED],
            &flights,
        ),
        Figure::new(
            "results forces",
            "Forces",
            &[ROTOR_THRUST, PROPELLER_THRUST, GEAR_REACTION],
            &flights,
        ),
        Figure::new(
            "results controls",
            "Procedure φ_R(t), θ₀(t)",
            &[SHAFT_TILT, COLLECTIVE],
            &flights,
        ),
    ]
}

fn objective_plot(ui: &mut egui::Ui, history: &[IterationRecord], height: f32) {
    ui.vertical(|ui| {
        ui.strong("Objective per iteration");
        plots::plot("results objective")
            .height(height)
            .x_axis_label("iteration")
            .y_axis_label("H(X) [m]")
            .show(ui, |plot| {
                let points: Vec<[f64; 2]> = history
                    .iter()
                    .map(|it| [it.iteration as f64, it.value])
                    .collect();
                plot.line(Line::new("H(X)", points.clone()).color(OBJECTIVE));
                plot.points(Points::new("", points).radius(3.0).color(OBJECTIVE));
            });
    });
}

fn table(ui: &mut egui::Ui, latest: &Latest) {
    match latest {
        Latest::Simulation {
            study, evaluation, ..
        } => {
            egui::Grid::new("simulation table")
                .striped(true)
                .show(ui, |ui| {
                    ui.strong("parameter");
                    ui.strong("value");
                    ui.end_row();
                    for (p, v) in study.parameters.iter().zip(&evaluation.params) {
                        ui.label(&p.name);
                        ui.label(format!("{v:.3}"));
                        ui.end_row();
                    }
                    flight_rows(ui, study, &[evaluation]);
                });
        }
        Latest::Optimization {
            study,
            optimization: o,
            ..
        } => {
            egui::Grid::new("optimization table")
                .striped(true)
                .show(ui, |ui| {
                    for head in ["parameter", "start", "optimized", "∂H/∂p [m/unit]", "box"] {
                        ui.strong(head);
                    }
                    ui.end_row();
                    for (i, p) in study.parameters.iter().enumerate() {
                        ui.label(&p.name);
                        ui.label(format!("{:.3}", o.initial.params[i]));
                        ui.label(format!("{:.3}", o.optimized.params[i]));
                        ui.label(
                            o.outcome
                                .gradient
                                .as_ref()
                                .map_or("–".into(), |g| format!("{:.2e}", g[i])),
                        );
                        ui.label(format!("{} … {}", p.min, p.max));
                        ui.end_row();
                    }
                    flight_rows(ui, study, &[&o.initial, &o.optimized]);
                    for a in &o.outcome.active {
                        ui.label("active constraint");
                        ui.label(&a.name);
                        ui.label(format!("multiplier {:.4} m/unit", a.multiplier));
                        ui.end_row();
                    }
                });
        }
    }
}

/// Rows of the numbers a pilot reads off a flight.
pub(super) fn flight_rows(ui: &mut egui::Ui, study: &Study, evals: &[&Evaluation]) {
    type Row = (String, fn(&Evaluation) -> String);
    let rows: [Row; 4] = [
        (
            format!("H({:.0} m) [m]", study.setup.target_distance_m),
            |e| format!("{:.3}", e.objective_m),
        ),
        ("liftoff [m]".into(), |e| {
            e.trajectory
                .liftoff
                .map_or("none".into(), |c| format!("{:.1}", c.x))
        }),
        ("rotor min–max [rpm]".into(), |e| {
            format!(
                "{:.0}–{:.0}",
                e.trajectory.min_rotor_rpm(),
                e.trajectory.max_rotor_rpm()
            )
        }),
        ("constraints".into(), |e| {
            if e.feasible {
                "hold".into()
            } else {
                "broken".into()
            }
        }),
    ];
    for (name, value) in rows {
        ui.label(name);
        for e in evals {
            ui.label(value(e));
        }
        ui.end_row();
    }
}
