//! The files one command reads and writes, checked before any work: an output that is the
//! same file as an input would destroy it (`ares replay RUN --csv RUN/champion.json`), and two
//! outputs that are the same file would leave only the last one written.
//!
//! Files are compared by their canonical paths (symbolic links and `..` resolved; for a file
//! that does not exist yet, its folder's canonical path joined with its name) and, on Unix, by
//! device and inode for files that exist, so that hard links are caught too.

use crate::Failure;
use std::path::{Path, PathBuf};

/// What identifies a file on disk.
#[derive(Debug)]
struct FileId {
    canonical: PathBuf,
    /// Device and inode of an existing file.
    inode: Option<(u64, u64)>,
}

impl FileId {
    fn of(path: &Path) -> Self {
        let canonical = std::fs::canonicalize(path).unwrap_or_else(|_| {
            let dir = match path.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            match (std::fs::canonicalize(dir), path.file_name()) {
                (Ok(dir), Some(name)) => dir.join(name),
                _ => std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf()),
            }
        });
        Self {
            canonical,
            inode: inode(path),
        }
    }

    fn same(&self, other: &Self) -> bool {
        self.canonical == other.canonical || (self.inode.is_some() && self.inode == other.inode)
    }
}

#[cfg(unix)]
fn inode(path: &Path) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

#[cfg(not(unix))]
fn inode(_: &Path) -> Option<(u64, u64)> {
    None
}

/// A file with what the command calls it: an input's description ("the scenario file") or an
/// output's flag ("--csv").
#[derive(Debug)]
struct Named {
    name: String,
    path: PathBuf,
    id: FileId,
}

impl Named {
    fn new(name: &str, path: &Path) -> Self {
        Self {
            name: name.to_string(),
            path: path.to_path_buf(),
            id: FileId::of(path),
        }
    }
}

/// The inputs and outputs of one command.
#[derive(Debug, Default)]
pub struct IoPaths {
    inputs: Vec<Named>,
    outputs: Vec<Named>,
}

impl IoPaths {
    /// No files yet.
    pub fn new() -> Self {
        Self::default()
    }

    /// A file the command reads, described as `what` ("the champion file").
    pub fn input(&mut self, what: &str, path: &Path) -> &mut Self {
        self.inputs.push(Named::new(what, path));
        self
    }

    /// A file the command writes, given with `flag` ("--csv"); "-" (standard output) is no
    /// file and is left out.
    pub fn output(&mut self, flag: &str, path: &Path) -> &mut Self {
        if path != Path::new("-") {
            self.outputs.push(Named::new(flag, path));
        }
        self
    }

    /// Refuses, as bad input naming the flag and the path, an output that is an input or
    /// another output.
    pub fn check(&self) -> Result<(), Failure> {
        for (k, out) in self.outputs.iter().enumerate() {
            if let Some(input) = self.inputs.iter().find(|i| i.id.same(&out.id)) {
                let spelled = match input.path == out.path {
                    true => String::new(),
                    false => format!(" ({})", input.path.display()),
                };
                return Err(Failure::bad_input(format!(
                    "{} {}: is {}{spelled}, which this command reads; writing it would destroy it: give the output another path",
                    out.name,
                    out.path.display(),
                    input.name,
                )));
            }
            if let Some(other) = self.outputs[..k].iter().find(|o| o.id.same(&out.id)) {
                return Err(Failure::bad_input(format!(
                    "{} {} and {} {}: are the same file; give each output its own path",
                    other.name,
                    other.path.display(),
                    out.name,
                    out.path.display()
                )));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(label: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("ares-io-paths-{label}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        std::fs::write(dir.join("champion.json"), "{}").unwrap();
        dir
    }

    fn message(paths: &IoPaths) -> String {
        match paths.check() {
            Err(Failure::BadInput(b)) => b.0,
            other => panic!("expected bad input, got {other:?}"),
        }
    }

    #[test]
    fn an_output_that_is_an_input_by_another_spelling_is_refused() {
        let dir = folder("input");
        let champion = dir.join("champion.json");
        let other_spelling = dir.join("sub/../champion.json");
        let mut paths = IoPaths::new();
        paths
            .input("the champion file", &champion)
            .output("--csv", &other_spelling);
        let m = message(&paths);
        assert!(m.starts_with("--csv "), "{m}");
        assert!(m.contains("the champion file"), "{m}");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn two_outputs_that_are_one_new_file_are_refused() {
        let dir = folder("outputs");
        let mut paths = IoPaths::new();
        paths
            .output("--csv", &dir.join("new.txt"))
            .output("--json", &dir.join("sub/../new.txt"));
        let m = message(&paths);
        assert!(m.contains("--csv") && m.contains("--json"), "{m}");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn distinct_files_and_standard_output_pass() {
        let dir = folder("distinct");
        let mut paths = IoPaths::new();
        paths
            .input("the champion file", &dir.join("champion.json"))
            .output("--csv", &dir.join("a.csv"))
            .output("--json", Path::new("-"))
            .output("--svg", Path::new("-"))
            .output("--html", &dir.join("sub/a.csv"));
        assert!(paths.check().is_ok());
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_hard_link_to_an_input_is_refused() {
        let dir = folder("link");
        std::fs::hard_link(dir.join("champion.json"), dir.join("linked.json")).unwrap();
        let mut paths = IoPaths::new();
        paths
            .input("the champion file", &dir.join("champion.json"))
            .output("--out", &dir.join("linked.json"));
        assert!(message(&paths).starts_with("--out "));
        std::fs::remove_dir_all(dir).unwrap();
    }
}
