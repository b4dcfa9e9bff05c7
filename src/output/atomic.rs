//! Files written whole or not at all.
//!
//! [`write()`] puts the bytes in a temporary file beside the target (`.NAME.tmp` in the same
//! directory, so that the rename stays on one file system) and renames it onto the target once
//! every byte is written: a reader, or a run stopped half-way, sees the old file or the new one,
//! never a part. The temporary name is hidden and ends in `.tmp`, so that it cannot be taken for
//! an output; [`completed`] maps it back, so that a run directory can recognise a temporary a
//! killed process left behind.
//!
//! The file is not synced to disk before the rename: this guards against a stopped process,
//! not against a power cut, and keeps a snapshot's write as cheap as it was.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use super::OutputError;

/// Writes `contents` to `path` through a temporary file beside it, replacing `path` only when
/// every byte is written. On failure the temporary is removed and `path` is left as it was.
pub fn write(path: &Path, contents: impl AsRef<[u8]>) -> Result<(), OutputError> {
    let tmp = temporary(path);
    let written = std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(contents.as_ref()))
        .and_then(|()| std::fs::rename(&tmp, path));
    written.map_err(|cause| {
        // Best effort: the error that matters is the one being returned.
        let _ = std::fs::remove_file(&tmp);
        OutputError {
            path: path.to_path_buf(),
            cause,
        }
    })
}

/// The temporary `path` is written to: `.NAME.tmp` in the same directory.
pub fn temporary(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    path.with_file_name(format!(".{name}.tmp"))
}

/// The name a temporary file name stands for (`.NAME.tmp` → `NAME`); `None` for a name that is
/// not a temporary's.
pub fn completed(temporary_name: &str) -> Option<&str> {
    temporary_name
        .strip_prefix('.')?
        .strip_suffix(".tmp")
        .filter(|name| !name.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_write_replaces_the_file_whole_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("summary.json");
        std::fs::write(&path, "old").unwrap();
        write(&path, "new contents").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new contents");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["summary.json"], "no temporary left");
    }

    #[test]
    fn a_failed_write_keeps_the_old_file_and_names_the_target() {
        let dir = tempfile::tempdir().unwrap();
        // A directory where the file should be: the rename fails after the bytes are written.
        let path = dir.path().join("report.html");
        std::fs::create_dir(&path).unwrap();
        std::fs::write(path.join("inside"), "kept").unwrap();
        let e = write(&path, "new").unwrap_err();
        assert_eq!(e.path, path);
        assert_eq!(
            std::fs::read_to_string(path.join("inside")).unwrap(),
            "kept"
        );
        assert!(!temporary(&path).exists(), "the temporary is removed");
    }

    #[test]
    fn temporary_names_map_back_to_their_files() {
        let tmp = temporary(Path::new("run/plots/front.png"));
        assert_eq!(tmp, Path::new("run/plots/.front.png.tmp"));
        let name = tmp.file_name().unwrap().to_str().unwrap();
        assert_eq!(completed(name), Some("front.png"));
        assert_eq!(completed("front.png"), None);
        assert_eq!(completed(".tmp"), None);
        assert_eq!(completed("..tmp"), None);
    }
}
