//! [`RunLock`]: the exclusive lock a command holds on a run folder while it writes it, and the
//! sweep of the temporary files a killed writer leaves.

use crate::Failure;
use std::fs::{File, TryLockError};
use std::path::{Path, PathBuf};

/// The lock file of a run folder. It is never removed: removing it would let a second command
/// lock a fresh file while a first still holds the removed one.
pub const LOCK_FILE: &str = ".ares-lock";

/// An exclusive lock on a run folder, released when dropped (or when the process dies, so a
/// killed run leaves no stale lock). Two commands never write one run folder at once.
#[derive(Debug)]
pub struct RunLock {
    _file: File,
}

impl RunLock {
    /// Locks the folder `dir` (which must exist), or fails at once, with exit code 2, if another
    /// command holds it.
    pub fn acquire(dir: &Path) -> Result<Self, Failure> {
        Self::try_acquire(dir, true)?.ok_or_else(|| in_use(dir))
    }

    /// Whether another command holds the lock of `dir` now (false if the folder has no lock
    /// file: none of this version ever wrote it). Creates nothing.
    pub fn is_held(dir: &Path) -> bool {
        dir.join(LOCK_FILE).is_file() && matches!(Self::try_acquire(dir, false), Ok(None))
    }

    /// The lock of `dir`, or None if another command holds it; `create`: make the lock file
    /// if it is missing.
    fn try_acquire(dir: &Path, create: bool) -> Result<Option<Self>, Failure> {
        let path = dir.join(LOCK_FILE);
        let file = ares_rng::in_place::open_read_write(&path, create).map_err(|e| {
            // Something planted at the lock's name (a link, a folder) is the folder's fault,
            // not the machine's.
            if path.symlink_metadata().is_ok_and(|m| !m.is_file()) {
                return Failure::bad_input(format!(
                    "{}: the run folder's lock is {e}; remove it (ares makes a regular file \
                     there)",
                    path.display()
                ));
            }
            Failure::Other(anyhow::anyhow!(
                "{}: cannot open the run folder's lock: {e}",
                path.display()
            ))
        })?;
        match file.try_lock() {
            Ok(()) => Ok(Some(Self { _file: file })),
            Err(TryLockError::WouldBlock) => Ok(None),
            Err(TryLockError::Error(e)) => Err(Failure::Other(anyhow::anyhow!(
                "{}: cannot lock the run folder: {e}",
                path.display()
            ))),
        }
    }
}

/// The error of a folder another command holds (exit code 2).
pub fn in_use(dir: &Path) -> Failure {
    Failure::bad_input(format!(
        "{}: the run folder is in use by another ares command (evolve or --resume); wait for \
         it to end, or choose another folder",
        dir.display()
    ))
}

/// Whether `name` is a file ares may leave in a run folder without it being a run's: the lock,
/// or the temporary file of an atomic write (`.<name>.<random>.tmp`; earlier versions wrote
/// `.<name>.<pid>[-<n>].tmp`).
pub fn is_housekeeping(name: &str) -> bool {
    name == LOCK_FILE || is_temp_file(name)
}

fn is_temp_file(name: &str) -> bool {
    name.starts_with('.') && name.ends_with(".tmp")
}

/// Removes the temporary files of atomic writes that a killed command left in `dir` (call it
/// with the folder locked, so no live writer's file goes), and links planted at such names
/// (the link goes, never what it points to). Returns what was removed.
pub fn sweep_temp_files(dir: &Path) -> Result<Vec<PathBuf>, Failure> {
    let mut removed = Vec::new();
    let entries = std::fs::read_dir(dir)
        .map_err(|e| Failure::Other(anyhow::anyhow!("{}: cannot list: {e}", dir.display())))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        // The entry's own type: a link is not followed.
        if is_temp_file(&name)
            && entry
                .file_type()
                .is_ok_and(|t| t.is_file() || t.is_symlink())
        {
            let path = entry.path();
            std::fs::remove_file(&path).map_err(|e| {
                Failure::Other(anyhow::anyhow!("{}: cannot remove: {e}", path.display()))
            })?;
            removed.push(path);
        }
    }
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_on_a_folder_is_refused_until_the_first_is_dropped() {
        let dir = std::env::temp_dir().join(format!("ares-run-lock-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let first = RunLock::acquire(&dir).unwrap();
        let e = RunLock::acquire(&dir).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("in use"), "{e}");
        drop(first);
        let again = RunLock::acquire(&dir).unwrap();
        std::fs::write(dir.join(".checkpoint.json.123-4.tmp"), "x").unwrap();
        std::fs::write(dir.join("run.json"), "{}").unwrap();
        let removed = sweep_temp_files(&dir).unwrap();
        assert_eq!(removed, vec![dir.join(".checkpoint.json.123-4.tmp")]);
        assert!(dir.join("run.json").exists() && dir.join(LOCK_FILE).exists());
        #[cfg(unix)]
        {
            let victim = dir.join("victim.txt");
            std::fs::write(&victim, "precious").unwrap();
            std::os::unix::fs::symlink(&victim, dir.join(".run.json.9-9.tmp")).unwrap();
            let removed = sweep_temp_files(&dir).unwrap();
            assert_eq!(removed, vec![dir.join(".run.json.9-9.tmp")]);
            assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
        }
        drop(again);
        std::fs::remove_dir_all(dir).unwrap();
    }
}
