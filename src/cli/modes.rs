//! `truckride modes`: natural frequencies, damping ratios and shapes of the half truck.

use anyhow::Result;
use clap::Args;
use truckride::linear::HalfTruck;
use truckride::report::modes::ModeRow;

use super::{TruckArgs, print_json};

#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum ModelArg {
    /// The half truck (7 DOF for two axles).
    Linear,
    /// The 3D truck, linearised about its static equilibrium (every effect that is linear
    /// there on, preload geometry included).
    Multibody,
}

#[derive(Debug, Args)]
pub struct ModesArgs {
    #[command(flatten)]
    truck: TruckArgs,
    /// Which model.
    #[arg(long, value_enum, default_value = "linear")]
    model: ModelArg,
    /// The 3D truck without the preloads' geometric stiffness (a scene's `[multibody]
    /// preload_geometry = false`: the weight's pendulum stiffness above the mounts left
    /// out), to set beside a model whose springs carry no preload.
    #[arg(long)]
    no_preload_geometry: bool,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// The half truck has no preloads' geometry to leave out.
fn check(a: &ModesArgs) -> Result<()> {
    if a.no_preload_geometry && matches!(a.model, ModelArg::Linear) {
        anyhow::bail!(
            "--no-preload-geometry: the half truck has no preloads' geometry (a 3D truck's effect: add --model multibody)"
        );
    }
    Ok(())
}

/// Exactly what `truckride modes --json` prints.
pub fn json(a: &ModesArgs) -> Result<serde_json::Value> {
    check(a)?;
    let (truck, _) = a.truck.build_with_description()?;
    Ok(match a.model {
        ModelArg::Multibody => {
            truckride::report::modal::multibody_modes_json(&truck, !a.no_preload_geometry)?
        }
        ModelArg::Linear => truckride::report::modal::linear_modes_json(&truck)?,
    })
}

pub fn run(a: ModesArgs) -> Result<()> {
    check(&a)?;
    if a.json {
        return print_json(&json(&a)?);
    }
    let (truck, _) = a.truck.build_with_description()?;
    if let ModelArg::Multibody = a.model {
        return multibody(&truck, !a.no_preload_geometry);
    }

    let model = HalfTruck::from_truck(&truck)?;
    let modes = model.modes()?;
    // A heavily damped cabin suspension has no lightly damped seat mode: say so.
    let seat_hz = modes.seat_damped_hz();
    outln!(
        "Modes of the {}-DOF half truck (preset {}{})",
        model.n_dof(),
        truck.variant.preset,
        truck
            .variant
            .scenario
            .map(|n| format!(", scenario {n}"))
            .unwrap_or_default()
    );
    let rows: Vec<ModeRow> = modes
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| ModeRow {
            damped_hz: m.damped_hz,
            undamped_hz: m.undamped_hz,
            damping_ratio: m.damping_ratio,
            time_constant_s: m.time_constant_s,
            detail: m
                .shape
                .iter()
                .map(|z| format!("{:>6.3}", z.re))
                .collect::<Vec<_>>()
                .join(" "),
            seat: Some(i) == modes.seat,
        })
        .collect();
    outln!("  mode shapes over q, the largest component 1:");
    let detail = model
        .dofs()
        .into_iter()
        .map(|d| format!("{:>6}", model.dof_symbol(d)))
        .collect::<Vec<_>>()
        .join(" ");
    super::emit(&truckride::report::modes::table(&detail, &rows))?;
    match seat_hz {
        Some(hz) => outln!("seat damped natural frequency: {hz:.4} Hz"),
        None => outln!(
            "no lightly damped seat mode (damping ratio below {} with at least {} of the kinetic energy in the seat)",
            truckride::linear::SEAT_MODE_MAX_DAMPING_RATIO,
            truckride::linear::SEAT_MODE_MIN_ENERGY_FRACTION
        ),
    }
    Ok(())
}

/// The modes of the linearised 3D truck: every mode with a name from its dominant motion.
fn multibody(truck: &truckride::vehicle::Truck, preload_geometry: bool) -> Result<()> {
    let modes = truckride::report::modal::multibody_modes(truck, preload_geometry)?;
    let names = truckride::report::mode_names::names(&modes);
    outln!(
        "Modes of the linearised 3D truck (preset {}{})",
        truck.variant.preset,
        truck
            .variant
            .scenario
            .map(|n| format!(", scenario {n}"))
            .unwrap_or_default()
    );
    let rows: Vec<ModeRow> = modes
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| ModeRow {
            damped_hz: m.damped_hz,
            undamped_hz: m.undamped_hz,
            damping_ratio: m.damping_ratio,
            time_constant_s: m.time_constant_s,
            detail: names[i].clone(),
            seat: Some(i) == modes.seat,
        })
        .collect();
    super::emit(&truckride::report::modes::table("dominant motion", &rows))?;
    match modes.seat_damped_hz() {
        Some(hz) => outln!("seat damped natural frequency: {hz:.4} Hz"),
        None => outln!("no lightly damped seat mode"),
    }
    Ok(())
}
