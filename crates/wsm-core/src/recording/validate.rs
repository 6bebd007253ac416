//! Consistency checks of a [`TimeSeries`] before it is recorded, and the sample times in ns.

use crate::activity::TimeSeries;

use super::{RecordingError, ToolGeometry};

/// What the checks derive from the series.
pub(super) struct Layout {
    /// Log time of every sample [ns] (non-decreasing).
    pub times_ns: Vec<u64>,
}

fn invalid(msg: String) -> RecordingError {
    RecordingError::InvalidSeries(msg)
}

/// Checks that every per-sample field of `series` has one entry per sample with the right
/// width, that the names match the model, and that the times are finite, non-negative and
/// non-decreasing.
pub(super) fn check(
    model: &dhm::Model,
    tool: Option<&ToolGeometry>,
    series: &TimeSeries,
) -> Result<Layout, RecordingError> {
    let n = series.t.len();
    if n == 0 {
        return Err(invalid("no samples".into()));
    }
    let nd = series.dof_names.len();
    let nj = series.joint_names.len();
    let nb = series.body_names.len();
    rows("q", &series.q, n, nd + 7)?;
    rows("tau", &series.tau, n, nd)?;
    rows("tau_normalised", &series.tau_normalised, n, nd)?;
    rows("joint_effort", &series.joint_effort, n, nj)?;
    rows("body_poses", &series.body_poses, n, nb)?;
    len("lumbar", series.lumbar.len(), n)?;
    len("com", series.com.len(), n)?;
    len("back_flexion", series.back_flexion.len(), n)?;
    len("com_margin", series.com_margin.len(), n)?;
    len("tracking_error", series.tracking_error.len(), n)?;
    len("belt_force", series.belt_force.len(), n)?;
    if let Some(tool) = tool {
        len("tool_pose", series.tool_pose.len(), n)?;
        check_tool(tool)?;
    }
    for body in &model.bodies {
        if !series.body_names.contains(&body.name) {
            return Err(invalid(format!(
                "body `{}` of the model has no poses",
                body.name
            )));
        }
    }
    for name in &series.body_names {
        if [super::WORLD_FRAME, super::TOOL_FRAME, super::COM_FRAME].contains(&name.as_str()) {
            return Err(invalid(format!(
                "body name `{name}` is a reserved frame name"
            )));
        }
    }
    let finite = |p: &nalgebra::Isometry3<f64>| {
        p.translation
            .vector
            .iter()
            .chain(p.rotation.coords.iter())
            .all(|x| x.is_finite())
    };
    if let Some(i) = series
        .body_poses
        .iter()
        .position(|ps| !ps.iter().all(finite))
    {
        return Err(invalid(format!("`body_poses[{i}]` is not finite")));
    }
    if tool.is_some() && !series.tool_pose.iter().all(finite) {
        return Err(invalid("`tool_pose` is not finite".into()));
    }
    Ok(Layout {
        times_ns: times_ns(&series.t)?,
    })
}

fn len(field: &str, got: usize, n: usize) -> Result<(), RecordingError> {
    if got == n {
        Ok(())
    } else {
        Err(invalid(format!("`{field}` has {got} samples, `t` has {n}")))
    }
}

fn rows<T>(field: &str, v: &[Vec<T>], n: usize, width: usize) -> Result<(), RecordingError> {
    len(field, v.len(), n)?;
    match v.iter().position(|r| r.len() != width) {
        None => Ok(()),
        Some(i) => Err(invalid(format!(
            "`{field}[{i}]` has {} entries, {width} expected",
            v[i].len()
        ))),
    }
}

fn check_tool(tool: &ToolGeometry) -> Result<(), RecordingError> {
    let tip = nalgebra::Vector3::from(tool.tip_offset);
    if !(tool.radius.is_finite() && tool.radius > 0.0) {
        return Err(RecordingError::InvalidTool(format!(
            "radius {}",
            tool.radius
        )));
    }
    if !(tip.iter().all(|x| x.is_finite()) && tip.norm() > 0.0) {
        return Err(RecordingError::InvalidTool(format!(
            "tip offset {:?}",
            tool.tip_offset
        )));
    }
    Ok(())
}

/// Sample times in ns, rounded; errors on non-finite, negative or decreasing times.
fn times_ns(t: &[f64]) -> Result<Vec<u64>, RecordingError> {
    let mut out = Vec::with_capacity(t.len());
    for (i, &ti) in t.iter().enumerate() {
        // u64 ns covers 584 years; stay far below to keep the conversion exact enough.
        if !(ti.is_finite() && (0.0..1e9).contains(&ti)) {
            return Err(invalid(format!(
                "t[{i}] = {ti} is not a time in [0, 1e9) s"
            )));
        }
        let ns = (ti * 1e9).round() as u64;
        if out.last().is_some_and(|&prev| ns < prev) {
            return Err(invalid(format!("t[{i}] = {ti} is before t[{}]", i - 1)));
        }
        out.push(ns);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_are_converted_to_ns_and_must_not_decrease() {
        assert_eq!(
            times_ns(&[0.0, 0.01, 1.5]).unwrap(),
            vec![0, 10_000_000, 1_500_000_000]
        );
        assert!(times_ns(&[0.0, 0.02, 0.01]).is_err());
        assert!(times_ns(&[-0.1]).is_err());
        assert!(times_ns(&[f64::NAN]).is_err());
    }
}
