//! Output folders written atomically: every file goes into a hidden sibling folder first,
//! and only when all are written is it renamed to the requested name. A run that fails half
//! way leaves no folder that looks complete, and an existing result is replaced only on
//! request and only after the new one is complete.
//!
//! The hidden folder is `.NAME.partial-PID` (PID: the writing process). A resumable run
//! (`railwear run`) keeps its finished samples' checkpoints there
//! ([`crate::planner::checkpoint`]); when its process was killed, the folder stays behind:
//! [`OutputDir::create`] refuses to discard one that holds finished samples unless asked
//! to (`--overwrite`), removes those that hold none, and [`OutputDir::resume`] takes one
//! over (or a run's committed folder that was stopped before all samples ran). A process
//! is alive when `/proc/PID` exists (Linux; elsewhere every other run's folder counts as
//! alive, and is neither removed nor taken over).

use std::path::{Path, PathBuf};

/// An output folder could not be prepared or written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{path} already exists and is not empty; remove it or pass --overwrite")]
    Exists { path: PathBuf },
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error(
        "{path} holds {samples} finished samples of an interrupted run (process {pid}): pass \
         --resume to continue it or --overwrite to discard it"
    )]
    Interrupted {
        path: PathBuf,
        pid: u32,
        samples: usize,
    },
    #[error("{path} is being written by a running process ({pid}); wait for it or stop it")]
    Busy { path: PathBuf, pid: u32 },
    #[error(
        "{path} holds a finished run, nothing to resume; remove it or pass --overwrite to run \
         again"
    )]
    Complete { path: PathBuf },
}

/// A hidden staging folder of some run of the same target.
#[derive(Debug, Clone)]
pub struct Staging {
    pub path: PathBuf,
    pub pid: u32,
    pub alive: bool,
}

/// Where a resumed run's finished samples come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Resumed {
    /// The staging folder of a killed run, taken over (its old path).
    Interrupted(PathBuf),
    /// The committed folder of a run stopped before all its samples ran.
    Stopped,
    /// Nothing to resume: a new run.
    Fresh,
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A folder being written; [`OutputDir::commit`] puts it in place.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: PathBuf,
    overwrite: bool,
    committed: bool,
    /// Keep the staging folder when dropped uncommitted if it holds finished samples.
    keep_checkpoints: bool,
}

impl OutputDir {
    /// Prepares to write `target`. Fails now (before any work) if it exists, is not empty and
    /// `overwrite` is false.
    pub fn create(target: &Path, overwrite: bool) -> Result<Self, OutputError> {
        if !overwrite && target.exists() {
            let empty = std::fs::read_dir(target)
                .map_err(io(target))?
                .next()
                .is_none();
            if !empty {
                return Err(OutputError::Exists {
                    path: target.to_path_buf(),
                });
            }
        }
        for old in stagings(target)?.into_iter().filter(|s| !s.alive) {
            let samples = crate::planner::checkpoint::count_samples(&old.path);
            if samples > 0 && !overwrite {
                return Err(OutputError::Interrupted {
                    path: old.path,
                    pid: old.pid,
                    samples,
                });
            }
            remove_dead_staging(&old)?;
        }
        let staging = own_staging(target);
        if staging.exists() {
            std::fs::remove_dir_all(&staging).map_err(io(&staging))?;
        }
        std::fs::create_dir_all(&staging).map_err(io(&staging))?;
        Ok(Self {
            target: target.to_path_buf(),
            staging,
            overwrite,
            committed: false,
            keep_checkpoints: false,
        })
    }

    /// Prepares to write `target` continuing an interrupted or stopped run: the staging
    /// folder of a killed run (the one with the most finished samples; other dead ones are
    /// removed) is renamed to this process's, or the checkpoints of a stopped run's
    /// committed folder are copied into a new one; without either a new run starts. Refused
    /// while another process writes the target, or when the target holds a finished run
    /// and `overwrite` is false.
    pub fn resume(target: &Path, overwrite: bool) -> Result<(Self, Resumed), OutputError> {
        let all = stagings(target)?;
        if let Some(busy) = all.iter().find(|s| s.alive) {
            return Err(OutputError::Busy {
                path: busy.path.clone(),
                pid: busy.pid,
            });
        }
        // Each staging folder's finished samples, counted once.
        let best = all
            .iter()
            .map(|s| (crate::planner::checkpoint::count_samples(&s.path), s))
            .filter(|(n, _)| *n > 0)
            .max_by_key(|(n, s)| (*n, s.pid))
            .map(|(_, s)| s.clone());
        for old in all
            .iter()
            .filter(|s| best.as_ref().is_none_or(|b| b.path != s.path))
        {
            remove_dead_staging(old)?;
        }
        let stopped = is_stopped_run(target);
        let finished_target = !stopped && !is_empty_or_missing(target)?;
        if finished_target && !overwrite {
            return Err(OutputError::Complete {
                path: target.to_path_buf(),
            });
        }
        let staging = own_staging(target);
        let out = Self {
            target: target.to_path_buf(),
            staging: staging.clone(),
            overwrite: overwrite || stopped,
            committed: false,
            keep_checkpoints: false,
        };
        if let Some(best) = best {
            std::fs::rename(&best.path, &staging).map_err(io(&staging))?;
            return Ok((out, Resumed::Interrupted(best.path)));
        }
        std::fs::create_dir_all(&staging).map_err(io(&staging))?;
        if stopped {
            copy_checkpoint(target, &staging)?;
            return Ok((out, Resumed::Stopped));
        }
        Ok((out, Resumed::Fresh))
    }

    /// The folder being written (where checkpoints go before the commit).
    pub fn staging(&self) -> &Path {
        &self.staging
    }

    /// From now on, an uncommitted folder that holds finished samples' checkpoints is kept
    /// when dropped (a failed run can be resumed), not removed.
    pub fn keep_checkpoints(&mut self) {
        self.keep_checkpoints = true;
    }

    /// Where a file of this folder is written before the commit.
    pub fn file(&self, name: &str) -> PathBuf {
        self.staging.join(name)
    }

    /// Writes one file of the folder.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), OutputError> {
        let path = self.file(name);
        std::fs::write(&path, bytes).map_err(io(&path))
    }

    /// The final path of the folder.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Moves the finished folder into place (replacing an old one if allowed).
    pub fn commit(mut self) -> Result<PathBuf, OutputError> {
        if self.target.exists() {
            if !self.overwrite
                && std::fs::read_dir(&self.target)
                    .map_err(io(&self.target))?
                    .next()
                    .is_some()
            {
                return Err(OutputError::Exists {
                    path: self.target.clone(),
                });
            }
            std::fs::remove_dir_all(&self.target).map_err(io(&self.target))?;
        }
        std::fs::rename(&self.staging, &self.target).map_err(io(&self.target))?;
        self.committed = true;
        Ok(self.target.clone())
    }
}

/// Removes the staging folder of a process that has ended, saying so.
fn remove_dead_staging(old: &Staging) -> Result<(), OutputError> {
    eprintln!(
        "removing {} (left by process {}, which has ended)",
        old.path.display(),
        old.pid
    );
    std::fs::remove_dir_all(&old.path).map_err(io(&old.path))
}

/// This process's staging folder for `target`.
fn own_staging(target: &Path) -> PathBuf {
    target.with_file_name(format!(
        ".{}.partial-{}",
        folder_name(target),
        std::process::id()
    ))
}

fn folder_name(target: &Path) -> &str {
    target
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("output")
}

/// The staging folders of other processes for `target`, by process id.
pub fn stagings(target: &Path) -> Result<Vec<Staging>, OutputError> {
    let prefix = format!(".{}.partial-", folder_name(target));
    let parent = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let entries = match std::fs::read_dir(&parent) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io(&parent)(e)),
    };
    let own = std::process::id();
    let mut found = Vec::new();
    for entry in entries {
        let entry = entry.map_err(io(&parent))?;
        let name = entry.file_name();
        let Some(pid) = name
            .to_str()
            .and_then(|n| n.strip_prefix(&prefix))
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        if pid == own || !entry.path().is_dir() {
            continue;
        }
        found.push(Staging {
            path: target.with_file_name(&name),
            pid,
            alive: process_alive(pid),
        });
    }
    found.sort_by_key(|s| s.pid);
    Ok(found)
}

/// Whether process `pid` runs (see the module docs).
fn process_alive(pid: u32) -> bool {
    let proc_root = Path::new("/proc");
    !proc_root.is_dir() || proc_root.join(pid.to_string()).exists()
}

/// A committed run folder that was stopped before all its samples ran keeps its
/// checkpoint manifest.
fn is_stopped_run(target: &Path) -> bool {
    target
        .join(crate::planner::checkpoint::MANIFEST_FILE)
        .is_file()
}

fn is_empty_or_missing(target: &Path) -> Result<bool, OutputError> {
    match std::fs::read_dir(target) {
        Ok(mut e) => Ok(e.next().is_none()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(true),
        Err(e) => Err(io(target)(e)),
    }
}

/// Copies the checkpoint files (manifest and finished samples) of `from` into `to`.
fn copy_checkpoint(from: &Path, to: &Path) -> Result<(), OutputError> {
    use crate::planner::checkpoint::{MANIFEST_FILE, SAMPLES_DIR};
    let copy = |a: &Path, b: &Path| std::fs::copy(a, b).map(|_| ()).map_err(io(a));
    copy(&from.join(MANIFEST_FILE), &to.join(MANIFEST_FILE))?;
    let samples = from.join(SAMPLES_DIR);
    let Ok(entries) = std::fs::read_dir(&samples) else {
        return Ok(());
    };
    let into = to.join(SAMPLES_DIR);
    std::fs::create_dir_all(&into).map_err(io(&into))?;
    for entry in entries {
        let entry = entry.map_err(io(&samples))?;
        copy(&entry.path(), &into.join(entry.file_name()))?;
    }
    Ok(())
}

impl Drop for OutputDir {
    /// An uncommitted folder is removed: nothing half-written stays behind.
    fn drop(&mut self) {
        let resumable =
            self.keep_checkpoints && crate::planner::checkpoint::count_samples(&self.staging) > 0;
        if !self.committed && !resumable {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
    }
}
