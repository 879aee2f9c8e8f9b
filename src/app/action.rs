//! What the user asks of the workbench, from a panel, a shortcut or a dialog: the panels only report actions,
//! and the workbench applies them once the frame is laid out.

use super::Tab;
use super::jobs::Kind;
use std::path::PathBuf;

/// A file dialog the user can open.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dialog {
    Open,
    SaveAs,
    Export,
    RecordTo,
    /// Where to save the Fly view's last flight's controls.
    SavePilot,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    Open(PathBuf),
    Save,
    SaveAs(PathBuf),
    /// Writes the latest results into this folder.
    Export(PathBuf),
    /// Records the runs for Rerun into this file.
    RecordTo(PathBuf),
    /// Writes the Fly view's last flight's controls into this pilot.csv.
    SavePilot(PathBuf),
    Pick(Dialog),
    Run(Kind),
    /// Goes on with the optimization of this study that was cut short (the window closed mid-run): its
    /// journal's flights are recalled, not flown.
    Resume,
    /// Forgets that cut-short optimization.
    DiscardInterrupted,
    Stop,
    Undo,
    Redo,
    Show(Tab),
    /// Moves the playback to this flight time [s] (a click on a plot).
    Seek(f64),
    /// Takes the latest optimum as the draft.
    UseOptimum,
    /// Takes these parameter values as the draft (a point of the landscape), undoably.
    UseParameters(Vec<f64>),
    /// Flies the study with the aircraft preset at this path (once the study is checked with it).
    SwitchAircraft(PathBuf),
    /// Fills the screen with the window, or gives it back its frame.
    FullScreen,
    Quit,
}
