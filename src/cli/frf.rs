//! `truckride frf`: frequency response of the half truck per unit road displacement.

use anyhow::{Result, bail};
use clap::{Args, ValueEnum};
use serde_json::json;
use truckride::dsp::frequency_grid;
use truckride::excitation::KMH_TO_M_S;
use truckride::linear::{FrfOutput, HalfTruck, HalfTruckDof, Quantity, RoadInput};

use super::{OutputArgs, TruckArgs, print_json};

#[derive(Debug, Clone, Copy, ValueEnum)]
enum InputArg {
    Front,
    Rear,
    Both,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum QuantityArg {
    Displacement,
    Velocity,
    Acceleration,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Spacing {
    Log,
    Linear,
}

/// Upper limit on `--points`.
const MAX_POINTS: usize = 1_000_000;

#[derive(Debug, Args)]
pub struct FrfArgs {
    #[command(flatten)]
    truck: TruckArgs,
    #[command(flatten)]
    out: OutputArgs,
    /// Road input: front axle, rear axle, or both (in phase, or delayed by the
    /// wheelbase at --speed-kmh).
    #[arg(long, value_enum, default_value = "both")]
    input: InputArg,
    /// Output: seat, cabin, chassis, front_axle, rear_axle, cabin_pitch,
    /// chassis_pitch, or an element group's deflection (GROUP or GROUP.deflection) or
    /// force (GROUP.force, e.g. tyre_front.force).
    #[arg(long, default_value = "seat")]
    output: String,
    /// Displacement, velocity or acceleration of the output.
    #[arg(long, value_enum, default_value = "displacement")]
    quantity: QuantityArg,
    /// Driving speed for --input both: the rear input lags by wheelbase / speed.
    #[arg(long, value_name = "KMH")]
    speed_kmh: Option<f64>,
    /// Lowest frequency, Hz.
    #[arg(long, default_value_t = 0.1)]
    fmin: f64,
    /// Highest frequency, Hz.
    #[arg(long, default_value_t = 20.0)]
    fmax: f64,
    /// Number of frequencies.
    #[arg(long, default_value_t = 500)]
    points: usize,
    /// Frequency spacing.
    #[arg(long, value_enum, default_value = "log")]
    spacing: Spacing,
}

fn parse_output(text: &str, model: &HalfTruck) -> Result<(FrfOutput, &'static str)> {
    for d in HalfTruckDof::ALL {
        if d.name() == text {
            return Ok((FrfOutput::Dof(d), if d.is_rotation() { "rad" } else { "m" }));
        }
    }
    let (group, what) = text.split_once('.').unwrap_or((text, "deflection"));
    let Some(i) = model.element_index(group) else {
        bail!(
            "--output '{text}': not a coordinate ({}) or an element group ({})",
            HalfTruckDof::ALL.map(|d| d.name()).join(", "),
            model
                .elements
                .iter()
                .map(|e| e.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        );
    };
    match what {
        "deflection" => Ok((FrfOutput::Deflection(i), "m")),
        "force" => Ok((FrfOutput::Force(i), "N")),
        other => bail!("--output '{text}': '{other}' is not deflection or force"),
    }
}

pub fn run(a: FrfArgs) -> Result<()> {
    let (truck, description) = a.truck.build_with_description()?;
    let model = HalfTruck::from_truck(&truck)?;
    let (output, unit) = parse_output(&a.output, &model)?;
    if !(a.fmin.is_finite() && a.fmax.is_finite() && a.fmin >= 0.0 && a.fmax > a.fmin) {
        bail!(
            "--fmin {} and --fmax {}: need 0 <= fmin < fmax, both finite",
            a.fmin,
            a.fmax
        );
    }
    if matches!(a.spacing, Spacing::Log) && a.fmin <= 0.0 {
        bail!("--fmin must be positive for --spacing log");
    }
    if !(2..=MAX_POINTS).contains(&a.points) {
        bail!("--points {}: between 2 and {MAX_POINTS}", a.points);
    }
    let input = match (a.input, a.speed_kmh) {
        (InputArg::Front, None) => RoadInput::Front,
        (InputArg::Rear, None) => RoadInput::Rear,
        (InputArg::Both, None) => RoadInput::Both { delay_s: 0.0 },
        (InputArg::Both, Some(v)) => RoadInput::at_speed(model.wheelbase_m, v * KMH_TO_M_S)?,
        (_, Some(_)) => bail!("--speed-kmh applies to --input both"),
    };
    let quantity = match a.quantity {
        QuantityArg::Displacement => Quantity::Displacement,
        QuantityArg::Velocity => Quantity::Velocity,
        QuantityArg::Acceleration => Quantity::Acceleration,
    };
    let mut set = truckride::output::OutputSet::new();
    super::register_inputs(&mut set, &description, None);
    a.out.declare(&mut set)?;
    let f = frequency_grid(a.fmin, a.fmax, a.points, matches!(a.spacing, Spacing::Log));
    let h = model.frequency_response(input, output, quantity, &f)?;
    let magnitude: Vec<f64> = h.iter().map(|z| z.norm()).collect();
    let phase_deg: Vec<f64> = h.iter().map(|z| z.arg().to_degrees()).collect();
    let unit = match quantity {
        Quantity::Displacement => format!("{unit}/m"),
        Quantity::Velocity => format!("{unit}/s per m"),
        Quantity::Acceleration => format!("{unit}/s^2 per m"),
    };
    a.out.stage_csv(&mut set, || {
        truckride::output::columns_csv(&[
            ("frequency_hz", &f),
            ("magnitude", &magnitude),
            ("phase_deg", &phase_deg),
        ])
    })?;
    set.commit()?;
    if a.out.json {
        return print_json(&json!({
            "input": format!("{:?}", a.input).to_lowercase(),
            "output": a.output,
            "quantity": format!("{:?}", a.quantity).to_lowercase(),
            "unit": unit,
            "speed_kmh": a.speed_kmh,
            "frequency_hz": f,
            "magnitude": magnitude,
            "phase_deg": phase_deg,
            "warnings": description.warnings(),
        }));
    }
    let (ipk, pk) =
        magnitude.iter().enumerate().fold(
            (0, 0.0),
            |acc, (i, m)| if *m > acc.1 { (i, *m) } else { acc },
        );
    outln!(
        "FRF {} {} per unit road displacement ({unit}), input {:?}{}",
        a.output,
        format!("{:?}", a.quantity).to_lowercase(),
        a.input,
        a.speed_kmh
            .map(|v| format!(" at {v} km/h"))
            .unwrap_or_default()
    );
    outln!("  peak {:.4} at {:.3} Hz", pk, f[ipk]);
    let stride = (f.len() / 20).max(1);
    outln!("  {:>10} {:>12} {:>10}", "f Hz", "magnitude", "phase deg");
    for i in (0..f.len()).step_by(stride) {
        outln!(
            "  {:>10.3} {:>12.5} {:>10.1}",
            f[i],
            magnitude[i],
            phase_deg[i]
        );
    }
    Ok(())
}
