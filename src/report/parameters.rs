//! The half truck's parameters derived from a truck, as `truckride params --json` prints
//! them (and the Python package returns them): a contract other tools read. `parameters`
//! holds Table 4.2's names for a truck of the thesis' layout (null for any other);
//! `coordinates`, `groups` and `axles` are every half truck's.

use serde_json::{Value, json};

use crate::linear::{HalfTruck, LinearError};
use crate::vehicle::Truck;

/// The half truck's parameters (Table 4.2's names, for the thesis' layout), its
/// coordinates with their masses, its groups, axles and other elements, the lumps and the
/// truck's warnings.
pub fn parameters_json(truck: &Truck) -> Result<Value, LinearError> {
    let model = HalfTruck::from_truck(truck)?;
    Ok(json!({
        "preset": truck.variant.preset,
        "scenario": truck.variant.scenario,
        "parameters": model.parameters,
        "wheelbase_m": model.wheelbase_m,
        "axles": model
            .axles
            .iter()
            .map(|a| json!({"name": a.name, "link": a.link, "behind_front_m": a.behind_front_m}))
            .collect::<Vec<_>>(),
        "coordinates": model
            .dofs()
            .into_iter()
            .enumerate()
            .map(|(i, d)| {
                let key = if d.is_rotation() { "pitch_inertia_kg_m2" } else { "mass_kg" };
                json!({"symbol": model.dof_symbol(d), "name": model.dof_name(d), key: model.mass[(i, i)]})
            })
            .collect::<Vec<_>>(),
        "groups": model
            .elements
            .iter()
            .take(model.required_groups())
            .map(|e| json!({
                "name": e.name,
                "stiffness_n_m": e.stiffness_n_m,
                "damping_n_s_m": e.damping_n_s_m,
            }))
            .collect::<Vec<_>>(),
        "other_elements": model
            .elements
            .iter()
            .skip(model.required_groups())
            .map(|e| json!({
                "name": e.name,
                "stiffness_n_m": e.stiffness_n_m,
                "damping_n_s_m": e.damping_n_s_m,
            }))
            .collect::<Vec<_>>(),
        "lumps": truck.lumps,
        "warnings": truck.warnings,
    }))
}
