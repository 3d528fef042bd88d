//! Publication of a finished temporary (file or folder) under its real name, and the clean-up
//! of what an interrupted run left behind.
//!
//! - [`rename_noreplace`]: `renameat2(RENAME_NOREPLACE)` on Linux; where the file system refuses
//!   the flag, `link` + `unlink` for files (a hard link is never made over an existing name);
//!   for folders, `rename` itself never replaces a non-empty folder. Of two racing writers of a
//!   new path exactly one wins; the other gets [`std::io::ErrorKind::AlreadyExists`].
//! - [`exchange`]: `renameat2(RENAME_EXCHANGE)`, both names swapped in one step (`None` where
//!   the file system cannot, the caller then moves the old one aside first).
//! - [`sync_dir`]: `fsync` of a folder, so that the renames in it survive a power cut.
//! - [`temporary_name`] / [`remove_stale`]: temporaries are named
//!   `.<name>.tmp-<pid>-<n>` (and `.<name>.old-<pid>-<n>` for a folder moved aside) beside the
//!   target; the next run on the same path removes those whose process is gone.

use std::io;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A fresh name beside `path` for a temporary of kind `kind` (`tmp` or `old`):
/// `.<name>.<kind>-<pid>-<n>`, unique within this process.
pub fn temporary_name(path: &Path, kind: &str) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}.{kind}-{}-{n}", std::process::id()))
}

/// Whether process `pid` is still running (on Unix: `kill(pid, 0)`; elsewhere assumed so).
pub fn process_alive(pid: u32) -> bool {
    #[cfg(unix)]
    {
        let Ok(p) = libc::pid_t::try_from(pid) else { return false };
        if p <= 0 {
            return false;
        }
        // SAFETY: signal 0 only checks that the process exists; no signal is sent.
        let r = unsafe { libc::kill(p, 0) };
        r == 0 || io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        true
    }
}

/// The pid in a temporary's name `.<name>.<kind>-<pid>[-<n>]`, when `entry` is one of `path`'s.
fn temporary_pid(entry: &str, name: &str) -> Option<(u32, bool)> {
    let rest = entry.strip_prefix('.')?.strip_prefix(name)?.strip_prefix('.')?;
    let (old, digits) = if let Some(d) = rest.strip_prefix("tmp-") {
        (false, d)
    } else {
        (true, rest.strip_prefix("old-")?)
    };
    let pid = digits.split('-').next()?;
    Some((pid.parse().ok()?, old))
}

/// Removes the temporaries beside `path` left by runs that are no longer running (files or
/// folders). When `path` itself is missing and a folder moved aside by an interrupted
/// replacement is found, that folder is put back first (the old set, whole). Errors are
/// ignored: a temporary that cannot be removed stays hidden and harms nothing.
pub fn remove_stale(path: &Path) {
    let Some(name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else { return };
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let Ok(entries) = std::fs::read_dir(&parent) else { return };
    let me = std::process::id();
    let mut stale = Vec::new();
    for e in entries.flatten() {
        let entry = e.file_name().to_string_lossy().into_owned();
        if let Some((pid, old)) = temporary_pid(&entry, &name)
            && pid != me
            && !process_alive(pid)
        {
            stale.push((parent.join(&entry), old));
        }
    }
    // an interrupted move-aside replacement: the old folder goes back whole
    if std::fs::symlink_metadata(path).is_err()
        && let Some((old, _)) = stale.iter().find(|(_, old)| *old)
    {
        let _ = std::fs::rename(old, path);
    }
    for (p, _) in stale {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.is_dir() => {
                let _ = std::fs::remove_dir_all(&p);
            }
            Ok(_) => {
                let _ = std::fs::remove_file(&p);
            }
            Err(_) => {}
        }
    }
}

#[cfg(target_os = "linux")]
fn renameat2(from: &Path, to: &Path, flags: libc::c_uint) -> io::Result<()> {
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| {
        std::ffi::CString::new(p.as_os_str().as_bytes())
            .map_err(|_| io::Error::new(io::ErrorKind::InvalidInput, "path contains a NUL byte"))
    };
    let (a, b) = (c(from)?, c(to)?);
    // SAFETY: both are NUL-terminated paths that live across the call.
    let r =
        unsafe { libc::renameat2(libc::AT_FDCWD, a.as_ptr(), libc::AT_FDCWD, b.as_ptr(), flags) };
    if r == 0 { Ok(()) } else { Err(io::Error::last_os_error()) }
}

/// Whether an error says the system or file system does not support the operation.
#[cfg(unix)]
fn unsupported(e: &io::Error) -> bool {
    matches!(e.raw_os_error(), Some(libc::EINVAL) | Some(libc::ENOSYS) | Some(libc::ENOTSUP))
}

/// Renames `from` to `to` unless `to` exists: then fails with
/// [`io::ErrorKind::AlreadyExists`] and `from` is left as it was.
pub fn rename_noreplace(from: &Path, to: &Path) -> io::Result<()> {
    let exists = || io::Error::new(io::ErrorKind::AlreadyExists, "the target exists");
    #[cfg(target_os = "linux")]
    match renameat2(from, to, libc::RENAME_NOREPLACE) {
        Ok(()) => return Ok(()),
        Err(e) if e.raw_os_error() == Some(libc::EEXIST) => return Err(exists()),
        Err(e) if !unsupported(&e) => return Err(e),
        Err(_) => {}
    }
    let is_dir = std::fs::symlink_metadata(from)?.is_dir();
    if is_dir {
        // rename never replaces a non-empty folder; an empty one at `to` counts as taken
        if std::fs::symlink_metadata(to).is_ok() {
            return Err(exists());
        }
        return std::fs::rename(from, to).map_err(|e| {
            #[cfg(unix)]
            if matches!(e.raw_os_error(), Some(libc::ENOTEMPTY) | Some(libc::EEXIST)) {
                return exists();
            }
            e
        });
    }
    match std::fs::hard_link(from, to) {
        Ok(()) => {
            let _ = std::fs::remove_file(from);
            Ok(())
        }
        Err(e) if e.kind() == io::ErrorKind::AlreadyExists => Err(exists()),
        Err(e) => {
            // no hard links on this file system: check, then rename (a narrow window remains)
            if std::fs::symlink_metadata(to).is_ok() {
                return Err(exists());
            }
            std::fs::rename(from, to).map_err(|_| e)
        }
    }
}

/// Swaps `a` and `b` in one step (`renameat2(RENAME_EXCHANGE)`); `Ok(false)` where that
/// cannot be done here (nothing changed).
pub fn exchange(a: &Path, b: &Path) -> io::Result<bool> {
    #[cfg(target_os = "linux")]
    match renameat2(a, b, libc::RENAME_EXCHANGE) {
        Ok(()) => Ok(true),
        Err(e) if unsupported(&e) => Ok(false),
        Err(e) => Err(e),
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = (a, b);
        Ok(false)
    }
}

/// `fsync` of folder `dir`, so that the names just renamed in it are durable (a no-op where
/// folders cannot be opened).
pub fn sync_dir(dir: &Path) -> io::Result<()> {
    let dir = if dir.as_os_str().is_empty() { Path::new(".") } else { dir };
    #[cfg(unix)]
    {
        std::fs::File::open(dir)?.sync_all()
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        Ok(())
    }
}

/// The folder holding `path` (`.` for a bare name).
pub fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

#[cfg(test)]
#[path = "tests/publish_unit.rs"]
mod tests;
