//! The system's file dialogs (rfd: xdg-desktop-portal or zenity), each on a thread of its own so that the
//! window never waits for one; their answers come back as actions.

use super::action::{Action, Dialog};
use std::path::PathBuf;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// A dialog that returns faster than this did not open.
const DIALOG_FAILED_WITHIN: Duration = Duration::from_millis(150);

/// What a dialog's thread sends back.
enum Answer {
    Picked(Action),
    /// The dialog returned at once with nothing: most likely no dialog service is installed.
    Unavailable,
    Cancelled,
}

/// At most one dialog open at a time.
pub struct Dialogs {
    tx: mpsc::Sender<Answer>,
    rx: mpsc::Receiver<Answer>,
    open: bool,
}

impl Default for Dialogs {
    fn default() -> Self {
        let (tx, rx) = mpsc::channel();
        Dialogs {
            tx,
            rx,
            open: false,
        }
    }
}

impl Dialogs {
    /// Opens `dialog` in `folder` unless one is open already; `ctx` is woken with the answer.
    pub fn pick(&mut self, dialog: Dialog, folder: PathBuf, ctx: &egui::Context) {
        if self.open {
            return;
        }
        self.open = true;
        let (tx, ctx) = (self.tx.clone(), ctx.clone());
        std::thread::spawn(move || {
            let asked = Instant::now();
            let files = rfd::FileDialog::new().set_directory(&folder);
            let toml = || files.clone().add_filter("gyrolab preset", &["toml"]);
            let answer = match dialog {
                Dialog::Open => toml()
                    .set_title("Open a preset")
                    .pick_file()
                    .map(Action::Open),
                Dialog::SaveAs => toml()
                    .set_title("Save the preset as")
                    .save_file()
                    .map(Action::SaveAs),
                Dialog::Export => files
                    .set_title("Export the results into")
                    .pick_folder()
                    .map(Action::Export),
                Dialog::RecordTo => files
                    .add_filter("Rerun recording", &["rrd"])
                    .set_title("Record the runs to")
                    .save_file()
                    .map(Action::RecordTo),
                Dialog::SavePilot => files
                    .add_filter("pilot's controls", &["csv"])
                    .set_file_name("pilot.csv")
                    .set_title("Save the flight's controls as")
                    .save_file()
                    .map(Action::SavePilot),
            };
            let answer = match answer {
                Some(action) => Answer::Picked(action),
                None if asked.elapsed() < DIALOG_FAILED_WITHIN => Answer::Unavailable,
                None => Answer::Cancelled,
            };
            let _ = tx.send(answer);
            ctx.request_repaint();
        });
    }

    /// The answers that arrived: the actions picked, or why no dialog could open.
    pub fn answers(&mut self) -> Vec<Result<Action, String>> {
        let mut out = Vec::new();
        while let Ok(answer) = self.rx.try_recv() {
            self.open = false;
            match answer {
                Answer::Picked(action) => out.push(Ok(action)),
                Answer::Cancelled => {}
                Answer::Unavailable => out.push(Err(
                    "no file dialog is available (it needs xdg-desktop-portal or zenity): drop a preset \
                     file on the window, or pick one from the recent files"
                        .into(),
                )),
            }
        }
        out
    }
}
