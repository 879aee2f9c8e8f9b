//! The keyboard shortcuts, as actions (none while a text field has the keyboard). The zoom keys (Ctrl +, Ctrl -,
//! Ctrl 0) are egui's own; the playback's keys are the playback's ([`super::playback`]).

use super::Tab;
use super::action::{Action, Dialog};
use super::jobs::Kind;
use egui::{Key, KeyboardShortcut, Modifiers};

const OPEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::O);
const SAVE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
const UNDO: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
const REDO: KeyboardShortcut =
    KeyboardShortcut::new(Modifiers::COMMAND.plus(Modifiers::SHIFT), Key::Z);
const REDO_Y: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Y);
const SIMULATE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::F5);
const OPTIMIZE: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::F6);
const STOP: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::Escape);
const FULL_SCREEN: KeyboardShortcut = KeyboardShortcut::new(Modifiers::NONE, Key::F11);
const QUIT: KeyboardShortcut = KeyboardShortcut::new(Modifiers::COMMAND, Key::Q);
const TABS: [(KeyboardShortcut, Tab); 6] = [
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
    (
        KeyboardShortcut::new(Modifiers::COMMAND, Key::Num4),
        Tab::Playback,
    ),
    (
        KeyboardShortcut::new(Modifiers::COMMAND, Key::Num5),
        Tab::Landscape,
    ),
    (
        KeyboardShortcut::new(Modifiers::COMMAND, Key::Num6),
        Tab::Fly,
    ),
];

/// The shortcuts pressed this frame, consumed so that the widgets do not see them too.
pub fn pressed(ctx: &egui::Context) -> Vec<Action> {
    if ctx.text_edit_focused() {
        return Vec::new();
    }
    let pressed = |s: &KeyboardShortcut| ctx.input_mut(|i| i.consume_shortcut(s));
    let mut actions = Vec::new();
    // Ctrl+Shift+Z is tested before Ctrl+Z, which it contains.
    if pressed(&REDO) || pressed(&REDO_Y) {
        actions.push(Action::Redo);
    } else if pressed(&UNDO) {
        actions.push(Action::Undo);
    }
    for (shortcut, action) in [
        (OPEN, Action::Pick(Dialog::Open)),
        (SAVE, Action::Save),
        (SIMULATE, Action::Run(Kind::Simulate)),
        (OPTIMIZE, Action::Run(Kind::Optimize)),
        (STOP, Action::Stop),
        (FULL_SCREEN, Action::FullScreen),
        (QUIT, Action::Quit),
    ] {
        if pressed(&shortcut) {
            actions.push(action);
        }
    }
    for (shortcut, tab) in TABS {
        if pressed(&shortcut) {
            actions.push(Action::Show(tab));
        }
    }
    actions
}
