//! The one atomic file writer of ares: every file is written to a temporary file beside it,
//! synced, then renamed over it, so that a reader sees the old file or the new one, never a
//! part, and a failed write leaves nothing behind.
//!
//! The temporary file is made by [`tempfile`]: created exclusively (`O_CREAT | O_EXCL`, so a
//! link planted at its name is never followed) under an unpredictable name
//! `.<name>.<random>[.<label>].tmp` in the destination's folder (so the rename stays on one
//! disk, and a run folder's sweep knows it by its leading `.` and its `.tmp` ending).
//!
//! ```
//! let dir = std::env::temp_dir().join(format!("ares-atomic-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! ares_rng::atomic::write_atomic(&dir.join("out.txt"), b"hello").unwrap();
//! assert_eq!(std::fs::read(dir.join("out.txt")).unwrap(), b"hello");
//! std::fs::remove_dir_all(dir).unwrap();
//! ```

use std::io::Write;
use std::path::Path;

pub use tempfile::{NamedTempFile, PersistError};

/// The folder of `dest` ("." for a bare file name).
fn folder(dest: &Path) -> &Path {
    match dest.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// A new temporary file in `dir` for a file named `name`: `.<name>.<random>.<label>tmp`
/// (`label` empty or ending in '.'), created exclusively, removed when dropped unless
/// persisted. Its mode is what the user's umask gives a new file (0644 under umask 022), not
/// tempfile's private 0600: it becomes an output the user shares like any other.
pub fn temporary_in(dir: &Path, name: &str, label: &str) -> std::io::Result<NamedTempFile> {
    let (prefix, suffix) = (format!(".{name}."), format!(".{label}tmp"));
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(&suffix);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    builder.tempfile_in(dir)
}

/// A new temporary file beside `dest` (in its folder, so that renaming it to `dest` stays on
/// one disk), named as [`temporary_in`] says.
pub fn temporary_beside(dest: &Path, label: &str) -> std::io::Result<NamedTempFile> {
    let name = dest
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    temporary_in(folder(dest), &name, label)
}

/// Writes `contents` to `path` atomically: to a new temporary file beside it, synced to disk,
/// then renamed to `path`. On any failure the temporary file is removed and `path` is as it
/// was.
pub fn write_atomic(path: &Path, contents: &[u8]) -> std::io::Result<()> {
    let mut tmp = temporary_beside(path, "")?;
    tmp.write_all(contents)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn folder_for(label: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "ares-atomic-{label}-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_write_replaces_the_file_and_leaves_no_temporary() {
        let dir = folder_for("replace");
        let path = dir.join("run.json");
        std::fs::write(&path, "old").unwrap();
        write_atomic(&path, b"new").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new");
        assert_eq!(names(&dir), ["run.json"]);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn temporaries_are_hidden_tmp_files_with_unpredictable_names() {
        let dir = folder_for("names");
        let a = temporary_beside(&dir.join("checkpoint.json"), "").unwrap();
        let b = temporary_beside(&dir.join("checkpoint.json"), "values.").unwrap();
        for (t, ending) in [(&a, ".tmp"), (&b, ".values.tmp")] {
            let name = t.path().file_name().unwrap().to_string_lossy().into_owned();
            assert!(name.starts_with(".checkpoint.json."), "{name}");
            assert!(name.ends_with(ending), "{name}");
            assert!(!name.contains(&std::process::id().to_string()), "{name}");
        }
        assert_ne!(a.path(), b.path());
        drop((a, b));
        assert_eq!(names(&dir), Vec::<String>::new());
        std::fs::remove_dir_all(dir).unwrap();
    }

    /// Links planted at every name the earlier writers used (`.NAME.PID.tmp`,
    /// `.NAME.PID.N.tmp`, `.NAME.PID-N.tmp`) and at the destination's own hidden names: the
    /// file they point to is never written.
    #[cfg(unix)]
    #[test]
    fn planted_links_are_not_written_through() {
        let dir = folder_for("links");
        let victim = dir.join("victim.txt");
        std::fs::write(&victim, "precious").unwrap();
        let runs = dir.join("run");
        std::fs::create_dir(&runs).unwrap();
        let pid = std::process::id();
        let mut planted = Vec::new();
        for name in ["run.json", "checkpoint.json", "fitness.json"] {
            planted.push(format!(".{name}.{pid}.tmp"));
            planted.push(format!(".{name}.tmp"));
            for n in 0..8 {
                planted.push(format!(".{name}.{pid}.{n}.tmp"));
                planted.push(format!(".{name}.{pid}-{n}.tmp"));
            }
        }
        for name in &planted {
            std::os::unix::fs::symlink(&victim, runs.join(name)).unwrap();
        }
        for name in ["run.json", "checkpoint.json", "fitness.json"] {
            for _ in 0..8 {
                write_atomic(&runs.join(name), b"written").unwrap();
            }
            assert_eq!(std::fs::read_to_string(runs.join(name)).unwrap(), "written");
            assert!(!runs.join(name).symlink_metadata().unwrap().is_symlink());
        }
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
        for name in &planted {
            let link = runs.join(name).symlink_metadata().unwrap();
            assert!(link.is_symlink(), "{name} is still the planted link");
        }
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_failed_write_leaves_nothing_behind() {
        let dir = folder_for("failed");
        // The destination is a folder: the rename fails after the temporary was written.
        let dest = dir.join("taken");
        std::fs::create_dir(&dest).unwrap();
        std::fs::write(dest.join("inside"), "kept").unwrap();
        assert!(write_atomic(&dest, b"new").is_err());
        assert_eq!(names(&dir), ["taken"]);
        assert_eq!(
            std::fs::read_to_string(dest.join("inside")).unwrap(),
            "kept"
        );
        // The folder does not exist: nothing is made.
        assert!(write_atomic(&dir.join("missing/out.json"), b"new").is_err());
        assert_eq!(names(&dir), ["taken"]);
        std::fs::remove_dir_all(dir).unwrap();
    }
}

#[cfg(all(test, unix))]
mod mode_tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    #[test]
    fn a_written_file_gets_the_mode_of_any_new_file() {
        let dir = tempfile::tempdir().unwrap();
        let (made, written) = (dir.path().join("made"), dir.path().join("written"));
        std::fs::write(&made, b"x").unwrap();
        write_atomic(&written, b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&written), mode(&made));
    }
}
