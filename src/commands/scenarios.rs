//! `wsm scenarios [NAME]`: the scenarios built into wsm ([`wsm_core::assets`]), which a
//! bare name finds from any folder; with a name, that scenario's file (or its reference
//! verdicts), to start a new scenario from.

use wsm_core::assets::{self, BuiltInScenario};
use wsm_core::scenario::Scenario;

/// Arguments of `wsm scenarios`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Print this built-in scenario's TOML file (`scenario_a` or `scenario_a.toml`).
    pub name: Option<String>,
    /// With NAME: print its reference verdicts (CSV) instead.
    #[arg(long, requires = "name")]
    pub reference: bool,
}

/// Runs `wsm scenarios`.
pub fn run(args: &Args) -> Result<(), String> {
    let Some(name) = &args.name else {
        for s in &assets::SCENARIOS {
            println!("{}", describe(s)?);
        }
        return Ok(());
    };
    let s = assets::scenario(name).ok_or_else(|| {
        format!(
            "`{name}` is not a built-in scenario (built in: {})",
            assets::scenario_names()
        )
    })?;
    if args.reference {
        print!(
            "{}",
            s.reference
                .ok_or(format!("{name} has no reference verdicts"))?
        );
    } else {
        print!("{}", s.toml);
    }
    Ok(())
}

/// One line about `s`: name, title, population grid, reference verdicts, description.
fn describe(s: &BuiltInScenario) -> Result<String, String> {
    let scenario = Scenario::from_toml_str(s.toml, s.name).map_err(|e| e.to_string())?;
    let grids: Vec<String> = (scenario.population.sexes().into_iter())
        .map(|sex| {
            let (h, b) = scenario.population.grid(sex);
            format!(
                "{} × {} {}",
                h.len(),
                b.len(),
                wsm_core::results::sex_plural(sex)
            )
        })
        .collect();
    let reference = match s.reference {
        Some(csv) => format!(
            "{} reference verdicts",
            csv.lines().count().saturating_sub(1)
        ),
        None => "no reference verdicts".to_string(),
    };
    Ok(format!(
        "{:<12} {}: {} morphologies, {reference}; {}",
        s.name,
        scenario.scenario.name,
        grids.join(" + "),
        scenario.scenario.description
    ))
}
