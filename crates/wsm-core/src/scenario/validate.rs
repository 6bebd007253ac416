//! Semantic checks of a parsed scenario, each naming the offending key.

use super::Scenario;

type Check = Result<(), (String, String)>;

fn fail(key: &str, msg: impl Into<String>) -> Check {
    Err((key.to_string(), msg.into()))
}

fn positive(key: &str, v: f64) -> Check {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        fail(key, format!("must be a positive number, got {v}"))
    }
}

fn non_negative(key: &str, v: f64) -> Check {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        fail(key, format!("must be ≥ 0, got {v}"))
    }
}

fn finite(key: &str, v: &[f64]) -> Check {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        fail(key, "must be finite")
    }
}

/// Longest reach considered physically possible from the stance area: the tallest
/// population member's arm span plus trunk lean, generous (used to reject holes and tool
/// holders out of any reach) [m, from the nearest point of the stance area].
const MAX_REACH_FRACTION_OF_HEIGHT: f64 = 1.0;

impl Scenario {
    /// All semantic checks; `Err((dotted key, message))` on the first failure.
    pub fn validate(&self) -> Result<(), (String, String)> {
        let c = &self.conveyor;
        finite("conveyor.front_x", &[c.front_x, c.center_y])?;
        positive("conveyor.depth", c.depth)?;
        positive("conveyor.height", c.height)?;
        positive("conveyor.length", c.length)?;
        positive("panel.thickness", self.panel.thickness)?;
        positive("panel.width", self.panel.width)?;
        if self.panel.top.is_nan() || self.panel.top <= c.height {
            return fail(
                "panel.top",
                format!("must be above the belt top ({} m)", c.height),
            );
        }
        if self.holes.is_empty() {
            return fail("holes", "at least one hole is needed");
        }
        let heights = self.population.heights.values();
        let bmis = self.population.bmis.values();
        if heights.is_empty() {
            return fail("population.heights", "the morphology grid has zero heights");
        }
        if bmis.is_empty() {
            return fail("population.bmis", "the morphology grid has zero BMIs");
        }
        for h in &heights {
            dhm::Morphology {
                height_m: *h,
                bmi: 22.0,
                sex: self.population.sex,
            }
            .validate()
            .or_else(|e| fail("population.heights", e.to_string()))?;
        }
        for b in &bmis {
            dhm::Morphology {
                height_m: 1.75,
                bmi: *b,
                sex: self.population.sex,
            }
            .validate()
            .or_else(|e| fail("population.bmis", e.to_string()))?;
        }
        let tallest = heights.iter().cloned().fold(f64::MIN, f64::max);
        let stance = self.stance.origin;
        let s = &self.search;
        let reach_from_stance = |p: [f64; 3]| {
            // Distance from the nearest point of the feet-midpoint box to the target, in xy.
            let cx = p[0].clamp(stance[0] + s.feet_x_root[0], stance[0] + s.feet_x_root[1]);
            let cy = p[1].clamp(stance[1] + s.feet_y_root[0], stance[1] + s.feet_y_root[1]);
            ((p[0] - cx).powi(2) + (p[1] - cy).powi(2)).sqrt()
        };
        let max_reach = MAX_REACH_FRACTION_OF_HEIGHT * tallest;
        for (i, h) in self.holes.iter().enumerate() {
            let key = format!("holes[{i}].position");
            finite(&key, &h.position)?;
            let n = h.normal;
            let norm = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            if !(norm.is_finite() && (norm - 1.0).abs() < 1e-6) {
                return fail(
                    &format!("holes[{i}].normal"),
                    format!("must be a unit vector, has norm {norm}"),
                );
            }
            if h.position[2] < 0.0
                || h.position[2] > 1.3 * tallest
                || reach_from_stance(h.position) > max_reach
            {
                return fail(
                    &key,
                    format!("hole `{}` is out of any worker's reach", h.name),
                );
            }
        }
        let t = &self.tool;
        positive("tool.mass", t.mass)?;
        positive("tool.radius", t.radius)?;
        finite("tool.tip_offset", &t.tip_offset)?;
        finite("tool.com_offset", &t.com_offset)?;
        finite("tool.holder_position", &t.holder_position)?;
        let tip = t.tip_offset;
        if (tip[0] * tip[0] + tip[1] * tip[1] + tip[2] * tip[2]).sqrt() < 1e-3 {
            return fail("tool.tip_offset", "the tip must be away from the handle");
        }
        if reach_from_stance(t.holder_position) > max_reach || t.holder_position[2] < 0.0 {
            return fail(
                "tool.holder_position",
                "the tool holder is out of any worker's reach",
            );
        }
        let tl = &self.timeline;
        for (k, v) in [
            ("timeline.reach", tl.reach),
            ("timeline.approach", tl.approach),
            ("timeline.insert", tl.insert),
            ("timeline.hold", tl.hold),
            ("timeline.transfer", tl.transfer),
        ] {
            positive(k, v)?;
        }
        non_negative("timeline.settle", tl.settle)?;
        non_negative("timeline.grasp", tl.grasp)?;
        non_negative("timeline.approach_distance", tl.approach_distance)?;
        let th = &self.thresholds;
        positive("thresholds.eps_p", th.eps_p)?;
        positive("thresholds.eps_r_deg", th.eps_r_deg)?;
        positive("thresholds.p1", th.p1)?;
        positive("thresholds.p2", th.p2)?;
        positive("thresholds.grasp_tolerance", th.grasp_tolerance)?;
        positive("thresholds.fall_pelvis_drop", th.fall_pelvis_drop)?;
        positive("thresholds.foot_tilt_deg", th.foot_tilt_deg)?;
        positive("thresholds.foot_lift", th.foot_lift)?;
        for (name, r) in wbc::params::OPTIMISED_NAMES
            .iter()
            .zip(self.search.ranges())
        {
            if !(r[0].is_finite() && r[1].is_finite() && r[0] < r[1]) {
                return fail(
                    &format!("search.{name}"),
                    format!("must be [low, high] with low < high, got {r:?}"),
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
        self.simulation
            .physics
            .validate()
            .or_else(|e| fail("simulation.physics", e))?;
        if self.simulation.physics.dt > 0.02 {
            return fail(
                "simulation.physics.dt",
                "time steps above 20 ms are not accurate for this model",
            );
        }
        non_negative("simulation.contact_settle", self.simulation.contact_settle)?;
        if self.simulation.record_every == 0 {
            return fail("simulation.record_every", "must be ≥ 1");
        }
        if let Err(e) = mtme::AlgorithmConfig::named(&self.campaign.algorithm) {
            return fail("campaign.algorithm", e.to_string());
        }
        Ok(())
    }
}

/// 1-based line of a dotted key (`conveyor.depth`, `holes[1].position`) in TOML text, or
/// the line of its table when the key itself is absent (a default), 0 when neither is found.
pub fn line_of_key(text: &str, key: &str) -> usize {
    let (table, leaf) = match key.rsplit_once('.') {
        Some((t, l)) => (t.to_string(), l.to_string()),
        None => (String::new(), key.to_string()),
    };
    // `holes[1]` → the second `[[holes]]` header.
    let (table_name, index) = match table.split_once('[') {
        Some((name, rest)) => (
            name.to_string(),
            rest.trim_end_matches(']').parse::<usize>().ok(),
        ),
        None => (table.clone(), None),
    };
    let mut seen = 0usize;
    let mut in_target = table.is_empty();
    let mut table_line = 0;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if let Some(h) = line.strip_prefix("[[").and_then(|l| l.split(']').next()) {
            if h.trim() == table_name {
                in_target = index.is_none_or(|k| k == seen);
                seen += 1;
                if in_target {
                    table_line = i + 1;
                }
            } else {
                in_target = false;
            }
            continue;
        }
        if let Some(h) = line.strip_prefix('[').and_then(|l| l.split(']').next()) {
            in_target = h.trim() == table_name && index.is_none();
            if in_target {
                table_line = i + 1;
            }
            continue;
        }
        if in_target
            && let Some((k, _)) = line.split_once('=')
            && k.trim() == leaf
        {
            return i + 1;
        }
        if table.is_empty() && line.starts_with(&format!("[{leaf}")) {
            return i + 1;
        }
    }
    table_line
}
