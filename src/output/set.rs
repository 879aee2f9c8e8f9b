//! A run's files as one unit. A run locks its output folder (a second run into it is refused, naming the
//! holder), writes every file into a staging folder inside it, and publishes them only when all are written:
//! the old manifest goes first, then each file is renamed into place, the files of the old set that the new one
//! has not are removed, and the new manifest (`manifest.json`: every file with its size and checksum) comes
//! last. Publishing only renames and removes, so a full disk fails a run while it writes its staging folder,
//! before anything of the previous set is touched; a folder without a manifest holds a set whose publication
//! was cut short. A run that fails or is stopped removes its staging folder; one that was killed leaves it,
//! and the next run into the folder removes it.

use crate::checksum::fnv1a64_hex;
use crate::error::{Error, Result};
use crate::files::{create_dir, kind, rename_onto, replaceable, unwritable_dir, write_json};
use serde_json::{Value, json};
use std::fs::File;
use std::os::unix::fs::FileExt as _;
use std::path::{Path, PathBuf};

/// The lock file of an output folder; it holds the holder's process id and command.
const LOCK: &str = ".gyrolab.lock";
/// The staging folders' prefix.
const STAGING: &str = ".gyrolab-staging-";
/// The manifest of the published set.
pub const MANIFEST: &str = "manifest.json";

/// An output folder held by this run.
pub struct ResultSet {
    dir: PathBuf,
    staging: PathBuf,
    /// Held open: the lock lasts as long as the set.
    _lock: File,
    published: bool,
}

impl ResultSet {
    /// Takes `dir` for a run of `command` that will publish the files `names` (checked now: none may be a
    /// folder, a link or a device). Creates it if need be, locks it, removes dead runs' staging folders and
    /// makes this run's (which proves the folder writable).
    pub fn open(dir: &Path, command: &str, names: &[&str]) -> Result<ResultSet> {
        create_dir(dir)?;
        for name in names {
            replaceable(&dir.join(name)).map_err(|e| Error::in_file(&dir.join(name), None, e))?;
        }
        let lock_path = dir.join(LOCK);
        let fail = |e: std::io::Error| {
            Error::in_file(
                &lock_path,
                None,
                format!("cannot lock the output folder: {e}"),
            )
        };
        let lock = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&lock_path)
            .map_err(fail)?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                let holder = std::fs::read_to_string(&lock_path).unwrap_or_default();
                let holder = match holder.trim() {
                    "" => "one that is starting".to_string(),
                    h => h.to_string(),
                };
                return Err(Error::in_file(
                    dir,
                    None,
                    format!(
                        "the output folder is in use by another gyrolab run ({holder}); wait for it or \
                         choose another --out"
                    ),
                ));
            }
            Err(std::fs::TryLockError::Error(e)) => return Err(fail(e)),
        }
        // Overwritten, then cut to length: truncating to nothing first would free the file's block and
        // allocate it again, which costs more than the rest of opening the set.
        let holder = format!("process {}, {command}\n", std::process::id());
        lock.write_all_at(holder.as_bytes(), 0).map_err(fail)?;
        lock.set_len(holder.len() as u64).map_err(fail)?;
        remove_staging(dir);
        let staging = dir.join(format!("{STAGING}{}", std::process::id()));
        std::fs::create_dir(&staging)
            .map_err(|e| unwritable_dir(dir, format!("cannot make the staging folder: {e}")))?;
        Ok(ResultSet {
            dir: dir.to_path_buf(),
            staging,
            _lock: lock,
            published: false,
        })
    }

    /// Where the run writes its files until they are published.
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    /// The folder the set is published in.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Publishes every file and folder of the staging folder into the output folder.
    pub fn publish(mut self) -> Result<()> {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(&self.staging)
            .map_err(|e| Error::run(format!("cannot read {}: {e}", self.staging.display())))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        entries.sort();
        let mut files = Vec::new();
        for entry in &entries {
            list_files(entry, &self.staging, &mut files)?;
        }
        let manifest = json!({
            "program": concat!("gyrolab ", env!("CARGO_PKG_VERSION")),
            "files": files,
        });
        let staged_manifest = self.staging.join(MANIFEST);
        write_json(&staged_manifest, &manifest)?;
        let old = self.old_files();
        let published_manifest = self.dir.join(MANIFEST);
        remove_if_file(&published_manifest)?;
        let replaced = self.staging.join(".replaced");
        for entry in &entries {
            let Some(name) = entry.file_name() else {
                continue;
            };
            let target = self.dir.join(name);
            if entry.is_dir() {
                // A flight's folder of flow files: the old one is moved aside, then removed.
                if let Ok(m) = std::fs::symlink_metadata(&target) {
                    if !m.is_dir() {
                        return Err(Error::in_file(
                            &target,
                            None,
                            format!("it is {}, where a folder is written", kind(&m.file_type())),
                        ));
                    }
                    std::fs::create_dir_all(&replaced).map_err(|e| Error::run(e.to_string()))?;
                    std::fs::rename(&target, replaced.join(name)).map_err(|e| {
                        Error::run(format!("cannot replace {}: {e}", target.display()))
                    })?;
                }
                std::fs::rename(entry, &target)
                    .map_err(|e| Error::run(format!("cannot write {}: {e}", target.display())))?;
            } else {
                rename_onto(entry, &target)?;
            }
        }
        let new: Vec<&str> = entries
            .iter()
            .filter_map(|e| e.file_name().and_then(|n| n.to_str()))
            .collect();
        for name in old.iter().filter(|n| !new.contains(&n.as_str())) {
            let path = self.dir.join(name);
            if std::fs::symlink_metadata(&path).is_ok_and(|m| m.is_file()) {
                let _ = std::fs::remove_file(path);
            }
        }
        rename_onto(&staged_manifest, &published_manifest)?;
        self.published = true;
        let _ = std::fs::remove_dir_all(&self.staging);
        Ok(())
    }

    /// The top-level files of the published set, from its manifest.
    fn old_files(&self) -> Vec<String> {
        let Ok(text) = std::fs::read_to_string(self.dir.join(MANIFEST)) else {
            return Vec::new();
        };
        let Ok(manifest) = serde_json::from_str::<Value>(&text) else {
            return Vec::new();
        };
        let mut names: Vec<String> = manifest["files"]
            .as_array()
            .map(|files| {
                files
                    .iter()
                    .filter_map(|f| f["path"].as_str())
                    .filter(|p| !p.contains('/'))
                    .map(str::to_string)
                    .collect()
            })
            .unwrap_or_default();
        names.dedup();
        names
    }
}

impl Drop for ResultSet {
    /// A set that was not published leaves nothing behind.
    fn drop(&mut self) {
        if !self.published {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// Removes the staging folders in `dir`: only the lock's holder stages there, so any other is a dead run's.
fn remove_staging(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        if entry
            .file_name()
            .to_str()
            .is_some_and(|n| n.starts_with(STAGING))
        {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

fn remove_if_file(path: &Path) -> Result<()> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.is_file() => std::fs::remove_file(path)
            .map_err(|e| Error::run(format!("cannot replace {}: {e}", path.display()))),
        _ => Ok(()),
    }
}

/// The files under `path` (relative to `root`) with their sizes and FNV-1a checksums.
fn list_files(path: &Path, root: &Path, out: &mut Vec<Value>) -> Result<()> {
    let fail = |e: std::io::Error| Error::run(format!("cannot read {}: {e}", path.display()));
    if path.is_dir() {
        let mut children: Vec<PathBuf> = std::fs::read_dir(path)
            .map_err(fail)?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        children.sort();
        for child in children {
            list_files(&child, root, out)?;
        }
        return Ok(());
    }
    let bytes = std::fs::read(path).map_err(fail)?;
    let relative = path.strip_prefix(root).unwrap_or(path);
    out.push(json!({
        "path": relative.to_string_lossy(),
        "bytes": bytes.len(),
        "fnv1a64": fnv1a64_hex(&bytes),
    }));
    Ok(())
}
