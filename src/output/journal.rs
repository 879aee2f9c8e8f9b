//! The journal of an optimization's finished flights, `journal.gyrolab` in its output folder, so that a run cut
//! short (killed, stopped, the machine gone) resumes with `--resume` without flying them again.
//!
//! Append-only text, a line per flight, each line `CHECKSUM JSON` (the checksum FNV-1a 64 of the JSON, in hex);
//! the first line names what the flights are of: the program's version and a checksum of the study as loaded
//! (aircraft, procedure, boxes, limits, conditions, flow grid, optimizer settings) with the fidelity plan. A line
//! the run was killed while writing is torn: the last line, without its newline; it is dropped (and cut from the
//! file), never read. Any other line that does not check is an error naming it.

use crate::checksum::fnv1a64;
use crate::error::{Error, Result};
use crate::optim::Value;
use crate::study::{Cluster, FidelityPlan, Journal, Study};
use serde_json::{Value as Json, json};
use std::collections::HashMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The journal's file name in the output folder.
pub const JOURNAL: &str = "journal.gyrolab";

/// A flight's stage and point (its bits), and what it gave.
type Key = (usize, Vec<u64>);
type Flown = std::result::Result<Value, String>;
type Kept = HashMap<Key, Flown>;

pub struct FileJournal {
    path: PathBuf,
    kept: Mutex<Kept>,
    file: Mutex<File>,
    /// The first error writing it, reported when the run ends.
    error: Mutex<Option<String>>,
}

/// What a journal's flights are of: the study whatever executor flies it (they fly alike), however its
/// conditions were set and by whichever path its preset was read.
fn header(study: &Study, plan: FidelityPlan) -> Json {
    let study = Study {
        path: PathBuf::new(),
        cluster: Cluster::default(),
        condition_overrides: Vec::new(),
        ..study.clone()
    };
    json!({
        "journal": "gyrolab optimization flights",
        "version": env!("CARGO_PKG_VERSION"),
        "study": format!("{:016x}", fnv1a64(format!("{study:?}").as_bytes())),
        "plan": plan.key(),
    })
}

fn line(body: &Json) -> String {
    let text = body.to_string();
    format!("{:016x} {text}\n", fnv1a64(text.as_bytes()))
}

/// The JSON of a line whose checksum matches.
fn checked(line: &str) -> Option<Json> {
    let (sum, text) = line.split_once(' ')?;
    let sum = u64::from_str_radix(sum, 16).ok()?;
    (sum == fnv1a64(text.as_bytes()))
        .then(|| serde_json::from_str(text).ok())
        .flatten()
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// A number as the hex of its bits (read back exactly), and back.
fn hex(v: f64) -> String {
    format!("{:016x}", v.to_bits())
}

fn unhex(v: &Json) -> Option<f64> {
    u64::from_str_radix(v.as_str()?, 16)
        .ok()
        .map(f64::from_bits)
}

fn unhex_all(values: &Json) -> Option<Vec<f64>> {
    values.as_array()?.iter().map(unhex).collect()
}

/// A flight's stage, point and value from a line's JSON.
fn entry(json: &Json) -> Option<(Key, Flown)> {
    let stage = json.get("stage")?.as_u64()? as usize;
    let x = unhex_all(json.get("x")?)?;
    let value = match json.get("error").and_then(Json::as_str) {
        Some(e) => Err(e.to_string()),
        None => Ok(Value {
            objective: unhex(json.get("objective")?)?,
            margins: unhex_all(json.get("margins")?)?,
            gradient: match json.get("gradient") {
                Some(rows) => Some(
                    rows.as_array()?
                        .iter()
                        .map(unhex_all)
                        .collect::<Option<_>>()?,
                ),
                None => None,
            },
        }),
    };
    Some(((stage, bits(&x)), value))
}

impl FileJournal {
    /// The journal of `study` optimized with `plan` in `dir`: a new one (any old one replaced), or with `resume`
    /// the one there, its flights recalled. A journal of another study, plan or version is refused.
    pub fn open(
        dir: &Path,
        study: &Study,
        plan: FidelityPlan,
        resume: bool,
    ) -> Result<FileJournal> {
        let path = dir.join(JOURNAL);
        let head = header(study, plan);
        // A journal that cannot be written fails the run (exit 1), as a result file would.
        let io = |e: std::io::Error| Error::run(format!("{}: cannot write: {e}", path.display()));
        let mut kept = Kept::new();
        let existing = if resume {
            match std::fs::read_to_string(&path) {
                Ok(text) => Some(text),
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
                Err(e) => return Err(Error::run(format!("{}: cannot read: {e}", path.display()))),
            }
        } else {
            None
        };
        let file = match existing {
            Some(text) => {
                let good = Self::read(&path, &text, &head, &mut kept)?;
                let file = OpenOptions::new().write(true).open(&path).map_err(io)?;
                // A torn last line is cut off; the next flight is written after the last whole one.
                file.set_len(good as u64).map_err(io)?;
                let mut file = file;
                std::io::Seek::seek(&mut file, std::io::SeekFrom::End(0)).map_err(io)?;
                file
            }
            None => {
                let mut file = File::create(&path).map_err(io)?;
                file.write_all(line(&head).as_bytes()).map_err(io)?;
                file
            }
        };
        Ok(FileJournal {
            path,
            kept: Mutex::new(kept),
            file: Mutex::new(file),
            error: Mutex::new(None),
        })
    }

    /// Reads the flights of `text` into `kept`; returns how many bytes of it are whole lines.
    fn read(path: &Path, text: &str, head: &Json, kept: &mut Kept) -> Result<usize> {
        let mut good = 0;
        let lines: Vec<&str> = text.split_inclusive('\n').collect();
        for (k, raw) in lines.iter().enumerate() {
            let whole = raw.ends_with('\n');
            let json = checked(raw.trim_end_matches('\n'));
            let last = k + 1 == lines.len();
            let bad = |what: &str| Error::in_file(path, Some(k + 1), what.to_string());
            match (k, json) {
                (0, Some(j)) if whole && j == *head => {}
                (0, Some(j)) if whole => {
                    return Err(bad(&format!(
                        "this journal is of another study, fidelity plan or program version ({j}; this run: \
                         {head}): run without --resume to start afresh"
                    )));
                }
                (_, Some(j)) if whole => {
                    let (key, value) =
                        entry(&j).ok_or_else(|| bad("not a flight of the journal"))?;
                    kept.insert(key, value);
                }
                // Killed while writing it (no newline yet): dropped.
                (k, _) if last && !whole && k > 0 => break,
                _ => return Err(bad("a damaged line (its checksum does not match)")),
            }
            good += raw.len();
        }
        Ok(good)
    }

    /// Flights recalled or recorded so far.
    pub fn len(&self) -> usize {
        self.kept.lock().map_or(0, |k| k.len())
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The first error writing the journal, if there was one: the run fails with it.
    pub fn finish(&self) -> Result<()> {
        match self.error.lock().ok().and_then(|mut e| e.take()) {
            Some(e) => Err(Error::run(format!("{}: {e}", self.path.display()))),
            None => Ok(()),
        }
    }
}

impl Journal for FileJournal {
    fn recall(&self, stage: usize, x: &[f64]) -> Option<std::result::Result<Value, String>> {
        self.kept.lock().ok()?.get(&(stage, bits(x))).cloned()
    }

    fn record(&self, stage: usize, x: &[f64], value: &std::result::Result<Value, String>) {
        let all = |v: &[f64]| v.iter().copied().map(hex).collect::<Vec<_>>();
        let mut body = json!({ "stage": stage, "x": all(x) });
        match value {
            Ok(v) => {
                body["objective"] = json!(hex(v.objective));
                body["margins"] = json!(all(&v.margins));
                if let Some(rows) = &v.gradient {
                    body["gradient"] = json!(rows.iter().map(|r| all(r)).collect::<Vec<_>>());
                }
            }
            Err(e) => body["error"] = json!(e),
        }
        let written = self
            .file
            .lock()
            .map_err(|_| "the journal's lock was poisoned".to_string())
            .and_then(|mut f| {
                f.write_all(line(&body).as_bytes())
                    .map_err(|e| e.to_string())
            });
        if let Err(e) = written
            && let Ok(mut first) = self.error.lock()
        {
            first.get_or_insert(format!("cannot write: {e}"));
        }
        if let Ok(mut kept) = self.kept.lock() {
            kept.insert((stage, bits(x)), value.clone());
        }
    }
}
