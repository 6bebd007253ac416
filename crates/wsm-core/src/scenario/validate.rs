//! Semantic checks of a parsed scenario, each naming the offending dotted key: every
//! scalar within its plausible range ([`super::bounds::BOUNDS`]), the workstation's
//! geometry consistent, the population grid well formed, the search ranges and seeds
//! usable, every name known, the activity short enough to simulate. The first failure is
//! reported; the file's line of the key is looked up by the loader.

use super::bounds::{BOUNDS, MAX_DURATION, MAX_MORPHOLOGIES, SEARCH_LIMIT_OPEN, SEARCH_LIMITS};
use super::{Axis, KeyLines, PopulationSex, Scenario};

/// `Err((dotted key, message))`.
pub(crate) type Check = Result<(), (String, String)>;

fn fail(key: &str, msg: impl Into<String>) -> Check {
    Err((key.to_string(), msg.into()))
}

fn finite(key: &str, v: &[f64]) -> Check {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        fail(key, format!("must be finite, got {v:?}"))
    }
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

/// Longest reach considered physically possible from the stance area, as a fraction of the
/// tallest worker's stature (arm span plus trunk lean, generous): holes and tool holders
/// farther than this from the nearest feet position are out of any worker's reach.
const MAX_REACH_FRACTION_OF_HEIGHT: f64 = 1.0;

/// Largest angle between a hole's normal and the panel's outward normal (−x) [deg].
const MAX_HOLE_TILT_DEG: f64 = 60.0;

/// Morphology names a campaign can record.
pub const RECORDABLE: [&str; 3] = ["smallest", "largest", "middle"];

impl Scenario {
    /// All semantic checks; `Err((dotted key, message))` on the first failure.
    pub fn validate(&self) -> Result<(), (String, String)> {
        self.validate_with(None)
    }

    /// [`Scenario::validate`], plus the checks that need the file's keys (`keys`): a
    /// value set in the file where the search sets it.
    pub(crate) fn validate_with(&self, keys: Option<&KeyLines>) -> Check {
        for b in BOUNDS {
            b.check((b.get)(self)).or_else(|m| fail(b.key, m))?;
        }
        if let Some(t) = self.controller.solver.time_limit
            && !(t.is_finite() && t > 0.0 && t <= 3600.0)
        {
            return fail(
                "controller.solver.time_limit",
                format!("{t} is outside (0, 3600] s: a wall-clock limit per QP solve"),
            );
        }
        if let Some(keys) = keys {
            for name in wbc::OPTIMISED_NAMES {
                let key = format!("controller.{name}");
                if keys.contains(&key) {
                    return fail(
                        &key,
                        format!(
                            "is one of the optimised parameters, which every genome sets: give \
                             its range as search.{name} (or a behaviour in [[search.seeds]])"
                        ),
                    );
                }
            }
        }
        self.check_population()?;
        if let Some(keys) = keys {
            self.check_axis_keys(keys)?;
        }
        self.check_search()?;
        self.check_workstation()?;
        self.check_names()?;
        let total = self.duration() + self.simulation.contact_settle;
        if total > MAX_DURATION {
            return fail(
                "timeline",
                format!(
                    "the activity lasts {total:.1} s (settle included), more than the {MAX_DURATION} s \
                     a campaign can afford per evaluation"
                ),
            );
        }
        Ok(())
    }

    // long: one check per geometric rule of the workstation, in the order of the file.
    fn check_workstation(&self) -> Check {
        let c = &self.conveyor;
        let p = &self.panel;
        if p.top <= c.height {
            return fail(
                "panel.top",
                format!(
                    "{} m is not above the belt top ({} m): the panel stands on the belt",
                    p.top, c.height
                ),
            );
        }
        if self.holes.is_empty() {
            return fail("holes", "at least one hole is needed");
        }
        let far = c.front_x + c.depth;
        let reach = self.reach_check();
        for (i, h) in self.holes.iter().enumerate() {
            let key = format!("holes[{i}].position");
            finite(&key, &h.position)?;
            let [x, y, z] = h.position;
            if (x - far).abs() > 1e-3 {
                return fail(
                    &key,
                    format!(
                        "hole `{}` at x = {x} m is not on the panel's face, which stands at the \
                         belt's far edge x = front_x + depth = {far} m",
                        h.name
                    ),
                );
            }
            if (y - c.center_y).abs() > 0.5 * p.width {
                return fail(
                    &key,
                    format!(
                        "hole `{}` at y = {y} m is off the panel, which spans y = {} ± {} m",
                        h.name,
                        c.center_y,
                        0.5 * p.width
                    ),
                );
            }
            if z <= c.height || z >= p.top {
                return fail(
                    &key,
                    format!(
                        "hole `{}` at z = {z} m is not on the panel, which spans z = {} to {} m \
                         above the belt",
                        h.name, c.height, p.top
                    ),
                );
            }
            let nkey = format!("holes[{i}].normal");
            finite(&nkey, &h.normal)?;
            let n = norm(h.normal);
            if (n - 1.0).abs() > 1e-6 {
                return fail(&nkey, format!("must be a unit vector, has norm {n}"));
            }
            let tilt = (-h.normal[0]).clamp(-1.0, 1.0).acos().to_degrees();
            if tilt > MAX_HOLE_TILT_DEG {
                return fail(
                    &nkey,
                    format!(
                        "points {tilt:.0}° away from the panel's outward normal (−x, towards the \
                         worker); at most {MAX_HOLE_TILT_DEG}°: the tool enters the panel from \
                         the worker's side"
                    ),
                );
            }
            if let Some(msg) = reach(h.position) {
                return fail(&key, format!("hole `{}` {msg}", h.name));
            }
        }
        let t = &self.tool;
        finite("tool.tip_offset", &t.tip_offset)?;
        finite("tool.com_offset", &t.com_offset)?;
        finite("tool.holder_position", &t.holder_position)?;
        let tip = norm(t.tip_offset);
        if !(0.05..=0.6).contains(&tip) {
            return fail(
                "tool.tip_offset",
                format!("the tip is {tip:.3} m from the handle; a hand tool's is 0.05–0.6 m"),
            );
        }
        if norm(t.com_offset) > tip + 0.1 {
            return fail(
                "tool.com_offset",
                "the centre of mass lies beyond the tool (more than 0.1 m past its tip's distance)",
            );
        }
        let [hx, hy, hz] = t.holder_position;
        let r = t.radius;
        if hz < r + 0.05 {
            return fail(
                "tool.holder_position",
                format!("z = {hz} m: the holder must hold the tool above the ground"),
            );
        }
        let inside_belt = hx > c.front_x - r
            && hx < far + p.thickness + r
            && (hy - c.center_y).abs() < 0.5 * c.length + r
            && hz < c.height + r;
        if inside_belt {
            return fail(
                "tool.holder_position",
                format!(
                    "({hx}, {hy}, {hz}) puts the tool inside the belt or the panel: the holder \
                     must stand beside the workstation"
                ),
            );
        }
        if let Some(msg) = reach(t.holder_position) {
            return fail("tool.holder_position", format!("the tool holder {msg}"));
        }
        finite("stance.origin", &self.stance.origin)?;
        Ok(())
    }

    /// A closure saying why a point is out of every worker's reach, if it is.
    fn reach_check(&self) -> impl Fn([f64; 3]) -> Option<String> + '_ {
        // The population is checked first: its grids exist.
        let tallest = self
            .morphologies()
            .iter()
            .map(|m| m.height_m)
            .fold(f64::MIN, f64::max);
        let o = self.stance.origin;
        let s = &self.search;
        move |p: [f64; 3]| {
            // min/max rather than clamp: no panic on a range that is not ordered.
            let cx = p[0]
                .max(o[0] + s.feet_x_root[0])
                .min(o[0] + s.feet_x_root[1]);
            let cy = p[1]
                .max(o[1] + s.feet_y_root[0])
                .min(o[1] + s.feet_y_root[1]);
            let d = ((p[0] - cx).powi(2) + (p[1] - cy).powi(2)).sqrt();
            let max = MAX_REACH_FRACTION_OF_HEIGHT * tallest;
            (d > max || p[2] > 1.3 * tallest).then(|| {
                format!(
                    "is out of any worker's reach: {d:.2} m from the nearest feet position, \
                     z = {} m (the tallest worker is {tallest} m)",
                    p[2]
                )
            })
        }
    }

    /// Every key of a population axis written as a table belongs to its form (`min`,
    /// `max`, `count` or `percentiles`, `count`): serde's untagged form would drop the
    /// others silently.
    fn check_axis_keys(&self, keys: &KeyLines) -> Check {
        let pop = &self.population;
        for (key, axis) in [
            ("population.heights", &pop.heights),
            ("population.bmis", &pop.bmis),
        ] {
            let (form, allowed): (&str, &[&str]) = match axis {
                Axis::Range { .. } => ("a range { min, max, count }", &["min", "max", "count"]),
                Axis::Percentiles { .. } => (
                    "percentiles { percentiles, count }",
                    &["percentiles", "count"],
                ),
                Axis::List(_) => continue,
            };
            if let Some(k) = keys.children(key).find(|k| !allowed.contains(k)) {
                return fail(
                    &format!("{key}.{k}"),
                    format!(
                        "is not a key of {form}: a list [..], a range {{ min, max, count }} or \
                         percentiles {{ percentiles, count }} are the forms of an axis"
                    ),
                );
            }
        }
        Ok(())
    }

    fn check_population(&self) -> Check {
        let pop = &self.population;
        let reference = match pop.reference.as_deref() {
            None => None,
            Some(name) => Some(
                crate::population::ReferencePopulation::built_in(name).ok_or_else(|| {
                    (
                        "population.reference".to_string(),
                        format!(
                            "unknown reference population `{name}` (known: {})",
                            crate::population::BUILT_IN.join(", ")
                        ),
                    )
                })?,
            ),
        };
        if let Some(f) = pop.female_share {
            if pop.sex != PopulationSex::Both {
                return fail(
                    "population.female_share",
                    "the share of women is only meaningful with sex = \"both\"",
                );
            }
            if !(0.0..=1.0).contains(&f) {
                return fail("population.female_share", format!("{f} is not in [0, 1]"));
            }
            if reference.is_none() {
                return fail(
                    "population.female_share",
                    "weights the morphologies of a reference population, and there is none: \
                     set population.reference (e.g. \"nhanes_2021_2023\") or remove it",
                );
            }
        }
        for (key, axis) in [
            ("population.heights", &pop.heights),
            ("population.bmis", &pop.bmis),
        ] {
            check_axis(key, axis, reference)?;
        }
        let mut n = 0;
        for sex in pop.sexes() {
            let (heights, bmis) = pop.grid(sex);
            for (key, values, probe) in [
                ("population.heights", &heights, true),
                ("population.bmis", &bmis, false),
            ] {
                for &v in values {
                    let (h, b) = if probe { (v, 22.0) } else { (1.75, v) };
                    dhm::Morphology {
                        height_m: h,
                        bmi: b,
                        sex,
                    }
                    .validate()
                    .or_else(|e| fail(key, e.to_string()))?;
                }
            }
            n += heights.len() * bmis.len();
        }
        if n > MAX_MORPHOLOGIES {
            return fail(
                "population",
                format!("{n} morphologies: at most {MAX_MORPHOLOGIES} (100 × 100) are allowed"),
            );
        }
        Ok(())
    }

    fn check_search(&self) -> Check {
        let ranges = self.search.ranges();
        for (i, name) in wbc::params::OPTIMISED_NAMES.iter().enumerate() {
            let key = format!("search.{name}");
            let [lo, hi] = ranges[i];
            if !(lo.is_finite() && hi.is_finite() && lo < hi) {
                return fail(
                    &key,
                    format!("must be [low, high] with low < high, got [{lo}, {hi}]"),
                );
            }
            let (min, max, why) = SEARCH_LIMITS[i];
            let low_ok = if SEARCH_LIMIT_OPEN[i] {
                lo > min
            } else {
                lo >= min
            };
            if !low_ok || hi > max {
                return fail(
                    &key,
                    format!("[{lo}, {hi}] is outside [{min}, {max}]: {why}"),
                );
            }
        }
        for (i, seed) in self.search.seeds.iter().enumerate() {
            for (name, &v) in &seed.values {
                if let Err(e) = self.search.physical([(name.as_str(), v)]) {
                    return fail(&format!("search.seeds[{i}].{name}"), e);
                }
            }
        }
        Ok(())
    }

    fn check_names(&self) -> Check {
        let locked = &self.simulation.locked_dofs;
        if !locked.is_empty() {
            let model = dhm::build_human(&dhm::Morphology {
                height_m: 1.75,
                bmi: 22.0,
                sex: self.population.first_sex(),
            })
            .map_err(|e| ("population.sex".to_string(), e.to_string()))?;
            for (i, name) in locked.iter().enumerate() {
                if !model.dofs.iter().any(|d| &d.name == name) {
                    return fail(
                        &format!("simulation.locked_dofs[{i}]"),
                        format!(
                            "no DoF is named `{name}` (e.g. left_toe_extension; `wsm human` lists them)"
                        ),
                    );
                }
                if locked[..i].contains(name) {
                    return fail(
                        &format!("simulation.locked_dofs[{i}]"),
                        format!("`{name}` is listed twice"),
                    );
                }
            }
        }
        if let Err(e) = mtme::AlgorithmConfig::named(&self.campaign.algorithm) {
            return fail("campaign.algorithm", e.to_string());
        }
        for (i, which) in self.campaign.record.iter().enumerate() {
            if !RECORDABLE.contains(&which.as_str()) {
                return fail(
                    &format!("campaign.record[{i}]"),
                    format!("unknown `{which}`; known: {}", RECORDABLE.join(", ")),
                );
            }
            if self.campaign.record[..i].contains(which) {
                return fail(
                    &format!("campaign.record[{i}]"),
                    format!("`{which}` is listed twice"),
                );
            }
        }
        Ok(())
    }
}

/// One population axis: a count in 1..=1000, finite increasing values, percentiles inside
/// the reference population's published range.
fn check_axis(
    key: &str,
    axis: &Axis,
    reference: Option<&crate::population::ReferencePopulation>,
) -> Check {
    match axis {
        Axis::Range { min, max, count } => {
            check_count(key, *count)?;
            finite(key, &[*min, *max])?;
            if min > max || (*count > 1 && min >= max) {
                return fail(
                    &format!("{key}.max"),
                    format!("max = {max} is not above min = {min}"),
                );
            }
        }
        Axis::Percentiles {
            percentiles: [lo, hi],
            count,
        } => {
            check_count(key, *count)?;
            let Some(r) = reference else {
                return fail(
                    &format!("{key}.percentiles"),
                    "percentiles need a reference population (population.reference = \"nhanes_2021_2023\")",
                );
            };
            let [a, b] = r.percentile_range();
            if !(lo.is_finite() && hi.is_finite() && a <= *lo && hi <= &b) {
                return fail(
                    &format!("{key}.percentiles"),
                    format!(
                        "[{lo}, {hi}] is outside the percentiles {a}–{b} that {} publishes",
                        r.name
                    ),
                );
            }
            if lo > hi || (*count > 1 && lo >= hi) {
                return fail(
                    &format!("{key}.percentiles"),
                    format!("{hi} is not above {lo}"),
                );
            }
        }
        Axis::List(v) => {
            if v.is_empty() {
                return fail(key, "the list is empty");
            }
            finite(key, v)?;
            if v.windows(2).any(|w| w[0] >= w[1]) {
                return fail(
                    key,
                    "values must increase strictly (the map draws them in this order)",
                );
            }
        }
    }
    Ok(())
}

fn check_count(key: &str, count: usize) -> Check {
    if count == 0 || count > 1000 {
        return fail(
            &format!("{key}.count"),
            format!("{count} values: 1 to 1000 are allowed"),
        );
    }
    Ok(())
}
