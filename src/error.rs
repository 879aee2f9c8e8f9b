//! The two ways a run can fail, and the exit status each gives (DESIGN.md contract).

use std::path::{Path, PathBuf};

/// A failure the user can act on: bad input (exit 2) or a run that failed (exit 1).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input: a preset, a polar file, a command-line value or an output folder. Exit status 2.
    #[error("{}", input_message(.file, .line, .message))]
    Input {
        file: Option<PathBuf>,
        line: Option<usize>,
        message: String,
    },
    /// The input was fine but the run could not finish (diverged, rotor stopped, cancelled). Exit status 1.
    #[error("run failed: {0}")]
    Run(String),
}

fn input_message(file: &Option<PathBuf>, line: &Option<usize>, message: &str) -> String {
    match (file, line) {
        (Some(f), Some(l)) => format!("{}:{}: {}", f.display(), l, message),
        (Some(f), None) => format!("{}: {}", f.display(), message),
        _ => message.to_string(),
    }
}

impl Error {
    /// Bad input not tied to a file (a command-line value, say).
    pub fn input(message: impl Into<String>) -> Self {
        Error::Input {
            file: None,
            line: None,
            message: message.into(),
        }
    }

    /// Bad input in `file`, at `line` when it is known.
    pub fn in_file(file: &Path, line: Option<usize>, message: impl Into<String>) -> Self {
        Error::Input {
            file: Some(file.to_path_buf()),
            line,
            message: message.into(),
        }
    }

    pub fn run(message: impl Into<String>) -> Self {
        Error::Run(message.into())
    }

    /// The process exit status for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Input { .. } => 2,
            Error::Run(_) => 1,
        }
    }
}

pub type Result<T> = std::result::Result<T, Error>;
