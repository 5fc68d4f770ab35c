//! All-or-nothing outputs: every output of a command is written to a temporary file beside its
//! destination, and only when all are complete are they renamed into place. A command that
//! fails before that (or panics) drops its [`Staging`], which removes the temporary files and
//! leaves every existing file as it was.

use crate::Failure;
use anyhow::Context;
use ares_rng::atomic::{NamedTempFile, temporary_beside, temporary_in};
use std::fs::File;
use std::path::{Path, PathBuf};

/// The temporary files of one command's outputs, and the scratch files it writes on the way.
/// Each is created exclusively under an unpredictable name ([`ares_rng::atomic`]) and removed
/// when dropped unless moved into place.
#[derive(Debug, Default)]
pub struct Staging {
    /// Temporary files and the destinations they are renamed to.
    staged: Vec<(NamedTempFile, PathBuf)>,
    /// Files removed at the end whatever happens.
    scratch: Vec<NamedTempFile>,
}

/// A handle on the temporary `tmp` (which stays with the [`Staging`]), for writing `dest`.
fn handle(tmp: &NamedTempFile, dest: &Path) -> Result<File, Failure> {
    let file = tmp
        .as_file()
        .try_clone()
        .with_context(|| format!("{}: cannot write the file", dest.display()))?;
    Ok(file)
}

fn cannot_write(dest: &Path) -> impl FnOnce() -> String + '_ {
    move || format!("{}: cannot write the file", dest.display())
}

impl Staging {
    /// No outputs yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// A new temporary file for the contents of `dest`, renamed to `dest` by [`Staging::commit`].
    pub fn create(&mut self, dest: &Path) -> Result<File, Failure> {
        let tmp = temporary_beside(dest, "").with_context(cannot_write(dest))?;
        let file = handle(&tmp, dest)?;
        self.staged.push((tmp, dest.to_path_buf()));
        Ok(file)
    }

    /// A new scratch file, opened for writing and reading, for a part of `dest` assembled at
    /// the end (beside `dest`, so that it is on the same disk; in the system's temporary
    /// folder for "-", standard output); it is removed at the end.
    pub fn scratch(&mut self, dest: &Path, label: &str) -> Result<File, Failure> {
        let label = format!("{label}.");
        let tmp = if dest == Path::new("-") {
            temporary_in(&std::env::temp_dir(), "ares-stdout", &label)
        } else {
            temporary_beside(dest, &label)
        }
        .with_context(cannot_write(dest))?;
        let file = handle(&tmp, dest)?;
        self.scratch.push(tmp);
        Ok(file)
    }

    /// Moves every output into place: each temporary file is synced to disk, then all are
    /// renamed to their destinations.
    pub fn commit(mut self) -> Result<(), Failure> {
        for (tmp, dest) in &self.staged {
            tmp.as_file().sync_all().with_context(cannot_write(dest))?;
        }
        for (tmp, dest) in std::mem::take(&mut self.staged) {
            // A failed rename hands the temporary back, and dropping it removes it.
            if let Err(e) = tmp.persist(&dest) {
                return Err(anyhow::Error::new(e.error)
                    .context(format!("{}: cannot write the file", dest.display()))
                    .into());
            }
        }
        Ok(())
    }
}

/// Writes each `(path, text)` all or nothing: every text to its temporary file first, then all
/// renamed into place.
pub fn write_all(outputs: &[(PathBuf, String)]) -> Result<(), Failure> {
    use std::io::Write;
    let mut staging = Staging::new();
    for (path, text) in outputs {
        staging
            .create(path)?
            .write_all(text.as_bytes())
            .with_context(|| format!("{}: cannot write the file", path.display()))?;
    }
    staging.commit()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    fn folder(label: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "ares-staging-{label}-{}-{:?}",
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
    fn committed_outputs_replace_their_destinations_and_leave_no_temporary() {
        let dir = folder("commit");
        std::fs::write(dir.join("a.csv"), "old").unwrap();
        let mut s = Staging::new();
        s.create(&dir.join("a.csv"))
            .unwrap()
            .write_all(b"new a")
            .unwrap();
        s.create(&dir.join("b.json"))
            .unwrap()
            .write_all(b"new b")
            .unwrap();
        s.scratch(&dir.join("b.json"), "values")
            .unwrap()
            .write_all(b"part")
            .unwrap();
        s.commit().unwrap();
        assert_eq!(names(&dir), ["a.csv", "b.json"]);
        assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "new a");
        assert_eq!(
            std::fs::read_to_string(dir.join("b.json")).unwrap(),
            "new b"
        );
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn outputs_dropped_before_commit_leave_every_file_as_it_was() {
        let dir = folder("drop");
        std::fs::write(dir.join("a.csv"), "old").unwrap();
        {
            let mut s = Staging::new();
            s.create(&dir.join("a.csv"))
                .unwrap()
                .write_all(b"new")
                .unwrap();
            s.scratch(&dir.join("a.csv"), "points").unwrap();
            assert_eq!(names(&dir).len(), 3, "the temporaries exist until the drop");
        }
        assert_eq!(names(&dir), ["a.csv"]);
        assert_eq!(std::fs::read_to_string(dir.join("a.csv")).unwrap(), "old");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_failed_output_writes_none_of_the_others() {
        let dir = folder("all-or-nothing");
        std::fs::write(dir.join("a.svg"), "old").unwrap();
        let outputs = [
            (dir.join("a.svg"), "new".to_string()),
            (dir.join("missing/b.svg"), "new".to_string()),
        ];
        assert!(write_all(&outputs).is_err());
        assert_eq!(names(&dir), ["a.svg"]);
        assert_eq!(std::fs::read_to_string(dir.join("a.svg")).unwrap(), "old");
        std::fs::remove_dir_all(dir).unwrap();
    }
}
