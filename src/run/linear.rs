//! The half truck driven by the plates: each axle's input the mean of its two plates,
//! its series in the shape every model's has.

use crate::linear::{HalfTruck, LinearError, LinearResponse, RoadSamples};
use crate::series::{Series, names};

/// The half truck's inputs from plate samples: each axle's mean.
pub fn road_samples(plates: &crate::excitation::PlateSamples) -> RoadSamples {
    let n = plates.plates.axles().len();
    RoadSamples {
        step_s: plates.step_s,
        displacement_m: plates
            .displacement_m
            .iter()
            .map(|d| HalfTruck::axle_inputs(d, n))
            .collect(),
        velocity_m_s: plates
            .velocity_m_s
            .iter()
            .map(|v| HalfTruck::axle_inputs(v, n))
            .collect(),
    }
}

/// Runs the half truck on sampled plate motions; returns its response and its series.
pub fn linear_series(
    model: &HalfTruck,
    plates: &crate::excitation::PlateSamples,
) -> Result<(LinearResponse, Series), LinearError> {
    let response = model.simulate(&road_samples(plates))?;
    let mut s = Series {
        time_s: response.time_s(),
        ..Series::default()
    };
    for dof in model.dofs() {
        let [d, v, a] = names::dof(&model.dof_name(dof), dof.is_rotation());
        s.push(d, response.displacement(dof));
        s.push(v, response.velocity(dof));
        s.push(a, response.acceleration(dof));
    }
    for (i, e) in model.elements.iter().enumerate() {
        s.push(names::deflection(&e.name), response.deflection(i));
        let force = response.force(i);
        if e.is_tyre {
            let load = force.iter().map(|f| f + model.static_force_n[i]).collect();
            s.push(names::tyre_load(&e.name), load);
        }
        s.push(names::force(&e.name), force);
        s.static_force_n
            .insert(e.name.clone(), model.static_force_n[i]);
    }
    for p in plates.plates.iter() {
        s.push(
            names::plate(&plates.plates.name(p)),
            plates.displacement_m.iter().map(|d| d[p.index()]).collect(),
        );
    }
    Ok((response, s))
}
