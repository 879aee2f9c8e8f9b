//! The preset being edited: the study as loaded, the user's edits to it (the draft) with their undo history, and
//! saving it back into the preset's own text, so that its comments and layout survive.

use crate::control::TrainerSpec;
use crate::error::{Error, Result};
use crate::files::write_atomic;
use crate::model::Aircraft;
use crate::optim::{FdStep, Settings};
use crate::preset::{PresetText, load_study, study_from_text};
use crate::sim::SixDof;
use crate::study::{Conditions, Model, Study};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use toml_edit::{DocumentMut, InlineTable, value};

/// What the user edits in the window: the design parameters' start values, the study settings, the conditions
/// of the day and the aircraft.
#[derive(Debug, Clone, PartialEq)]
pub struct Draft {
    pub params: Vec<f64>,
    pub target_distance_m: f64,
    pub optimizer: Settings,
    pub cfd_max_iterations: usize,
    /// Most flights in the flow of the multi-fidelity plan.
    pub multi_max_evaluations: usize,
    pub conditions: Conditions,
    /// The aircraft preset, as the study preset names it (relative to it).
    pub aircraft: String,
    /// The equations of motion (`[dynamics] model`).
    pub dynamics: Model,
    /// How the Fly view's flights are flown (`[trainer]`).
    pub trainer: TrainerSpec,
}

/// An aircraft checked with the study, and whether it has what the 6-DOF model needs (asked once, not every
/// frame the study panel draws).
struct Checked {
    aircraft: Aircraft,
    six_dof: bool,
}

impl Checked {
    fn new(study: &Study, aircraft: Aircraft) -> Checked {
        let six_dof = SixDof::new(&aircraft, study.dynamics.pilot).is_ok();
        Checked { aircraft, six_dof }
    }
}

/// Most undo steps kept.
const HISTORY: usize = 200;

pub struct Document {
    pub path: PathBuf,
    text: String,
    loaded: Study,
    /// The aircraft the draft can name, each checked with the study (the loaded one, and every one switched to).
    aircraft: HashMap<String, Checked>,
    pub draft: Draft,
    /// The draft at the last undo point.
    committed: Draft,
    undos: Vec<Draft>,
    redos: Vec<Draft>,
}

impl Document {
    /// Loads and validates a study preset; a bad file is an error that names it, its line and the problem.
    pub fn open(path: &Path) -> Result<Document> {
        let loaded = load_study(path)?;
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::in_file(path, None, format!("cannot read preset: {e}")))?;
        let named = aircraft_key(&text).unwrap_or_default();
        let draft = Draft {
            params: loaded.parameter_values(),
            target_distance_m: loaded.setup.target_distance_m,
            optimizer: loaded.optimizer,
            cfd_max_iterations: loaded.cfd_max_iterations,
            multi_max_evaluations: loaded.multi.max_evaluations,
            conditions: loaded.conditions,
            aircraft: named.clone(),
            dynamics: loaded.dynamics.model,
            trainer: loaded.trainer,
        };
        Ok(Document {
            path: path.to_path_buf(),
            text,
            aircraft: HashMap::from([(named, Checked::new(&loaded, loaded.aircraft.clone()))]),
            loaded,
            committed: draft.clone(),
            draft,
            undos: Vec::new(),
            redos: Vec::new(),
        })
    }

    /// The study with the draft applied: what Simulate, Optimize and the preview run.
    pub fn study(&self) -> Study {
        let mut study = self.loaded.clone();
        for (p, &v) in study.parameters.iter_mut().zip(&self.draft.params) {
            p.value = v;
        }
        study.setup.target_distance_m = self.draft.target_distance_m;
        study.optimizer = self.draft.optimizer;
        study.cfd_max_iterations = self.draft.cfd_max_iterations;
        study.multi.max_evaluations = self.draft.multi_max_evaluations;
        if let Some(a) = self.aircraft.get(&self.draft.aircraft) {
            study.aircraft = a.aircraft.clone();
        }
        study.conditions = self.draft.conditions;
        study.trainer = self.draft.trainer;
        study.apply_conditions();
        // An aircraft without the 6-DOF tables flies 3 DOF: the window offers 6 DOF only for one that has them.
        if study.set_dynamics(self.draft.dynamics).is_err() {
            // 3 DOF asks nothing of the aircraft: it cannot fail.
            let _ = study.set_dynamics(Model::ThreeDof);
        }
        study
    }

    /// Whether the draft's aircraft has what the 6-DOF model needs.
    pub fn flies_six_dof(&self) -> bool {
        self.aircraft
            .get(&self.draft.aircraft)
            .is_some_and(|a| a.six_dof)
    }

    /// The draft's aircraft.
    pub fn aircraft(&self) -> &Aircraft {
        self.aircraft
            .get(&self.draft.aircraft)
            .map_or(&self.loaded.aircraft, |a| &a.aircraft)
    }

    /// Makes the aircraft preset at `path` the draft's, once the study has been checked with it (its flow box,
    /// its limits); an error leaves the draft as it was.
    pub fn switch_aircraft(&mut self, path: &Path) -> Result<()> {
        let dir = self.path.parent().unwrap_or(Path::new("."));
        let key = relative_to(path, dir);
        let mut draft = self.draft.clone();
        draft.aircraft = key.clone();
        let text = self.text_with(&draft, &self.path)?;
        let study = study_from_text(PresetText {
            path: &self.path,
            text,
        })?;
        self.aircraft
            .insert(key.clone(), Checked::new(&self.loaded, study.aircraft));
        self.draft.aircraft = key;
        if !self.flies_six_dof() {
            self.draft.dynamics = Model::ThreeDof;
        }
        Ok(())
    }

    /// The study as the file has it (names, boxes, limits).
    pub fn loaded(&self) -> &Study {
        &self.loaded
    }

    /// The study as loaded, beside the draft to edit.
    pub fn loaded_and_draft(&mut self) -> (&Study, &mut Draft) {
        (&self.loaded, &mut self.draft)
    }

    /// Whether the draft differs from the file.
    pub fn is_modified(&self) -> bool {
        self.draft.params != self.loaded.parameter_values()
            || self.draft.target_distance_m != self.loaded.setup.target_distance_m
            || self.draft.optimizer != self.loaded.optimizer
            || self.draft.cfd_max_iterations != self.loaded.cfd_max_iterations
            || self.draft.multi_max_evaluations != self.loaded.multi.max_evaluations
            || self.draft.conditions != self.loaded.conditions
            || self.draft.dynamics != self.loaded.dynamics.model
            || self.draft.trainer != self.loaded.trainer
            || Some(&self.draft.aircraft) != aircraft_key(&self.text).as_ref()
    }

    /// Ends an edit: a draft changed since the last undo point becomes one step of the history. The window
    /// calls this when no widget is being dragged or typed into, so one drag is one step.
    pub fn checkpoint(&mut self) {
        if self.draft != self.committed {
            let before = std::mem::replace(&mut self.committed, self.draft.clone());
            self.undos.push(before);
            if self.undos.len() > HISTORY {
                self.undos.remove(0);
            }
            self.redos.clear();
        }
    }

    pub fn can_undo(&self) -> bool {
        !self.undos.is_empty() || self.draft != self.committed
    }

    pub fn can_redo(&self) -> bool {
        !self.redos.is_empty()
    }

    pub fn undo(&mut self) {
        self.checkpoint();
        if let Some(previous) = self.undos.pop() {
            self.redos
                .push(std::mem::replace(&mut self.draft, previous));
            self.committed = self.draft.clone();
        }
    }

    pub fn redo(&mut self) {
        self.checkpoint();
        if let Some(next) = self.redos.pop() {
            self.undos.push(std::mem::replace(&mut self.draft, next));
            self.committed = self.draft.clone();
        }
    }

    /// Writes the preset with the draft to `path`: the draft's values go into the file's own text, which is
    /// checked as a preset at `path` before it is written (to a temporary name, then renamed). A failure leaves
    /// `path` as it was.
    pub fn save_as(&mut self, path: &Path) -> Result<()> {
        let text = self.text_with(&self.draft, path)?;
        let study = study_from_text(PresetText {
            path,
            text: text.clone(),
        })?;
        write_atomic(path, text.as_bytes())?;
        self.aircraft = HashMap::from([(
            aircraft_key(&text).unwrap_or_default(),
            Checked::new(&study, study.aircraft.clone()),
        )]);
        self.draft.aircraft = aircraft_key(&text).unwrap_or_default();
        self.committed.aircraft = self.draft.aircraft.clone();
        self.loaded = study;
        self.text = text;
        self.path = path.to_path_buf();
        Ok(())
    }

    /// The preset's text with the values of draft `d`, for a file at `path`.
    fn text_with(&self, d: &Draft, path: &Path) -> Result<String> {
        let mut doc: DocumentMut = self
            .text
            .parse()
            .map_err(|e| Error::in_file(&self.path, None, format!("cannot edit preset: {e}")))?;
        doc["target_distance_m"] = value(d.target_distance_m);
        doc["aircraft"] = value(d.aircraft.as_str());
        if d.conditions != self.loaded.conditions {
            write_conditions(&mut doc, &d.conditions);
        }
        if d.dynamics != self.loaded.dynamics.model {
            if !doc.contains_table("dynamics") {
                doc["dynamics"] = toml_edit::table();
            }
            doc["dynamics"]["model"] = value(d.dynamics.key());
        }
        if d.trainer != self.loaded.trainer {
            write_trainer(&mut doc, &d.trainer);
        }
        for (p, &v) in self.loaded.parameters.iter().zip(&d.params) {
            doc["parameters"][&p.name]["start"] = value(v);
        }
        let (was, now) = (self.loaded.optimizer, d.optimizer);
        let mut set = |key: &str, item: toml_edit::Item| {
            if !doc.contains_table("optimizer") {
                doc["optimizer"] = toml_edit::table();
            }
            doc["optimizer"][key] = item;
        };
        if now.max_iterations != was.max_iterations {
            set("max_iterations", value(now.max_iterations as i64));
        }
        if d.cfd_max_iterations != self.loaded.cfd_max_iterations {
            set("cfd_max_iterations", value(d.cfd_max_iterations as i64));
        }
        if d.multi_max_evaluations != self.loaded.multi.max_evaluations {
            set(
                "multi_max_evaluations",
                value(d.multi_max_evaluations as i64),
            );
        }
        if now.max_evaluations != was.max_evaluations {
            set("max_evaluations", value(now.max_evaluations as i64));
        }
        if now.gradient_tolerance != was.gradient_tolerance {
            set("gradient_tolerance", value(now.gradient_tolerance));
        }
        if now.objective_tolerance != was.objective_tolerance {
            set("objective_tolerance", value(now.objective_tolerance));
        }
        if now.fd_step != was.fd_step {
            set(
                "fd_step",
                match now.fd_step {
                    FdStep::Auto => value("auto"),
                    FdStep::Fixed(h) => value(h),
                },
            );
        }
        // The aircraft is named relative to the preset: a copy in another folder names it by its full path.
        let folder = |p: &Path| {
            p.parent()
                .map(|d| d.canonicalize().unwrap_or(d.to_path_buf()))
        };
        if folder(path) != folder(&self.path)
            && let Some(name) = doc["aircraft"].as_str()
            && !Path::new(name).is_absolute()
        {
            let dir = self.path.parent().unwrap_or(Path::new("."));
            let aircraft = dir.join(name);
            let absolute = aircraft.canonicalize().unwrap_or(aircraft);
            doc["aircraft"] = value(absolute.display().to_string());
        }
        Ok(doc.to_string())
    }
}

/// The aircraft key of a preset's text, as written.
fn aircraft_key(text: &str) -> Option<String> {
    let doc: DocumentMut = text.parse().ok()?;
    doc.get("aircraft")?.as_str().map(str::to_string)
}

/// `path` as a study preset in `dir` names it: relative to `dir` where it lies below it, else in full.
fn relative_to(path: &Path, dir: &Path) -> String {
    let (Ok(path), Ok(dir)) = (path.canonicalize(), dir.canonicalize()) else {
        return path.display().to_string();
    };
    match path.strip_prefix(&dir) {
        Ok(rest) => rest.display().to_string(),
        Err(_) => path.display().to_string(),
    }
}

/// The `[trainer]` table's keys written from `t` (the table's other lines and comments kept).
fn write_trainer(doc: &mut DocumentMut, t: &TrainerSpec) {
    if !doc.contains_table("trainer") {
        doc["trainer"] = toml_edit::table();
    }
    doc["trainer"]["assist"] = value(t.assist.key());
    for (key, set) in [
        ("engine_failure_s", t.engine_failure_s),
        ("engine_failure_height_m", t.engine_failure_height_m),
    ] {
        match set {
            Some(v) => doc["trainer"][key] = value(v),
            None => {
                if let Some(table) = doc["trainer"].as_table_mut() {
                    table.remove(key);
                }
            }
        }
    }
}

/// The `[conditions]` table written from `c` (replacing the file's, with its comments).
fn write_conditions(doc: &mut DocumentMut, c: &Conditions) {
    let mut t = toml_edit::Table::new();
    t["headwind_mps"] = value(c.headwind_mps);
    t["crosswind_mps"] = value(c.crosswind_mps);
    t["elevation_m"] = value(c.elevation_m);
    if let Some(temperature) = c.temperature_c {
        t["temperature_c"] = value(temperature);
    }
    t["runway_slope_pct"] = value(c.runway_slope_pct);
    if let Some(surface) = c.surface {
        t["surface"] = value(surface.key());
    }
    t["roughness_m"] = value(c.roughness_m);
    if let Some(g) = c.gust {
        let mut gust = InlineTable::new();
        gust.insert("headwind_mps", g.headwind_mps.into());
        gust.insert("updraft_mps", g.updraft_mps.into());
        if g.crosswind_mps != 0.0 {
            gust.insert("crosswind_mps", g.crosswind_mps.into());
        }
        gust.insert("onset_m", g.onset_m.into());
        gust.insert("length_m", g.length_m.into());
        t["gust"] = value(gust);
    }
    if let Some(turbulence) = c.turbulence {
        let mut w = InlineTable::new();
        if let Some(w20) = turbulence.w20_mps {
            w.insert("w20_mps", w20.into());
        }
        w.insert("seed", (turbulence.seed as i64).into());
        t["turbulence"] = value(w);
    }
    doc["conditions"] = toml_edit::Item::Table(t);
}
