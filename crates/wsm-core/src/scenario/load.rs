//! Reading a scenario file: TOML syntax and schema errors from `toml` (which give the
//! line), semantic checks from [`super::validate`] (which look the key's line up).

use std::path::{Path, PathBuf};

use super::Scenario;

/// Why a scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{path}: {source}")]
    Io {
        /// File path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// TOML syntax error, unknown key or wrong type (the message names key and line).
    #[error("{path}: {message}")]
    Parse {
        /// File path (or `<string>`).
        path: String,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A value that parses but makes no sense.
    #[error("{path}:{line}: `{key}`: {message}")]
    Invalid {
        /// File path (or `<string>`).
        path: String,
        /// Dotted key, e.g. `conveyor.depth`.
        key: String,
        /// 1-based line of the key (0 when it is not in the file, i.e. a default).
        line: usize,
        /// What is wrong.
        message: String,
    },
}

impl Scenario {
    /// Parses and validates scenario TOML text; `origin` names it in error messages.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            path: origin.to_string(),
            message: e.to_string().trim_end().replace('\n', " | "),
        })?;
        let keys = super::KeyLines::parse(text);
        scenario
            .validate_with(Some(&keys))
            .map_err(|(key, message)| ScenarioError::Invalid {
                path: origin.to_string(),
                line: keys.line(&key),
                key,
                message,
            })?;
        Ok(scenario)
    }

    /// Reads the `resolved_scenario.toml` of a run directory. Files written before the
    /// optimised parameters were left out of `[controller]` still load (those values are
    /// dropped: every genome sets them).
    pub fn from_resolved_file(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.display().to_string(),
            source,
        })?;
        let origin = path.display().to_string();
        let mut value: toml::Value = toml::from_str(&text).map_err(|e| ScenarioError::Parse {
            path: origin.clone(),
            message: e.to_string().trim_end().replace('\n', " | "),
        })?;
        let stale = value
            .get_mut("controller")
            .and_then(toml::Value::as_table_mut)
            .is_some_and(|c| {
                let n = c.len();
                c.retain(|k, _| !wbc::OPTIMISED_NAMES.contains(&k));
                c.len() != n
            });
        if !stale {
            return Scenario::from_toml_str(&text, &origin);
        }
        let cleaned = toml::to_string_pretty(&value).expect("a TOML value serialises");
        Scenario::from_toml_str(&cleaned, &origin)
    }

    /// Reads a scenario file (see [`find_scenario_file`] for bare names).
    pub fn from_file(path: &Path) -> Result<Scenario, ScenarioError> {
        let resolved = find_scenario_file(path);
        let text = std::fs::read_to_string(&resolved).map_err(|source| ScenarioError::Io {
            path: resolved.display().to_string(),
            source,
        })?;
        Scenario::from_toml_str(&text, &resolved.display().to_string())
    }

    /// The scenario as TOML text (the `resolved_scenario.toml` of a run). The optimised
    /// parameters are left out of `[controller]` (every genome sets them; their ranges are
    /// in `[search]`), so that the text loads back.
    pub fn to_toml_string(&self) -> String {
        let mut value = toml::Value::try_from(self).expect("a scenario serialises to TOML");
        if let Some(c) = value
            .get_mut("controller")
            .and_then(toml::Value::as_table_mut)
        {
            for name in wbc::OPTIMISED_NAMES {
                c.remove(name);
            }
        }
        toml::to_string_pretty(&value).expect("a scenario serialises to TOML")
    }
}

/// A path as given when it exists; otherwise, a bare file name is looked up in the
/// shipped `assets/` directory (next to the crate, then in the working directory).
pub fn find_scenario_file(path: &Path) -> PathBuf {
    if path.exists() {
        return path.to_path_buf();
    }
    let candidates = [
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("assets")
            .join(path),
        Path::new("assets").join(path),
    ];
    candidates
        .into_iter()
        .find(|p| p.exists())
        .unwrap_or_else(|| path.to_path_buf())
}
