//! The charts of a sweep: a_w over damping, one curve per rate, dashed where a constraint
//! fails (Figures 5.3, 6.7); maps of a_w, seat frequency and travel over (k, c) with each
//! constraint's boundary and the optimum; the seat/axle transmissibility families over
//! rate and over damping at the optimum (Figures 4.27, 4.28).

use super::*;

/// As [`spread`], with `must` among them (replacing the nearest).
pub(super) fn spread_with(len: usize, n: usize, must: Option<usize>) -> Vec<usize> {
    let mut v = spread(len, n);
    if let Some(m) = must.filter(|m| *m < len && !v.contains(m)) {
        if let Some(nearest) = v.iter_mut().min_by_key(|i| i.abs_diff(m)) {
            *nearest = m;
        }
        v.sort_unstable();
        v.dedup();
    }
    v
}

/// Up to `n` indices spread evenly over `0..len`.
pub(super) fn spread(len: usize, n: usize) -> Vec<usize> {
    if len <= n {
        return (0..len).collect();
    }
    let mut v: Vec<usize> = (0..n)
        .map(|i| (i * (len - 1) + (n - 1) / 2) / (n - 1))
        .collect();
    v.dedup();
    v
}

/// Writes the sweep's charts into `dir`: a_w over damping per rate (Figure 5.3 / 6.7),
/// the a_w, seat-frequency and travel maps with the constraints and the optimum, and the
/// seat/axle transmissibility families over rate and over damping (Figures 4.27, 4.28).
pub fn plot(
    result: &SweepResult,
    scene: &Scene,
    description: &Description,
    dir: &Path,
) -> Result<Vec<crate::plot::ChartFile>, StudyError> {
    let mut files = a_w_over_damping(result, dir)?;
    files.extend(maps(result, dir)?);
    files.extend(transmissibility_families(result, scene, description, dir)?);
    Ok(files)
}

fn kn(k: f64) -> String {
    format!("{:.0} kN/m", k / 1e3)
}

/// Which model the sweep ran, as the charts' titles name it.
fn who(result: &SweepResult) -> &'static str {
    match result.model {
        SweepModel::Linear => "7-DOF half truck",
        SweepModel::Multibody => "3D multibody truck",
    }
}

/// The optimum's rate and damping among the grid's values (indices), when it is on it.
fn optimum_indices(result: &SweepResult) -> (Option<usize>, Option<usize>) {
    let o = result.optimum.as_ref();
    (
        o.and_then(|o| result.k_values.iter().position(|k| *k == o.k)),
        o.and_then(|o| result.c_values.iter().position(|c| *c == o.c)),
    )
}

/// a_w over damping, one curve per rate: solid where feasible, dashed where not
/// (Figures 5.3, 6.7).
fn a_w_over_damping(
    result: &SweepResult,
    dir: &Path,
) -> Result<Vec<crate::plot::ChartFile>, StudyError> {
    let who = who(result);
    let mark = result.optimum.as_ref().map(|o| Mark {
        label: format!(
            "optimum{}: k {}, c {:.0} N s/m, a_w {:.3} m/s²",
            if o.feasible {
                ""
            } else {
                " (no feasible design)"
            },
            kn(o.k),
            o.c,
            o.a_w_m_s2
        ),
        at: (o.c, o.a_w_m_s2),
    });
    let (optimum_k, _) = optimum_indices(result);
    let mut lines = Vec::new();
    for (n, i) in spread_with(result.k_values.len(), MAX_CURVES, optimum_k)
        .into_iter()
        .enumerate()
    {
        let pts = |only_feasible: bool| -> Vec<(f64, f64)> {
            (0..result.c_values.len())
                .map(|j| result.at(i, j))
                .filter(|p| !only_feasible || p.feasible)
                .filter_map(|p| p.a_w_m_s2.map(|a| (p.c, a)))
                .collect()
        };
        let all = pts(false);
        let feasible = pts(true);
        if feasible.len() < all.len() {
            lines.push(Line {
                label: String::new(),
                points: all,
                color: n,
                dashed: true,
            });
        }
        lines.push(Line {
            label: format!("k = {}", kn(result.k_values[i])),
            points: feasible,
            color: n,
            dashed: false,
        });
    }
    Ok(plot::lines(
        &dir.join("sweep-a_w-over-damping"),
        &format!(
            "Seat a_w over cabin-mount damping per rate ({who}; Figures 5.3, 6.7)\n{}; dashed: violates a constraint",
            result.road
        ),
        "cabin-mount damping c, N s/m",
        "seat a_w (Wk), m/s²",
        false,
        &lines,
        mark.as_slice(),
    )?)
}

/// Maps of a_w, seat frequency and travel over the grid, with each constraint's boundary
/// and the optimum.
fn maps(result: &SweepResult, dir: &Path) -> Result<Vec<crate::plot::ChartFile>, StudyError> {
    let who = who(result);
    let mut files = Vec::new();
    let at_kc = result.optimum.as_ref().map(|o| Mark {
        label: format!("optimum: k {}, c {:.0} N s/m", kn(o.k), o.c),
        at: (o.k, o.c),
    });
    let limits = result.constraints;
    let boundaries = vec![
        Boundary {
            label: format!("cabin-mount travel <= {:.0} mm", limits.max_travel_m * 1e3),
            color: 3,
            holds: result.over_grid(|p| p.max_travel_m.is_some_and(|t| t <= limits.max_travel_m)),
        },
        Boundary {
            label: format!(
                "seat damped frequency >= {} Hz",
                plot::tick(limits.min_seat_hz)
            ),
            color: 1,
            holds: result.over_grid(|p| p.seat_damped_hz.is_some_and(|h| h >= limits.min_seat_hz)),
        },
    ];
    for (stem, what, f) in [
        (
            "sweep-a_w-map",
            "Seat a_w (Wk, m/s²)",
            &(|p: &DesignPoint| p.a_w_m_s2.unwrap_or(f64::NAN)) as &dyn Fn(&DesignPoint) -> f64,
        ),
        (
            "sweep-seat-frequency-map",
            "Seat damped natural frequency (Hz)",
            &|p: &DesignPoint| p.seat_damped_hz.unwrap_or(f64::NAN),
        ),
        (
            "sweep-travel-map",
            "Largest cabin-mount travel (m)",
            &|p: &DesignPoint| p.max_travel_m.unwrap_or(f64::NAN),
        ),
    ] {
        files.extend(plot::map(
            &dir.join(stem),
            &format!(
                "{what} over the cabin-mount design ({who})\n{}",
                result.road
            ),
            "cabin-mount rate k, N/m",
            "cabin-mount damping c, N s/m",
            &result.k_values,
            &result.c_values,
            &result.over_grid(f),
            &boundaries,
            at_kc.as_slice(),
        )?);
    }
    Ok(files)
}

/// The seat/axle transmissibility families of the half truck at the optimum's damping
/// (over rate, Figure 4.27) and rate (over damping, Figure 4.28).
fn transmissibility_families(
    result: &SweepResult,
    scene: &Scene,
    description: &Description,
    dir: &Path,
) -> Result<Vec<crate::plot::ChartFile>, StudyError> {
    let (optimum_k, optimum_c) = optimum_indices(result);
    let mut files = Vec::new();
    let (_, half, base_values) = base_design(scene, description)?;
    let (k_opt, c_opt) = result
        .optimum
        .as_ref()
        .map_or((base_values[0], base_values[1]), |o| (o.k, o.c));
    let f = frequency_grid(0.1, 20.0, 500, true);
    let family = |designs: Vec<(f64, f64)>,
                  label: &dyn Fn(f64, f64, Option<f64>) -> String|
     -> Result<Vec<Line>, StudyError> {
        designs
            .into_iter()
            .enumerate()
            .map(|(n, (k, c))| {
                let v = mount_values(result.mounts, base_values, k, c);
                let h = with_mounts(&half, v)?;
                let t = h.frequency_response(
                    RoadInput::InPhase,
                    FrfOutput::Dof(HalfTruckDof::Seat),
                    Quantity::Displacement,
                    &f,
                )?;
                Ok(Line {
                    label: label(k, c, seat_damped_hz(&h)),
                    points: f.iter().zip(&t).map(|(x, z)| (*x, z.norm())).collect(),
                    color: n,
                    dashed: false,
                })
            })
            .collect()
    };
    let hz = |h: Option<f64>| {
        h.map_or("no lightly damped seat mode".to_string(), |h| {
            format!("seat {h:.2} Hz")
        })
    };
    let over_k = family(
        spread_with(result.k_values.len(), MAX_CURVES, optimum_k)
            .into_iter()
            .map(|i| (result.k_values[i], c_opt))
            .collect(),
        &|k, _, h| format!("k = {}, {}", kn(k), hz(h)),
    )?;
    files.extend(plot::lines(
        &dir.join("sweep-frf-over-rate"),
        &format!("Seat/axle transmissibility per cabin-mount rate (Figure 4.27)\n7-DOF half truck, cabin-mount damping c = {c_opt:.0} N s/m (the optimum's), axles in phase"),
        "frequency, Hz",
        "seat/axle displacement ratio",
        true,
        &over_k,
        &[],
    )?);
    let over_c = family(
        spread_with(result.c_values.len(), MAX_CURVES, optimum_c)
            .into_iter()
            .map(|j| (k_opt, result.c_values[j]))
            .collect(),
        &|_, c, h| format!("c = {c:.0} N s/m, {}", hz(h)),
    )?;
    files.extend(plot::lines(
        &dir.join("sweep-frf-over-damping"),
        &format!("Seat/axle transmissibility per cabin-mount damping (Figure 4.28)\n7-DOF half truck, cabin-mount rate k = {} (the optimum's), axles in phase", kn(k_opt)),
        "frequency, Hz",
        "seat/axle displacement ratio",
        true,
        &over_c,
        &[],
    )?);
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_keeps_the_ends_and_is_even() {
        assert_eq!(spread(5, 8), vec![0, 1, 2, 3, 4]);
        assert_eq!(spread(100, 4), vec![0, 33, 66, 99]);
    }
}
