//! Why a cell is not suitable (issue #29 §2): every cell of a campaign's map that does
//! not meet C_perf carries one [`Label`], from the statics computed at the campaign's
//! start (`reach.json`) and the best behaviour found:
//!
//! * **proven unable**: the statics prove that no behaviour of this worker meets C_perf
//!   (the reach bound against ε_p, [`crate::statics`]); the factor and margin say why;
//! * **unable in motion**: a static posture holds the tool on every hole, the search is
//!   over (its budget spent, or its map settled) and no behaviour found met C_perf: the
//!   behaviour falls, hits the belt or loses accuracy although a posture at rest exists;
//! * **open**: neither, the verdict can still change (no behaviour found yet, reachable at
//!   rest or not, and no proof).
//!
//! A sentence per cell says it in words, e.g. "1.50 m, BMI 16: reachable at rest with the
//! CoM 11 mm inside the support polygon and right ankle inversion at 45 % of capacity; the best
//! behaviour found misses the holes by 52 mm on average (ε_p ≤ 50 mm); open".

use serde::{Deserialize, Serialize};

use crate::results::{MorphologyResult, Status};
use crate::statics::{CellStatics, StaticVerdict};

/// The label of a cell that is not suitable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Label {
    /// No behaviour can meet C_perf (a proof for every motion).
    ProvenUnable,
    /// The verdict can still change.
    Open,
    /// Reachable at rest, the search over, no behaviour met C_perf.
    UnableInMotion,
}

impl Label {
    /// `proven_unable`, `open`, `unable_in_motion`.
    pub fn as_str(self) -> &'static str {
        match self {
            Label::ProvenUnable => "proven_unable",
            Label::Open => "open",
            Label::UnableInMotion => "unable_in_motion",
        }
    }

    /// In words: `proven unable`, `open`, `unable in motion`.
    pub fn words(self) -> &'static str {
        match self {
            Label::ProvenUnable => "proven unable",
            Label::Open => "open",
            Label::UnableInMotion => "unable in motion",
        }
    }
}

/// The label of one cell: `None` for a suitable cell. `search_over`: the campaign has
/// spent its budget or settled.
pub fn label(
    m: &MorphologyResult,
    statics: Option<&CellStatics>,
    search_over: bool,
) -> Option<Label> {
    if m.status == Status::Suitable {
        return None;
    }
    Some(match statics {
        Some(c) if c.proven_in_every_motion() => Label::ProvenUnable,
        Some(c)
            if c.verdict == StaticVerdict::ReachableAtRest
                && search_over
                && m.status != Status::NotEvaluated =>
        {
            Label::UnableInMotion
        }
        _ => Label::Open,
    })
}

/// What the best behaviour found does, in words.
pub fn behaviour_words(m: &MorphologyResult, eps_p: f64, eps_r_deg: f64) -> String {
    match m.status {
        Status::Suitable => "the best behaviour found meets C_perf".into(),
        Status::NotEvaluated => "no behaviour evaluated yet".into(),
        Status::Terminated => format!(
            "every behaviour tried ended early (the best: {})",
            (m.record.termination.as_deref())
                .unwrap_or("terminated")
                .replace('_', " ")
        ),
        Status::Inaccurate if m.record.eps_p.is_some_and(|e| e > eps_p) => format!(
            "the best behaviour found misses the holes by {:.0} mm on average (ε_p ≤ {:.0} mm)",
            m.record.eps_p.unwrap_or(f64::NAN) * 1e3,
            eps_p * 1e3
        ),
        Status::Inaccurate if m.record.eps_r.is_some_and(|e| e > eps_r_deg) => format!(
            "the best behaviour found holds the tool {:.1}° off the hole axis (ε_r ≤ {:.1}°)",
            m.record.eps_r.unwrap_or(f64::NAN),
            eps_r_deg
        ),
        Status::Inaccurate => "the best behaviour found does not meet C_perf".into(),
    }
}

/// `x` with at most `max` decimals and at least `min`, trailing zeros dropped: a grid value
/// as it was given (1.725 m, not 1.73; BMI 20.5, not 20; 1.50 m and BMI 16 as usual).
fn decimals(x: f64, min: usize, max: usize) -> String {
    let mut s = format!("{x:.max$}");
    if max > 0 {
        let keep = s.len() - (max - min);
        while s.len() > keep && s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    s
}

/// The sentence of a cell that is not suitable: morphology, statics, behaviour, label.
pub fn sentence(
    m: &MorphologyResult,
    statics: Option<&CellStatics>,
    label: Label,
    eps_p: f64,
    eps_r_deg: f64,
) -> String {
    let mut parts = vec![format!(
        "{} m, BMI {}",
        decimals(m.height_m, 2, 3),
        decimals(m.bmi, 0, 1)
    )];
    let mut rest = Vec::new();
    if let Some(c) = statics {
        rest.push(c.sentence().trim_start_matches("open: ").to_string());
    }
    if label != Label::ProvenUnable {
        rest.push(behaviour_words(m, eps_p, eps_r_deg));
    }
    rest.push(label.words().to_string());
    parts.push(rest.join("; "));
    parts.join(": ")
}

/// The labels of every cell of `results` with their sentences, in task order (`None`:
/// suitable). The cells are matched to the static map by morphology.
pub fn cell_labels(
    results: &crate::results::CampaignResults,
    statics: Option<&crate::statics::StaticMap>,
    search_over: bool,
    eps_p: f64,
    eps_r_deg: f64,
) -> Vec<Option<(Label, String)>> {
    results
        .morphologies
        .iter()
        .map(|m| {
            let c = statics.and_then(|s| s.cell(m.height_m, m.bmi, m.sex));
            let l = label(m, c, search_over)?;
            Some((l, sentence(m, c, l, eps_p, eps_r_deg)))
        })
        .collect()
}

/// The report's section "Why not suitable": counts per label and one sentence per cell
/// that is not suitable (empty when every cell is suitable).
pub fn section_html(
    results: &crate::results::CampaignResults,
    statics: Option<&crate::statics::StaticMap>,
    search_over: bool,
    eps_p: f64,
    eps_r_deg: f64,
) -> String {
    let labels = cell_labels(results, statics, search_over, eps_p, eps_r_deg);
    let rows: Vec<&(Label, String)> = labels.iter().flatten().collect();
    if rows.is_empty() {
        return String::new();
    }
    let count = |l: Label| rows.iter().filter(|r| r.0 == l).count();
    let esc = |s: &str| {
        s.replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;")
    };
    let mut h = String::from("<h2>Why not suitable</h2>\n<p>");
    h.push_str(&format!(
        "{} cells are not suitable: {} proven unable (no behaviour can meet C_perf), {} \
         unable in motion (a posture at rest exists, the search is over), {} open (the \
         verdict can still change).",
        rows.len(),
        count(Label::ProvenUnable),
        count(Label::UnableInMotion),
        count(Label::Open)
    ));
    if statics.is_none() {
        h.push_str(" This run has no static map (reach.json): every such cell is open.");
    }
    h.push_str("</p>\n<ul>\n");
    for (_, s) in rows {
        h.push_str(&format!("<li>{}</li>\n", esc(s)));
    }
    h.push_str("</ul>\n");
    h
}

/// Sets the label and sentence of every cell of `results` ([`cell_labels`]) with the
/// thresholds of `scenario`.
pub fn apply(
    results: &mut crate::results::CampaignResults,
    statics: Option<&crate::statics::StaticMap>,
    search_over: bool,
    scenario: &crate::scenario::Scenario,
) {
    let t = &scenario.thresholds;
    let labels = cell_labels(results, statics, search_over, t.eps_p, t.eps_r_deg);
    for (m, l) in results.morphologies.iter_mut().zip(labels) {
        (m.label, m.why) = match l {
            Some((l, s)) => (Some(l), Some(s)),
            None => (None, None),
        };
        if m.label == Some(Label::ProvenUnable) {
            m.settled_at = Some(0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(status: Status, eps_p: f64) -> MorphologyResult {
        MorphologyResult {
            height_m: 1.5,
            bmi: 16.0,
            sex: dhm::Sex::Male,
            weight: None,
            status,
            f_suit: 1.0,
            record: crate::results::EvaluationRecord {
                eps_p: eps_p.is_finite().then_some(eps_p),
                eps_r: Some(1.0),
                ..Default::default()
            },
            parameters: vec![0.0; 10],
            found_at: 1,
            label: None,
            why: None,
            settled_at: None,
        }
    }

    fn statics(verdict: StaticVerdict, in_motion: bool) -> CellStatics {
        CellStatics {
            height_m: 1.5,
            bmi: 16.0,
            sex: dhm::Sex::Male,
            verdict,
            factor: (verdict == StaticVerdict::ProvenUnable)
                .then_some(crate::statics::Factor::Reach),
            margin: (verdict == StaticVerdict::ProvenUnable).then_some(0.3),
            proven_in_motion: in_motion,
            bounds: Vec::new(),
            balance: Vec::new(),
            posture: None,
        }
    }

    #[test]
    fn every_unsuitable_cell_gets_one_label() {
        let inaccurate = result(Status::Inaccurate, 0.083);
        let suitable = result(Status::Suitable, 0.03);
        let at_rest = statics(StaticVerdict::ReachableAtRest, false);
        let proven = statics(StaticVerdict::ProvenUnable, true);
        let at_rest_only = statics(StaticVerdict::ProvenUnable, false);
        assert_eq!(label(&suitable, Some(&proven), true), None);
        assert_eq!(
            label(&inaccurate, Some(&proven), false),
            Some(Label::ProvenUnable)
        );
        // A proof at rest only (balance) does not exclude a motion: open.
        assert_eq!(
            label(&inaccurate, Some(&at_rest_only), true),
            Some(Label::Open)
        );
        assert_eq!(label(&inaccurate, Some(&at_rest), false), Some(Label::Open));
        assert_eq!(
            label(&inaccurate, Some(&at_rest), true),
            Some(Label::UnableInMotion)
        );
        let never = result(Status::NotEvaluated, f64::NAN);
        assert_eq!(label(&never, Some(&at_rest), true), Some(Label::Open));
        assert_eq!(label(&inaccurate, None, true), Some(Label::Open));
        let s = sentence(&inaccurate, Some(&at_rest), Label::Open, 0.05, 5.0);
        assert!(s.starts_with("1.50 m, BMI 16: reachable at rest"), "{s}");
        let mut other = inaccurate.clone();
        (other.height_m, other.bmi) = (1.725, 20.5);
        let s = sentence(&other, Some(&at_rest), Label::Open, 0.05, 5.0);
        assert!(s.starts_with("1.725 m, BMI 20.5: "), "{s}");
        assert!(
            s.contains("misses the holes by 83 mm on average (ε_p ≤ 50 mm)"),
            "{s}"
        );
        assert!(s.ends_with("; open"), "{s}");
        let s = sentence(&inaccurate, Some(&proven), Label::ProvenUnable, 0.05, 5.0);
        assert!(
            s.contains("proven unable (reach)") && s.ends_with("; proven unable"),
            "{s}"
        );
    }
}
