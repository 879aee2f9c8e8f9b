//! The menu bar: File, Edit, View.

use super::Tab;
use super::action::{Action, Dialog};
use super::widgets::{menu_item, recent_list};
use std::path::PathBuf;

/// What the menus need to know to enable their entries.
pub struct MenuBar<'a> {
    pub has_doc: bool,
    pub has_results: bool,
    pub can_undo: bool,
    pub can_redo: bool,
    pub tab: Tab,
    pub recent: &'a [PathBuf],
}

impl MenuBar<'_> {
    pub fn ui(&self, ui: &mut egui::Ui) -> Vec<Action> {
        let mut actions = Vec::new();
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if menu_item(ui, true, "Open preset…  Ctrl+O") {
                    actions.push(Action::Pick(Dialog::Open));
                }
                if menu_item(ui, self.has_doc, "Save  Ctrl+S") {
                    actions.push(Action::Save);
                }
                if menu_item(ui, self.has_doc, "Save as…") {
                    actions.push(Action::Pick(Dialog::SaveAs));
                }
                ui.menu_button("Recent", |ui| {
                    if let Some(path) = recent_list(ui, self.recent) {
                        actions.push(Action::Open(path));
                        ui.close();
                    }
                });
                ui.separator();
                if menu_item(ui, self.has_results, "Export results…") {
                    actions.push(Action::Pick(Dialog::Export));
                }
                ui.separator();
                if menu_item(ui, true, "Quit  Ctrl+Q") {
                    actions.push(Action::Quit);
                }
            });
            ui.menu_button("Edit", |ui| {
                if menu_item(ui, self.can_undo, "Undo  Ctrl+Z") {
                    actions.push(Action::Undo);
                }
                if menu_item(ui, self.can_redo, "Redo  Ctrl+Shift+Z") {
                    actions.push(Action::Redo);
                }
            });
            ui.menu_button("View", |ui| {
                for (name, tab) in [
                    ("Editor  Ctrl+1", Tab::Editor),
                    ("Results  Ctrl+2", Tab::Results),
                    ("Compare  Ctrl+3", Tab::Compare),
                    ("Playback  Ctrl+4", Tab::Playback),
                    ("Landscape  Ctrl+5", Tab::Landscape),
                    ("Fly  Ctrl+6", Tab::Fly),
                ] {
                    if ui.selectable_label(self.tab == tab, name).clicked() {
                        actions.push(Action::Show(tab));
                        ui.close();
                    }
                }
                ui.separator();
                egui::gui_zoom::zoom_menu_buttons(ui);
                if menu_item(ui, true, "Full screen  F11") {
                    actions.push(Action::FullScreen);
                }
            });
        });
        actions
    }
}
