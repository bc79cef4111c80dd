//! The fields the explorer's page edits, from the truck loaded: the ride parameters of the
//! groups the half truck has and the masses of the bodies it moves (`GET /api/fields`).

use std::sync::Arc;

use axum::Json;
use axum::extract::{RawQuery, State as Shared};
use serde_json::json;
use truckride::study::sweep::Constraints;

use super::State;
use super::api::{ApiResult, blocking, cli_args, pairs, parse};
use crate::cli::TruckArgs;

/// A field the page edits: `NAME.FIELD`, what it is, its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct EditableField {
    /// `GROUP.FIELD` or `LINK.mass`, as `--set` takes it.
    pub key: String,
    /// What it is, for a person.
    pub label: String,
    /// Its unit.
    pub unit: String,
}

/// The parameters of a law that set the ride: its vertical (or torsional) rate, damping
/// and friction, the half truck's k and c; not its bushing rates, stops or grip.
const RIDE_PARAMETERS: [&str; 7] = [
    "k",
    "c",
    "c_rebound",
    "c_compression",
    "friction_n",
    "k_roll",
    "c_roll",
];

/// The fields the page edits, from the truck loaded (not a fixed list, so that each truck
/// offers its own elements): the ride parameters of the groups the half truck has (its
/// k1..k7 and the dampers and friction beside them), then the masses of the bodies the
/// half truck moves.
pub fn editable_fields(truck: &truckride::vehicle::Truck) -> Vec<EditableField> {
    let mut out = Vec::new();
    for g in truck.half_truck_groups() {
        let Some(e) = truck.group(g).next() else {
            continue;
        };
        for f in e
            .law
            .fields()
            .into_iter()
            .filter(|f| RIDE_PARAMETERS.contains(&f.name) && f.value.is_finite())
        {
            out.push(EditableField {
                key: format!("{g}.{}", f.name),
                label: format!("{}: {}", g.replace('_', " "), f.meaning),
                unit: f.unit.to_string(),
            });
        }
    }
    let mut bodies: Vec<&str> = Vec::new();
    for b in &truck.bodies {
        let lumped = truck.half_truck_body(&b.name);
        if b.role.is_dynamic() && lumped == b.name && !bodies.contains(&b.name.as_str()) {
            bodies.push(&b.name);
        }
    }
    for b in bodies {
        out.push(EditableField {
            key: format!("{b}.mass"),
            label: format!("{} mass", b.replace('_', " ")),
            unit: "kg".into(),
        });
    }
    out
}

fn field_value(truck: &truckride::vehicle::Truck, key: &str) -> Option<f64> {
    let (target, field) = key.rsplit_once('.')?;
    if field == "mass" {
        return truck.body(target).map(|b| b.mass_kg);
    }
    truck.group(target).next().and_then(|e| e.law.get(field))
}

/// `GET /api/fields`: every field the page edits with its value in the current design
/// and in the base design (the preset and scenario without the overrides).
pub async fn fields(Shared(state): Shared<Arc<State>>, RawQuery(q): RawQuery) -> ApiResult {
    let args = cli_args(&state, "fields", &pairs(q), &[])?;
    #[derive(Debug, clap::Args)]
    struct Only {
        #[command(flatten)]
        truck: TruckArgs,
    }
    let a: Only = parse(args)?;
    blocking(move || {
        let (truck, description) = a.truck.build_with_description()?;
        let base_args = TruckArgs {
            set: Vec::new(),
            ..a.truck.clone()
        };
        let (base, _) = base_args.build_with_description()?;
        let limits = Constraints::for_truck(&truck);
        Ok(Json(json!({
            "preset": truck.variant.preset,
            "scenario": truck.variant.scenario,
            "fields": editable_fields(&base).iter().map(|f| json!({
                "key": f.key,
                "label": f.label,
                "unit": f.unit,
                "value": field_value(&truck, &f.key),
                "base": field_value(&base, &f.key),
            })).collect::<Vec<_>>(),
            "rattle_space_m": limits.max_travel_m,
            "min_seat_hz": limits.min_seat_hz,
            // The loaded description's own presets and design scenarios.
            "presets": description.presets().iter().map(|p| p.name.clone()).collect::<Vec<_>>(),
            "scenarios": description.scenarios().iter().map(|s| s.number).collect::<Vec<u32>>(),
        })))
    })
    .await
}
