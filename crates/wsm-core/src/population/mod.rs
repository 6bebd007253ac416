//! The workforce a map stands for: reference populations (stature × BMI per sex, as data
//! with their source), the grid of a sex spanned by their percentiles, the share of the
//! workforce each grid cell stands for, and the share who can do the job.
//!
//! A reference population gives, per sex, published percentiles of stature and BMI. Each
//! marginal is read as the piecewise-linear function through (Φ⁻¹(percentile), value),
//! extended linearly beyond the outer percentiles with the slope of the outer segment: it
//! reproduces every published percentile exactly and is a normal distribution between two
//! of them (the distribution of a normal variable when the percentiles lie on a line).
//! Stature and BMI are joined by a Gaussian copula: their normal scores are standard
//! bivariate normal with the population's correlation.
//!
//! The weight of a morphology is the probability of its cell: the cell of a grid value
//! spans from the midpoint with the previous value to the midpoint with the next one, the
//! outer cells extend to ±∞ (every worker is counted, by the morphology nearest them), and
//! the weight is the copula's mass of the cell ([`normal::rectangle`]) times the share of
//! the sex in the workforce. The weights of a population sum to 1.

pub mod normal;

use std::sync::OnceLock;

use serde::Deserialize;

/// One sex of a reference population: published percentiles of stature and BMI.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SexData {
    /// Number of people examined (stature).
    pub examined: u64,
    /// Stature at each of the population's percentiles [cm].
    pub stature_cm: Vec<f64>,
    /// Published mean stature [cm] (a check of the marginal, not used by it).
    pub stature_mean_cm: f64,
    /// BMI at each of the population's percentiles [kg/m²].
    pub bmi: Vec<f64>,
    /// Published mean BMI (a check of the marginal, not used by it).
    pub bmi_mean: f64,
    /// Correlation of the normal scores of stature and BMI (the Gaussian copula).
    pub correlation: f64,
}

/// A reference population (`assets/populations/<name>.toml`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferencePopulation {
    /// Short name (`nhanes_2021_2023`), as scenario files name it.
    pub name: String,
    /// Who the population is.
    pub title: String,
    /// Where the percentiles come from.
    pub source: String,
    /// Where the correlation comes from.
    pub correlation_source: String,
    /// The percentiles (0–100, increasing) at which the values are given.
    pub percentiles: Vec<f64>,
    /// Men.
    pub male: SexData,
    /// Women.
    pub female: SexData,
}

/// The reference populations shipped with wsm, by name.
pub const BUILT_IN: [&str; 1] = ["nhanes_2021_2023"];

impl ReferencePopulation {
    /// A shipped reference population by name ([`BUILT_IN`]).
    pub fn built_in(name: &str) -> Option<&'static ReferencePopulation> {
        static NHANES: OnceLock<ReferencePopulation> = OnceLock::new();
        match name {
            "nhanes_2021_2023" => Some(NHANES.get_or_init(|| {
                let text = crate::assets::population(name).expect("a shipped population");
                let p: ReferencePopulation =
                    toml::from_str(text).expect("the shipped population parses (tests)");
                p.check()
                    .expect("the shipped population is consistent (tests)");
                p
            })),
            _ => None,
        }
    }

    /// The data of one sex.
    pub fn sex(&self, sex: dhm::Sex) -> &SexData {
        match sex {
            dhm::Sex::Male => &self.male,
            dhm::Sex::Female => &self.female,
        }
    }

    /// Checks that the percentiles lie in (0, 100) and increase, that every value list
    /// has one value per percentile and increases, and that the correlations are within
    /// ±[`normal::MAX_CORRELATION`].
    pub fn check(&self) -> Result<(), String> {
        let p = &self.percentiles;
        if p.len() < 2 || p.iter().any(|&x| !(x > 0.0 && x < 100.0)) {
            return Err("percentiles: at least two, each strictly between 0 and 100".into());
        }
        if p.windows(2).any(|w| w[0] >= w[1]) {
            return Err("percentiles must increase strictly".into());
        }
        for (sex, d) in [("male", &self.male), ("female", &self.female)] {
            for (key, v) in [("stature_cm", &d.stature_cm), ("bmi", &d.bmi)] {
                if v.len() != p.len() {
                    return Err(format!(
                        "{sex}.{key}: {} values for {} percentiles",
                        v.len(),
                        p.len()
                    ));
                }
                if v.iter().any(|x| !x.is_finite() || *x <= 0.0)
                    || v.windows(2).any(|w| w[0] >= w[1])
                {
                    return Err(format!("{sex}.{key}: values must be positive and increase"));
                }
            }
            if d.correlation.is_nan() || d.correlation.abs() > normal::MAX_CORRELATION {
                return Err(format!(
                    "{sex}.correlation: {} is outside ±{}",
                    d.correlation,
                    normal::MAX_CORRELATION
                ));
            }
        }
        Ok(())
    }

    /// The stature marginal of a sex [m].
    pub fn stature(&self, sex: dhm::Sex) -> Marginal {
        let d = self.sex(sex);
        Marginal::new(&self.percentiles, d.stature_cm.iter().map(|c| c / 100.0))
    }

    /// The BMI marginal of a sex [kg/m²].
    pub fn bmi(&self, sex: dhm::Sex) -> Marginal {
        let d = self.sex(sex);
        Marginal::new(&self.percentiles, d.bmi.iter().copied())
    }

    /// The smallest and largest percentile given (the range a grid may span).
    pub fn percentile_range(&self) -> [f64; 2] {
        [
            self.percentiles[0],
            *self.percentiles.last().expect("checked"),
        ]
    }
}

/// A marginal distribution: the piecewise-linear map between normal score z and value x
/// through the published percentiles, extended linearly beyond the outer ones.
#[derive(Debug, Clone, PartialEq)]
pub struct Marginal {
    /// (z, x) knots, increasing in both.
    knots: Vec<(f64, f64)>,
}

impl Marginal {
    /// The marginal through `values` at `percentiles` (0–100, increasing).
    pub fn new(percentiles: &[f64], values: impl IntoIterator<Item = f64>) -> Marginal {
        Marginal {
            knots: percentiles
                .iter()
                .map(|p| normal::quantile(p / 100.0))
                .zip(values)
                .collect(),
        }
    }

    fn segment(&self, i: usize) -> ((f64, f64), (f64, f64)) {
        (self.knots[i], self.knots[i + 1])
    }

    /// The value at normal score `z`.
    pub fn value(&self, z: f64) -> f64 {
        let n = self.knots.len();
        let i = self.knots[1..n - 1].iter().take_while(|k| k.0 < z).count();
        let ((z0, x0), (z1, x1)) = self.segment(i);
        x0 + (x1 - x0) * (z - z0) / (z1 - z0)
    }

    /// The normal score of value `x` (±∞ for ±∞).
    pub fn score(&self, x: f64) -> f64 {
        if x.is_infinite() {
            return x;
        }
        let n = self.knots.len();
        let i = self.knots[1..n - 1].iter().take_while(|k| k.1 < x).count();
        let ((z0, x0), (z1, x1)) = self.segment(i);
        z0 + (z1 - z0) * (x - x0) / (x1 - x0)
    }

    /// The value at percentile `p` (0–100).
    pub fn percentile(&self, p: f64) -> f64 {
        self.value(normal::quantile(p / 100.0))
    }

    /// The cumulative probability of `x`.
    pub fn cdf(&self, x: f64) -> f64 {
        normal::cdf(self.score(x))
    }

    /// The mean, by quadrature over z (a check against the published mean).
    pub fn mean(&self) -> f64 {
        let nodes = normal::gauss_legendre(64);
        // z in [−8, 8] holds all but ~1e-15 of the mass.
        nodes
            .iter()
            .map(|&(t, w)| {
                let z = 8.0 * t;
                w * 8.0 * self.value(z) * (-0.5 * z * z).exp()
            })
            .sum::<f64>()
            / (2.0 * std::f64::consts::PI).sqrt()
    }
}

/// The cell edges of grid `values` (increasing): midpoints between neighbours, ±∞ outside.
pub fn cell_edges(values: &[f64]) -> Vec<(f64, f64)> {
    let n = values.len();
    (0..n)
        .map(|i| {
            let lo = if i == 0 {
                f64::NEG_INFINITY
            } else {
                0.5 * (values[i - 1] + values[i])
            };
            let hi = if i + 1 == n {
                f64::INFINITY
            } else {
                0.5 * (values[i] + values[i + 1])
            };
            (lo, hi)
        })
        .collect()
}

/// The probability of each cell of the grid `heights` × `bmis` (heights outer, BMIs inner)
/// for one sex of `reference`; they sum to 1.
pub fn grid_weights(
    reference: &ReferencePopulation,
    sex: dhm::Sex,
    heights: &[f64],
    bmis: &[f64],
) -> Vec<f64> {
    let (stature, bmi) = (reference.stature(sex), reference.bmi(sex));
    let rho = reference.sex(sex).correlation;
    let score = |m: &Marginal, (lo, hi): (f64, f64)| (m.score(lo), m.score(hi));
    let bmi_cells: Vec<(f64, f64)> = cell_edges(bmis)
        .into_iter()
        .map(|c| score(&bmi, c))
        .collect();
    let mut out = Vec::with_capacity(heights.len() * bmis.len());
    for h in cell_edges(heights) {
        let zh = score(&stature, h);
        out.extend(bmi_cells.iter().map(|&zb| normal::rectangle(zh, zb, rho)));
    }
    out
}

/// The share of a population that can do the job, from each morphology's weight and
/// whether it is suitable (in M_p+).
#[derive(Debug, Clone, PartialEq, serde::Serialize, Deserialize)]
pub struct Share {
    /// Share of the whole workforce in M_p+ (0–1).
    pub overall: f64,
    /// Per sex present: (sex, share of that sex in M_p+, share of that sex in the
    /// workforce).
    pub by_sex: Vec<(dhm::Sex, f64, f64)>,
}

impl Share {
    /// The share from per-morphology `(sex, weight, suitable)`; weights are shares of the
    /// whole workforce (they sum to 1 over all sexes).
    pub fn of(morphologies: impl IntoIterator<Item = (dhm::Sex, f64, bool)>) -> Share {
        let mut overall = 0.0;
        let mut by_sex: Vec<(dhm::Sex, f64, f64)> = Vec::new();
        for (sex, w, ok) in morphologies {
            let i = match by_sex.iter().position(|s| s.0 == sex) {
                Some(i) => i,
                None => {
                    by_sex.push((sex, 0.0, 0.0));
                    by_sex.len() - 1
                }
            };
            by_sex[i].2 += w;
            if ok {
                by_sex[i].1 += w;
                overall += w;
            }
        }
        for s in &mut by_sex {
            s.1 = if s.2 > 0.0 { s.1 / s.2 } else { 0.0 };
        }
        Share { overall, by_sex }
    }
}
