//! Reading input files and writing output files safely: inputs must be regular files under a size limit (never
//! a device, a FIFO or a folder read until memory runs out), and outputs are written whole to a temporary name
//! and renamed onto nothing but a regular file, so an interrupted run never leaves a half-written file where a
//! result was expected.

use crate::error::{Error, Result};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Largest preset file read [bytes].
pub const MAX_PRESET_BYTES: u64 = 1 << 20;
/// Largest polar file read [bytes].
pub const MAX_POLAR_BYTES: u64 = 4 << 20;

/// The last `limit` bytes of the file at `path` as text (a log's end, for a message).
pub fn read_tail(path: &Path, limit: u64) -> std::io::Result<String> {
    use std::io::{Seek, SeekFrom};
    let mut file = std::fs::File::open(path)?;
    let len = file.metadata()?.len();
    file.seek(SeekFrom::Start(len.saturating_sub(limit)))?;
    let mut bytes = Vec::new();
    file.take(limit).read_to_end(&mut bytes)?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Reads the text of input file `path` (`what` names it in messages): a regular file of at most `limit` bytes,
/// in UTF-8 (an invalid byte is named with its line).
pub fn read_input(path: &Path, what: &str, limit: u64) -> Result<String> {
    let fail = |m: String| Error::in_file(path, None, m);
    let meta = std::fs::metadata(path).map_err(|e| fail(format!("cannot read {what}: {e}")))?;
    if !meta.is_file() {
        return Err(fail(format!(
            "cannot read {what}: it is {}, not a regular file",
            kind(&meta.file_type())
        )));
    }
    if meta.len() > limit {
        return Err(fail(format!(
            "the {what} is {} bytes, more than the {limit} a {what} may have",
            meta.len()
        )));
    }
    // Sized from the metadata, the file is read in one call rather than in growing chunks.
    let mut bytes = Vec::with_capacity(meta.len() as usize + 1);
    std::fs::File::open(path)
        .and_then(|f| f.take(limit + 1).read_to_end(&mut bytes))
        .map_err(|e| fail(format!("cannot read {what}: {e}")))?;
    if bytes.len() as u64 > limit {
        return Err(fail(format!(
            "the {what} grew past {limit} bytes while it was read"
        )));
    }
    String::from_utf8(bytes).map_err(|e| {
        let valid = e.utf8_error().valid_up_to();
        let before = &e.as_bytes()[..valid];
        let line_start = before
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |p| p + 1);
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        // What comes before the bad byte on its line (valid UTF-8 by construction) says where it is.
        let near: String = String::from_utf8_lossy(&before[line_start..])
            .trim()
            .chars()
            .take(40)
            .collect();
        Error::at(
            path,
            line,
            valid - line_start + 1,
            format!("`{near}…`: the {what} is not UTF-8 text (byte {valid} is not)"),
        )
    })
}

/// What a file system entry is, in words.
pub fn kind(t: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_dir() {
        "a folder"
    } else if t.is_symlink() {
        "a symbolic link"
    } else if t.is_fifo() {
        "a FIFO"
    } else if t.is_socket() {
        "a socket"
    } else if t.is_block_device() || t.is_char_device() {
        "a device"
    } else if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

/// The error of an output folder that cannot be written.
pub fn unwritable_dir(dir: &Path, why: impl std::fmt::Display) -> Error {
    Error::in_file(dir, None, format!("output folder cannot be written: {why}"))
}

/// Creates the output folder (and parents), refusing anything there that is not a folder.
pub fn create_dir(dir: &Path) -> Result<()> {
    if let Ok(meta) = std::fs::metadata(dir)
        && !meta.is_dir()
    {
        return Err(unwritable_dir(
            dir,
            format!("it is {}", kind(&meta.file_type())),
        ));
    }
    std::fs::create_dir_all(dir).map_err(|e| unwritable_dir(dir, e))
}

/// Creates the output folder (and parents) and checks that files can be written in it.
pub fn prepare_dir(dir: &Path) -> Result<()> {
    let fail = |e: std::io::Error| unwritable_dir(dir, e);
    create_dir(dir)?;
    let probe = dir.join(format!(".gyrolab-probe-{}", std::process::id()));
    std::fs::write(&probe, b"").map_err(fail)?;
    std::fs::remove_file(&probe).map_err(fail)?;
    Ok(())
}

/// Checks, before a run, that `path` can take an output file: absent or a regular file, in a folder that can
/// be written. `flag` names the option in the message.
pub fn check_output_file(path: &Path, flag: &str) -> Result<()> {
    let fail = |m: String| Error::in_file(path, None, format!("{flag}: {m}"));
    replaceable(path).map_err(fail)?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    match std::fs::metadata(parent) {
        Ok(m) if m.is_dir() => {}
        Ok(m) => return Err(fail(format!("its folder is {}", kind(&m.file_type())))),
        Err(e) => return Err(fail(format!("its folder cannot be used: {e}"))),
    }
    let probe = temp_path(path);
    std::fs::write(&probe, b"").map_err(|e| fail(format!("cannot be written: {e}")))?;
    let _ = std::fs::remove_file(&probe);
    remove_stale_temps(parent);
    Ok(())
}

/// Whether `path` may be replaced by a rename: nothing is there, or a regular file (never a folder, a link, a
/// device, a FIFO or a socket).
pub fn replaceable(path: &Path) -> std::result::Result<(), String> {
    match std::fs::symlink_metadata(path) {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(format!("cannot be checked: {e}")),
        Ok(m) if m.file_type().is_file() => Ok(()),
        Ok(m) => Err(format!(
            "it is {}, which gyrolab does not replace",
            kind(&m.file_type())
        )),
    }
}

/// The temporary name a result is written under before it is renamed to `path` (same folder, hidden, with this
/// process's id, so that a later run can tell a dead run's leftovers).
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("out");
    path.with_file_name(format!(".{name}.tmp-{}", std::process::id()))
}

/// Removes the temporary files (`.NAME.tmp-PID`) in `dir` of processes that no longer run.
pub fn remove_stale_temps(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(name) = name.to_str() else { continue };
        if let Some(pid) = name
            .strip_prefix('.')
            .and_then(|n| n.rsplit_once(".tmp-"))
            .and_then(|(_, pid)| pid.parse::<u32>().ok())
            && !process_alive(pid)
            && entry.file_type().is_ok_and(|t| t.is_file())
        {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Whether process `pid` runs (on this machine).
pub fn process_alive(pid: u32) -> bool {
    pid == std::process::id() || Path::new(&format!("/proc/{pid}")).exists()
}

/// Renames `from` onto `to`, which must be replaceable.
pub fn rename_onto(from: &Path, to: &Path) -> Result<()> {
    replaceable(to).map_err(|e| Error::in_file(to, None, e))?;
    std::fs::rename(from, to).map_err(|e| Error::run(format!("cannot write {}: {e}", to.display())))
}

/// Writes `contents` to `path` atomically (temporary file in the same folder, then rename); the temporary file
/// is removed if anything fails.
pub fn write_atomic(path: &Path, contents: &[u8]) -> Result<()> {
    let tmp = temp_path(path);
    let written = std::fs::write(&tmp, contents)
        .map_err(|e| Error::run(format!("cannot write {}: {e}", path.display())))
        .and_then(|()| rename_onto(&tmp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

/// Writes a JSON value with a trailing newline.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    let mut text = serde_json::to_string_pretty(value)
        .map_err(|e| Error::run(format!("cannot encode {}: {e}", path.display())))?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}
