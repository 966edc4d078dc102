//! Atomic outputs: a set of files is written into a staging folder beside its target and put
//! into place only when the whole set is complete, so an interrupted or failed run leaves the
//! previous complete set exactly as it was.
//!
//! * [`StagedDir`]: the staging folder starts as a copy of the target folder (so files this run
//!   does not rewrite are kept), the run writes its files into it, and [`StagedDir::commit`]
//!   swaps the two folders in one `renameat2(RENAME_EXCHANGE)` (Linux), then deletes the old
//!   set. Where the exchange is not supported, each file is renamed into place after the whole
//!   set is complete. Dropping an uncommitted staging folder deletes it.
//! * [`write_file_atomic`]: one file through a temporary name beside it and a rename.
//! * [`interrupt`]: SIGINT deletes the current staging folder and exits with status 130, except
//!   while a commit is under way, which then completes first.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicU8, Ordering};

use crate::error::{Result, XtaskError};

/// Staging folders to delete on SIGINT.
static STAGING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
/// What the process is doing, as far as SIGINT is concerned: [`IDLE`], [`COMMITTING`] (SIGINT
/// waits for the commit) or [`EXITING`] (the handler is deleting the staging folders: no commit
/// may start). One atomic state, so that the handler and a commit cannot both proceed: a
/// handler that checked "not committing" while a commit started would delete the staging
/// folder under the rename.
static STATE: AtomicU8 = AtomicU8::new(IDLE);
const IDLE: u8 = 0;
const COMMITTING: u8 = 1;
const EXITING: u8 = 2;
/// SIGINT arrived during a commit.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// SIGINT handling for every writing command.
pub mod interrupt {
    use super::*;

    /// Installs the SIGINT handler (once per process; later calls do nothing).
    pub fn install() {
        let _ = ctrlc::set_handler(|| {
            if STATE.compare_exchange(IDLE, EXITING, Ordering::SeqCst, Ordering::SeqCst).is_err() {
                // A commit is under way: it finishes, then the command exits 130.
                INTERRUPTED.store(true, Ordering::SeqCst);
                return;
            }
            cleanup_all();
            crate::diag!("error: interrupted; the output is unchanged");
            std::process::exit(130);
        });
    }

    /// Whether SIGINT arrived during a commit (the command then exits 130 after it).
    pub fn pending() -> bool {
        INTERRUPTED.load(Ordering::SeqCst)
    }
}

fn cleanup_all() {
    let dirs = STAGING.lock().map(|mut v| std::mem::take(&mut *v)).unwrap_or_default();
    for d in dirs {
        let _ = std::fs::remove_dir_all(&d);
        let _ = std::fs::remove_file(&d);
    }
}

/// Runs `f`, a change to the files inside registered staging paths, under the registry's lock:
/// the handler (which takes the lock after announcing [`EXITING`]) waits for a change under way
/// and no change starts after its cleanup began, so `remove_dir_all` never races a file being
/// created in the folder it deletes (which would leave the folder behind).
fn guarded<T>(f: impl FnOnce(&mut Vec<PathBuf>) -> Result<T>) -> Result<T> {
    let mut registry = STAGING.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    if STATE.load(Ordering::SeqCst) == EXITING {
        drop(registry);
        // The handler is deleting the staging folders and exits the process.
        loop {
            std::thread::park();
        }
    }
    f(&mut registry)
}

/// Registers `path` for deletion on SIGINT and creates it with `create`, both under the
/// registry's lock (see [`guarded`]), so nothing is created after the handler's cleanup.
fn register_and_create<T>(path: &Path, create: impl FnOnce() -> Result<T>) -> Result<T> {
    guarded(|registry| {
        registry.push(path.to_path_buf());
        create()
    })
}

fn unregister(path: &Path) {
    if let Ok(mut v) = STAGING.lock() {
        v.retain(|p| p != path);
    }
}

/// A hidden sibling of `target`: `.NAME.KIND-PID`.
fn sibling(target: &Path, kind: &str) -> PathBuf {
    let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    let parent = target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    parent.join(format!(".{name}.{kind}-{}", std::process::id()))
}

/// Deletes staging folders and temporary files that killed runs left beside `target`
/// (`.NAME.staging-PID`, `.NAME.tmp-PID`): one writer per output at a time is assumed.
fn remove_stale(target: &Path) {
    let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let parent = target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    for e in entries.flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        if n.starts_with(&format!(".{name}.staging-")) || n.starts_with(&format!(".{name}.tmp-")) {
            let _ = std::fs::remove_dir_all(e.path());
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// A staging folder for a set of files that replaces (or updates) the folder `target`.
#[derive(Debug)]
pub struct StagedDir {
    target: PathBuf,
    staging: PathBuf,
    written: Vec<String>,
    committed: bool,
}

impl StagedDir {
    /// Creates the staging folder beside `target` (creating `target`'s parent if needed) as a
    /// copy of `target`'s files.
    pub fn new(target: &Path) -> Result<Self> {
        if let Some(parent) = target.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(XtaskError::io("cannot create", parent))?;
        }
        let staging = sibling(target, "staging");
        remove_stale(target);
        let me = Self { target: target.to_path_buf(), staging, written: Vec::new(), committed: false };
        register_and_create(&me.staging, || {
            std::fs::create_dir(&me.staging).map_err(XtaskError::io("cannot create", &me.staging))?;
            if target.is_dir() {
                for entry in std::fs::read_dir(target).map_err(XtaskError::io("cannot read", target))? {
                    let entry = entry.map_err(XtaskError::io("cannot read", target))?;
                    if entry.file_type().map(|t| t.is_file()).unwrap_or(false) {
                        let to = me.staging.join(entry.file_name());
                        std::fs::copy(entry.path(), &to).map_err(XtaskError::io("cannot copy to", &to))?;
                    }
                }
            }
            Ok(())
        })?;
        Ok(me)
    }

    /// Writes `name` into the staging folder (under the lock the SIGINT handler takes).
    pub fn write(&mut self, name: &str, bytes: &[u8]) -> Result<()> {
        self.written.push(name.to_string());
        let path = self.staging.join(name);
        guarded(|_| std::fs::write(&path, bytes).map_err(XtaskError::io("cannot write", &path)))
    }

    /// The current text of `name` (the target's copy, or what this run wrote), if any.
    pub fn read(&self, name: &str) -> Option<String> {
        std::fs::read_to_string(self.staging.join(name)).ok()
    }

    /// Removes `name` from the staging folder if a previous run left it there (a figure this
    /// run skipped must not keep an earlier run's table beside its "skipped" entry).
    pub fn remove(&mut self, name: &str) -> Result<()> {
        let path = self.staging.join(name);
        guarded(|_| match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                Err(XtaskError::io("cannot remove", &path)(e))
            }
            _ => Ok(()),
        })
    }

    /// Puts the whole set into place, then deletes the staging folder.
    pub fn commit(mut self) -> Result<()> {
        crate::fail_point("commit")?;
        if STATE.compare_exchange(IDLE, COMMITTING, Ordering::SeqCst, Ordering::SeqCst).is_err() {
            // SIGINT is deleting the staging folders and exiting: never swap a half-deleted set in.
            loop {
                std::thread::park();
            }
        }
        let result = self.swap_in();
        STATE.store(IDLE, Ordering::SeqCst);
        self.committed = result.is_ok();
        result
    }

    fn swap_in(&self) -> Result<()> {
        if !self.target.exists() {
            return std::fs::rename(&self.staging, &self.target)
                .map_err(XtaskError::io("cannot rename into", &self.target));
        }
        if exchange(&self.staging, &self.target).is_ok() {
            // The staging path now holds the previous set.
            let _ = std::fs::remove_dir_all(&self.staging);
            return Ok(());
        }
        for name in &self.written {
            let to = self.target.join(name);
            std::fs::rename(self.staging.join(name), &to)
                .map_err(XtaskError::io("cannot rename into", &to))?;
        }
        let _ = std::fs::remove_dir_all(&self.staging);
        Ok(())
    }
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = std::fs::remove_dir_all(&self.staging);
        }
        unregister(&self.staging);
    }
}

/// Exchanges two paths atomically (Linux `renameat2(RENAME_EXCHANGE)`).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn exchange(a: &Path, b: &Path) -> std::io::Result<()> {
    use nix::fcntl::{AT_FDCWD, RenameFlags, renameat2};
    renameat2(AT_FDCWD, a, AT_FDCWD, b, RenameFlags::RENAME_EXCHANGE).map_err(std::io::Error::from)
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn exchange(_: &Path, _: &Path) -> std::io::Result<()> {
    Err(std::io::Error::from(std::io::ErrorKind::Unsupported))
}

/// Writes `bytes` to `path` through a temporary sibling and a rename: `path` holds either its
/// previous contents or all of `bytes`, never a part.
pub fn write_file_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(XtaskError::io("cannot create", parent))?;
    }
    let tmp = sibling(path, "tmp");
    remove_stale(path);
    let result = register_and_create(&tmp, || {
        std::fs::write(&tmp, bytes).map_err(XtaskError::io("cannot write", &tmp))
    })
    .and_then(|()| std::fs::rename(&tmp, path).map_err(XtaskError::io("cannot rename into", path)));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    unregister(&tmp);
    result
}
