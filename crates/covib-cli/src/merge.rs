//! `covib merge` and the shard folders it reads (`covib study --shard K/N`, `covib
//! sensitivity --shard K/N`).
//!
//! A shard folder holds `rows.csv` (its rows of the design: the row index, the design
//! values, the responses), a copy of the system file it ran on (`system.toml` or
//! `system.json`) and a `run.json` that says which shard of which design it is: the
//! command, the covib version, the seed, the settings, the system file's SHA-256, the
//! parameters in effect, and `shard` (`index`, `count`, `rows`, `design_rows`, `design`).
//! `covib merge` checks that the folders are the shards of one design, every row once,
//! then finishes the run as the single run does and writes the same files, byte for byte
//! (its own `run.json` says it merged them).

use std::ops::Range;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use covib_study::{Shard, StudySpace, parse_rows_csv, shard_range};
use covib_system::{Format, SystemModel};
use sha2::Digest;

use crate::outdir::{Committed, OutArgs, RunDir};
use crate::system::Loaded;

/// The files of a shard folder (besides `run.json`).
pub const SHARD_OUTPUTS: &[&str] = &["rows.csv", "system.toml", "system.json"];

/// Arguments of `covib merge`.
#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(flatten)]
    out: OutArgs,
    /// The shard folders (of `covib study --shard K/N` or `covib sensitivity --shard K/N`),
    /// all N of one design, in any order.
    #[arg(value_name = "SHARD_DIR", required = true)]
    shards: Vec<PathBuf>,
}

/// The value parser of `--shard K/N`: shard K (1-based) of N.
pub fn shard_arg(text: &str) -> Result<Shard, String> {
    text.parse::<Shard>().map_err(|e| match e {
        covib_study::StudyError::Shard { rule, .. } => rule,
        e => e.to_string(),
    })
}

/// The rows of `shard` in a design of `total` rows, the error naming `--shard` as typed.
///
/// # Errors
/// More shards than rows.
pub fn shard_rows(shard: Shard, total: usize) -> anyhow::Result<Range<usize>> {
    shard.rows(total).map_err(|e| match e {
        covib_study::StudyError::Shard { rule, .. } => {
            anyhow::anyhow!("--shard {}: {rule}", crate::args::typed("shard", shard))
        }
        e => e.into(),
    })
}

/// SHA-256 of `bytes`, lowercase hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    format!("{:x}", sha2::Sha256::digest(bytes))
}

/// The `run.json` keys that identify a design, written by every run of `study` and
/// `sensitivity`, whole or sharded: seed, system (its origin and SHA-256), settings and
/// the parameters in effect.
pub fn identity(loaded: &Loaded, seed: u64, settings: serde_json::Value) -> serde_json::Value {
    serde_json::json!({
        "seed": seed,
        "system": loaded.model.origin,
        "system_sha256": sha256_hex(loaded.text.as_bytes()),
        "settings": settings,
        "parameters": loaded.parameters_json(),
    })
}

/// What a shard run computed: its place in the design and its rows file.
pub struct ShardRows {
    /// Which shard.
    pub shard: Shard,
    /// Its rows of the design.
    pub rows: Range<usize>,
    /// The design's row count.
    pub total: usize,
    /// `latin hypercube` or `saltelli`.
    pub design: &'static str,
    /// `rows.csv`.
    pub csv: String,
}

/// Opens the folder of a shard run of `command` (before the work, so that a protected
/// folder is refused at once).
///
/// # Errors
/// As [`RunDir::open`].
pub fn open_shard(out: &OutArgs, command: &'static str) -> anyhow::Result<RunDir> {
    RunDir::open(out, command, SHARD_OUTPUTS)
}

/// Writes a shard folder: `rows.csv`, the system file's copy and `run.json` (`identity`
/// and the shard's place).
///
/// # Errors
/// As [`RunDir::write`] and [`RunDir::commit`].
pub fn write_shard(
    mut dir: RunDir,
    loaded: &Loaded,
    identity: serde_json::Value,
    s: &ShardRows,
) -> anyhow::Result<Committed> {
    dir.write("rows.csv", s.csv.as_bytes())?;
    dir.write(system_file(loaded.format), loaded.text.as_bytes())?;
    let mut info = identity;
    info["shard"] = serde_json::json!({
        "index": s.shard.index,
        "count": s.shard.count,
        "rows": [s.rows.start, s.rows.end],
        "design_rows": s.total,
        "design": s.design,
    });
    dir.commit(&info)
}

/// The summary of a shard run.
pub fn shard_summary(command: &str, s: &ShardRows, what: &str, done: &Committed) -> String {
    format!(
        "covib {command}: shard {} of {}: rows {}..{} ({} of the {} rows of {what})\n\
         merge the {} shard folders with `covib merge --out DIR SHARD_DIR...`\n\n{}",
        s.shard.index,
        s.shard.count,
        s.rows.start,
        s.rows.end,
        s.rows.len(),
        s.total,
        s.shard.count,
        crate::summary::files(done)
    )
}

fn system_file(f: Format) -> &'static str {
    match f {
        Format::Toml => "system.toml",
        Format::Json => "system.json",
    }
}

/// One shard folder as its `run.json` describes it.
struct ShardDir {
    dir: PathBuf,
    manifest: serde_json::Value,
    index: usize,
    count: usize,
    rows: Range<usize>,
}

impl ShardDir {
    fn name(&self) -> String {
        self.dir.display().to_string()
    }
}

fn read_shard(dir: &Path) -> anyhow::Result<ShardDir> {
    let name = dir.display();
    let path = dir.join(crate::outdir::MANIFEST);
    let text = std::fs::read_to_string(&path).with_context(|| {
        format!("shard folder {name}: cannot read its run.json (is it the folder of a shard run?)")
    })?;
    let manifest: serde_json::Value = serde_json::from_str(&text)
        .with_context(|| format!("shard folder {name}: its run.json is not valid JSON"))?;
    if manifest["complete"] != true {
        bail!("shard folder {name}: its run did not complete (run.json says \"complete\": false)");
    }
    let command = manifest["command"].as_str().unwrap_or("");
    if !["study", "sensitivity"].contains(&command) {
        bail!(
            "shard folder {name}: it holds a run of `covib {command}`; only `covib study` and \
             `covib sensitivity` runs come in shards"
        );
    }
    let s = &manifest["shard"];
    if s.is_null() {
        bail!(
            "shard folder {name}: it holds a whole `covib {command}` run, not a shard (it was \
             run without --shard)"
        );
    }
    let num = |v: &serde_json::Value, what: &str| -> anyhow::Result<usize> {
        v.as_u64()
            .map(|n| n as usize)
            .with_context(|| format!("shard folder {name}: run.json has no {what}"))
    };
    let index = num(&s["index"], "shard.index")?;
    let count = num(&s["count"], "shard.count")?;
    let start = num(&s["rows"][0], "shard.rows")?;
    let end = num(&s["rows"][1], "shard.rows")?;
    Ok(ShardDir {
        dir: dir.to_path_buf(),
        manifest,
        index,
        count,
        rows: start..end,
    })
}

/// A short text of a JSON value for messages; for objects, the first key that differs
/// from `other`.
fn differ(a: &serde_json::Value, b: &serde_json::Value) -> String {
    if let (Some(x), Some(y)) = (a.as_object(), b.as_object()) {
        for (k, v) in x {
            match y.get(k) {
                Some(w) if w == v => {}
                Some(w) => return format!("{k} = {v} against {w}"),
                None => return format!("{k} = {v} against none"),
            }
        }
        if let Some(k) = y.keys().find(|k| !x.contains_key(*k)) {
            return format!("no {k} against {k} = {}", y[k]);
        }
    }
    format!("{a} against {b}")
}

/// Reads every folder and checks that they are the shards of one design, every row once;
/// returns them ordered by shard.
fn check_shards(dirs: &[PathBuf]) -> anyhow::Result<Vec<ShardDir>> {
    let mut shards = dirs
        .iter()
        .map(|d| read_shard(d))
        .collect::<anyhow::Result<Vec<_>>>()?;
    let first = &shards[0];
    let (f, fm) = (first.name(), &first.manifest);
    for s in &shards[1..] {
        for (key, what) in [
            ("command", "command"),
            ("covib_version", "covib version"),
            ("system_sha256", "system file (SHA-256)"),
            ("seed", "seed"),
            ("settings", "settings"),
            ("parameters", "parameters in effect"),
        ] {
            if s.manifest[key] != fm[key] {
                bail!(
                    "shard folder {} does not match {f} in its {what} ({}): the shards are not \
                     of one design",
                    s.name(),
                    differ(&s.manifest[key], &fm[key])
                );
            }
        }
        for key in ["count", "design_rows", "design"] {
            if s.manifest["shard"][key] != fm["shard"][key] {
                bail!(
                    "shard folder {}: it is a shard of a design with shard.{key} = {}, {f} of one \
                     with {}: the shards are not of one design",
                    s.name(),
                    s.manifest["shard"][key],
                    fm["shard"][key]
                );
            }
        }
    }
    let total = fm["shard"]["design_rows"].as_u64().unwrap_or(0) as usize;
    let count = first.count;
    for s in &shards {
        if s.index == 0 || s.index > count {
            bail!(
                "shard folder {}: shard {}/{count} is not a shard of {count}",
                s.name(),
                s.index
            );
        }
        let want = shard_range(s.index, count, total);
        if s.rows != want {
            bail!(
                "shard folder {}: shard {}/{count} of {total} rows must hold rows {}..{}, its \
                 run.json says {}..{}",
                s.name(),
                s.index,
                want.start,
                want.end,
                s.rows.start,
                s.rows.end
            );
        }
    }
    shards.sort_by_key(|s| s.index);
    for w in shards.windows(2) {
        if w[0].index == w[1].index {
            bail!(
                "shard folders {} and {} are both shard {}/{count}: give each shard once",
                w[0].name(),
                w[1].name(),
                w[0].index
            );
        }
    }
    if shards.len() != count {
        let have: Vec<usize> = shards.iter().map(|s| s.index).collect();
        let missing: Vec<String> = (1..=count)
            .filter(|k| !have.contains(k))
            .map(|k| format!("{k}/{count}"))
            .collect();
        bail!(
            "shard {} missing: the design has {count} shards, {} given ({}); every row must be \
             merged once",
            missing.join(", ") + if missing.len() == 1 { " is" } else { " are" },
            shards.len(),
            shards
                .iter()
                .map(|s| format!("{}/{count} from {}", s.index, s.name()))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    Ok(shards)
}

/// A file of a shard folder, checked against the size and SHA-256 its `run.json` lists.
fn read_listed(s: &ShardDir, file: &str) -> anyhow::Result<Vec<u8>> {
    let rec = s.manifest["files"]
        .as_array()
        .and_then(|a| a.iter().find(|f| f["name"] == file))
        .with_context(|| {
            format!(
                "shard folder {}: its run.json does not list {file}",
                s.name()
            )
        })?;
    let bytes = std::fs::read(s.dir.join(file))
        .with_context(|| format!("shard folder {}: cannot read {file}", s.name()))?;
    if rec["sha256"].as_str() != Some(sha256_hex(&bytes).as_str()) {
        bail!(
            "shard folder {}: {file} is not the file its run wrote (its SHA-256 differs from \
             run.json's): changed or cut short since",
            s.name()
        );
    }
    Ok(bytes)
}

/// The system the shards ran on, from the first shard's copy.
fn system_of(s: &ShardDir) -> anyhow::Result<SystemModel> {
    let (file, format) = if s.dir.join("system.json").exists() {
        ("system.json", Format::Json)
    } else {
        ("system.toml", Format::Toml)
    };
    let bytes = read_listed(s, file)?;
    if s.manifest["system_sha256"].as_str() != Some(sha256_hex(&bytes).as_str()) {
        bail!(
            "shard folder {}: its {file} is not the system file run.json names (SHA-256)",
            s.name()
        );
    }
    let text = String::from_utf8(bytes)
        .with_context(|| format!("shard folder {}: {file} is not UTF-8", s.name()))?;
    let origin = s.manifest["system"].as_str().unwrap_or(file);
    Ok(covib_system::read(&text, format, origin)?)
}

/// Every shard's rows, checked against the design (`row(k, x)` writes design row `k`):
/// the responses of all rows, in design order.
fn gather_rows(
    shards: &[ShardDir],
    columns: &[String],
    d: usize,
    row: &dyn Fn(usize, &mut [f64]),
) -> anyhow::Result<Vec<f64>> {
    let mut y = Vec::new();
    let mut want = vec![0.0; d];
    for s in shards {
        let bytes = read_listed(s, "rows.csv")?;
        let text = String::from_utf8(bytes)
            .with_context(|| format!("shard folder {}: rows.csv is not UTF-8", s.name()))?;
        let file = s.dir.join("rows.csv").display().to_string();
        let (x, ys) = parse_rows_csv(&file, &text, columns, d, s.rows.clone())?;
        for (i, k) in s.rows.clone().enumerate() {
            row(k, &mut want);
            let got = &x[i * d..(i + 1) * d];
            if got
                .iter()
                .zip(&want)
                .any(|(a, b)| a.to_bits() != b.to_bits())
            {
                bail!(
                    "{file}, line {}: row {k} is not row {k} of the design that run.json names \
                     (seed, N, system): the shard was not computed from it",
                    i + 2
                );
            }
        }
        y.extend(ys);
    }
    Ok(y)
}

fn merged_info(shards: &[ShardDir]) -> serde_json::Value {
    let fm = &shards[0].manifest;
    let list: Vec<serde_json::Value> = shards
        .iter()
        .map(|s| {
            serde_json::json!({
                "folder": s.name(),
                "shard": format!("{}/{}", s.index, s.count),
                "rows": [s.rows.start, s.rows.end],
            })
        })
        .collect();
    serde_json::json!({
        "seed": fm["seed"],
        "system": fm["system"],
        "system_sha256": fm["system_sha256"],
        "settings": fm["settings"],
        "parameters": fm["parameters"],
        "merged": { "command": fm["command"], "design_rows": fm["shard"]["design_rows"], "shards": list },
    })
}

/// Runs `covib merge`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let shards = check_shards(&args.shards)?;
    let fm = &shards[0].manifest;
    let model = system_of(&shards[0])?;
    let space = StudySpace::of(&model)?;
    let seed = fm["seed"].as_u64().context("run.json has no seed")?;
    let settings = &fm["settings"];
    let samples = settings["samples"]
        .as_u64()
        .context("run.json has no settings.samples")? as usize;
    let d = space.dim();
    let mut columns = space.names.clone();
    columns.extend(space.responses());
    match fm["command"].as_str() {
        Some("study") => {
            let config = covib_study::StudyConfig { samples, seed };
            let x = covib_study::design(&space, &config)?;
            let y = gather_rows(&shards, &columns, d, &|k, out| {
                out.copy_from_slice(&x[k * d..(k + 1) * d]);
            })?;
            let samples = covib_study::StudySamples {
                variables: space.names.clone(),
                responses: space.responses(),
                x,
                y,
                space: space.clone(),
            };
            let skip_fit = settings["skip_fit"].as_bool().unwrap_or(false);
            let mut dir = RunDir::open(&args.out, "merge", crate::study::OUTPUTS)?;
            let fit = crate::study::write_outputs(&mut dir, &samples, false, &config, skip_fit)?;
            let done = dir.commit(&merged_info(&shards))?;
            crate::output::emit(&crate::summary::study(
                &samples,
                &config,
                fit.as_ref().map(|(c, n)| (c, n)),
                &done,
            ))
        }
        Some("sensitivity") => {
            let config = covib_study::SensitivityConfig {
                samples,
                seed,
                resamples: settings["resamples"]
                    .as_u64()
                    .context("run.json has no settings.resamples")?
                    as usize,
            };
            let design = covib_study::saltelli_design(&space, &config)?;
            let y = gather_rows(&shards, &columns, d, &|k, out| {
                let _ = design.row(k, out);
            })?;
            let names = crate::sensitivity::outputs(&space);
            let refs: Vec<&str> = names.iter().map(String::as_str).collect();
            let mut dir = RunDir::open(&args.out, "merge", &refs)?;
            let sens = crate::sensitivity::finish(&mut dir, &space, &y, &config)?;
            let done = dir.commit(&merged_info(&shards))?;
            crate::output::emit(&crate::sensitivity::summary(&sens, &done))
        }
        other => bail!(
            "shard folder {}: shards of `covib {}` cannot be merged",
            shards[0].name(),
            other.unwrap_or("?")
        ),
    }
}
