//! `--system FILE` and `--config FILE`: the system a subcommand runs on and the parameter
//! values in effect, with the warnings about them.

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use anyhow::{Context, bail};
use covib_system::{Format, SystemModel};

/// The system and the values in effect: one struct flattened into every subcommand that
/// analyses a system.
#[derive(Debug, Clone, clap::Args)]
pub struct SystemArgs {
    /// A system description file, TOML (.toml) or JSON (.json); docs/SYSTEM.md gives the
    /// format. Default: the embedded truck (examples/systems/truck.toml).
    #[arg(long, value_name = "FILE")]
    pub system: Option<PathBuf>,
    /// JSON object of parameter overrides (name -> number) over the system's own values.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
}

/// A system with the parameter values in effect.
pub struct Loaded {
    /// The system.
    pub model: Cow<'static, SystemModel>,
    /// Every parameter's value (the file's, overridden by `--config`).
    pub values: Vec<f64>,
    /// The parameters `--config` changed, by index.
    pub changed: Vec<usize>,
    /// The system file's text as read (the embedded truck's TOML without `--system`).
    pub text: Cow<'static, str>,
    /// Its format.
    pub format: Format,
}

impl Loaded {
    /// Where the system comes from, for headings: its name and file.
    pub fn source(&self) -> String {
        let m = &self.model;
        match &m.name {
            Some(n) => format!("{n} ({})", m.origin),
            None => m.origin.clone(),
        }
    }

    /// The parameters changed by `--config`, as `name = value` (for messages that must say
    /// which value moved a result).
    pub fn changed_text(&self) -> Option<String> {
        if self.changed.is_empty() {
            return None;
        }
        let list = self.model.parameters.list();
        let parts: Vec<String> = self
            .changed
            .iter()
            .map(|&i| format!("{} = {}", list[i].name, covib_format::typed(self.values[i])))
            .collect();
        Some(parts.join(", "))
    }

    /// `e` with the values `--config` moved, when it moved any: an analysis that fails for
    /// a configuration says which values made it fail.
    pub fn explain(&self, e: impl std::fmt::Display) -> anyhow::Error {
        match self.changed_text() {
            Some(c) => anyhow::anyhow!("{e} (with {c} from --config)"),
            None => anyhow::anyhow!("{e}"),
        }
    }

    /// Every parameter in effect as a JSON object name → value.
    pub fn parameters_json(&self) -> serde_json::Value {
        let map: serde_json::Map<String, serde_json::Value> = self
            .model
            .parameters
            .list()
            .iter()
            .zip(&self.values)
            .map(|(p, v)| (p.name.clone(), serde_json::json!(v)))
            .collect();
        serde_json::Value::Object(map)
    }
}

/// Reads a system file, choosing the format by its extension.
///
/// # Errors
/// An unreadable file, an extension other than `.toml` or `.json`, or every problem of the
/// file (with line and column where the format gives them).
pub fn read_system(path: &Path) -> anyhow::Result<SystemModel> {
    Ok(read_system_text(path)?.0)
}

/// As [`read_system`], with the file's text and format.
///
/// # Errors
/// As [`read_system`].
pub fn read_system_text(path: &Path) -> anyhow::Result<(SystemModel, String, Format)> {
    let format = match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("toml") => Format::Toml,
        Some(e) if e.eq_ignore_ascii_case("json") => Format::Json,
        _ => bail!(
            "--system {}: a system file must end in .toml or .json (the extension chooses the \
             format)",
            path.display()
        ),
    };
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("--system {}: cannot read the file", path.display()))?;
    let model = covib_system::read(&text, format, &path.display().to_string())?;
    Ok((model, text, format))
}

impl SystemArgs {
    /// The system (`--system`, else the embedded truck) and its values with `--config`
    /// applied; prints a `warning:` for each value outside its bounds.
    ///
    /// # Errors
    /// As [`read_system`], and every problem of the config file.
    pub fn load(&self) -> anyhow::Result<Loaded> {
        let (model, text, format): (Cow<'static, SystemModel>, Cow<'static, str>, Format) =
            match &self.system {
                Some(path) => {
                    let (m, t, f) = read_system_text(path)?;
                    (Cow::Owned(m), Cow::Owned(t), f)
                }
                None => (
                    Cow::Borrowed(covib_vehicle::model()),
                    Cow::Borrowed(covib_vehicle::TRUCK_TOML),
                    Format::Toml,
                ),
            };
        let (values, changed) = match &self.config {
            None => (model.parameters.baseline(), Vec::new()),
            Some(path) => {
                let text = std::fs::read_to_string(path).with_context(|| {
                    format!("--config {}: cannot read the file", path.display())
                })?;
                let o = model
                    .parameters
                    .overrides(&text, &path.display().to_string())?;
                for w in &o.warnings {
                    crate::output::warn(w);
                }
                let base = model.parameters.baseline();
                let changed = (0..base.len())
                    .filter(|&i| o.values[i].to_bits() != base[i].to_bits())
                    .collect();
                (o.values, changed)
            }
        };
        Ok(Loaded {
            model,
            values,
            changed,
            text,
            format,
        })
    }
}
