//! A human-readable summary of a scaled human model (the `wsm human` command).

use std::fmt::Write;

use dhm::{Data, Model, Shape};

/// Multi-line text: morphology, mass, stature check, CoM, segments, strongest/weakest DoFs.
pub fn summarize(model: &Model) -> String {
    let mut s = String::new();
    let mut data = Data::new(model);
    dhm::forward_kinematics(model, &mut data, &model.neutral);
    let vertex = model
        .frame_id("vertex")
        .map(|f| dhm::frame_placement(model, &data, f).translation.vector.z);
    let com = dhm::center_of_mass(model, &mut data, &model.neutral);
    if let Some(m) = model.morphology {
        let _ = writeln!(
            s,
            "morphology: height {:.3} m, BMI {:.1} kg/m², {:?}",
            m.height_m, m.bmi, m.sex
        );
    }
    let _ = writeln!(
        s,
        "bodies {}, joints {}, actuated DoFs {}, nq {}, nv {}",
        model.bodies.len(),
        model.joints.len(),
        model.n_actuated(),
        model.nq(),
        model.nv()
    );
    let _ = writeln!(s, "total mass {:.2} kg", model.total_mass());
    if let Some(v) = vertex {
        let _ = writeln!(s, "N-pose vertex height {v:.3} m");
    }
    let _ = writeln!(s, "N-pose CoM ({:.3}, {:.3}, {:.3}) m", com.x, com.y, com.z);
    let _ = writeln!(
        s,
        "{:<18} {:>8} {:>9} {:>11}",
        "segment", "length m", "mass kg", "thickness m"
    );
    for b in &model.bodies {
        let thickness = b.collision.first().map(|c| match c.shape {
            Shape::Capsule { radius, .. } | Shape::Sphere { radius } => 2.0 * radius,
            Shape::Box { half_extents } => 2.0 * half_extents.x,
        });
        let _ = writeln!(
            s,
            "{:<18} {:>8.3} {:>9.3} {:>11.3}",
            b.name,
            b.length,
            model.links[b.link].inertia.mass,
            thickness.unwrap_or(0.0)
        );
    }
    let _ = writeln!(s, "{:<36} {:>9} {:>15}", "DoF", "τ_max N·m", "range deg");
    for d in &model.dofs {
        let _ = writeln!(
            s,
            "{:<36} {:>9.1} {:>7.1} {:>7.1}",
            d.name,
            d.tau_max,
            d.lower.to_degrees(),
            d.upper.to_degrees()
        );
    }
    s
}
