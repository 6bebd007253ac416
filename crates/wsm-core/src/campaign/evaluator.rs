//! The activity as an optimisation problem for crates/mtme: a task is a morphology of the
//! scenario's population grid, a genome the ten normalised controller parameters, the
//! cost f_suit and the feasibility C_perf.

use crate::activity::evaluate::{EvalOptions, evaluate, params_from_genome};
use crate::results::EvaluationRecord;
use crate::scenario::Scenario;
use mtme::{Evaluation, Evaluator};

/// The screw-driving activity of a scenario over its population grid.
pub struct ActivityEvaluator {
    scenario: Scenario,
    morphologies: Vec<dhm::Morphology>,
    bounds: ([f64; 2], [f64; 2]),
}

impl ActivityEvaluator {
    /// The evaluator of `scenario`; tasks are `scenario.morphologies()` in order (heights
    /// outer, BMIs inner).
    pub fn new(scenario: Scenario) -> Self {
        let morphologies = scenario.morphologies();
        let span = |v: Vec<f64>| {
            let lo = v.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = v.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            [lo, hi]
        };
        let bounds = (
            span(morphologies.iter().map(|m| m.height_m).collect()),
            span(morphologies.iter().map(|m| m.bmi).collect()),
        );
        ActivityEvaluator {
            scenario,
            morphologies,
            bounds,
        }
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The morphology of each task.
    pub fn morphologies(&self) -> &[dhm::Morphology] {
        &self.morphologies
    }
}

impl Evaluator for ActivityEvaluator {
    type Meta = EvaluationRecord;

    fn genome_dim(&self) -> usize {
        wbc::OPTIMISED_NAMES.len()
    }

    fn n_tasks(&self) -> usize {
        self.morphologies.len()
    }

    /// (height, BMI) normalised on the population's extent; with both sexes a third
    /// coordinate, 0 for men and 1 for women (a task's nearest neighbours are of its sex
    /// first, the other sex's same morphology one unit away).
    fn task_coords(&self, task: usize) -> Vec<f64> {
        let m = &self.morphologies[task];
        let norm = |x: f64, [lo, hi]: [f64; 2]| {
            if hi > lo { (x - lo) / (hi - lo) } else { 0.5 }
        };
        let mut c = vec![norm(m.height_m, self.bounds.0), norm(m.bmi, self.bounds.1)];
        if self.scenario.population.sexes().len() > 1 {
            c.push(f64::from(u8::from(m.sex == dhm::Sex::Female)));
        }
        c
    }

    fn evaluate(&self, genome: &[f64], task: usize) -> Evaluation<EvaluationRecord> {
        let params = params_from_genome(&self.scenario, genome);
        match evaluate(
            &self.scenario,
            &self.morphologies[task],
            &params,
            EvalOptions::default(),
        ) {
            // Early terminations all cost p1: the secondary cost prefers the behaviour that
            // kept going longest (it only orders evaluations of equal f_suit).
            Ok(o) => Evaluation::new(
                o.costs.f_suit,
                o.costs.c_perf && o.ended.is_none(),
                EvaluationRecord::of_outcome(&o),
            )
            .with_secondary(-o.simulated),
            Err(e) => Evaluation::failed(e),
        }
    }
}
