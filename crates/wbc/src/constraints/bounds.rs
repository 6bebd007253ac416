//! Joint position and velocity limits as joint-acceleration bounds, in the viability form
//! of TSID's `TaskJointPosVelAccBounds` (Del Prete, RA-L 2018): the acceleration of one
//! control period dt must keep the next state able to stop before the position limit
//! with the deceleration a_max, keep |v| ≤ v_max, and |ν̇| ≤ a_max.

/// Joint limits and bound settings shared by both sides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointBounds {
    /// Velocity bound [rad/s].
    pub vmax: f64,
    /// Acceleration cap [rad/s²].
    pub amax: f64,
    /// Braking deceleration of the viability bound [rad/s²].
    pub brake: f64,
    /// Control period [s].
    pub dt: f64,
}

/// Upper acceleration bound for a joint at (q, v) with position limit `hi`.
///
/// The state one period later is taken from semi-implicit Euler, the integrator of the
/// plants (v' = v + dt a, q' = q + dt v'), so the bounds are bounds on v':
/// * position: q' ≤ hi ⇔ v' ≤ (hi − q)/dt;
/// * viability: v'² ≤ 2 b (hi − q'), i.e. v' ≤ −b dt + √(b² dt² + 2 b (hi − q));
/// * velocity: v' ≤ v_max;
///
/// and a ≤ a_max. At rest on the limit the bound is exactly 0, so a joint pressed against
/// its limit stays still instead of chattering.
pub fn upper_acceleration(q: f64, v: f64, hi: f64, b: &JointBounds) -> f64 {
    let JointBounds {
        vmax,
        amax,
        brake,
        dt,
    } = *b;
    let room = hi - q;
    let mut v_next = vmax.min(room / dt);
    if room > 0.0 && brake > 0.0 {
        let bd = brake * dt;
        v_next = v_next.min(-bd + (bd * bd + 2.0 * brake * room).sqrt());
    }
    ((v_next - v) / dt).min(amax)
}

/// Acceleration bounds (lower, upper) of a joint; when the limits conflict (a state
/// already outside them) both collapse onto their midpoint.
pub fn acceleration_bounds(q: f64, v: f64, lo: f64, hi: f64, b: &JointBounds) -> (f64, f64) {
    let ub = upper_acceleration(q, v, hi, b);
    let lb = -upper_acceleration(-q, -v, -lo, b);
    if lb <= ub {
        (lb, ub)
    } else {
        let m = 0.5 * (lb + ub);
        (m, m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_keep_the_joint_viable() {
        let (lo, hi) = (-1.0, 1.0);
        let (vmax, amax, dt) = (5.0, 100.0, 0.002);
        let b = JointBounds {
            vmax,
            amax,
            brake: 50.0,
            dt,
        };
        // Far from the limits at rest: the cap.
        let (lb, ub) = acceleration_bounds(0.0, 0.0, lo, hi, &b);
        assert_eq!((lb, ub), (-amax, amax));
        // Rushing toward the upper limit: applying the bound every step never crosses it.
        let (mut q, mut v) = (0.5, 4.9);
        for _ in 0..2000 {
            let (_, ub) = acceleration_bounds(q, v, lo, hi, &b);
            let a = ub; // the most aggressive admissible acceleration
            v += dt * a;
            q += dt * v;
            assert!(q <= hi + 1e-9, "q = {q}");
            assert!(v.abs() <= vmax + 1e-9);
        }
        // At the limit at rest the joint may not push further.
        let (_, ub) = acceleration_bounds(hi, 0.0, lo, hi, &b);
        assert!(ub <= 1e-9);
    }
}
