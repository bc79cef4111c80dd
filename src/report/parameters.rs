//! The 7-DOF parameters derived from a truck, as `truckride params --json` prints them
//! (and the Python package returns them): a contract other tools read.

use serde_json::{Value, json};

use crate::linear::{HalfTruck, LinearError, THESIS_GROUPS};
use crate::vehicle::Truck;

/// The half truck's parameters (Table 4.2's names), its other elements, the lumps and
/// the truck's warnings.
pub fn parameters_json(truck: &Truck) -> Result<Value, LinearError> {
    let model = HalfTruck::from_truck(truck)?;
    Ok(json!({
        "preset": truck.variant.preset,
        "scenario": truck.variant.scenario,
        "parameters": model.parameters,
        "wheelbase_m": model.wheelbase_m,
        "other_elements": model
            .elements
            .iter()
            .skip(THESIS_GROUPS.len())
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
