//! URDF export: well-formed, and reading it back gives the same dynamics.

mod common;

use common::{Rng, random_q, random_v, reference_humans};
use dhm::{Data, Model, crba, nonlinear_effects};

#[test]
fn urdf_round_trip_preserves_dynamics_and_frames() {
    let mut rng = Rng(11);
    for m in reference_humans() {
        let text = m.to_urdf();
        assert!(text.contains("<robot"));
        let back = Model::from_urdf(&text).expect("our URDF reads back");
        assert_eq!(back.nq(), m.nq());
        assert_eq!(back.dof_names(), m.dof_names(), "DoF order changed");
        assert!((back.total_mass() - m.total_mass()).abs() < 1e-12 * m.total_mass());
        for d in &m.dofs {
            let b = &back.dofs[back.dof_id(&d.name).unwrap()];
            assert_eq!(
                (b.lower, b.upper, b.tau_max, b.velocity_max),
                (d.lower, d.upper, d.tau_max, d.velocity_max)
            );
        }
        let (mut d1, mut d2) = (Data::new(&m), Data::new(&back));
        for _ in 0..5 {
            let q = random_q(&m, &mut rng);
            let v = random_v(&m, &mut rng, 1.0);
            let e = (crba(&m, &mut d1, &q) - crba(&back, &mut d2, &q))
                .abs()
                .max();
            assert!(e < 1e-10, "M differs by {e}");
            let e = (nonlinear_effects(&m, &mut d1, &q, &v)
                - nonlinear_effects(&back, &mut d2, &q, &v))
            .abs()
            .max();
            assert!(e < 1e-9, "h differs by {e}");
            for f in &m.frames {
                let id = back
                    .frame_id(&f.name)
                    .unwrap_or_else(|| panic!("frame {} lost", f.name));
                dhm::forward_kinematics(&m, &mut d1, &q);
                dhm::forward_kinematics(&back, &mut d2, &q);
                let p1 = dhm::frame_placement(&m, &d1, m.frame_id(&f.name).unwrap());
                let p2 = dhm::frame_placement(&back, &d2, id);
                assert!((p1.translation.vector - p2.translation.vector).norm() < 1e-12);
                assert!(p1.rotation.angle_to(&p2.rotation) < 1e-9);
            }
        }
    }
}

#[test]
fn malformed_urdf_is_an_error() {
    assert!(Model::from_urdf("<robot name='x'><link name='a'/><link name='b'/></robot>").is_err());
    assert!(Model::from_urdf("not xml").is_err());
}
