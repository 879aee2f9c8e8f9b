//! What the command-line tests share: the binary, scratch folders, presets written as variants.
#![allow(dead_code)]

pub mod student;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh scratch folder for one test, removed when the test passes (kept when it fails, to be looked at).
pub fn scratch(name: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("gyrolab-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    Scratch(dir)
}

/// A test's scratch folder (see [`scratch`]).
pub struct Scratch(PathBuf);

impl std::ops::Deref for Scratch {
    type Target = Path;
    fn deref(&self) -> &Path {
        &self.0
    }
}

impl AsRef<Path> for Scratch {
    fn as_ref(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

/// The program under test: this build's, or the one `GYROLAB_BIN` names (to run the suite against another
/// build, an earlier one say).
pub fn bin() -> PathBuf {
    std::env::var_os("GYROLAB_BIN")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_BIN_EXE_gyrolab")))
}

pub fn gyrolab(args: &[&str]) -> Output {
    Command::new(bin())
        .current_dir(repo())
        .args(args)
        .output()
        .expect("runs")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The aircraft preset with its polar paths made absolute, so a variant can live in a scratch folder.
pub fn aircraft_text() -> String {
    let text = std::fs::read_to_string(repo().join("presets/aircraft/g600.toml")).unwrap();
    text.replace("../../assets", &repo().join("assets").display().to_string())
}

/// The classic study preset pointing at `aircraft`.
pub fn study_text(aircraft: &Path) -> String {
    let text = std::fs::read_to_string(repo().join("presets/classic.toml")).unwrap();
    text.replace(
        "\"aircraft/g600.toml\"",
        &format!("{:?}", aircraft.display().to_string()),
    )
}

/// Writes a study whose aircraft preset is `aircraft` (text) and returns the study's path.
pub fn write_study(dir: &Path, aircraft: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let ac = dir.join("aircraft.toml");
    std::fs::write(&ac, aircraft).unwrap();
    let study = dir.join("study.toml");
    std::fs::write(&study, edit(study_text(&ac))).unwrap();
    study
}

pub fn simulate(study: &Path, out: &Path, extra: &[&str]) -> Output {
    let mut args = vec![
        "--headless",
        "simulate",
        study.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    gyrolab(&args)
}

/// A JSON file the program wrote.
pub fn read_json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

pub fn assert_bad_input(o: &Output, needles: &[&str]) {
    assert_eq!(
        o.status.code(),
        Some(2),
        "exit status; stderr: {}",
        stderr(o)
    );
    let e = stderr(o);
    for n in needles {
        assert!(e.contains(n), "message `{e}` lacks `{n}`");
    }
    assert!(!e.contains("panicked"), "{e}");
}

/// Runs `cmd` to its end within `seconds` (else kills it and fails the test), returning its output and how long
/// it took.
pub fn run_bounded(cmd: &mut Command, seconds: f64) -> (Output, std::time::Duration) {
    use std::io::Read;
    let started = std::time::Instant::now();
    let mut child = cmd
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("starts");
    // Read the pipes on threads so a chatty child cannot block on a full pipe.
    let mut out = child.stdout.take().unwrap();
    let mut err = child.stderr.take().unwrap();
    let out = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = out.read_to_end(&mut v);
        v
    });
    let err = std::thread::spawn(move || {
        let mut v = Vec::new();
        let _ = err.read_to_end(&mut v);
        v
    });
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if started.elapsed().as_secs_f64() > seconds {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{cmd:?} ran past {seconds} s");
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    let output = Output {
        status,
        stdout: out.join().unwrap(),
        stderr: err.join().unwrap(),
    };
    (output, started.elapsed())
}

/// The command for `gyrolab ARGS`, run from the repository.
pub fn gyrolab_command(args: &[&str]) -> Command {
    let mut cmd = Command::new(bin());
    cmd.current_dir(repo()).args(args);
    cmd
}

/// DIR/result.json without its wall times (a measurement, not a result).
pub fn result_without_wall_times(out: &Path) -> serde_json::Value {
    fn strip(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(m) => {
                m.remove("wall_time_s");
                m.values_mut().for_each(strip);
            }
            serde_json::Value::Array(a) => a.iter_mut().for_each(strip),
            _ => {}
        }
    }
    let mut v =
        serde_json::from_str(&std::fs::read_to_string(out.join("result.json")).unwrap()).unwrap();
    strip(&mut v);
    v
}

/// Writes an executable shell script.
pub fn write_script(path: &Path, text: &str) {
    std::fs::write(path, text).unwrap();
    Command::new("chmod").arg("+x").arg(path).status().unwrap();
}

/// The lines of an optimization's journal in `out` (its header, then a line per finished flight).
pub fn journal_lines(out: &Path) -> usize {
    std::fs::read_to_string(out.join("journal.gyrolab")).map_or(0, |t| t.lines().count())
}

/// Runs gyrolab with `args` and kills it (SIGKILL) once its journal in `out` has `lines` lines, which it must
/// reach within `limit`.
pub fn kill_at_journal_lines(args: &[&str], out: &Path, lines: usize, limit: std::time::Duration) {
    let mut child = gyrolab_command(args).spawn().unwrap();
    let started = std::time::Instant::now();
    while journal_lines(out) < lines {
        assert!(started.elapsed() < limit, "the run never got there");
        std::thread::sleep(std::time::Duration::from_millis(1));
    }
    child.kill().unwrap();
    child.wait().unwrap();
}
