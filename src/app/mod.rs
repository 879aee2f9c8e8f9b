//! The workbench window (eframe): the study panel, the procedure editor with its live preview, Simulate /
//! Optimize / Stop on a background thread, the results and the comparison of flights. The window only reads what
//! the runs report ([`jobs`]) and never waits for them.

pub mod document;
pub mod editor;
pub mod jobs;
pub mod plots;
pub mod preview;
pub mod results;

use crate::error::Error;
use crate::study::optimize::FidelityPlan;
use crate::viz::recorder::Target;
use document::{Document, Draft};
use editor::Editor;
use egui::{Key, KeyboardShortcut, Modifiers};
use jobs::{Finished, Job, Kind};
use preview::Preview;
use results::Results;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// The central view.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Tab {
    #[default]
    Editor,
    Results,
    Compare,
}

/// Where the runs are streamed for the Rerun viewer.
#[derive(Debug, Clone, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Rerun {
    #[default]
    Off,
    /// The running viewer, or one spawned from `rerun` on PATH.
    Viewer,
    /// An `.rrd` file, rewritten by each run.
    File(PathBuf),
}

/// What the window remembers between sessions (eframe also keeps the window's size and place).
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct Memory {
    /// Presets opened, newest first.
    pub recent: Vec<PathBuf>,
    pub tab: Tab,
    pub rerun: Rerun,
    /// The aerodynamics of Simulate (the last of the plan's) and Optimize.
    pub fidelity: FidelityPlan,
}

const RECENT: usize = 8;

/// A file dialog's answer, from its thread.
enum Picked {
    Open(PathBuf),
    SaveAs(PathBuf),
    Export(PathBuf),
    RecordTo(PathBuf),
    /// The dialog returned at once with nothing: most likely no dialog service is installed.
    Unavailable,
    Cancelled,
}

/// A dialog that returns faster than this did not open.
const DIALOG_FAILED_WITHIN: Duration = Duration::from_millis(150);

const OPEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::O);
const SAVE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
const UNDO: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
const REDO: KeyboardShortcut =
    KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::Z);
const REDO_Y: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Y);
const SIMULATE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::F5);
const OPTIMIZE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::F6);
const STOP: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Escape);
const QUIT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Q);
const TABS: [(KeyboardShortcut, Tab); 3] = [
    (
        KeyboardShortcut::new(Modifiers::COMMAND, Key::Num1),
        Tab::Editor,
    ),
    (
        KeyboardShortcut::new(Modifiers::COMMAND, Key::Num2),
        Tab::Results,
    ),
    (
        KeyboardShortcut::new(Modifiers::COMMAND, Key::Num3),
        Tab::Compare,
    ),
];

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
    /// Where the bundled presets are, and their (study name, path).
    presets_dir: PathBuf,
    presets: Vec<(String, PathBuf)>,
    picked_tx: mpsc::Sender<Picked>,
    picked: mpsc::Receiver<Picked>,
    dialog_open: bool,
    /// The draft the preview last flew, to ask again only when it changes.
    previewed: Option<(PathBuf, document::Draft)>,
    /// A plots PNG waiting for the next frame's screenshot.
    png_to: Option<PathBuf>,
    title: String,
    /// CPU time of the last frame (UI pass, tessellation, paint call), from eframe.
    pub frame_cpu: Option<f32>,
}

impl Workbench {
    pub fn new(memory: Memory, presets_dir: &Path) -> Workbench {
        let (picked_tx, picked) = mpsc::channel();
        Workbench {
            memory,
            doc: None,
            error: None,
            status: String::new(),
            editor: Editor::default(),
            preview: Preview::default(),
            job: None,
            results: Results::default(),
            presets_dir: presets_dir.to_path_buf(),
            presets: bundled_presets(presets_dir),
            picked_tx,
            picked,
            dialog_open: false,
            previewed: None,
            png_to: None,
            title: String::new(),
            frame_cpu: None,
        }
    }

    /// Opens a preset; a bad one leaves everything as it was and shows why.
    pub fn open(&mut self, path: &Path) {
        match Document::open(path) {
            Ok(doc) => {
                self.status = format!("opened {}", shown(path));
                self.error = None;
                self.remember(path);
                self.doc = Some(doc);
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

    pub fn is_running(&self) -> bool {
        self.job.is_some()
    }

    /// Starts Simulate or Optimize on the draft.
    pub fn start(&mut self, kind: Kind, ctx: &egui::Context) {
        let Some(doc) = &mut self.doc else { return };
        if self.job.is_some() {
            return;
        }
        doc.checkpoint();
        let record = match &self.memory.rerun {
            Rerun::Off => None,
            Rerun::Viewer => Some(Target::Viewer),
            Rerun::File(path) => Some(Target::File(path.clone())),
        };
        self.error = None;
        let plan = self.memory.fidelity;
        self.status = match kind {
            Kind::Simulate => format!("simulating ({})…", plan.last().name()),
            Kind::Optimize => format!("optimizing ({})…", plan.name()),
        };
        self.job = Some(Job::start(kind, Arc::new(doc.study()), plan, record, ctx));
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

    /// One frame of the window.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        self.take_news(ui.ctx());
        self.shortcuts(ui);
        egui::Panel::top("menu").show(ui, |ui| self.menu_bar(ui));
        egui::Panel::bottom("run bar").show(ui, |ui| self.run_bar(ui));
        egui::Panel::left("study")
            .resizable(true)
            .default_size(270.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| self.study_panel(ui))
            });
        egui::CentralPanel::default().show(ui, |ui| self.central(ui));
        self.after_frame(ui.ctx());
    }

    /// Dialog answers, dropped files, the run's and the preview's news.
    fn take_news(&mut self, ctx: &egui::Context) {
        while let Ok(p) = self.picked.try_recv() {
            self.dialog_open = false;
            match p {
                Picked::Open(path) => self.open(&path),
                Picked::SaveAs(path) => self.save_as(&path),
                Picked::Export(dir) => self.export(&dir),
                Picked::RecordTo(path) => self.memory.rerun = Rerun::File(path),
                Picked::Cancelled => {}
                Picked::Unavailable => {
                    self.error = Some(
                        "no file dialog is available (it needs xdg-desktop-portal or zenity): drop a preset \
                         file on the window, or pick one from the recent files"
                            .into(),
                    )
                }
            }
        }
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        if let Some(path) = dropped.first() {
            self.open(path);
        }
        if let Some(job) = &mut self.job {
            let finished = job.poll();
            self.status = job.notices.last().cloned().unwrap_or(self.status.clone());
            if let Some(result) = finished {
                let job = self.job.take().expect("a job");
                self.finish(job, result);
            }
        }
        self.preview.poll();
    }

    fn finish(&mut self, job: Job, result: Result<Finished, String>) {
        match result {
            Ok(Finished::Simulation(e)) => {
                self.status = format!("simulated in {:.2} s", job.elapsed().as_secs_f64());
                self.results
                    .add_simulation(job.study, e, job.plan.last(), job.progress.flow);
                self.memory.tab = Tab::Results;
            }
            Ok(Finished::Optimization(o)) => {
                self.status = format!(
                    "optimized ({}) in {:.2} s: {}",
                    job.plan.name(),
                    job.elapsed().as_secs_f64(),
                    o.outcome.stop.describe()
                );
                self.results.add_optimization(job.study, o);
                self.memory.tab = Tab::Results;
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

    fn shortcuts(&mut self, ui: &egui::Ui) {
        if ui.ctx().text_edit_focused() {
            return;
        }
        let ctx = ui.ctx().clone();
        let pressed = |s: &KeyboardShortcut| ctx.input_mut(|i| i.consume_shortcut(s));
        if pressed(&REDO) || pressed(&REDO_Y) {
            self.redo();
        } else if pressed(&UNDO) {
            self.undo();
        }
        if pressed(&OPEN) {
            self.pick(Dialog::Open, &ctx);
        }
        if pressed(&SAVE) {
            self.save();
        }
        if pressed(&SIMULATE) {
            self.start(Kind::Simulate, &ctx);
        }
        if pressed(&OPTIMIZE) {
            self.start(Kind::Optimize, &ctx);
        }
        if pressed(&STOP) {
            self.stop();
        }
        if pressed(&QUIT) {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        }
        for (s, tab) in TABS {
            if pressed(&s) {
                self.memory.tab = tab;
            }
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

    fn save(&mut self) {
        if let Some(path) = self.doc.as_ref().map(|d| d.path.clone()) {
            self.save_as(&path);
        }
    }

    fn menu_bar(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                let (has_doc, has_results) = (self.doc.is_some(), self.results.latest.is_some());
                if menu_item(ui, true, "Open preset…  Ctrl+O") {
                    self.pick(Dialog::Open, &ctx);
                }
                if menu_item(ui, has_doc, "Save  Ctrl+S") {
                    self.save();
                }
                if menu_item(ui, has_doc, "Save as…") {
                    self.pick(Dialog::SaveAs, &ctx);
                }
                ui.menu_button("Recent", |ui| {
                    if let Some(path) = self.recent_list(ui) {
                        self.open(&path);
                        ui.close();
                    }
                });
                ui.separator();
                if menu_item(ui, has_results, "Export results…") {
                    self.pick(Dialog::Export, &ctx);
                }
                ui.separator();
                if menu_item(ui, true, "Quit  Ctrl+Q") {
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            });
            ui.menu_button("Edit", |ui| {
                let (undo, redo) = self
                    .doc
                    .as_ref()
                    .map_or((false, false), |d| (d.can_undo(), d.can_redo()));
                if menu_item(ui, undo, "Undo  Ctrl+Z") {
                    self.undo();
                }
                if menu_item(ui, redo, "Redo  Ctrl+Shift+Z") {
                    self.redo();
                }
            });
            ui.menu_button("View", |ui| {
                for (name, tab) in [
                    ("Editor  Ctrl+1", Tab::Editor),
                    ("Results  Ctrl+2", Tab::Results),
                    ("Compare  Ctrl+3", Tab::Compare),
                ] {
                    if ui.selectable_label(self.memory.tab == tab, name).clicked() {
                        self.memory.tab = tab;
                        ui.close();
                    }
                }
            });
        });
    }

    /// The recent files as buttons; returns the one clicked.
    fn recent_list(&self, ui: &mut egui::Ui) -> Option<PathBuf> {
        if self.memory.recent.is_empty() {
            ui.weak("no recent files");
        }
        let mut clicked = None;
        for path in &self.memory.recent {
            let name = shown(path);
            if ui
                .add(egui::Button::new(&name).truncate())
                .on_hover_text(&name)
                .clicked()
            {
                clicked = Some(path.clone());
            }
        }
        clicked
    }

    fn run_bar(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        ui.horizontal(|ui| {
            let idle = self.job.is_none() && self.doc.is_some();
            if ui
                .add_enabled(idle, egui::Button::new("Simulate"))
                .on_hover_text("F5")
                .clicked()
            {
                self.start(Kind::Simulate, &ctx);
            }
            if ui
                .add_enabled(idle, egui::Button::new("Optimize"))
                .on_hover_text("F6")
                .clicked()
            {
                self.start(Kind::Optimize, &ctx);
            }
            let stoppable = self.job.as_ref().is_some_and(|j| !j.is_stopping());
            if ui
                .add_enabled(stoppable, egui::Button::new("Stop"))
                .on_hover_text("Esc: an optimization keeps the best procedure found")
                .clicked()
            {
                self.stop();
            }
            if let Some(job) = &self.job {
                let (fraction, left) = job.estimate();
                let p = &job.progress;
                let text = match job.kind {
                    Kind::Simulate => format!("flying: x = {:.0} m", p.distance_m),
                    Kind::Optimize => {
                        let best = p
                            .iterations
                            .last()
                            .map_or("–".into(), |it| format!("{:.3} m", it.value));
                        let stage =
                            p.stage
                                .as_ref()
                                .filter(|s| s.count > 1)
                                .map_or(String::new(), |s| {
                                    format!(
                                        "{} stage {}/{} · ",
                                        s.fidelity.name(),
                                        s.index + 1,
                                        s.count
                                    )
                                });
                        format!(
                            "{stage}iteration {} · best H(X) {best} · {} simulations",
                            p.iterations.len().saturating_sub(1),
                            p.evaluations
                        )
                    }
                };
                let eta = left.map_or(String::new(), |d| match job.kind {
                    Kind::Simulate => format!(" · {:.1} s left", d.as_secs_f64()),
                    Kind::Optimize => format!(" · at most {:.0} s left", d.as_secs_f64()),
                });
                ui.add(
                    egui::ProgressBar::new(fraction)
                        .desired_width(520.0)
                        .text(format!(
                            "{text} · {:.1} s{eta}",
                            job.elapsed().as_secs_f64()
                        )),
                );
            }
            ui.label(&self.status);
            if let Some(cpu) = self.frame_cpu {
                ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                    ui.weak(format!("frame {:.1} ms", cpu * 1e3)).on_hover_text(
                        "CPU time of the last frame: layout, tessellation and the paint call",
                    );
                });
            }
        });
        if let Some(e) = &self.error {
            ui.horizontal(|ui| {
                ui.colored_label(plots::LIMIT, format!("Error: {e}"));
            });
        }
    }

    fn study_panel(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        ui.heading("Study");
        let current = self.doc.as_ref().map(|d| d.loaded().name.clone());
        let mut chosen = None;
        egui::ComboBox::from_label("Scenario")
            .selected_text(current.clone().unwrap_or("none".into()))
            .show_ui(ui, |ui| {
                for (name, path) in &self.presets {
                    if ui
                        .selectable_label(current.as_ref() == Some(name), name)
                        .clicked()
                    {
                        chosen = Some(path.clone());
                    }
                }
            });
        if let Some(path) = chosen {
            self.open(&path);
        }
        ui.horizontal(|ui| {
            if ui.button("Open…").clicked() {
                self.pick(Dialog::Open, &ctx);
            }
            if ui
                .add_enabled(self.doc.is_some(), egui::Button::new("Save"))
                .clicked()
            {
                self.save();
            }
            if ui
                .add_enabled(self.doc.is_some(), egui::Button::new("Save as…"))
                .clicked()
            {
                self.pick(Dialog::SaveAs, &ctx);
            }
        });
        if let Some(doc) = &mut self.doc {
            let modified = if doc.is_modified() { " (modified)" } else { "" };
            ui.weak(format!("{}{modified}", shown(&doc.path)));
            let a = &doc.loaded().aircraft;
            ui.label(format!("Aircraft: {}", a.name))
                .on_hover_text("edit the aircraft preset the study names to change it");
            ui.add(
                egui::DragValue::new(&mut doc.draft.target_distance_m)
                    .range(10.0..=2000.0)
                    .speed(1.0)
                    .prefix("Target distance X = ")
                    .suffix(" m"),
            );
            ui.horizontal(|ui| {
                ui.label("Fidelity:");
                let fidelity = &mut self.memory.fidelity;
                ui.selectable_value(fidelity, FidelityPlan::Bet, FidelityPlan::Bet.name())
                    .on_hover_text("blade element theory with momentum inflow (milliseconds a flight)");
                ui.selectable_value(fidelity, FidelityPlan::Cfd, FidelityPlan::Cfd.name())
                    .on_hover_text(
                        "the flow solver with virtual blades, coupled step by step (about 20 s a flight)",
                    );
                ui.selectable_value(fidelity, FidelityPlan::Multi, FidelityPlan::Multi.name())
                    .on_hover_text(
                        "Optimize with BET to its optimum, then go on from there with CFD \
                         (Simulate flies CFD)",
                    );
            });
            ui.collapsing("Optimizer", |ui| optimizer_fields(ui, &mut doc.draft));
        }
        ui.separator();
        ui.strong("Rerun viewer");
        let mut mode = match self.memory.rerun {
            Rerun::Off => 0,
            Rerun::Viewer => 1,
            Rerun::File(_) => 2,
        };
        ui.radio_value(&mut mode, 0, "off (the window's own plots)");
        ui.radio_value(&mut mode, 1, "stream to a viewer")
            .on_hover_text("the viewer that is running, else one started from `rerun` on PATH");
        ui.radio_value(&mut mode, 2, "record to a file");
        match (mode, &self.memory.rerun) {
            (0, _) => self.memory.rerun = Rerun::Off,
            (1, _) => self.memory.rerun = Rerun::Viewer,
            (2, Rerun::File(path)) => {
                let path = path.clone();
                ui.horizontal(|ui| {
                    ui.weak(shown(&path));
                    if ui.button("Choose…").clicked() {
                        self.pick(Dialog::RecordTo, &ctx);
                    }
                });
            }
            (_, _) => self.memory.rerun = Rerun::File(PathBuf::from("gyrolab-run.rrd")),
        }
        ui.separator();
        ui.strong("Recent files");
        if let Some(path) = self.recent_list(ui) {
            self.open(&path);
        }
    }

    fn central(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            for (name, tab) in [
                ("Editor", Tab::Editor),
                ("Results", Tab::Results),
                ("Compare", Tab::Compare),
            ] {
                ui.selectable_value(&mut self.memory.tab, tab, name);
            }
        });
        ui.separator();
        match self.memory.tab {
            Tab::Editor => match &mut self.doc {
                Some(doc) => {
                    self.editor.ui(ui, doc, &self.preview);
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
                if let Some(doc) = &mut self.doc
                    && let Some(o) = self.results.optimum_for(doc.loaded())
                    && ui
                        .button("Use the optimized procedure in the editor")
                        .clicked()
                {
                    doc.draft.params = o;
                    doc.checkpoint();
                    self.memory.tab = Tab::Editor;
                }
                // A flight in the flow shows the flow as it goes.
                if let Some(job) = &self.job
                    && !job.progress.flow.is_empty()
                {
                    let planes = job.progress.flow.clone();
                    self.results.flow_ui(ui, &planes);
                    ui.separator();
                }
                self.results.ui(ui, live);
                if let Some(path) = self.png_to.take() {
                    self.save_plots_png(ui.ctx(), rect, path);
                }
            }
            Tab::Compare => self.results.compare_ui(ui),
        }
    }

    /// Screenshots the next frame and writes the part inside `rect` as a PNG.
    fn save_plots_png(&self, ctx: &egui::Context, rect: egui::Rect, path: PathBuf) {
        let ppp = ctx.pixels_per_point();
        ctx.request_screenshot(move |image| {
            if let Err(e) = write_png(&image, rect, ppp, &path) {
                eprintln!("gyrolab: {e}");
            }
        });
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

    fn pick(&mut self, dialog: Dialog, ctx: &egui::Context) {
        if self.dialog_open {
            return;
        }
        self.dialog_open = true;
        let (tx, ctx) = (self.picked_tx.clone(), ctx.clone());
        let folder = self
            .doc
            .as_ref()
            .and_then(|d| d.path.parent().map(Path::to_path_buf))
            .unwrap_or(self.presets_dir.clone());
        std::thread::spawn(move || {
            let asked = Instant::now();
            let files = rfd::FileDialog::new().set_directory(&folder);
            let toml = || files.clone().add_filter("gyrolab preset", &["toml"]);
            let answer = match dialog {
                Dialog::Open => toml()
                    .set_title("Open a preset")
                    .pick_file()
                    .map(Picked::Open),
                Dialog::SaveAs => toml()
                    .set_title("Save the preset as")
                    .save_file()
                    .map(Picked::SaveAs),
                Dialog::Export => files
                    .set_title("Export the results into")
                    .pick_folder()
                    .map(Picked::Export),
                Dialog::RecordTo => files
                    .add_filter("Rerun recording", &["rrd"])
                    .set_title("Record the runs to")
                    .save_file()
                    .map(Picked::RecordTo),
            };
            let answer = answer.unwrap_or(if asked.elapsed() < DIALOG_FAILED_WITHIN {
                Picked::Unavailable
            } else {
                Picked::Cancelled
            });
            let _ = tx.send(answer);
            ctx.request_repaint();
        });
    }
}

/// A menu entry: whether it was clicked (the menu then closes).
fn menu_item(ui: &mut egui::Ui, enabled: bool, label: &str) -> bool {
    let clicked = ui.add_enabled(enabled, egui::Button::new(label)).clicked();
    if clicked {
        ui.close();
    }
    clicked
}

#[derive(Clone, Copy)]
enum Dialog {
    Open,
    SaveAs,
    Export,
    RecordTo,
}

fn optimizer_fields(ui: &mut egui::Ui, draft: &mut Draft) {
    use crate::optim::FdStep;
    let s = &mut draft.optimizer;
    ui.add(
        egui::DragValue::new(&mut s.max_iterations)
            .range(1..=10_000)
            .prefix("max iterations "),
    );
    ui.add(
        egui::DragValue::new(&mut draft.cfd_max_iterations)
            .range(1..=10_000)
            .prefix("max iterations with CFD "),
    )
    .on_hover_text("a flight in the flow solver takes seconds, not milliseconds");
    ui.add(
        egui::DragValue::new(&mut s.max_evaluations)
            .range(1..=1_000_000)
            .prefix("max simulations "),
    );
    ui.add(
        egui::DragValue::new(&mut s.gradient_tolerance)
            .range(0.0..=1.0)
            .speed(1e-6)
            .custom_formatter(|v, _| format!("{v:.1e}"))
            .prefix("gradient tolerance "),
    );
    ui.add(
        egui::DragValue::new(&mut s.objective_tolerance)
            .range(0.0..=1.0)
            .speed(1e-9)
            .custom_formatter(|v, _| format!("{v:.1e}"))
            .prefix("objective tolerance "),
    );
    let mut auto = s.fd_step == FdStep::Auto;
    ui.checkbox(&mut auto, "finite-difference step from the noise")
        .on_hover_text("measured at the start point (Moré & Wild); off: one fixed step");
    match (auto, s.fd_step) {
        (true, _) => s.fd_step = FdStep::Auto,
        (false, FdStep::Auto) => s.fd_step = FdStep::Fixed(1e-3),
        (false, FdStep::Fixed(mut h)) => {
            ui.add(
                egui::DragValue::new(&mut h)
                    .range(1e-12..=1.0)
                    .speed(1e-4)
                    .custom_formatter(|v, _| format!("{v:.1e}"))
                    .prefix("step "),
            );
            s.fd_step = FdStep::Fixed(h);
        }
    }
}

/// A path as the user reads it: relative to the working folder when it is inside it.
fn shown(path: &Path) -> String {
    let here = std::env::current_dir().ok();
    here.as_deref()
        .and_then(|d| path.strip_prefix(d).ok())
        .unwrap_or(path)
        .display()
        .to_string()
}

/// The bundled presets: (study name, path), by file name.
fn bundled_presets(dir: &Path) -> Vec<(String, PathBuf)> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .filter_map(|p| crate::study::Study::load(&p).ok().map(|s| (s.name, p)))
        .collect()
}

/// Writes the part of a screenshot inside `rect` (points) as a PNG.
fn write_png(
    image: &egui::ColorImage,
    rect: egui::Rect,
    ppp: f32,
    path: &Path,
) -> crate::Result<()> {
    let full = egui::Rect::from_min_size(
        egui::Pos2::ZERO,
        egui::vec2(image.size[0] as f32, image.size[1] as f32) / ppp,
    );
    let part = image.region(&rect.intersect(full), Some(ppp));
    let rgba: Vec<u8> = part.pixels.iter().flat_map(|c| c.to_array()).collect();
    let mut png = Vec::new();
    use image::ImageEncoder;
    image::codecs::png::PngEncoder::new(&mut png)
        .write_image(
            &rgba,
            part.size[0] as u32,
            part.size[1] as u32,
            image::ExtendedColorType::Rgba8,
        )
        .map_err(|e| Error::in_file(path, None, format!("cannot encode the plots: {e}")))?;
    crate::output::write_atomic(path, &png)
}

/// Whether a window can be opened (winit's own test: an X11 or Wayland display is named).
pub fn display_available() -> bool {
    let set = |k: &str| std::env::var_os(k).is_some_and(|v| !v.is_empty());
    set("DISPLAY") || set("WAYLAND_DISPLAY") || set("WAYLAND_SOCKET")
}

/// Opens the window on `preset` (else the last preset, else the bundled classic takeoff) and runs it until it is
/// closed.
pub fn run(preset: Option<PathBuf>) -> Result<(), String> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("gyrolab")
            .with_app_id("gyrolab")
            .with_inner_size([1440.0, 900.0])
            .with_min_inner_size([960.0, 640.0])
            .with_drag_and_drop(true),
        renderer: eframe::Renderer::Glow,
        ..Default::default()
    };
    eframe::run_native(
        "gyrolab",
        options,
        Box::new(move |cc| {
            let memory = cc
                .storage
                .and_then(|s| eframe::get_value(s, eframe::APP_KEY))
                .unwrap_or_default();
            let mut app = Workbench::new(memory, Path::new("presets"));
            app.open_first(preset);
            Ok(Box::new(app))
        }),
    )
    .map_err(|e| e.to_string())
}

impl eframe::App for Workbench {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.frame_cpu = frame.info().cpu_usage;
        Workbench::ui(self, ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, eframe::APP_KEY, &self.memory);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plots_png_is_the_screenshot_cut_to_the_plots() {
        // 2 pixels per point: an 80 × 40 pixel screen, red on the left half, blue on the right.
        let (red, blue) = (egui::Color32::RED, egui::Color32::BLUE);
        let pixels = (0..40)
            .flat_map(|_| (0..80).map(move |x| if x < 40 { red } else { blue }))
            .collect();
        let screen = egui::ColorImage::new([80, 40], pixels);
        let path = std::env::temp_dir().join(format!("gyrolab-plots-{}.png", std::process::id()));
        // The right half in points, reaching past the screen's edge (clipped).
        let rect = egui::Rect::from_min_max(egui::pos2(20.0, 5.0), egui::pos2(60.0, 15.0));
        write_png(&screen, rect, 2.0, &path).unwrap();
        let png = image::open(&path).unwrap().to_rgba8();
        assert_eq!(png.dimensions(), (40, 20));
        assert!(png.pixels().all(|p| p.0 == [0, 0, 255, 255]));
        std::fs::remove_file(path).unwrap();
    }
}
