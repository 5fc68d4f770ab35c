//! The one reader of ares's input files: regular files only (a FIFO would block the command
//! forever, a device such as `/dev/zero` would fill the memory), each kind of file with a size
//! cap, read through a bounded reader so that no file is read past its cap.

use std::io::Read;
use std::path::Path;

/// 1 MiB.
const MIB: u64 = 1 << 20;

/// Experiment and scenario files (TOML, written by hand): 16 MiB.
pub const MAX_TOML_BYTES: u64 = 16 * MIB;
/// Small records of a run folder (`run.json`, `replicates.json`, `validation.json`): 64 MiB.
pub const MAX_RECORD_BYTES: u64 = 64 * MIB;
/// Fitness logs and curves (`fitness.jsonl`, `fitness.json`): 1 GiB, millions of generations.
pub const MAX_LOG_BYTES: u64 = 1024 * MIB;
/// Champion files and checkpoints: 4 GiB, room for the largest genome (2^24 genes)
/// and a full CMA-ES covariance at its memory limit.
pub const MAX_STATE_BYTES: u64 = 4096 * MIB;

/// The bytes of the input file `path`, refused if it is not a regular file (after following
/// links: a link to a regular file is read) or larger than `cap` bytes.
pub fn read_capped(path: &Path, cap: u64) -> std::io::Result<Vec<u8>> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // A FIFO opens at once instead of waiting for a writer, and is then refused.
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(std::io::Error::other(format!(
            "{}, not a regular file: ares reads its inputs from regular files only",
            kind_of(&meta)
        )));
    }
    let too_large = || {
        std::io::Error::other(format!(
            "larger than {}, the cap for this kind of file",
            shown_size(cap)
        ))
    };
    if meta.len() > cap {
        return Err(too_large());
    }
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    // Bounded even if the file grows while it is read.
    file.take(cap.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > cap {
        return Err(too_large());
    }
    Ok(bytes)
}

/// [`read_capped`] as UTF-8 text (invalid UTF-8 is an `InvalidData` error).
pub fn read_capped_text(path: &Path, cap: u64) -> std::io::Result<String> {
    String::from_utf8(read_capped(path, cap)?)
        .map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e.utf8_error()))
}

/// What a file that is not a regular file is, in words.
fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if meta.is_dir() {
        "a folder"
    } else {
        "a special file"
    }
}

/// `bytes` in MiB or GiB, as the caps are documented.
fn shown_size(bytes: u64) -> String {
    if bytes >= 1024 * MIB && bytes.is_multiple_of(1024 * MIB) {
        format!("{} GiB", bytes / (1024 * MIB))
    } else if bytes >= MIB {
        format!("{} MiB", bytes / MIB)
    } else {
        format!("{bytes} bytes")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn folder(label: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("ares-input-{label}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn regular_files_within_their_cap_are_read_others_refused() {
        let dir = folder("caps");
        let file = dir.join("a.toml");
        std::fs::write(&file, "x = 1\n").unwrap();
        assert_eq!(read_capped_text(&file, 6).unwrap(), "x = 1\n");
        let e = read_capped(&file, 5).unwrap_err().to_string();
        assert!(e.contains("larger than 5 bytes"), "{e}");
        let e = read_capped(&dir, MAX_TOML_BYTES).unwrap_err().to_string();
        assert!(e.contains("a folder, not a regular file"), "{e}");
        std::fs::write(&file, [0xff, 0xfe]).unwrap();
        assert!(read_capped_text(&file, 6).is_err());
        assert_eq!(shown_size(MAX_STATE_BYTES), "4 GiB");
        assert_eq!(shown_size(MAX_TOML_BYTES), "16 MiB");
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_and_a_device_are_refused_at_once() {
        let dir = folder("fifo");
        let fifo = dir.join("champion.json");
        let status = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(status.success());
        let e = read_capped(&fifo, MAX_STATE_BYTES).unwrap_err().to_string();
        assert!(e.contains("a FIFO"), "{e}");
        let e = read_capped(Path::new("/dev/zero"), MAX_STATE_BYTES)
            .unwrap_err()
            .to_string();
        assert!(e.contains("a device"), "{e}");
        std::fs::remove_dir_all(dir).unwrap();
    }
}
