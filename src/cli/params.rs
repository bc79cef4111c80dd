//! `truckride params`: the 7-DOF parameters derived from the description.

use anyhow::Result;
use clap::Args;
use truckride::linear::{HalfTruck, HalfTruckParameters, THESIS_GROUPS};

use super::{TruckArgs, print_json};

#[derive(Debug, Args)]
pub struct ParamsArgs {
    #[command(flatten)]
    truck: TruckArgs,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

/// Exactly what `truckride params --json` prints.
pub fn json(a: &ParamsArgs) -> Result<serde_json::Value> {
    let (truck, _) = a.truck.build_with_description()?;
    Ok(truckride::report::parameters::parameters_json(&truck)?)
}

pub fn run(a: ParamsArgs) -> Result<()> {
    if a.json {
        return print_json(&json(&a)?);
    }
    let (truck, _) = a.truck.build_with_description()?;
    let model = HalfTruck::from_truck(&truck)?;
    outln!(
        "{}-DOF half truck derived from {} (preset {})",
        model.n_dof(),
        truck.truck_file.display(),
        truck.variant.preset
    );
    match model.parameters {
        Some(p) => thesis_table(&p, model.wheelbase_m)?,
        None => any_axles(&model)?,
    }
    let others: Vec<_> = model
        .elements
        .iter()
        .skip(model.required_groups())
        .collect();
    if !others.is_empty() {
        outln!("  other elements of the half truck (per side):");
        for e in others {
            outln!(
                "     {:<21} {:>10.0} N/m       {:>8.0} N s/m",
                e.name,
                e.stiffness_n_m,
                e.damping_n_s_m
            );
        }
    }
    if !truck.lumps.is_empty() {
        outln!("  lumped (moving rigidly with a body of the half truck):");
        for l in &truck.lumps {
            outln!("     {} with the {}: {}", l.link, l.into, l.why);
        }
    }
    Ok(())
}

/// Table 4.2's parameters, for a truck of the thesis' layout.
fn thesis_table(p: &HalfTruckParameters, wheelbase_m: f64) -> Result<()> {
    outln!(
        "  m1 front axle   {:>10.1} kg      I3 chassis pitch {:>8.1} kg m^2",
        p.m1_kg,
        p.i3_kg_m2
    );
    outln!(
        "  m2 rear axle    {:>10.1} kg      I4 cabin pitch   {:>8.1} kg m^2",
        p.m2_kg,
        p.i4_kg_m2
    );
    outln!("  m3 chassis      {:>10.1} kg", p.m3_kg);
    outln!("  m4 cabin        {:>10.1} kg", p.m4_kg);
    outln!("  m5 seat+driver  {:>10.1} kg", p.m5_kg);
    for (i, g) in THESIS_GROUPS.iter().enumerate() {
        outln!(
            "  k{n} {g:<18} {:>10.0} N/m    c{n} {:>8.0} N s/m",
            p.k_n_m[i],
            p.c_n_s_m[i],
            n = i + 1
        );
    }
    outln!(
        "  L1 {:.3} m  L2 {:.3} m  L3 {:.3} m  L4 {:.3} m  wheelbase {wheelbase_m:.3} m",
        p.l1_m,
        p.l2_m,
        p.l3_m,
        p.l4_m,
    );
    Ok(())
}

/// Any half truck's coordinates (each with its mass or pitch inertia) and the groups every
/// half truck has, per side.
fn any_axles(model: &HalfTruck) -> Result<()> {
    outln!(
        "  axles: {}",
        model
            .axles
            .iter()
            .map(|a| format!("{} ({:.3} m behind the front)", a.name, a.behind_front_m))
            .collect::<Vec<_>>()
            .join(", ")
    );
    outln!("  coordinates (per side):");
    for (i, d) in model.dofs().into_iter().enumerate() {
        let (value, unit) = (
            model.mass[(i, i)],
            if d.is_rotation() { "kg m^2" } else { "kg" },
        );
        outln!(
            "     {:<4} {:<16} {value:>10.1} {unit}",
            model.dof_symbol(d),
            model.dof_name(d)
        );
    }
    outln!("  groups (per side):");
    for e in model.elements.iter().take(model.required_groups()) {
        outln!(
            "     {:<21} {:>10.0} N/m       {:>8.0} N s/m",
            e.name,
            e.stiffness_n_m,
            e.damping_n_s_m
        );
    }
    Ok(())
}
