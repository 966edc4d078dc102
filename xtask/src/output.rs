//! Atomic outputs: a set of files is written into a staging folder beside its target and put
//! into place only when the whole set is complete, so an interrupted or failed run leaves the
//! previous complete set exactly as it was.
//!
//! * [`StagedDir`]: the staging folder starts as a copy of the target folder (so files this run
//!   does not rewrite are kept), the run writes its files into it, and [`StagedDir::commit`]
//!   swaps the two folders in one `renameat2(RENAME_EXCHANGE)` (Linux), then deletes the old
//!   set. Where the exchange is not supported, each file is renamed into place after the whole
//!   set is complete. Dropping an uncommitted staging folder deletes it.
//! * [`write_file_atomic`]: one file through a temporary name beside it and a rename; it replaces
//!   only a regular file (or the regular file a symlink names), and refuses a directory, a
//!   device, a fifo, a socket or a dangling symlink before writing anything.
//! * [`out_dir`]: a folder output's target, checked before any work: an existing non-directory
//!   is an error, a symlink to a folder stands for that folder. [`swap_dir_into`] puts a
//!   complete folder in place by the same exchange as [`StagedDir::commit`].
//! * Nothing here moves, truncates or deletes a file it did not create: staging folders and
//!   temporary files are hidden siblings named `.NAME.KIND-PID`, made with `create_new`.
//! * [`write_staged`] and [`append_synced`] are the writes of every output and journal; the
//!   hidden test hook `XTASK_FAIL_AT=enospc:NAME[@K]` makes the (K-th) write of file `NAME` stop
//!   half-way with "no space left on device", as a full disk does.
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
/// (`.NAME.staging-PID`, `.NAME.tmp-PID`, `.NAME.trash-PID`): one writer per output at a time
/// is assumed.
fn remove_stale(target: &Path) {
    let name = target.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let parent = target.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let Ok(entries) = std::fs::read_dir(parent) else { return };
    for e in entries.flatten() {
        let n = e.file_name().to_string_lossy().into_owned();
        if ["staging", "tmp", "trash"].iter().any(|k| n.starts_with(&format!(".{name}.{k}-"))) {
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
    /// copy of `target`'s files; `target` must be a folder or absent ([`out_dir`]).
    pub fn new(target: &Path) -> Result<Self> {
        let target = &out_dir(target)?;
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
        guarded(|_| write_staged(&path, bytes))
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
        let result = committing(|| self.swap_in());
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

/// Runs `f`, a commit, with SIGINT held back until it is done (the command then exits 130).
///
/// Commits are one at a time: a second one (another thread of the same process, as when the
/// library is called from several threads) waits for the first to finish.
fn committing<T>(f: impl FnOnce() -> Result<T>) -> Result<T> {
    loop {
        match STATE.compare_exchange(IDLE, COMMITTING, Ordering::SeqCst, Ordering::SeqCst) {
            Ok(_) => break,
            // SIGINT is deleting the staging folders and exiting: never swap a half-deleted set in.
            Err(EXITING) => loop {
                std::thread::park();
            },
            // Another thread's commit is under way.
            Err(_) => std::thread::sleep(std::time::Duration::from_millis(1)),
        }
    }
    let result = f();
    STATE.store(IDLE, Ordering::SeqCst);
    result
}

/// What a path is, for messages: `a regular file`, `a directory`, `a character device`, ...
fn kind(t: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_file() {
        "a regular file"
    } else if t.is_dir() {
        "a directory"
    } else if t.is_symlink() {
        "a symbolic link"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_fifo() {
        "a fifo"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// The folder an output folder `out` names: `out` itself (absent or a directory), or the
/// directory a symlink `out` points to. Anything else that exists at `out` (a regular file, a
/// device, a fifo, a socket, a symlink to one of them or to nothing) is an error, before any
/// work: a folder of outputs never replaces it.
pub fn out_dir(out: &Path) -> Result<PathBuf> {
    let Ok(meta) = std::fs::symlink_metadata(out) else { return Ok(out.to_path_buf()) };
    let refuse = |what: &'static str| XtaskError::OutNotFolder { path: out.to_path_buf(), what };
    if meta.is_dir() {
        return Ok(out.to_path_buf());
    }
    if !meta.file_type().is_symlink() {
        return Err(refuse(kind(meta.file_type())));
    }
    match std::fs::metadata(out) {
        Ok(m) if m.is_dir() => std::fs::canonicalize(out).map_err(XtaskError::io("cannot resolve", out)),
        Ok(m) => Err(refuse(match kind(m.file_type()) {
            "a regular file" => "a symbolic link to a regular file",
            _ => "a symbolic link to something other than a folder",
        })),
        Err(_) => Err(refuse("a dangling symbolic link")),
    }
}

/// The regular file a single-file output `path` replaces: `path` itself (absent or a regular
/// file), or the regular file a symlink `path` points to; anything else is an error.
fn out_file(path: &Path) -> Result<PathBuf> {
    let Ok(meta) = std::fs::symlink_metadata(path) else { return Ok(path.to_path_buf()) };
    let refuse = |what: &'static str| XtaskError::OutNotFile { path: path.to_path_buf(), what };
    if meta.is_file() {
        return Ok(path.to_path_buf());
    }
    if !meta.file_type().is_symlink() {
        return Err(refuse(kind(meta.file_type())));
    }
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => std::fs::canonicalize(path).map_err(XtaskError::io("cannot resolve", path)),
        Ok(m) => Err(refuse(match kind(m.file_type()) {
            "a directory" => "a symbolic link to a directory",
            _ => "a symbolic link to something other than a regular file",
        })),
        Err(_) => Err(refuse("a dangling symbolic link")),
    }
}

/// Writes so far to the file the hidden test hook names.
static HOOKED_WRITES: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// Whether this write to `path` is the one the hidden test hook `XTASK_FAIL_AT=enospc:NAME`
/// (the first write to a file named `NAME`) or `enospc:NAME@K` (the K-th) makes fail.
fn disk_full_at(path: &Path) -> bool {
    let Ok(hook) = std::env::var("XTASK_FAIL_AT") else { return false };
    let Some(spec) = hook.strip_prefix("enospc:") else { return false };
    let (name, nth) = match spec.split_once('@') {
        Some((name, k)) => (name, k.parse().unwrap_or(1)),
        None => (spec, 1),
    };
    path.file_name().is_some_and(|n| n.to_string_lossy() == name)
        && HOOKED_WRITES.fetch_add(1, Ordering::SeqCst) + 1 == nth
}

/// Writes `bytes` to `w`, or, under the test hook, half of them and then "no space left".
fn write_or_fill(w: &mut impl std::io::Write, path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if disk_full_at(path) {
        w.write_all(&bytes[..bytes.len() / 2])?;
        return Err(std::io::Error::from(std::io::ErrorKind::StorageFull));
    }
    w.write_all(bytes)
}

/// Writes a file inside a staging folder (one this run made, so truncating a file there
/// touches nothing of the user's), synced to disk.
pub fn write_staged(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut f = std::fs::File::create(path).map_err(XtaskError::io("cannot write", path))?;
    write_or_fill(&mut f, path, bytes)
        .and_then(|()| f.sync_data())
        .map_err(XtaskError::io("cannot write", path))
}

/// Appends `bytes` to an open journal `file` (at `path`) and syncs it: a failure part-way
/// leaves a torn last line, which a resumed run drops.
pub fn append_synced(file: &mut std::fs::File, path: &Path, bytes: &[u8]) -> Result<()> {
    write_or_fill(file, path, bytes)
        .and_then(|()| file.sync_data())
        .map_err(XtaskError::io("cannot append to", path))
}

/// Puts the complete folder `stage` in place at `out` (absent or a folder, [`out_dir`]): a
/// rename, or an exchange with the previous set, which is then deleted; a kill at any moment
/// leaves `out` the old set or the new one. Without the exchange (not Linux), the old set is
/// moved to a hidden sibling this run names, the new one renamed in, the old one deleted.
pub fn swap_dir_into(stage: &Path, out: &Path) -> Result<()> {
    let out = &out_dir(out)?;
    if let Some(parent) = out.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(XtaskError::io("cannot create", parent))?;
    }
    crate::fail_point("commit")?;
    remove_stale(out);
    committing(|| {
        if std::fs::symlink_metadata(out).is_err() {
            return std::fs::rename(stage, out).map_err(XtaskError::io("cannot rename into", out));
        }
        let trash = sibling(out, "trash");
        if exchange(stage, out).is_ok() {
            // `stage` holds the previous set: out of the way at once, then deleted.
            let _ = std::fs::rename(stage, &trash);
        } else {
            std::fs::rename(out, &trash).map_err(XtaskError::io("cannot move aside", out))?;
            if let Err(e) = std::fs::rename(stage, out) {
                let _ = std::fs::rename(&trash, out);
                return Err(XtaskError::io("cannot rename into", out)(e));
            }
        }
        let _ = std::fs::remove_dir_all(&trash);
        Ok(())
    })
}

/// Deletes the folder `dir` (one this command's kind made: a staging folder) so that a kill
/// never leaves it half deleted: it is renamed to a hidden sibling first (`.NAME.trash-PID`,
/// which a later run clears), then removed.
pub fn discard_dir(dir: &Path) -> Result<()> {
    remove_stale(dir);
    let trash = sibling(dir, "trash");
    std::fs::rename(dir, &trash).map_err(XtaskError::io("cannot move aside", dir))?;
    std::fs::remove_dir_all(&trash).map_err(XtaskError::io("cannot remove", &trash))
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
/// previous contents or all of `bytes`, never a part. `path` must be absent or a regular file
/// (a symlink to a regular file replaces that file): a directory, a device, a fifo, a socket
/// or a dangling symlink is an error before anything is written.
pub fn write_file_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let path = &out_file(path)?;
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(XtaskError::io("cannot create", parent))?;
    }
    let tmp = sibling(path, "tmp");
    remove_stale(path);
    let result = register_and_create(&tmp, || {
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
            .map_err(XtaskError::io("cannot create", &tmp))?;
        write_or_fill(&mut f, path, bytes)
            .and_then(|()| f.sync_data())
            .map_err(XtaskError::io("cannot write", &tmp))
    })
    .and_then(|()| {
        // Checked again just before the rename: a device or folder put there meanwhile stays.
        out_file(path)?;
        std::fs::rename(&tmp, path).map_err(XtaskError::io("cannot rename into", path))
    });
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    unregister(&tmp);
    result
}
