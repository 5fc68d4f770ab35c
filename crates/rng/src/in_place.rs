//! The files ares writes in place rather than atomically (a run's append-only fitness log and
//! its lock file): opened without following a link at their name, so that a link planted in a
//! run folder never makes ares write, truncate or lock a file elsewhere.

use std::fs::{File, OpenOptions};
use std::path::Path;

/// Opens `path` for reading and writing, creating it if `create` (never truncating it), and
/// refusing (`ELOOP`, shown as "a symbolic link, not followed") if its last component is a
/// symbolic link. Anything but a regular file (a folder, a FIFO, a device) is refused too.
pub fn open_read_write(path: &Path, create: bool) -> std::io::Result<File> {
    let mut options = OpenOptions::new();
    options
        .read(true)
        .write(true)
        .create(create)
        .truncate(false);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        // O_NONBLOCK: a FIFO planted at the name opens at once (and is then refused) instead
        // of waiting for a writer; on a regular file the flag changes nothing.
        options.custom_flags(libc::O_NOFOLLOW | libc::O_NONBLOCK);
    }
    let file = options.open(path).map_err(|e| {
        #[cfg(unix)]
        if e.raw_os_error() == Some(libc::ELOOP) {
            return std::io::Error::other("a symbolic link, not followed");
        }
        e
    })?;
    if !file.metadata()?.is_file() {
        return Err(std::io::Error::other("not a regular file"));
    }
    Ok(file)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn a_planted_link_is_refused_and_its_target_untouched() {
        let dir = std::env::temp_dir().join(format!("ares-in-place-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let victim = dir.join("victim.txt");
        std::fs::write(&victim, "precious").unwrap();
        let link = dir.join("fitness.jsonl");
        std::os::unix::fs::symlink(&victim, &link).unwrap();
        let e = open_read_write(&link, true).unwrap_err();
        assert!(e.to_string().contains("symbolic link"), "{e}");
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
        // A folder at the name is refused too; a missing file is made, an existing one kept.
        std::fs::create_dir(dir.join("sub")).unwrap();
        assert!(open_read_write(&dir.join("sub"), true).is_err());
        std::fs::write(dir.join("kept"), "12").unwrap();
        let file = open_read_write(&dir.join("kept"), false).unwrap();
        assert_eq!(file.metadata().unwrap().len(), 2);
        assert!(open_read_write(&dir.join("new"), false).is_err());
        assert!(open_read_write(&dir.join("new"), true).is_ok());
        std::fs::remove_dir_all(dir).unwrap();
    }
}
