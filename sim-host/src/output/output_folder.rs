//! An output folder that is complete or absent, never half-written.
//!
//! A run writes into a staging folder beside `--out` (`.NAME.partial-PID`), created
//! before anything is simulated (so an unwritable place is found at once), and moves it
//! into place only when every file is written. A failed write (a full disk, a broken
//! path) removes the staging folder and leaves `--out` as it was. A non-empty `--out` is
//! refused unless the user asks to replace it; then the old folder is moved aside, the
//! new one moved in, and the old one removed, so `--out` never mixes files of two runs.

use std::io;
use std::path::{Path, PathBuf};

/// Why an output folder could not be prepared or put in place.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// `--out` holds files and replacing was not asked for.
    #[error("{0}: folder is not empty (it holds an earlier run?): pass --replace to replace it")]
    NotEmpty(PathBuf),
    /// `--out` exists and is not a folder.
    #[error("{0}: exists and is not a folder")]
    NotAFolder(PathBuf),
    /// A file system operation failed.
    #[error("{path}: {source}")]
    Io {
        /// The path operated on.
        path: PathBuf,
        /// The OS error.
        source: io::Error,
    },
}

fn io_at(path: &Path) -> impl FnOnce(io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_owned(),
        source,
    }
}

/// A staging folder that becomes `target` on [`OutputFolder::commit`], or disappears.
#[derive(Debug)]
pub struct OutputFolder {
    target: PathBuf,
    staging: PathBuf,
    committed: bool,
}

impl OutputFolder {
    /// Checks `target` (absent, empty, or `replace`) and creates the staging folder
    /// beside it.
    ///
    /// # Errors
    /// [`OutputError`] when `target` is not empty and `replace` is false, is a file, or
    /// the staging folder cannot be created.
    pub fn prepare(target: &Path, replace: bool) -> Result<Self, OutputError> {
        match std::fs::metadata(target) {
            Ok(meta) if !meta.is_dir() => return Err(OutputError::NotAFolder(target.into())),
            Ok(_) => {
                let mut entries = std::fs::read_dir(target).map_err(io_at(target))?;
                if entries.next().is_some() && !replace {
                    return Err(OutputError::NotEmpty(target.into()));
                }
            }
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) => return Err(io_at(target)(e)),
        }
        let staging = sibling(target, "partial");
        if let Some(parent) = staging.parent() {
            std::fs::create_dir_all(parent).map_err(io_at(parent))?;
        }
        if staging.exists() {
            std::fs::remove_dir_all(&staging).map_err(io_at(&staging))?;
        }
        std::fs::create_dir(&staging).map_err(io_at(&staging))?;
        Ok(Self {
            target: target.to_owned(),
            staging,
            committed: false,
        })
    }

    /// Where to write the files now.
    pub fn path(&self) -> &Path {
        &self.staging
    }

    /// The folder the files will be in once committed.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Moves the complete folder into place (replacing an old one, which was allowed by
    /// [`OutputFolder::prepare`]).
    ///
    /// # Errors
    /// [`OutputError::Io`] when a rename fails; the old folder is then left in place.
    pub fn commit(mut self) -> Result<PathBuf, OutputError> {
        let old = sibling(&self.target, "old");
        let had_old = self.target.exists();
        if had_old {
            std::fs::rename(&self.target, &old).map_err(io_at(&self.target))?;
        }
        if let Err(e) = std::fs::rename(&self.staging, &self.target) {
            if had_old {
                // Put the old run back: the user keeps what they had.
                let _ = std::fs::rename(&old, &self.target);
            }
            return Err(io_at(&self.target)(e));
        }
        self.committed = true;
        if had_old {
            std::fs::remove_dir_all(&old).map_err(io_at(&old))?;
        }
        Ok(self.target.clone())
    }
}

impl Drop for OutputFolder {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}

/// `.NAME.KIND-PID` beside `target`.
fn sibling(target: &Path, kind: &str) -> PathBuf {
    let name = target
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let hidden = format!(".{name}.{kind}-{}", std::process::id());
    match target.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.join(hidden),
        _ => PathBuf::from(hidden),
    }
}

/// Writes `bytes` to `path` through a temporary file beside it and a rename, so a
/// reader never sees a half-written file (used for Monte Carlo runs kept as they finish).
///
/// # Errors
/// The OS error of the write or the rename.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let tmp = sibling(path, "tmp");
    std::fs::write(&tmp, bytes).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })?;
    std::fs::rename(&tmp, path)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("tether-out-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// A replaced run leaves only the new run's files; nothing of the old one survives
    /// beside them (a stale `timeseries.csv` of the old run, say).
    #[test]
    fn replacing_leaves_only_the_new_files() {
        let out = scratch("replace").join("run");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("timeseries.csv"), "old").unwrap();
        assert!(matches!(
            OutputFolder::prepare(&out, false),
            Err(OutputError::NotEmpty(_))
        ));
        let folder = OutputFolder::prepare(&out, true).unwrap();
        std::fs::write(folder.path().join("summary.json"), "new").unwrap();
        // Until committed, the old run is untouched.
        assert!(out.join("timeseries.csv").exists());
        folder.commit().unwrap();
        let names: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["summary.json"]);
        let leftovers = std::fs::read_dir(out.parent().unwrap()).unwrap().count();
        assert_eq!(leftovers, 1, "no staging or old folder left beside --out");
    }

    /// A folder dropped before commit (a failed write, a full disk) disappears and
    /// `--out` keeps what it had.
    #[test]
    fn abandoned_folder_leaves_out_untouched() {
        let out = scratch("abandon").join("run");
        std::fs::create_dir_all(&out).unwrap();
        std::fs::write(out.join("summary.json"), "earlier run").unwrap();
        {
            let folder = OutputFolder::prepare(&out, true).unwrap();
            std::fs::write(folder.path().join("summary.json"), "half").unwrap();
        }
        assert_eq!(
            std::fs::read_to_string(out.join("summary.json")).unwrap(),
            "earlier run"
        );
        assert_eq!(std::fs::read_dir(out.parent().unwrap()).unwrap().count(), 1);
    }

    /// A file where the folder should be is refused before anything runs.
    #[test]
    fn a_file_is_not_a_folder() {
        let out = scratch("file").join("run");
        std::fs::write(&out, "x").unwrap();
        assert!(matches!(
            OutputFolder::prepare(&out, true),
            Err(OutputError::NotAFolder(_))
        ));
    }
}
