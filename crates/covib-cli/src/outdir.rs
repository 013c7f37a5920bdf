//! Output folders of the commands that write files (`study`, `sensitivity`, `optimize` and
//! `merge`): a folder that holds anything is protected unless
//! `--force`, a run's files replace an earlier run's as a whole, and every run leaves a
//! manifest `DIR/run.json`.
//!
//! The rule (also in `--help` of `--force`):
//! - `--out DIR` must be new or empty. Anything in it, an earlier run's files (those its
//!   `run.json` lists, or files named like this command's outputs) or files covib did not
//!   write, is an error that names the folder and what is in it, unless `--force`.
//! - With `--force` the earlier run's files are removed and the new run's files take their
//!   place; entries covib did not write are left as they are (and never overwritten: they
//!   cannot carry an output's name).
//! - The new files are written into a hidden scratch folder `DIR/.covib-partial-*` and moved
//!   in only once the run has succeeded, so a run that fails or is interrupted while it
//!   computes leaves `DIR` as it was. The move itself is journaled: `run.json` is first
//!   rewritten with `"complete": false` and the list of every file being replaced, and
//!   rewritten complete at the end; a folder whose `run.json` says incomplete holds an
//!   interrupted run, which `--force` removes whole.
//! - A lock file `DIR/.covib-lock` keeps two runs out of one folder at the same time; a
//!   scratch folder left by a killed run is removed by the next run in that folder.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use sha2::Digest;

/// The manifest every run writes into its folder.
pub const MANIFEST: &str = "run.json";
const LOCK: &str = ".covib-lock";
const SCRATCH_PREFIX: &str = ".covib-partial-";

/// The long help of `--force`: the folder rule in the user's terms.
pub const FORCE_HELP: &str = "Replace an earlier run in --out.

--out must be new or empty: anything in it is an error unless --force.
With --force the earlier run's files (those its run.json lists, and files
named like this command's outputs) are removed and the new run's files take
their place as a whole; files and folders covib did not write are kept.
The new files are written into a hidden scratch folder inside --out and moved
in only when the run has succeeded, so a run that fails or is interrupted
leaves the folder as it was. A run interrupted while moving its files in says
\"complete\": false in its run.json; --force replaces it whole.";

/// `--out DIR` and `--force`, for every command that writes a folder.
#[derive(Debug, clap::Args)]
pub struct OutArgs {
    /// Output folder: created if missing, must be new or empty unless --force.
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
    /// Replace an earlier run in --out (files covib did not write are kept).
    #[arg(long, long_help = FORCE_HELP)]
    pub force: bool,
}

/// One file of a run, as `run.json` lists it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FileRecord {
    /// The file name inside the folder.
    pub name: String,
    /// Its size, bytes.
    pub bytes: u64,
    /// SHA-256 of its contents, lowercase hex.
    pub sha256: String,
}

/// What a finished run left in its folder.
#[derive(Debug)]
pub struct Committed {
    /// The folder.
    pub dir: PathBuf,
    /// The files written (`run.json` besides).
    pub files: Vec<FileRecord>,
    /// Files of an earlier run that were removed or replaced.
    pub replaced: Vec<String>,
    /// Entries covib did not write, kept as they were.
    pub kept: Vec<String>,
}

/// An output folder being written: files go to a scratch folder until [`RunDir::commit`].
pub struct RunDir {
    dir: PathBuf,
    command: &'static str,
    outputs: Vec<String>,
    scratch: Option<tempfile::TempDir>,
    lock: Option<File>,
    earlier: Vec<String>,
    kept: Vec<String>,
    files: Vec<FileRecord>,
    created: bool,
}

/// What an earlier `run.json` says.
struct Earlier {
    files: Vec<String>,
    complete: bool,
    command_line: Option<String>,
}

fn read_manifest(path: &Path) -> Option<Earlier> {
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).ok()?).ok()?;
    let mut files = Vec::new();
    let names = |key: &str| -> Vec<String> {
        v[key]
            .as_array()
            .map(|a| {
                a.iter()
                    .filter_map(|f| f.get("name").unwrap_or(f).as_str())
                    .map(str::to_string)
                    .collect()
            })
            .unwrap_or_default()
    };
    files.extend(names("files"));
    files.extend(names("replacing"));
    let command_line = v["command_line"].as_array().map(|a| {
        a.iter()
            .filter_map(|s| s.as_str())
            .collect::<Vec<_>>()
            .join(" ")
    });
    Some(Earlier {
        files,
        complete: v["complete"].as_bool().unwrap_or(false),
        command_line,
    })
}

/// A plain file name (no folder part), as a manifest may list.
fn plain_name(name: &str) -> bool {
    !name.is_empty()
        && name != "."
        && name != ".."
        && !name.contains(['/', '\\'])
        && Path::new(name).components().count() == 1
}

fn list(names: &[String]) -> String {
    const SHOWN: usize = 8;
    let mut s = names
        .iter()
        .take(SHOWN)
        .cloned()
        .collect::<Vec<_>>()
        .join(", ");
    if names.len() > SHOWN {
        s.push_str(&format!(" and {} more", names.len() - SHOWN));
    }
    s
}

impl RunDir {
    /// Opens `out.out` for a run of `covib <command>` whose files are named in `outputs`,
    /// applying the folder rule (module docs).
    ///
    /// # Errors
    /// The path is a file; the folder cannot be created or locked; it is in use by another
    /// run; it holds anything and `out.force` is not set.
    pub fn open(out: &OutArgs, command: &'static str, outputs: &[&str]) -> anyhow::Result<RunDir> {
        let dir = out.out.clone();
        let created = match std::fs::metadata(&dir) {
            Ok(m) if m.is_dir() => false,
            Ok(_) => bail!(
                "the output folder {} is a file, not a folder: choose another --out",
                dir.display()
            ),
            Err(_) => {
                std::fs::create_dir_all(&dir).with_context(|| {
                    format!("cannot create the output folder {}", dir.display())
                })?;
                true
            }
        };
        let mut run = RunDir {
            dir,
            command,
            outputs: outputs.iter().map(|s| s.to_string()).collect(),
            scratch: None,
            lock: None,
            earlier: Vec::new(),
            kept: Vec::new(),
            files: Vec::new(),
            created,
        };
        run.lock()?;
        run.survey(out.force)?;
        let scratch = tempfile::Builder::new()
            .prefix(SCRATCH_PREFIX)
            .tempdir_in(&run.dir)
            .with_context(|| {
                format!(
                    "cannot create a scratch folder in the output folder {}",
                    run.dir.display()
                )
            })?;
        run.scratch = Some(scratch);
        Ok(run)
    }

    fn lock(&mut self) -> anyhow::Result<()> {
        let path = self.dir.join(LOCK);
        let file = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)
            .with_context(|| {
                format!(
                    "cannot write into the output folder {} (creating {LOCK})",
                    self.dir.display()
                )
            })?;
        match file.try_lock() {
            Ok(()) => {
                self.lock = Some(file);
                Ok(())
            }
            Err(std::fs::TryLockError::WouldBlock) => bail!(
                "another covib run is writing to the output folder {}: wait for it to finish, \
                 or choose another --out",
                self.dir.display()
            ),
            Err(std::fs::TryLockError::Error(e)) => Err(e)
                .with_context(|| format!("cannot lock the output folder {}", self.dir.display())),
        }
    }

    /// Sorts what is in the folder into the earlier run's files and entries covib did not
    /// write; removes stale scratch folders; refuses anything without `force`.
    fn survey(&mut self, force: bool) -> anyhow::Result<()> {
        let mut names = Vec::new();
        let entries = std::fs::read_dir(&self.dir)
            .with_context(|| format!("cannot list the output folder {}", self.dir.display()))?;
        for e in entries {
            let e = e.with_context(|| format!("cannot list {}", self.dir.display()))?;
            let name = e.file_name().to_string_lossy().into_owned();
            if name == LOCK {
                continue;
            }
            let is_dir = e.file_type().map(|t| t.is_dir()).unwrap_or(false);
            if name.starts_with(SCRATCH_PREFIX) && is_dir {
                // We hold the lock, so the run that made it is gone: its files are an
                // unfinished computation, never a result.
                std::fs::remove_dir_all(e.path()).with_context(|| {
                    format!(
                        "cannot remove the scratch folder {} of an interrupted run",
                        e.path().display()
                    )
                })?;
                continue;
            }
            names.push((name, is_dir));
        }
        names.sort();
        let manifest = read_manifest(&self.dir.join(MANIFEST));
        let listed: Vec<&str> = manifest
            .as_ref()
            .map(|m| m.files.iter().map(String::as_str).collect())
            .unwrap_or_default();
        for (name, is_dir) in names {
            let ours = !is_dir
                && (name == MANIFEST
                    || self.outputs.contains(&name)
                    || (plain_name(&name) && listed.contains(&name.as_str())));
            if ours {
                self.earlier.push(name);
            } else {
                self.kept
                    .push(if is_dir { format!("{name}/") } else { name });
            }
        }
        if force || (self.earlier.is_empty() && self.kept.is_empty()) {
            return Ok(());
        }
        let mut parts = Vec::new();
        if !self.earlier.is_empty() {
            let what = match &manifest {
                Some(m) if !m.complete => "an interrupted covib run".to_string(),
                Some(m) => match &m.command_line {
                    Some(c) => format!("an earlier run (`{c}`)"),
                    None => "an earlier covib run".to_string(),
                },
                None if self.earlier.iter().any(|n| n == MANIFEST) => {
                    "an earlier covib run (its run.json is unreadable)".to_string()
                }
                None => "files of an earlier covib run".to_string(),
            };
            parts.push(format!("{what}: {}", list(&self.earlier)));
        }
        if !self.kept.is_empty() {
            parts.push(format!(
                "{} {} covib did not write: {}",
                self.kept.len(),
                if self.kept.len() == 1 {
                    "entry"
                } else {
                    "entries"
                },
                list(&self.kept)
            ));
        }
        bail!(
            "the output folder {} is not empty; it holds {}\n\
             use --force to replace the earlier run's files (entries covib did not write are \
             kept), or choose another --out",
            self.dir.display(),
            parts.join("; and ")
        )
    }

    fn scratch(&self) -> &Path {
        self.scratch
            .as_ref()
            .map_or(self.dir.as_path(), tempfile::TempDir::path)
    }

    /// Writes one output file of the run (into the scratch folder until [`RunDir::commit`]).
    ///
    /// # Errors
    /// `name` is not one of the command's outputs (a bug), or the file cannot be written.
    pub fn write(&mut self, name: &str, contents: &[u8]) -> anyhow::Result<()> {
        self.write_file(name, contents)
    }

    /// Starts one output file of the run that its caller writes piece by piece while it
    /// makes the contents (`covib study` writes `samples.csv` while the study runs), into
    /// the scratch folder like [`RunDir::write`]; [`RunDir::finish`] records it. A run that
    /// fails before then leaves nothing: the scratch folder goes with the `RunDir`.
    ///
    /// # Errors
    /// `name` is not one of the command's outputs (a bug), or the file cannot be created.
    pub fn stream(&mut self, name: &str) -> anyhow::Result<StreamedFile> {
        self.check_declared(name)?;
        let context = || format!("cannot write {name} in {}", self.dir.display());
        let file = File::create(self.scratch().join(name)).with_context(context)?;
        // what is written goes to the disk while the rest is made, so that the final sync
        // has little left to wait for
        let early = file.try_clone().with_context(context)?;
        let (tx, rx) = std::sync::mpsc::channel::<()>();
        let syncer = std::thread::spawn(move || -> std::io::Result<()> {
            while rx.recv().is_ok() {
                // requests that came while the last sync ran are covered by this one
                while rx.try_recv().is_ok() {}
                early.sync_data()?;
            }
            Ok(())
        });
        Ok(StreamedFile {
            name: name.to_string(),
            file,
            bytes: 0,
            digest: sha2::Sha256::new(),
            failed: None,
            unsynced: 0,
            syncer: Some((tx, syncer)),
        })
    }

    /// Syncs a file written by [`RunDir::stream`] and records it with its size and digest.
    ///
    /// # Errors
    /// A write to it failed, or it cannot be synced.
    pub fn finish(&mut self, f: StreamedFile) -> anyhow::Result<()> {
        let StreamedFile {
            name,
            file,
            bytes,
            digest,
            failed,
            syncer,
            ..
        } = f;
        let early = syncer.map_or(Ok(()), |(tx, handle)| {
            drop(tx);
            handle
                .join()
                .unwrap_or_else(|_| Err(std::io::Error::other("the writeback thread failed")))
        });
        let written = match failed {
            Some(e) => Err(e),
            None => early.and_then(|()| file.sync_all()),
        };
        written.with_context(|| format!("cannot write {name} in {}", self.dir.display()))?;
        self.record(&name, bytes, format!("{:x}", digest.finalize()));
        Ok(())
    }

    fn check_declared(&self, name: &str) -> anyhow::Result<()> {
        if !self.outputs.iter().any(|o| o == name) || name == MANIFEST {
            bail!(
                "internal error: `covib {}` does not declare the output file {name}",
                self.command
            );
        }
        Ok(())
    }

    fn record(&mut self, name: &str, bytes: u64, sha256: String) {
        self.files.retain(|r| r.name != name);
        self.files.push(FileRecord {
            name: name.to_string(),
            bytes,
            sha256,
        });
    }

    fn write_file(&mut self, name: &str, contents: &[u8]) -> anyhow::Result<()> {
        self.check_declared(name)?;
        let path = self.scratch().join(name);
        // the digest on a second thread while this one writes and syncs
        let (written, sha256) = std::thread::scope(|scope| {
            let digest = scope.spawn(|| format!("{:x}", sha2::Sha256::digest(contents)));
            let written = File::create(&path).and_then(|mut f| {
                f.write_all(contents)?;
                f.sync_all()
            });
            (written, digest.join())
        });
        written.with_context(|| format!("cannot write {name} in {}", self.dir.display()))?;
        let sha256 =
            sha256.map_err(|_| anyhow::anyhow!("internal error: the digest of {name} failed"))?;
        self.record(name, contents.len() as u64, sha256);
        Ok(())
    }

    fn manifest(&self, info: &serde_json::Value, replacing: Option<&[String]>) -> Vec<u8> {
        let command_line: Vec<String> = std::env::args_os()
            .map(|a| a.to_string_lossy().into_owned())
            .collect();
        let mut v = serde_json::json!({
            "covib_version": env!("CARGO_PKG_VERSION"),
            "command": self.command,
            "command_line": command_line,
            "complete": replacing.is_none(),
        });
        if let (Some(obj), Some(extra)) = (v.as_object_mut(), info.as_object()) {
            for (k, x) in extra {
                obj.insert(k.clone(), x.clone());
            }
        }
        v["files"] = serde_json::json!(self.files);
        if let Some(r) = replacing {
            v["replacing"] = serde_json::json!(r);
        }
        crate::output::json(&v).into_bytes()
    }

    /// Writes `bytes` as `name` in the scratch folder, then renames it into the folder.
    fn place_manifest(&self, bytes: &[u8]) -> anyhow::Result<()> {
        let tmp = self.scratch().join(MANIFEST);
        let mut f = File::create(&tmp)
            .with_context(|| format!("cannot write {MANIFEST} in {}", self.dir.display()))?;
        f.write_all(bytes)
            .and_then(|()| f.sync_all())
            .with_context(|| format!("cannot write {MANIFEST} in {}", self.dir.display()))?;
        std::fs::rename(&tmp, self.dir.join(MANIFEST))
            .with_context(|| format!("cannot move {MANIFEST} into {}", self.dir.display()))
    }

    /// Moves the run's files into the folder, replacing the earlier run's, and writes
    /// `run.json` with `info`'s keys (seed, parameters, settings) besides the command line,
    /// the version and the files with their sizes and SHA-256.
    ///
    /// # Errors
    /// A file cannot be removed, moved or written.
    pub fn commit(mut self, info: &serde_json::Value) -> anyhow::Result<Committed> {
        let new: Vec<String> = self.files.iter().map(|f| f.name.clone()).collect();
        let mut replacing: Vec<String> = self
            .earlier
            .iter()
            .filter(|n| *n != MANIFEST)
            .cloned()
            .collect();
        for n in &new {
            if !replacing.contains(n) {
                replacing.push(n.clone());
            }
        }
        // 1. The journal: from here until step 4 the folder says it is being replaced.
        self.place_manifest(&self.manifest(info, Some(&replacing)))?;
        // 2. The earlier run's files that the new run does not write.
        for n in self.earlier.iter().filter(|n| *n != MANIFEST) {
            if !new.contains(n) {
                match std::fs::remove_file(self.dir.join(n)) {
                    Ok(()) => {}
                    Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                    Err(e) => {
                        return Err(e).with_context(|| {
                            format!(
                                "cannot remove {n}, a file of the earlier run in {}",
                                self.dir.display()
                            )
                        });
                    }
                }
            }
        }
        // 3. The new files, each by one rename.
        for n in &new {
            std::fs::rename(self.scratch().join(n), self.dir.join(n))
                .with_context(|| format!("cannot move {n} into {}", self.dir.display()))?;
        }
        // 4. The complete manifest.
        self.place_manifest(&self.manifest(info, None))?;
        if let Ok(d) = File::open(&self.dir) {
            let _ = d.sync_all();
        }
        let replaced = self
            .earlier
            .iter()
            .filter(|n| *n != MANIFEST)
            .cloned()
            .collect();
        self.created = false;
        Ok(Committed {
            dir: self.dir.clone(),
            files: self.files.clone(),
            replaced,
            kept: self.kept.clone(),
        })
    }
}

/// An output file being written piece by piece ([`RunDir::stream`]), digested as it goes.
pub struct StreamedFile {
    name: String,
    file: File,
    bytes: u64,
    digest: sha2::Sha256,
    /// The first write that failed; [`RunDir::finish`] reports it.
    failed: Option<std::io::Error>,
    /// Bytes written since the writeback thread was last asked to sync.
    unsynced: u64,
    /// That thread (it syncs a second handle of the file) and its requests.
    syncer: Option<(
        std::sync::mpsc::Sender<()>,
        std::thread::JoinHandle<std::io::Result<()>>,
    )>,
}

/// How much [`StreamedFile::write`] lets accumulate before it asks for a sync.
const WRITEBACK_BYTES: u64 = 1 << 20;

impl StreamedFile {
    /// Appends `piece` (after a failed write, nothing more is written).
    pub fn write(&mut self, piece: &[u8]) {
        if self.failed.is_some() {
            return;
        }
        self.digest.update(piece);
        self.bytes += piece.len() as u64;
        if let Err(e) = self.file.write_all(piece) {
            self.failed = Some(e);
            return;
        }
        self.unsynced += piece.len() as u64;
        if self.unsynced >= WRITEBACK_BYTES {
            self.unsynced = 0;
            if let Some((tx, _)) = &self.syncer {
                // the thread only stops at `finish`, or with an error it reports there
                let _ = tx.send(());
            }
        }
    }
}

impl Drop for RunDir {
    fn drop(&mut self) {
        drop(self.scratch.take());
        if self.lock.take().is_some() {
            let _ = std::fs::remove_file(self.dir.join(LOCK));
        }
        if self.created {
            // A folder this run created and did not fill: leave no empty folder behind.
            let _ = std::fs::remove_dir(&self.dir);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file written piece by piece, past several writeback syncs, lands whole, with the
    /// size and the SHA-256 of its bytes in `run.json` (an independent digest of the file
    /// read back); an undeclared name is refused.
    #[test]
    fn a_streamed_file_is_recorded_with_its_size_and_digest() {
        let tmp = tempfile::tempdir().unwrap();
        let out = OutArgs {
            out: tmp.path().join("run"),
            force: false,
        };
        let mut dir = RunDir::open(&out, "study", &["samples.csv"]).unwrap();
        assert!(dir.stream("other.csv").is_err());
        let mut f = dir.stream("samples.csv").unwrap();
        let piece: Vec<u8> = (0..200_000u32).map(|i| b'a' + (i % 26) as u8).collect();
        for _ in 0..17 {
            f.write(&piece);
        }
        dir.finish(f).unwrap();
        let done = dir.commit(&serde_json::json!({})).unwrap();
        let bytes = std::fs::read(tmp.path().join("run/samples.csv")).unwrap();
        assert_eq!(bytes.len(), 17 * piece.len());
        assert!(bytes.chunks(piece.len()).all(|c| c == piece.as_slice()));
        let rec = done.files.iter().find(|r| r.name == "samples.csv").unwrap();
        assert_eq!(rec.bytes, bytes.len() as u64);
        assert_eq!(rec.sha256, format!("{:x}", sha2::Sha256::digest(&bytes)));
    }

    #[test]
    fn manifest_names_must_be_plain() {
        assert!(plain_name("samples.csv"));
        for bad in ["", ".", "..", "../x", "a/b", "/etc/passwd", "a\\b"] {
            assert!(!plain_name(bad), "{bad}");
        }
    }
}
