//! CMA-ES convergence in 10-D (unbounded variants, and the clipped box).

use mtme::sampling::rng_from_seed;
use mtme::{CmaConfig, CmaEs};

const N: usize = 10;

fn unbounded(mean: f64, sigma0: f64) -> CmaConfig {
    CmaConfig {
        sigma0,
        initial_mean: mean,
        population: None,
        bounds: None,
    }
}

fn sphere(x: &[f64]) -> f64 {
    x.iter().map(|v| v * v).sum()
}

fn ellipsoid(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    x.iter()
        .enumerate()
        .map(|(i, v)| 1e6f64.powf(i as f64 / (n - 1.0)) * v * v)
        .sum()
}

fn rosenbrock(x: &[f64]) -> f64 {
    x.windows(2)
        .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
        .sum()
}

fn run(config: &CmaConfig, f: fn(&[f64]) -> f64, budget: usize, seed: u64) -> (f64, usize) {
    let mut es = CmaEs::new(N, config).unwrap();
    assert_eq!(es.lambda(), 10); // 4 + ⌊3 ln 10⌋
    let mut rng = rng_from_seed(seed);
    let (_, best, evals) = es.minimize(&mut rng, f, budget, 1e-10);
    (best, evals)
}

#[test]
fn sphere_10d() {
    for seed in 0..3 {
        let (best, evals) = run(&unbounded(3.0, 2.0), sphere, 3_000, seed);
        assert!(best < 1e-10, "seed {seed}: f = {best:e} after {evals}");
        eprintln!("sphere seed {seed}: {evals} evaluations to {best:e}");
    }
}

#[test]
fn ellipsoid_10d_condition_1e6() {
    for seed in 0..3 {
        let (best, evals) = run(&unbounded(3.0, 2.0), ellipsoid, 12_000, seed);
        assert!(best < 1e-10, "seed {seed}: f = {best:e} after {evals}");
        eprintln!("ellipsoid seed {seed}: {evals} evaluations to {best:e}");
    }
}

#[test]
fn rosenbrock_10d() {
    let mut solved = 0;
    for seed in 0..3 {
        let (best, evals) = run(&unbounded(0.0, 0.5), rosenbrock, 15_000, seed);
        eprintln!("rosenbrock seed {seed}: {evals} evaluations to {best:e}");
        solved += usize::from(best < 1e-10);
    }
    // 10-D Rosenbrock has a local optimum that CMA-ES with default λ sometimes finds.
    assert!(solved >= 2, "{solved}/3 runs reached 1e-10");
}

#[test]
fn box_clipping_keeps_points_inside_and_finds_interior_and_corner_optima() {
    let config = CmaConfig::default();
    let mut es = CmaEs::new(N, &config).unwrap();
    let mut rng = rng_from_seed(7);
    let shifted = |x: &[f64]| x.iter().map(|v| (v - 0.3) * (v - 0.3)).sum::<f64>();
    let (x, best, _) = es.minimize(&mut rng, shifted, 3_000, 1e-10);
    assert!(best < 1e-10, "{best:e}");
    assert!(x.iter().all(|v| (0.0..=1.0).contains(v)));
    // Optimum outside the box: the best feasible point is the corner x = 1.
    let mut es = CmaEs::new(N, &config).unwrap();
    let outside = |x: &[f64]| x.iter().map(|v| (v - 1.5) * (v - 1.5)).sum::<f64>();
    let (x, best, _) = es.minimize(&mut rng, outside, 3_000, 0.0);
    assert!((best - 2.5).abs() < 1e-9, "{best}");
    assert!(x.iter().all(|&v| v == 1.0));
    let samples = es.ask(&mut rng);
    assert!(samples.iter().flatten().all(|v| (0.0..=1.0).contains(v)));
}

#[test]
fn state_roundtrips_through_json() {
    let mut es = CmaEs::new(N, &CmaConfig::default()).unwrap();
    let mut rng = rng_from_seed(1);
    es.minimize(&mut rng, sphere, 300, 0.0);
    let json = serde_json::to_string(&(&es, &rng)).unwrap();
    let (mut es2, mut rng2): (CmaEs, mtme::sampling::ChaCha8Rng) =
        serde_json::from_str(&json).unwrap();
    assert_eq!(es, es2);
    let a = es.minimize(&mut rng, sphere, 300, 0.0);
    let b = es2.minimize(&mut rng2, sphere, 300, 0.0);
    assert_eq!(a, b);
}
