//! Why the 7-DOF half truck and the 3D truck differ, split into parts that add up: the
//! model's structure (the linearised 3D truck against the 7-DOF one: roll, the seats'
//! offsets, the 3D geometry, the preloads' geometry) and each nonlinear effect (the 3D
//! truck with it against the 3D truck without it), the rest being their interaction.
//!
//! With `L7`, `L3` and `N` the seat r.m.s. of the half truck, of the linearised 3D truck
//! and of the 3D truck, and `N_e` that of the 3D truck with effect `e` off, all in percent
//! of `L7`. When the scene's tyres envelope the road (`disc`, `flexible`), the half truck
//! and the linearised truck are driven as the thesis drives them, by a point follower,
//! and the envelope is one more part: `N` against the 3D truck on the point input.
//!
//! ```text
//!     total       = (N - L7) / L7
//!     structure   = (L3 - L7) / L7
//!     effect e    = (N - N_e) / L7
//!     interaction = total - structure - sum(effects)
//! ```

use std::collections::BTreeMap;

use serde::Serialize;

use super::StudyError;
use crate::multibody::NonlinearEffects;
use crate::run::run_scene;
use crate::scene::{ModelKind, Scene};
use crate::vehicle::Description;

/// The decomposition of the difference between the 7-DOF and the 3D seat r.m.s.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Explain {
    /// The 3D truck's seat r.m.s. over the half truck's, less one, %.
    pub total_percent: f64,
    /// The linearised 3D truck's over the half truck's, less one, %.
    pub structure_percent: f64,
    /// Per nonlinear effect (`NAME_percent`): the 3D truck with it less without it, % of
    /// the half truck's seat r.m.s.
    pub effects: BTreeMap<String, f64>,
    /// What the parts leave of the total, %.
    pub interaction_percent: f64,
    /// The seat r.m.s. of each run, m/s^2: `linear`, `linearised`, `multibody`, and
    /// `multibody_without_NAME`.
    pub seat_rms_m_s2: BTreeMap<String, f64>,
}

/// The decomposition from the seat r.m.s. of the half truck, of the linearised and of the
/// 3D truck, and of the 3D truck without each nonlinear effect. When the half truck does
/// not respond at all (an input it cannot see, such as a twist), the percentages are
/// undefined: NaN (null in JSON).
pub fn decompose(linear: f64, linearised: f64, multibody: f64, without: &[(&str, f64)]) -> Explain {
    let responds = linear > 1e-9 * multibody.abs().max(linearised.abs());
    let pct = |v: f64| {
        if responds {
            100.0 * v / linear
        } else {
            f64::NAN
        }
    };
    let total = pct(multibody - linear);
    let structure = pct(linearised - linear);
    let effects: BTreeMap<String, f64> = without
        .iter()
        .map(|(name, rms)| (format!("{name}_percent"), pct(multibody - rms)))
        .collect();
    let mut seat = BTreeMap::from([
        ("linear".to_string(), linear),
        ("linearised".to_string(), linearised),
        ("multibody".to_string(), multibody),
    ]);
    for (name, rms) in without {
        seat.insert(format!("multibody_without_{name}"), *rms);
    }
    Explain {
        interaction_percent: total - structure - effects.values().sum::<f64>(),
        total_percent: total,
        structure_percent: structure,
        effects,
        seat_rms_m_s2: seat,
    }
}

/// Runs what the decomposition of a scene needs: the three models, then the 3D truck once
/// without each of the nonlinear effects the scene has on (and on the point input, when
/// the scene's tyres envelope the road).
pub fn explain(scene: &Scene, description: &Description) -> Result<Explain, StudyError> {
    let point = scene.with_point_contact();
    let seat = |s: &Scene, kinds: &[ModelKind]| -> Result<Vec<f64>, StudyError> {
        let o = run_scene(s, description, kinds)?.summary();
        Ok(kinds
            .iter()
            .map(|k| o.models[k.as_str()].seat.rms_m_s2)
            .collect())
    };
    let lin = seat(&point, &[ModelKind::Linear, ModelKind::Linearised])?;
    let multibody = seat(scene, &[ModelKind::Multibody])?[0];
    let mut without = Vec::new();
    if scene.envelopes_roads() {
        without.push(("tyre_envelope", seat(&point, &[ModelKind::Multibody])?[0]));
    }
    let has_nonlinear_laws = scene
        .truck(description)
        .map_err(crate::run::RunError::from)?
        .has_nonlinear_laws();
    for name in NonlinearEffects::NONLINEAR {
        if !scene.effects.active().contains(&name)
            || (name == "nonlinear_laws" && !has_nonlinear_laws)
        {
            continue;
        }
        let mut s = scene.clone();
        s.effects = scene.effects.without(name);
        without.push((name, seat(&s, &[ModelKind::Multibody])?[0]));
    }
    Ok(decompose(lin[0], lin[1], multibody, &without))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_parts_are_in_percent_of_the_half_truck() {
        // Half truck 1.0, linearised 1.01, 3D 1.5, without a 1.2, without b 1.45 (m/s^2):
        // total 50 %, structure 1 %, a 30 %, b 5 %, leaving 14 % of interaction.
        let e = decompose(1.0, 1.01, 1.5, &[("a", 1.2), ("b", 1.45)]);
        assert!((e.total_percent - 50.0).abs() < 1e-12);
        assert!((e.structure_percent - 1.0).abs() < 1e-12);
        assert!((e.effects["a_percent"] - 30.0).abs() < 1e-12);
        assert!((e.effects["b_percent"] - 5.0).abs() < 1e-12);
        assert!((e.interaction_percent - 14.0).abs() < 1e-12);
        // A half truck that does not respond: undefined, not infinite.
        let twist = decompose(0.0, 0.09, 0.09, &[("a", 0.09)]);
        assert!(twist.total_percent.is_nan() && twist.effects["a_percent"].is_nan());
    }
}
