//! The workforce: reference populations, percentile grids, the share of the workforce each
//! morphology stands for, and the share who can do the job.

use wsm_core::population::{
    Marginal, ReferencePopulation, Share, cell_edges, grid_weights, normal,
};
use wsm_core::results::{MorphologyResult, Status};
use wsm_core::scenario::Scenario;

fn nhanes() -> &'static ReferencePopulation {
    ReferencePopulation::built_in("nhanes_2021_2023").unwrap()
}

/// Scenario B with the population replaced.
fn scenario_b(population: &str) -> Scenario {
    let text = std::fs::read_to_string("assets/scenario_b.toml").unwrap();
    let start = text.find("[population]").unwrap();
    let end = start + text[start..].find("\n\n").unwrap();
    let text = format!("{}{}{}", &text[..start], population, &text[end..]);
    Scenario::from_toml_str(&text, "test").unwrap()
}

const WORKFORCE: &str = "[population]
sex = \"both\"
reference = \"nhanes_2021_2023\"
female_share = 0.4
heights = { percentiles = [5, 95], count = 4 }
bmis = { percentiles = [5, 95], count = 3 }";

/// Standard bivariate normal density.
fn density(x: f64, y: f64, rho: f64) -> f64 {
    let d = 1.0 - rho * rho;
    (-(x * x - 2.0 * rho * x * y + y * y) / (2.0 * d)).exp()
        / (2.0 * std::f64::consts::PI * d.sqrt())
}

/// ∫∫ of the density over a finite rectangle by tensor Gauss–Legendre (independent of the
/// one-dimensional integral `normal::rectangle` uses).
fn integrate(z1: (f64, f64), z2: (f64, f64), rho: f64) -> f64 {
    let g = normal::gauss_legendre(48);
    let (h1, m1) = (0.5 * (z1.1 - z1.0), 0.5 * (z1.1 + z1.0));
    let (h2, m2) = (0.5 * (z2.1 - z2.0), 0.5 * (z2.1 + z2.0));
    let mut s = 0.0;
    for &(a, wa) in &g {
        for &(b, wb) in &g {
            s += wa * wb * density(m1 + h1 * a, m2 + h2 * b, rho);
        }
    }
    s * h1 * h2
}

#[test]
fn the_shipped_population_is_consistent_and_its_marginals_give_the_published_numbers() {
    let r = nhanes();
    r.check().unwrap();
    assert!(r.source.contains("doi:10.15620/cdc/174595"));
    for sex in [wsm_core::dhm::Sex::Male, wsm_core::dhm::Sex::Female] {
        let d = r.sex(sex);
        let (st, bmi) = (r.stature(sex), r.bmi(sex));
        // Every published percentile is reproduced exactly.
        for (k, &p) in r.percentiles.iter().enumerate() {
            assert!((st.percentile(p) - d.stature_cm[k] / 100.0).abs() < 1e-12);
            assert!((bmi.percentile(p) - d.bmi[k]).abs() < 1e-12);
            assert!((bmi.cdf(d.bmi[k]) - p / 100.0).abs() < 1e-12);
        }
        // The means (not used to build the marginals) come out close to the published
        // ones: stature within 3 mm, BMI within 0.5.
        let (ms, mb) = (st.mean(), bmi.mean());
        assert!(
            (100.0 * ms - d.stature_mean_cm).abs() < 0.3,
            "{sex:?}: {ms}"
        );
        assert!(
            (mb - d.bmi_mean).abs() < 0.5,
            "{sex:?}: {mb} vs {}",
            d.bmi_mean
        );
    }
}

#[test]
fn score_and_value_are_inverse_and_the_tails_are_linear() {
    let m = Marginal::new(&[5.0, 50.0, 95.0], [20.0, 28.0, 42.0]);
    for z in [-4.0, -1.7, -0.3, 0.0, 0.9, 1.7, 5.0] {
        assert!((m.score(m.value(z)) - z).abs() < 1e-12);
    }
    // Beyond P95 the slope of the upper segment carries on.
    let z95 = normal::quantile(0.95);
    let slope = (42.0 - 28.0) / z95;
    assert!((m.value(z95 + 1.0) - (42.0 + slope)).abs() < 1e-12);
    assert_eq!(m.score(f64::INFINITY), f64::INFINITY);
}

#[test]
fn bivariate_normal_rectangles_match_a_two_dimensional_quadrature_and_the_closed_forms() {
    for rho in [-0.6, -0.11, 0.0, 0.3, 0.85] {
        for (z1, z2) in [
            ((-1.0, 0.5), (-0.2, 1.3)),
            ((0.3, 2.0), (-2.5, -0.4)),
            ((-3.0, -1.5), (1.0, 3.5)),
        ] {
            let got = normal::rectangle(z1, z2, rho);
            let want = integrate(z1, z2, rho);
            assert!((got - want).abs() < 1e-12, "rho {rho}: {got} vs {want}");
        }
    }
    // ρ = 0: the product of the one-dimensional masses.
    let p = |a: f64, b: f64| normal::cdf(b) - normal::cdf(a);
    let got = normal::rectangle((-0.4, 1.1), (0.2, f64::INFINITY), 0.0);
    assert!((got - p(-0.4, 1.1) * p(0.2, f64::INFINITY)).abs() < 1e-15);
    // Φ₂(0, 0; ρ) = 1/4 + asin(ρ)/(2π).
    for rho in [-0.8, -0.3, 0.2, 0.7] {
        let want = 0.25 + f64::asin(rho) / (2.0 * std::f64::consts::PI);
        assert!((normal::bivariate_cdf(0.0, 0.0, rho) - want).abs() < 1e-14);
    }
    // Unbounded in one direction: the marginal.
    let m = normal::rectangle((f64::NEG_INFINITY, f64::INFINITY), (-0.5, 0.7), -0.11);
    assert!((m - p(-0.5, 0.7)).abs() < 1e-14);
}

#[test]
fn grid_weights_sum_to_one_and_each_is_the_mass_of_its_cell() {
    let r = nhanes();
    let sex = wsm_core::dhm::Sex::Female;
    let heights = [1.50, 1.56, 1.62, 1.68, 1.74];
    let bmis = [18.0, 24.0, 30.0, 36.0];
    let w = grid_weights(r, sex, &heights, &bmis);
    assert_eq!(w.len(), 20);
    assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    let (st, bm) = (r.stature(sex), r.bmi(sex));
    let rho = r.sex(sex).correlation;
    let (hc, bc) = (cell_edges(&heights), cell_edges(&bmis));
    for (i, &(h0, h1)) in hc.iter().enumerate() {
        // Each row holds the stature marginal's mass of its interval.
        let row: f64 = w[i * 4..(i + 1) * 4].iter().sum();
        assert!((row - (st.cdf(h1) - st.cdf(h0))).abs() < 1e-12);
        for (j, &(b0, b1)) in bc.iter().enumerate() {
            if [h0, h1, b0, b1].iter().all(|x| x.is_finite()) {
                // The copula's mass of the cell by an independent quadrature, in normal
                // scores (the marginals are monotone maps of the axes).
                let want = integrate(
                    (st.score(h0), st.score(h1)),
                    (bm.score(b0), bm.score(b1)),
                    rho,
                );
                assert!((w[i * 4 + j] - want).abs() < 1e-12, "{i},{j}");
            }
        }
    }
}

#[test]
fn a_workforce_of_both_sexes_spans_the_percentiles_of_each_and_its_weights_sum_to_one() {
    let s = scenario_b(WORKFORCE);
    let m = s.morphologies();
    assert_eq!(m.len(), 2 * 12);
    assert!(m[..12].iter().all(|x| x.sex == wsm_core::dhm::Sex::Male));
    assert!(m[12..].iter().all(|x| x.sex == wsm_core::dhm::Sex::Female));
    // Men from P5 to P95 of stature (162.2 → 187.2 cm), women 149.6 → 172.5 cm.
    assert!((m[0].height_m - 1.622).abs() < 1e-12 && (m[11].height_m - 1.872).abs() < 1e-12);
    assert!((m[12].height_m - 1.496).abs() < 1e-12 && (m[23].height_m - 1.725).abs() < 1e-12);
    assert!((m[0].bmi - 20.9).abs() < 1e-12 && (m[2].bmi - 42.1).abs() < 1e-12);
    let w = s.population.weights().unwrap();
    assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    assert!((w[..12].iter().sum::<f64>() - 0.6).abs() < 1e-12);
    assert!((w[12..].iter().sum::<f64>() - 0.4).abs() < 1e-12);
    // The grid spans P5–P95 and the outer cells reach out to everyone beyond: the corner
    // cells hold more than the central ones' row share.
    assert!(w.iter().all(|&x| x > 0.0));
}

fn result(sex: wsm_core::dhm::Sex, weight: f64, status: Status) -> MorphologyResult {
    MorphologyResult {
        height_m: 1.7,
        bmi: 25.0,
        sex,
        weight: Some(weight),
        status,
        f_suit: 0.0,
        record: wsm_core::results::EvaluationRecord::default(),
        parameters: vec![],
        found_at: 1,
        label: None,
        why: None,
        settled_at: None,
    }
}

#[test]
fn the_share_who_can_do_the_job_is_exact_on_a_hand_made_archive() {
    use wsm_core::dhm::Sex::{Female, Male};
    let ms = [
        result(Male, 0.125, Status::Suitable),
        result(Male, 0.25, Status::Inaccurate),
        result(Male, 0.125, Status::Suitable),
        result(Female, 0.375, Status::Terminated),
        result(Female, 0.125, Status::Suitable),
    ];
    let share = Share::of(
        ms.iter()
            .map(|m| (m.sex, m.weight.unwrap(), m.status == Status::Suitable)),
    );
    assert_eq!(share.overall, 0.375);
    assert_eq!(share.by_sex, vec![(Male, 0.5, 0.5), (Female, 0.25, 0.5)]);
}

#[test]
fn campaign_results_carry_the_weights_the_grids_and_the_share() {
    let s = scenario_b(WORKFORCE);
    let ev = wsm_core::campaign::ActivityEvaluator::new(s.clone());
    // An archive with one hand-inserted suitable elite per sex: the share is their weight.
    let mut archive = mtme::Archive::new(24);
    let weights = s.population.weights().unwrap();
    for task in [5, 17] {
        let e = mtme::Evaluation::new(0.1, true, wsm_core::results::EvaluationRecord::default());
        archive.insert(task, &[0.5; 10], e, 1);
    }
    let r = wsm_core::campaign::results_of(&ev, "mtme", &archive, &[]);
    assert_eq!(r.grids.len(), 2);
    let w = r.workforce.as_ref().unwrap();
    assert!((w.share.overall - (weights[5] + weights[17])).abs() < 1e-15);
    assert_eq!(r.share().unwrap(), w.share);
    assert!((w.share.by_sex[0].1 - weights[5] / 0.6).abs() < 1e-12);
    let panels = r.panels();
    assert_eq!(panels.len(), 2);
    assert_eq!(panels[1].1.morphologies.len(), 12);
    assert_eq!(panels[1].0, Some(wsm_core::dhm::Sex::Female));
    // The map has one panel per sex and mentions the share.
    let img = wsm_core::outputs::render_suitability_map(&r).unwrap();
    assert_eq!((img.width, img.height), (2000, 800));
    let reba = wsm_core::outputs::render_reba_map(&r).unwrap();
    assert_eq!((reba.width, reba.height), (2000, 800));
    let (_, sub) = wsm_core::outputs::map_caption(&panels[0].1, panels[0].0);
    assert!(sub.contains("of men can do it"), "{sub}");
}

#[test]
fn compare_says_how_many_points_of_the_workforce_can_do_the_job_on_b() {
    let s = scenario_b(WORKFORCE);
    let ev = wsm_core::campaign::ActivityEvaluator::new(s.clone());
    let weights = s.population.weights().unwrap();
    let archive_of = |suitable: &[usize]| {
        let mut a = mtme::Archive::new(24);
        for task in 0..24 {
            let ok = suitable.contains(&task);
            let e = mtme::Evaluation::new(
                if ok { 0.1 } else { 0.9 },
                ok,
                wsm_core::results::EvaluationRecord::default(),
            );
            a.insert(task, &[0.5; 10], e, 1);
        }
        wsm_core::campaign::results_of(&ev, "mtme", &a, &[])
    };
    let a = archive_of(&[1, 13]);
    let b = archive_of(&[1, 2, 13, 14, 20]);
    let text = wsm_core::outputs::compare_summary(&a, &b).unwrap();
    let points = 100.0 * (weights[2] + weights[14] + weights[20]);
    assert!(
        text.contains(&format!("+{points:.1} points of the workforce on B")),
        "{text}"
    );
    assert!(
        text.contains("— women —") && text.contains("— men —"),
        "{text}"
    );
    // One flip among the men (task 2) and two among the women (14, 20).
    assert!(
        text.contains("M_p− → M_p+: 1") && text.contains("M_p− → M_p+: 2"),
        "{text}"
    );
}
