//! Blow-up guard: absurd torques end in an error, never in a panic, and poison the world.

use crate::physics_common::human;
use nalgebra::DVector;
use wsm_core::physics::{PhysicsError, PhysicsSettings, WorldBuilder};

#[test]
fn absurd_torques_give_an_error_not_a_panic() {
    let model = human(1.75, 24.0);
    let mut world = WorldBuilder::new(&model, PhysicsSettings::default())
        .build()
        .unwrap();
    let tau = DVector::from_fn(46, |i, _| if i % 2 == 0 { 1e6 } else { -1e6 });
    world.apply_torques(&tau).unwrap();
    let mut failed = None;
    for _ in 0..200 {
        if let Err(e) = world.step() {
            failed = Some(e);
            break;
        }
    }
    let e = failed.expect("the guard must stop a blow-up");
    assert!(
        matches!(
            e,
            PhysicsError::Diverged { .. } | PhysicsError::SolverPanicked { .. }
        ),
        "{e}"
    );
    assert!(world.is_poisoned());
    assert_eq!(world.step(), Err(PhysicsError::Poisoned));
}

#[test]
fn bad_inputs_are_errors() {
    let model = human(1.75, 24.0);
    let mut world = WorldBuilder::new(&model, PhysicsSettings::default())
        .build()
        .unwrap();
    assert!(world.apply_torques(&DVector::zeros(3)).is_err());
    assert!(
        world
            .apply_torques(&DVector::from_element(46, f64::NAN))
            .is_err()
    );
    let (q, v) = world.state();
    assert!(world.set_state(&q.rows(0, 10).into_owned(), &v).is_err());
    let bad = PhysicsSettings {
        dt: 0.0,
        ..PhysicsSettings::default()
    };
    assert!(WorldBuilder::new(&model, bad).build().is_err());
    let toml = toml::to_string(&PhysicsSettings::default()).unwrap();
    let back: PhysicsSettings = toml::from_str(&toml).unwrap();
    assert_eq!(back, PhysicsSettings::default());
}
