//! The files of `assets/` that ship inside the library, and so inside the `wsm` binary and
//! the Python wheel: the scenarios, their reference verdicts, the reference populations and
//! the REBA tables. A scenario or reference file is found by its bare name (`scenario_a`
//! or `scenario_a.toml`, `scenario_a.csv` for its reference verdicts) from any folder; a
//! path that exists on disk always wins over a built-in name ([`open`]).

use std::borrow::Cow;
use std::io;
use std::path::Path;

/// A scenario shipped with wsm.
#[derive(Debug, Clone, Copy)]
pub struct BuiltInScenario {
    /// Its name, the file stem (`scenario_a`).
    pub name: &'static str,
    /// The scenario file (`assets/<name>.toml`).
    pub toml: &'static str,
    /// Its reference verdicts (`assets/reference/<name>.csv`, made by `wsm reference`),
    /// when there are any.
    pub reference: Option<&'static str>,
}

/// The shipped scenarios, by name.
pub const SCENARIOS: [BuiltInScenario; 2] = [
    BuiltInScenario {
        name: "scenario_a",
        toml: include_str!("../../../assets/scenario_a.toml"),
        reference: Some(include_str!("../../../assets/reference/scenario_a.csv")),
    },
    BuiltInScenario {
        name: "scenario_b",
        toml: include_str!("../../../assets/scenario_b.toml"),
        reference: Some(include_str!("../../../assets/reference/scenario_b.csv")),
    },
];

/// The shipped reference populations (`assets/populations/<name>.toml`): name and text.
pub const POPULATIONS: [(&str, &str); 1] = [(
    "nhanes_2021_2023",
    include_str!("../../../assets/populations/nhanes_2021_2023.toml"),
)];

/// The REBA lookup tables (`assets/reba/tables.toml`).
pub const REBA_TABLES: &str = include_str!("../../../assets/reba/tables.toml");

/// The shipped scenario that the bare name `name` means: `scenario_a` or
/// `scenario_a.toml`. `None` for anything else (a path with a folder, an unknown name).
pub fn scenario(name: &str) -> Option<&'static BuiltInScenario> {
    let stem = name.strip_suffix(".toml").unwrap_or(name);
    SCENARIOS.iter().find(|s| s.name == stem)
}

/// The text of the shipped reference population `name`.
pub fn population(name: &str) -> Option<&'static str> {
    POPULATIONS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, t)| *t)
}

/// The names of the shipped scenarios, comma-separated (for error messages).
pub fn scenario_names() -> String {
    SCENARIOS.map(|s| s.name).join(", ")
}

/// What kind of shipped file a bare name stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A scenario (`scenario_a`, `scenario_a.toml`).
    Scenario,
    /// The reference verdicts of a scenario (`scenario_a`, `scenario_a.csv`).
    Reference,
}

/// The text of `path`: the file when it exists on disk, else the shipped file of that
/// `kind` when `path` is a bare name of one, else the error of reading `path` (its message
/// lists the shipped scenarios). The second value names where the text came from, for
/// messages: the path, or `<name> (built in)`.
pub fn open(path: &Path, kind: Kind) -> io::Result<(Cow<'static, str>, String)> {
    let shown = path.display().to_string();
    let built_in = || {
        let name = path.to_str()?;
        let bare = Path::new(name).file_name().is_some_and(|f| f == name);
        if !bare {
            return None;
        }
        match kind {
            Kind::Scenario => scenario(name).map(|s| s.toml),
            Kind::Reference => {
                let stem = name.strip_suffix(".csv").unwrap_or(name);
                scenario(stem).and_then(|s| s.reference)
            }
        }
    };
    match std::fs::read_to_string(path) {
        Ok(text) => Ok((Cow::Owned(text), shown)),
        Err(e) if e.kind() == io::ErrorKind::NotFound => match built_in() {
            Some(text) => Ok((Cow::Borrowed(text), format!("{shown} (built in)"))),
            None if path.components().count() == 1 => Err(io::Error::new(
                e.kind(),
                format!(
                    "{e}; not a built-in name either (built in: {}; `wsm scenarios` lists them)",
                    scenario_names()
                ),
            )),
            None => Err(e),
        },
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bare_names_find_the_shipped_files_and_paths_on_disk_win() {
        let (text, origin) = open(Path::new("scenario_b"), Kind::Scenario).unwrap();
        assert_eq!(text, SCENARIOS[1].toml);
        assert_eq!(origin, "scenario_b (built in)");
        let (text, _) = open(Path::new("scenario_a.toml"), Kind::Scenario).unwrap();
        assert!(text.contains("conveyor belt 100 cm"));
        let (csv, _) = open(Path::new("scenario_a.csv"), Kind::Reference).unwrap();
        assert!(csv.starts_with("height_m,bmi,verdict"));
        // A file of that name on disk wins.
        let dir = std::env::temp_dir().join(format!("wsm-assets-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let here = dir.join("scenario_b.toml");
        std::fs::write(&here, "edited").unwrap();
        assert_eq!(open(&here, Kind::Scenario).unwrap().0, "edited");
        // A path with a folder is never a built-in name; an unknown bare name lists them.
        assert!(open(&dir.join("scenario_a.toml"), Kind::Scenario).is_err());
        let e = open(Path::new("scenario_z.toml"), Kind::Scenario).unwrap_err();
        assert!(e.to_string().contains("scenario_a, scenario_b"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
