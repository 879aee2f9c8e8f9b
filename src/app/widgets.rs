//! Small pieces several panels share.

use std::path::{Path, PathBuf};

/// A labelled choice of speed among `speeds`, times real time (the playback's, the Fly view's slow motion).
pub fn speed_choice(ui: &mut egui::Ui, speed: &mut f64, speeds: &[f64]) -> egui::Response {
    let label = ui.label("speed");
    egui::ComboBox::from_id_salt(label.id)
        .selected_text(format!("×{speed}"))
        .width(60.0)
        .show_ui(ui, |ui| {
            for &s in speeds {
                ui.selectable_value(speed, s, format!("×{s}"));
            }
        })
        .response
        .labelled_by(label.id)
}

/// A menu entry: whether it was clicked (the menu then closes).
pub fn menu_item(ui: &mut egui::Ui, enabled: bool, label: &str) -> bool {
    let clicked = ui.add_enabled(enabled, egui::Button::new(label)).clicked();
    if clicked {
        ui.close();
    }
    clicked
}

/// The recent files as buttons; returns the one clicked.
pub fn recent_list(ui: &mut egui::Ui, recent: &[PathBuf]) -> Option<PathBuf> {
    if recent.is_empty() {
        ui.weak("no recent files");
    }
    let mut clicked = None;
    for path in recent {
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

/// A path as the user reads it: relative to the working folder when it is inside it.
pub fn shown(path: &Path) -> String {
    let here = std::env::current_dir().ok();
    here.as_deref()
        .and_then(|d| path.strip_prefix(d).ok())
        .unwrap_or(path)
        .display()
        .to_string()
}

/// A flight's safety limits, one line each: the worst value against the limit, the margin, and the optimizer's
/// multiplier where the limit held the optimum (`state`: the optimum's state constraints).
pub fn safety_lines(
    ui: &mut egui::Ui,
    margins: &[crate::study::Margin],
    state: Option<&[crate::optim::StateMargin]>,
) {
    for m in margins {
        let unit = m.limit.unit();
        let mut text = format!(
            "{} {:.1} {unit} against {:.1} {unit}: margin {:+.2} {unit}",
            m.limit.key().replace('_', " "),
            m.worst,
            m.bound,
            m.margin
        );
        if let Some(s) = state
            .and_then(|s| s.iter().find(|s| s.name == m.limit.key()))
            .filter(|s| s.multiplier > 0.0)
        {
            text.push_str(&format!(
                ", held the optimum ({:.3} m per {unit})",
                s.multiplier
            ));
        }
        let line = if m.holds() {
            ui.label(format!("holds: {text}"))
        } else {
            ui.colored_label(super::plots::LIMIT, format!("broken: {text}"))
        };
        line.on_hover_text(m.limit.describe());
    }
}
