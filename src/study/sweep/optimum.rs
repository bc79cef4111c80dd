//! Judging the designs of a sweep against its constraints, and its optimum: the feasible
//! design with the lowest seat a_w (or, when none is feasible, the lowest of all).

use super::*;

pub(super) fn judge(
    k: f64,
    c: f64,
    e: Evaluation,
    hz: Option<f64>,
    limits: &Constraints,
) -> DesignPoint {
    let mut violations = Vec::new();
    if let Some(err) = &e.error {
        violations.push(format!("failed: {err}"));
    }
    if let Some(t) = e.max_travel_m.filter(|t| *t > limits.max_travel_m) {
        violations.push(format!(
            "cabin-mount travel {:.1} mm exceeds {:.1} mm",
            t * 1e3,
            limits.max_travel_m * 1e3
        ));
    }
    match hz {
        Some(h) if h < limits.min_seat_hz => violations.push(format!(
            "seat damped frequency {h:.3} Hz is below {:.3} Hz",
            limits.min_seat_hz
        )),
        None => violations.push(format!(
            "no lightly damped seat mode (zeta < {}) to judge against the {:.2} Hz limit",
            crate::linear::SEAT_MODE_MAX_DAMPING_RATIO,
            limits.min_seat_hz
        )),
        _ => {}
    }
    DesignPoint {
        k,
        c,
        a_w_m_s2: e.a_w_m_s2,
        rms_m_s2: e.rms_m_s2,
        max_travel_m: e.max_travel_m,
        seat_damped_hz: hz,
        feasible: violations.is_empty(),
        violations,
    }
}

pub(super) fn best<'a>(points: impl Iterator<Item = &'a DesignPoint>) -> Option<&'a DesignPoint> {
    points
        .filter(|p| p.a_w_m_s2.is_some_and(f64::is_finite))
        .min_by(|a, b| {
            a.a_w_m_s2
                .partial_cmp(&b.a_w_m_s2)
                .unwrap_or(std::cmp::Ordering::Equal)
        })
}

pub(super) fn optimum(p: &DesignPoint, base: Option<f64>) -> Optimum {
    let a_w = p.a_w_m_s2.unwrap_or(f64::NAN);
    Optimum {
        k: p.k,
        c: p.c,
        a_w_m_s2: a_w,
        feasible: p.feasible,
        max_travel_m: p.max_travel_m,
        seat_damped_hz: p.seat_damped_hz,
        a_w_change_percent: base.map(|b| crate::study::change_percent(a_w, b)),
    }
}

/// The scene's truck, its half truck, and its cabin mounts `[k5, c5, k6, c6]`.
pub(super) fn base_design(
    scene: &Scene,
    description: &Description,
) -> Result<(crate::vehicle::Truck, HalfTruck, [f64; 4]), StudyError> {
    let truck = scene
        .truck(description)
        .map_err(crate::run::RunError::from)?;
    let half = HalfTruck::from_truck(&truck)?;
    let mount = |g: &str| {
        half.element(g)
            .map(|e| (e.stiffness_n_m, e.damping_n_s_m))
            .expect("every half truck has the cabin's mounts")
    };
    let (front, rear) = (
        mount(crate::kinds::groups::CABIN_MOUNT_FRONT),
        mount(crate::kinds::groups::CABIN_MOUNT_REAR),
    );
    let mounts = [front.0, front.1, rear.0, rear.1];
    Ok((truck, half, mounts))
}
