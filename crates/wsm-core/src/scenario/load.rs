//! Reading a scenario file: TOML syntax and schema errors from `toml` (which give the
//! line), semantic checks from [`super::validate`] (which look the key's line up).

use std::borrow::Cow;
use std::path::Path;

use super::Scenario;

/// Keys of switches that were retired once their speed-up was shown exact, with what
/// replaced them. A scenario file that still sets one gets an error naming it (the key
/// has no effect any more); the `resolved_scenario.toml` and checkpoints of runs made
/// before, which the program wrote with every key, load without them
/// ([`Scenario::from_written_toml_str`]).
pub const RETIRED_KEYS: [(&str, &str); 4] = [
    (
        "simulation.single_dynamics_pass",
        "one dhm dynamics pass per step after the velocity estimate is the only path",
    ),
    (
        "simulation.physics.merge_locked_links",
        "the locked DoFs are always welded into their parent's body",
    ),
    (
        "controller.solver.fast_rotations",
        "the QP's Givens rotations without libm hypot are the only path",
    ),
    (
        "controller.solver.reuse_factorizations",
        "one mass-matrix factorisation per step is the only path",
    ),
];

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
    #[error("{path}{}: `{key}`: {message}", if *line > 0 { format!(":{line}") } else { String::new() })]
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
        let parsed: Result<Scenario, _> = toml::from_str(text);
        let keys = super::KeyLines::parse(text);
        let scenario =
            parsed.map_err(
                |e| match RETIRED_KEYS.iter().find(|(k, _)| keys.contains(k)) {
                    Some((key, what)) => ScenarioError::Invalid {
                        path: origin.to_string(),
                        line: keys.line(key),
                        key: key.to_string(),
                        message: format!("retired: {what}; delete the key"),
                    },
                    None => ScenarioError::Parse {
                        path: origin.to_string(),
                        message: e.to_string().trim_end().replace('\n', " | "),
                    },
                },
            )?;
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

    /// Reads the `resolved_scenario.toml` of a run directory
    /// ([`Scenario::from_written_toml_str`]).
    pub fn from_resolved_file(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.display().to_string(),
            source,
        })?;
        Scenario::from_written_toml_str(&text, &path.display().to_string())
    }

    /// Parses scenario text the program wrote (a run's `resolved_scenario.toml`, a
    /// checkpoint's fingerprint). Texts written before the optimised parameters were left
    /// out of `[controller]` still load (those values are dropped: every genome sets them),
    /// and so do texts written before a switch was retired ([`RETIRED_KEYS`]: dropped, the
    /// retired paths gave the same evaluations to 1e-9, `tests/it/golden.rs`).
    pub fn from_written_toml_str(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let mut value: toml::Value = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            path: origin.to_string(),
            message: e.to_string().trim_end().replace('\n', " | "),
        })?;
        let mut stale = value
            .get_mut("controller")
            .and_then(toml::Value::as_table_mut)
            .is_some_and(|c| {
                let n = c.len();
                c.retain(|k, _| !wbc::OPTIMISED_NAMES.contains(&k));
                c.len() != n
            });
        for (key, _) in RETIRED_KEYS {
            let (table, name) = key.rsplit_once('.').expect("a dotted key");
            let parent = table
                .split('.')
                .try_fold(&mut value, |v, part| v.get_mut(part));
            if let Some(t) = parent.and_then(toml::Value::as_table_mut) {
                stale |= t.remove(name).is_some();
            }
        }
        if !stale {
            return Scenario::from_toml_str(text, origin);
        }
        let cleaned = toml::to_string_pretty(&value).expect("a TOML value serialises");
        Scenario::from_toml_str(&cleaned, origin)
    }

    /// Reads a scenario file with some values replaced: each override is a dotted key
    /// (`population.heights`, `conveyor.depth`, `holes[1].position`) and a TOML value
    /// (`[1.5, 1.75]`, `{ min = 1.5, max = 1.95, count = 5 }`, `0.9`; a bare word is a
    /// string). The result is validated as a whole; an error in an overridden key names
    /// the override, an error elsewhere the file's line.
    pub fn from_file_with(
        path: &Path,
        overrides: &[(String, String)],
    ) -> Result<Scenario, ScenarioError> {
        if overrides.is_empty() {
            return Scenario::from_file(path);
        }
        let (text, origin) = read_scenario_file(path)?;
        let mut doc: toml::Value = toml::from_str(&text).map_err(|e| ScenarioError::Parse {
            path: origin.clone(),
            message: e.to_string().trim_end().replace('\n', " | "),
        })?;
        for (key, value) in overrides {
            let bad = |message: String| ScenarioError::Invalid {
                path: format!("--set {key}={value}"),
                key: key.clone(),
                line: 0,
                message,
            };
            let v = parse_value(value);
            set_dotted(&mut doc, key, v).map_err(bad)?;
        }
        let edited = toml::to_string_pretty(&doc).expect("a TOML value serialises");
        let scenario: Scenario = toml::from_str(&edited).map_err(|e| ScenarioError::Parse {
            path: format!("{origin} with --set"),
            message: e.to_string().trim_end().replace('\n', " | "),
        })?;
        let keys = super::KeyLines::parse(&text);
        scenario
            .validate_with(Some(&super::KeyLines::parse(&edited)))
            .map_err(|(key, message)| {
                match overrides.iter().find(|(k, _)| {
                    key == *k
                        || key.starts_with(&format!("{k}."))
                        || key.starts_with(&format!("{k}["))
                }) {
                    Some((k, v)) => ScenarioError::Invalid {
                        path: format!("--set {k}={v}"),
                        line: 0,
                        key,
                        message,
                    },
                    None => ScenarioError::Invalid {
                        path: origin.clone(),
                        line: keys.line(&key),
                        key,
                        message,
                    },
                }
            })?;
        Ok(scenario)
    }

    /// Reads a scenario file (see [`read_scenario_file`] for bare names).
    pub fn from_file(path: &Path) -> Result<Scenario, ScenarioError> {
        let (text, origin) = read_scenario_file(path)?;
        Scenario::from_toml_str(&text, &origin)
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

/// A TOML value from command-line text; text that is not a TOML value is a string.
fn parse_value(text: &str) -> toml::Value {
    toml::from_str::<toml::Table>(&format!("v = {text}"))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(text.to_string()))
}

/// Sets `key` (dotted, with `[i]` indices into arrays) in `doc`, creating missing tables.
fn set_dotted(doc: &mut toml::Value, key: &str, value: toml::Value) -> Result<(), String> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err("not a dotted key".into());
    }
    let mut node = doc;
    for (i, part) in parts.iter().enumerate() {
        let last = i + 1 == parts.len();
        let (name, index) = match part.split_once('[') {
            Some((n, rest)) => {
                let idx = rest
                    .strip_suffix(']')
                    .and_then(|r| r.parse::<usize>().ok())
                    .ok_or_else(|| format!("`{part}`: an index is written `name[0]`"))?;
                (n, Some(idx))
            }
            None => (*part, None),
        };
        let table = node
            .as_table_mut()
            .ok_or_else(|| format!("`{name}` is not inside a table"))?;
        match index {
            None if last => {
                table.insert(name.to_string(), value);
                return Ok(());
            }
            None => {
                node = table
                    .entry(name.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            }
            Some(idx) => {
                let arr = table
                    .get_mut(name)
                    .and_then(toml::Value::as_array_mut)
                    .ok_or_else(|| format!("`{name}` is not an array in the scenario"))?;
                let len = arr.len();
                let slot = arr
                    .get_mut(idx)
                    .ok_or_else(|| format!("`{name}` has {len} elements, no [{idx}]"))?;
                if last {
                    *slot = value;
                    return Ok(());
                }
                node = slot;
            }
        }
    }
    Ok(())
}

/// The text of scenario file `path` and its name for messages: the file when it exists,
/// else the shipped scenario when `path` is a bare name of one (`scenario_a` or
/// `scenario_a.toml`, [`crate::assets`]), from whatever folder.
pub fn read_scenario_file(path: &Path) -> Result<(Cow<'static, str>, String), ScenarioError> {
    crate::assets::open(path, crate::assets::Kind::Scenario).map_err(|source| ScenarioError::Io {
        path: path.display().to_string(),
        source,
    })
}
