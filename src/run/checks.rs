//! The checks of a run's inputs against the truck: its static state (an element that
//! sags beyond its length is an error, one that sags more than any truck's a warning) and
//! plate motions that look like a unit mistake.

use super::RunError;
use crate::linear::HalfTruck;
use crate::vehicle::Truck;

/// Checks the truck's static state: an element compressed beyond its own length by the
/// truck's weight is an error, one that sags more than
/// [`crate::limits::PLAUSIBLE_STATIC_DEFLECTION_M`] a warning.
pub fn static_checks(truck: &Truck, half: Option<&HalfTruck>) -> Result<Vec<String>, RunError> {
    let Some(half) = half else {
        return Ok(Vec::new());
    };
    let mut warnings = Vec::new();
    for (i, e) in half.elements.iter().enumerate() {
        if e.stiffness_n_m <= 0.0 {
            continue;
        }
        let deflection_m = half.static_force_n[i] / e.stiffness_n_m;
        let length_m = truck
            .group(&e.name)
            .map(|m| (m.child_point_m.z - m.parent_point_m.z).abs())
            .fold(f64::INFINITY, f64::min);
        if deflection_m >= length_m {
            return Err(RunError::StaticDeflection {
                file: truck.truck_file.clone(),
                group: e.name.clone(),
                deflection_m,
                length_m,
            });
        }
        if deflection_m.abs() > crate::limits::PLAUSIBLE_STATIC_DEFLECTION_M {
            warnings.push(format!(
                "{}: element group '{}' sags {deflection_m:.3} m under the truck's weight (more than {} m): is its k right?",
                truck.truck_file.display(),
                e.name,
                crate::limits::PLAUSIBLE_STATIC_DEFLECTION_M
            ));
        }
    }
    Ok(warnings)
}

/// Refuses plate motions no rig could make, as the unit mistake they are: a
/// displacement beyond [`crate::limits::MAX_PLATE_DISPLACEMENT_M`].
pub fn plate_refusals(
    plates: &crate::excitation::PlateSamples,
    scene: &std::path::Path,
) -> Result<(), RunError> {
    use crate::limits::MAX_PLATE_DISPLACEMENT_M;
    for p in plates.plates.iter() {
        let k = p.index();
        let worst = plates
            .displacement_m
            .iter()
            .enumerate()
            .map(|(i, v)| (i, v[k]))
            .fold(
                (0, 0.0f64),
                |a, b| if b.1.abs() > a.1.abs() { b } else { a },
            );
        if worst.1.abs() > MAX_PLATE_DISPLACEMENT_M {
            return Err(RunError::PlateBeyondAnyRig {
                scene: scene.to_path_buf(),
                plate: plates.plates.name(p),
                displacement_m: worst.1,
                time_s: worst.0 as f64 * plates.step_s,
            });
        }
    }
    Ok(())
}

/// Warnings on plate motions that look like a unit mistake: a displacement more than any
/// rig's stroke (the rig's own limits are checked by [`crate::rig::check_command`]).
pub fn plate_warnings(plates: &crate::excitation::PlateSamples) -> Vec<String> {
    use crate::limits::PLAUSIBLE_PLATE_DISPLACEMENT_M;
    let mut out = Vec::new();
    for p in plates.plates.iter() {
        let k = p.index();
        let (i, d) = plates
            .displacement_m
            .iter()
            .enumerate()
            .map(|(i, v)| (i, v[k].abs()))
            .fold((0, 0.0f64), |a, b| if b.1 > a.1 { b } else { a });
        if d > PLAUSIBLE_PLATE_DISPLACEMENT_M {
            out.push(format!(
                "the excitation moves plate {} by {d:.3} m (at t = {:.3} s), more than a rig's stroke (about {PLAUSIBLE_PLATE_DISPLACEMENT_M} m at most): are the values in mm?",
                plates.plates.name(p),
                i as f64 * plates.step_s
            ));
        }
    }
    out
}
