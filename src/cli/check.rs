//! `truckride check`: the truck as truckride reads it (`truckride::report::check`).

use anyhow::Result;
use clap::Args;
use truckride::report::check::{Check, check};

use super::{TruckArgs, print_json};

#[derive(Debug, Args)]
pub struct CheckArgs {
    #[command(flatten)]
    truck: TruckArgs,
    /// Print JSON (`mass_kg`, `cg_m`, `axle_loads_n`, `elements`, `bodies`, `modes`,
    /// `warnings`).
    #[arg(long)]
    json: bool,
}

pub fn run(a: CheckArgs) -> Result<()> {
    let (truck, _) = a.truck.build_with_description()?;
    let c = check(&truck)?;
    if a.json {
        return print_json(&serde_json::to_value(&c)?);
    }
    super::warn(&c.warnings);
    text(&c)
}

fn text(c: &Check) -> Result<()> {
    outln!("{} (preset {})", c.truck, c.preset);
    outln!(
        "  mass {:.1} kg, CG at x {:.3}, y {:.3}, z {:.3} m",
        c.mass_kg,
        c.cg_m[0],
        c.cg_m[1],
        c.cg_m[2]
    );
    outln!("  static axle loads:");
    for (axle, load) in &c.axle_loads_n {
        let share = c.axle_load_shares[axle].as_f64().unwrap_or(f64::NAN);
        outln!(
            "     {:<12} {:>10.0} N  {:>5.1} %",
            axle,
            load.as_f64().unwrap_or(f64::NAN),
            100.0 * share
        );
    }
    outln!("  elements at rest (force compression positive; deflection = force / rate):");
    outln!(
        "     {:<28} {:<14} {:>11} {:>12} {:>10} {:>10}",
        "element",
        "law",
        "force N",
        "rate N/m",
        "defl. mm",
        "stop mm"
    );
    let mm = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{:.1}", 1e3 * v));
    for e in &c.elements {
        outln!(
            "     {:<28} {:<14} {:>11.0} {:>12.0} {:>10} {:>10}",
            e.name,
            e.law,
            e.static_force_n,
            e.rate_n_m,
            mm(e.static_deflection_m),
            mm(e.travel_to_stop_m)
        );
    }
    outln!("  bodies:");
    for b in &c.bodies {
        outln!(
            "     {:<22} {:>8.1} kg  CG ({:.3}, {:.3}, {:.3}) m  held by {}",
            b.name,
            b.mass_kg,
            b.cg_m[0],
            b.cg_m[1],
            b.cg_m[2],
            b.held_by.join(", ")
        );
    }
    for (title, modes) in [
        ("half truck", &c.modes.linear),
        ("linearised 3D truck", &c.modes.multibody),
    ] {
        outln!("  lowest modes, {title}:");
        for m in modes {
            match m.time_constant_s {
                Some(tau) => outln!("     {:<40} overdamped, time constant {tau:.4} s", m.name),
                None => outln!(
                    "     {:<40} {:>8.3} Hz  zeta {:.3}",
                    m.name,
                    m.undamped_hz,
                    m.damping_ratio
                ),
            }
        }
    }
    if c.warnings.is_empty() {
        outln!("  no warnings");
    }
    Ok(())
}
