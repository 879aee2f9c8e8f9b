//! The workbench: the state of the window, its frame laid out from the panels, and the actions they report
//! applied. The window only reads what the runs report ([`super::jobs`]) and never waits for them.

use super::action::{Action, Dialog};
use super::beyond::{BeyondChoice, BeyondPanel};
use super::dialogs::Dialogs;
use super::document::{self, Document};
use super::editor::Editor;
use super::fly::{Fly, FlyAction};
use super::jobs::{Finished, Job, Kind, RunJournal, interrupted_flights};
use super::landscape::Landscape;
use super::menu::MenuBar;
use super::playback::{Playback, Shown};
use super::preview::Preview;
use super::results::Results;
use super::run_bar::RunBar;
use super::screenshot::save_plots_png;
use super::shortcuts;
use super::study_panel::StudyPanel;
use super::widgets::shown;
use super::{Memory, Rerun, Tab};
use crate::checksum::fnv1a64_hex;
use crate::output::JOURNAL;
use crate::study::FidelityPlan;
use crate::viz::Target;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Presets opened, kept in the recent list.
const RECENT: usize = 8;

pub struct Workbench {
    pub memory: Memory,
    pub doc: Option<Document>,
    /// The last error, shown until the next action succeeds.
    pub error: Option<String>,
    pub status: String,
    pub editor: Editor,
    pub preview: Preview,
    pub job: Option<Job>,
    pub results: Results,
    pub playback: Playback,
    pub landscape: Landscape,
    pub fly: Fly,
    /// The free form and the Pareto front the Results view computes next.
    pub beyond: BeyondChoice,
    /// Where the bundled presets are.
    presets_dir: PathBuf,
    study_panel: StudyPanel,
    dialogs: Dialogs,
    /// The draft the preview last flew, to ask again only when it changes.
    previewed: Option<(PathBuf, document::Draft)>,
    /// A plots PNG waiting for the next frame's screenshot.
    png_to: Option<PathBuf>,
    title: String,
    /// CPU time of the last frame (UI pass, tessellation, paint call), from eframe.
    pub frame_cpu: Option<f32>,
    /// Whether the remembered zoom has been set.
    zoom_restored: bool,
    /// The folder under which each study's optimization keeps its journal while it runs (a folder per
    /// preset); none: optimizations keep none and cannot be resumed.
    pub journals: Option<PathBuf>,
    /// The flights of an optimization of the open study that was cut short (the window closed mid-run).
    pub interrupted: Option<usize>,
}

impl Workbench {
    pub fn new(memory: Memory, presets_dir: &Path) -> Workbench {
        Workbench {
            memory,
            doc: None,
            error: None,
            status: String::new(),
            editor: Editor::default(),
            preview: Preview::default(),
            job: None,
            results: Results::default(),
            playback: Playback::default(),
            landscape: Landscape::default(),
            beyond: BeyondChoice::default(),
            fly: Fly::default(),
            presets_dir: presets_dir.to_path_buf(),
            study_panel: StudyPanel::new(presets_dir),
            dialogs: Dialogs::default(),
            previewed: None,
            png_to: None,
            title: String::new(),
            frame_cpu: None,
            zoom_restored: false,
            journals: None,
            interrupted: None,
        }
    }

    /// The folder of the open study's journal: one per preset file.
    pub fn journal_dir(&self) -> Option<PathBuf> {
        let (root, doc) = (self.journals.as_ref()?, self.doc.as_ref()?);
        let path = doc.path.canonicalize().unwrap_or(doc.path.clone());
        let key = fnv1a64_hex(path.to_string_lossy().as_bytes());
        Some(root.join(key))
    }

    /// Looks for an optimization of the open study cut short.
    fn find_interrupted(&mut self) {
        self.interrupted = self.journal_dir().and_then(|dir| interrupted_flights(&dir));
    }

    /// Opens a preset; a bad one leaves everything as it was and shows why.
    pub fn open(&mut self, path: &Path) {
        match Document::open(path) {
            Ok(doc) => {
                self.status = format!("opened {}", shown(path));
                self.error = None;
                self.remember(path);
                self.doc = Some(doc);
                self.find_interrupted();
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// Opens `preset`, else the newest recent file, else the bundled classic takeoff.
    pub fn open_first(&mut self, preset: Option<PathBuf>) {
        let candidates = preset
            .into_iter()
            .chain(self.memory.recent.first().cloned())
            .chain(Some(self.presets_dir.join("classic.toml")));
        for path in candidates {
            self.open(&path);
            if self.doc.is_some() {
                return;
            }
        }
    }

    fn remember(&mut self, path: &Path) {
        let path = path.canonicalize().unwrap_or(path.to_path_buf());
        self.memory.recent.retain(|p| p != &path);
        self.memory.recent.insert(0, path);
        self.memory.recent.truncate(RECENT);
    }

    pub fn save_as(&mut self, path: &Path) {
        let Some(doc) = &mut self.doc else { return };
        match doc.save_as(path) {
            Ok(()) => {
                self.status = format!("saved {}", shown(path));
                self.error = None;
                self.remember(path);
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    fn save(&mut self) {
        if let Some(path) = self.doc.as_ref().map(|d| d.path.clone()) {
            self.save_as(&path);
        }
    }

    pub fn is_running(&self) -> bool {
        self.job.is_some()
    }

    /// Starts Simulate or Optimize on the draft.
    pub fn start(&mut self, kind: Kind, ctx: &egui::Context) {
        self.launch(kind, false, ctx);
    }

    /// Goes on with the open study's optimization that was cut short.
    pub fn resume(&mut self, ctx: &egui::Context) {
        self.launch(Kind::Optimize, true, ctx);
    }

    /// Starts a run; `resume`: an optimization goes on from the flights its journal holds.
    fn launch(&mut self, kind: Kind, resume: bool, ctx: &egui::Context) {
        let journal = match kind {
            Kind::Optimize => self.journal_dir().map(|dir| RunJournal { dir, resume }),
            Kind::Simulate | Kind::Front(..) | Kind::FreeForm(_) => None,
        };
        let record = self.record_target();
        let Some(doc) = &mut self.doc else { return };
        if self.job.is_some() {
            return;
        }
        if kind == Kind::Optimize {
            // Started afresh or resumed, the cut-short run is this one now.
            self.interrupted = None;
        }
        doc.checkpoint();
        self.error = None;
        // A front and a free form are drawn with the BET model, whatever the window's fidelity.
        let plan = match kind {
            Kind::Front(..) | Kind::FreeForm(_) => FidelityPlan::Bet,
            Kind::Simulate | Kind::Optimize => self.memory.fidelity,
        };
        self.status = match kind {
            Kind::Simulate => format!("simulating ({})…", plan.last().name()),
            Kind::Optimize => format!("optimizing ({})…", plan.name()),
            Kind::Front(limit, _) => format!(
                "drawing the Pareto front against {} (BET)…",
                limit.key().replace('_', " ")
            ),
            Kind::FreeForm(knots) => {
                format!("optimizing, then the free form on {knots} knots (BET)…")
            }
        };
        let study = Arc::new(doc.study());
        self.job = Some(Job::start(kind, study, plan, record, journal, ctx));
    }

    /// Where a run is streamed for the Rerun viewer, as the window's Rerun choice says.
    fn record_target(&self) -> Option<Target> {
        match &self.memory.rerun {
            Rerun::Off => None,
            Rerun::Viewer => Some(Target::Viewer),
            Rerun::File(path) => Some(Target::File(path.clone())),
        }
    }

    pub fn stop(&mut self) {
        if let Some(job) = &self.job {
            job.stop();
            self.status = "stopping…".into();
        }
    }

    /// Writes the latest results into `dir` (CSV and JSON now, the plots' PNG with the next frame).
    pub fn export(&mut self, dir: &Path) {
        match self.results.export(dir) {
            Ok(()) => {
                self.status = format!("results written to {}", shown(dir));
                self.memory.tab = Tab::Results;
                self.png_to = Some(dir.join("plots.png"));
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    pub fn undo(&mut self) {
        if let Some(d) = &mut self.doc {
            d.undo();
        }
    }

    pub fn redo(&mut self) {
        if let Some(d) = &mut self.doc {
            d.redo();
        }
    }

    /// One frame of the window: the news, the shortcuts, the panels, then what they asked for.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        // The zoom the window was closed with, once; then the zoom egui's keys and the View menu set.
        match (self.zoom_restored, self.memory.zoom) {
            (false, Some(zoom)) => ctx.set_zoom_factor(zoom),
            _ => self.memory.zoom = Some(ctx.zoom_factor()).filter(|z| *z != 1.0),
        }
        self.zoom_restored = true;
        let mut actions = self.take_news(&ctx);
        actions.extend(shortcuts::pressed(&ctx));
        let menu = MenuBar {
            has_doc: self.doc.is_some(),
            has_results: self.results.latest.is_some(),
            can_undo: self.doc.as_ref().is_some_and(Document::can_undo),
            can_redo: self.doc.as_ref().is_some_and(Document::can_redo),
            tab: self.memory.tab,
            recent: &self.memory.recent,
        };
        egui::Panel::top("menu").show(ui, |ui| actions.extend(menu.ui(ui)));
        let run_bar = RunBar {
            job: self.job.as_ref(),
            can_start: self.job.is_none() && self.doc.is_some(),
            status: &self.status,
            error: self.error.as_deref(),
            frame_cpu: self.frame_cpu,
            interrupted: self.interrupted.filter(|_| self.job.is_none()),
        };
        egui::Panel::bottom("run bar").show(ui, |ui| actions.extend(run_bar.ui(ui)));
        let (panel, doc, memory) = (&self.study_panel, self.doc.as_mut(), &mut self.memory);
        egui::Panel::left("study")
            .resizable(true)
            .default_size(270.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical()
                    .show(ui, |ui| actions.extend(panel.ui(ui, doc, memory)))
            });
        egui::CentralPanel::default().show(ui, |ui| actions.extend(self.central(ui)));
        for action in actions {
            self.apply(action, &ctx);
        }
        self.after_frame(&ctx);
    }

    fn apply(&mut self, action: Action, ctx: &egui::Context) {
        match action {
            Action::Open(path) => self.open(&path),
            Action::Save => self.save(),
            Action::SaveAs(path) => self.save_as(&path),
            Action::Export(dir) => self.export(&dir),
            Action::RecordTo(path) => self.memory.rerun = Rerun::File(path),
            Action::SavePilot(path) => self.save_pilot(&path),
            Action::Pick(dialog) => self.pick(dialog, ctx),
            Action::Run(kind) => self.start(kind, ctx),
            Action::Resume => self.resume(ctx),
            Action::DiscardInterrupted => {
                if let Some(dir) = self.journal_dir() {
                    let _ = std::fs::remove_file(dir.join(JOURNAL));
                }
                self.interrupted = None;
            }
            Action::Stop => self.stop(),
            Action::Undo => self.undo(),
            Action::Redo => self.redo(),
            Action::Show(tab) => self.memory.tab = tab,
            Action::Seek(t) => self.playback.seek(t),
            Action::UseOptimum => {
                if let Some(doc) = &mut self.doc
                    && let Some(o) = self.results.optimum_for(doc.loaded())
                {
                    doc.draft.params = o;
                    doc.checkpoint();
                    self.memory.tab = Tab::Editor;
                }
            }
            Action::UseParameters(params) => {
                if let Some(doc) = &mut self.doc {
                    doc.draft.params = params;
                    doc.checkpoint();
                }
            }
            Action::SwitchAircraft(path) => {
                if let Some(doc) = &mut self.doc {
                    match doc.switch_aircraft(&path) {
                        Ok(()) => {
                            doc.checkpoint();
                            self.status = format!("flying the {}", doc.aircraft().name);
                        }
                        Err(e) => self.error = Some(e.to_string()),
                    }
                }
            }
            Action::FullScreen => {
                let full = ctx.input(|i| i.viewport().fullscreen.unwrap_or(false));
                ctx.send_viewport_cmd(egui::ViewportCommand::Fullscreen(!full));
            }
            Action::Quit => ctx.send_viewport_cmd(egui::ViewportCommand::Close),
        }
    }

    fn pick(&mut self, dialog: Dialog, ctx: &egui::Context) {
        let folder = self
            .doc
            .as_ref()
            .and_then(|d| d.path.parent().map(Path::to_path_buf))
            .unwrap_or(self.presets_dir.clone());
        self.dialogs.pick(dialog, folder, ctx);
    }

    /// Dialog answers and dropped files as actions; the run's and the preview's news taken in.
    fn take_news(&mut self, ctx: &egui::Context) -> Vec<Action> {
        let mut actions = Vec::new();
        for answer in self.dialogs.answers() {
            match answer {
                Ok(action) => actions.push(action),
                Err(e) => self.error = Some(e),
            }
        }
        let dropped = ctx.input(|i| i.raw.dropped_files.first().map(|f| f.path().to_path_buf()));
        if let Some(path) = dropped {
            actions.push(Action::Open(path));
        }
        if let Some(job) = &mut self.job {
            let finished = job.poll();
            self.status = job.notices.last().cloned().unwrap_or(self.status.clone());
            if let Some(result) = finished
                && let Some(job) = self.job.take()
            {
                self.finish(job, result);
            }
        }
        self.preview.poll();
        actions
    }

    fn finish(&mut self, job: Job, result: Result<Finished, String>) {
        match result {
            Ok(Finished::Simulation(e)) => {
                self.status = format!("simulated in {:.2} s", job.elapsed().as_secs_f64());
                self.results.add_simulation(
                    job.study,
                    e,
                    job.plan.last(),
                    job.progress.flow_history,
                );
                self.playback.show_run(self.results.flights.len(), false);
                self.memory.tab = Tab::Playback;
            }
            Ok(Finished::Optimization(o, beyond)) => {
                self.status = beyond.status(&o, job.plan, job.elapsed().as_secs_f64());
                // A front or a bound is read where it was asked for; an optimization is watched flying.
                self.memory.tab = if beyond.is_empty() {
                    Tab::Playback
                } else {
                    Tab::Results
                };
                self.results.add_optimization(job.study, o, beyond);
                self.playback.show_run(self.results.flights.len(), true);
            }
            Err(e) => {
                self.status = "the run failed".into();
                self.error = Some(e);
            }
        }
        if let Some(n) = job.notices.last() {
            self.status = format!("{}; {n}", self.status);
        }
    }

    /// Writes the Fly view's last flight's controls to `path`.
    fn save_pilot(&mut self, path: &Path) {
        let Some(flight) = self.fly.flight() else {
            return;
        };
        let csv = crate::output::pilot_csv(flight.history());
        match crate::files::write_atomic(path, csv.as_bytes()) {
            Ok(()) => {
                self.status = format!("the flight's controls saved to {}", shown(path));
                self.error = None;
            }
            Err(e) => self.error = Some(e.to_string()),
        }
    }

    /// What the Fly view asked for.
    fn fly_action(&mut self, action: FlyAction) -> Option<Action> {
        match action {
            FlyAction::Landed => {
                if let Some((study, evaluation)) = self.fly.finished() {
                    self.results.add_pilot_flight(Arc::new(study), evaluation);
                }
                None
            }
            FlyAction::SavePilot => Some(Action::Pick(Dialog::SavePilot)),
            FlyAction::FitProcedure => {
                let (Some(doc), Some(flight)) = (&mut self.doc, self.fly.flight()) else {
                    return None;
                };
                match doc.study().fit_procedure(&flight.trajectory()) {
                    Ok(params) => {
                        doc.draft.params = params;
                        doc.checkpoint();
                        self.status = "the procedure fitted to your flight is in the editor".into();
                        Some(Action::Show(Tab::Editor))
                    }
                    Err(e) => {
                        self.error = Some(e.to_string());
                        None
                    }
                }
            }
        }
    }

    /// The tabs and the view under way.
    fn central(&mut self, ui: &mut egui::Ui) -> Vec<Action> {
        let mut actions = Vec::new();
        ui.horizontal(|ui| {
            for (name, tab) in [
                ("Editor", Tab::Editor),
                ("Results", Tab::Results),
                ("Compare", Tab::Compare),
                ("Playback", Tab::Playback),
                ("Landscape", Tab::Landscape),
                ("Fly", Tab::Fly),
            ] {
                ui.selectable_value(&mut self.memory.tab, tab, name);
            }
        });
        ui.separator();
        match self.memory.tab {
            Tab::Editor => match &mut self.doc {
                Some(doc) => {
                    let bound = self.results.free_form_for(doc.loaded());
                    self.editor.ui(ui, doc, &self.preview, bound);
                }
                None => {
                    ui.label("Open a preset (Ctrl+O), or drop one on the window.");
                }
            },
            Tab::Results => {
                let live = self
                    .job
                    .as_ref()
                    .filter(|j| j.kind == Kind::Optimize)
                    .map(|j| j.progress.iterations.as_slice());
                let rect = ui.available_rect_before_wrap();
                if let Some(doc) = &self.doc
                    && self.results.optimum_for(doc.loaded()).is_some()
                    && ui
                        .button("Use the optimized procedure in the editor")
                        .clicked()
                {
                    actions.push(Action::UseOptimum);
                }
                // A flight in the flow shows the flow as it goes.
                if let Some(job) = &self.job
                    && let Some((t, planes)) = &job.progress.flow
                {
                    self.results.flow_ui(ui, planes, *t);
                    ui.separator();
                }
                let panel = BeyondPanel {
                    choice: &mut self.beyond,
                    open: self.doc.as_ref().map(Document::loaded),
                    front: self.results.front(),
                    can_start: self.doc.is_some() && self.job.is_none(),
                };
                actions.extend(panel.ui(ui, 220.0));
                ui.separator();
                actions.extend(self.results.ui(ui, live, self.playback.t).map(Action::Seek));
                if let Some(path) = self.png_to.take() {
                    save_plots_png(ui.ctx(), rect, path);
                }
            }
            Tab::Compare => {
                let seek = self.results.compare_ui(ui, self.playback.t);
                actions.extend(seek.map(Action::Seek));
            }
            Tab::Playback => {
                let live = self.job.as_ref().and_then(|j| {
                    j.progress.live.as_ref().map(|trajectory| Shown {
                        name: "the simulation under way",
                        study: &j.study,
                        trajectory,
                        objective_m: None,
                        flow: &j.progress.flow_history,
                    })
                });
                self.playback.ui(ui, &self.results.flights, live);
            }
            Tab::Fly => {
                self.fly.record = self.record_target();
                let asked = self.fly.ui(ui, self.doc.as_mut(), &self.results.flights);
                for a in asked {
                    actions.extend(self.fly_action(a));
                }
            }
            Tab::Landscape => match &self.doc {
                Some(doc) => {
                    let history = self.results.history_for(doc.loaded());
                    let bound = self.results.free_form_for(doc.loaded());
                    actions.extend(self.landscape.ui(ui, doc, history, bound));
                }
                None => {
                    ui.label("Open a preset (Ctrl+O), or drop one on the window.");
                }
            },
        }
        actions
    }

    /// Undo points, the preview request and the window title, once the frame has applied the user's edits.
    fn after_frame(&mut self, ctx: &egui::Context) {
        let Some(doc) = &mut self.doc else { return };
        let busy = ctx.egui_is_using_pointer()
            || ctx.input(|i| i.pointer.any_down())
            || ctx.memory(|m| m.focused().is_some());
        if !busy {
            doc.checkpoint();
        }
        let key = (doc.path.clone(), doc.draft.clone());
        if self.previewed.as_ref() != Some(&key) {
            self.preview
                .request(ctx, Arc::new(doc.study()), &doc.draft.params);
            self.previewed = Some(key);
        }
        let title = format!(
            "gyrolab — {}{}",
            doc.loaded().name,
            if doc.is_modified() { " •" } else { "" }
        );
        if title != self.title {
            ctx.send_viewport_cmd(egui::ViewportCommand::Title(title.clone()));
            self.title = title;
        }
    }
}
