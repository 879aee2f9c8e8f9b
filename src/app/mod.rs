//! The workbench window (eframe). [`workbench`] holds its state and applies what the panels report: the menu
//! bar ([`menu`]), the run bar ([`run_bar`]), the study panel ([`study_panel`]), the procedure editor with its
//! live preview ([`editor`], [`preview`]), the results and the comparison of flights ([`results`]), the takeoff
//! played back ([`playback`]), the objective's landscape ([`landscape`]); each panel
//! is a struct whose `ui()` returns [`action::Action`]s. Runs go on background threads ([`jobs`]).

pub mod action;
pub mod beyond;
pub mod compare;
mod conditions_panel;
mod dialogs;
pub mod document;
pub mod editor;
mod flow_pictures;
pub mod fly;
pub mod jobs;
pub mod landscape;
mod menu;
pub mod playback;
pub mod plots;
pub mod preview;
pub mod results;
mod run_bar;
mod screenshot;
mod shortcuts;
mod study_panel;
mod widgets;
pub mod workbench;

pub use workbench::Workbench;

use crate::study::FidelityPlan;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The central view.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Tab {
    #[default]
    Editor,
    Results,
    Compare,
    Playback,
    Landscape,
    Fly,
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
    /// The whole window's scale (View → zoom, Ctrl + / Ctrl - / Ctrl 0); none: 1.
    pub zoom: Option<f32>,
}

/// Where the window keeps what must outlive it but is no setting: `$XDG_STATE_HOME/gyrolab`, else
/// `~/.local/state/gyrolab`.
fn state_dir() -> Option<PathBuf> {
    let non_empty = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    non_empty("XDG_STATE_HOME")
        .or_else(|| non_empty("HOME").map(|h| h.join(".local/state")))
        .map(|d| d.join("gyrolab"))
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
            app.journals = state_dir().map(|d| d.join("runs"));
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
