//! `truckride frf`: frequency response of the half truck (or of the linearised 3D truck)
//! per unit road displacement; with `--rig`, the servo rig's own response from command to
//! plate displacement with the truck on it.

use anyhow::{Result, bail};
use clap::{Args, ValueEnum};
use serde_json::json;
use truckride::dsp::frequency_grid;
use truckride::linear::Quantity;

use super::{OutputArgs, TruckArgs, print_json};

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ModelArg {
    /// The half truck (7 DOF for two axles).
    Linear,
    /// The 3D truck, linearised about its static equilibrium.
    Multibody,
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

/// The highest frequency a response is given at, Hz.
pub const MAX_FRF_HZ: f64 = 1000.0;

/// Upper limit on `--points`.
const MAX_POINTS: usize = 1_000_000;

#[derive(Debug, Args)]
pub struct FrfArgs {
    #[command(flatten)]
    truck: TruckArgs,
    #[command(flatten)]
    out: OutputArgs,
    /// Which model: the 7-DOF half truck, or the linearised 3D truck.
    #[arg(long, value_enum, default_value = "linear")]
    model: ModelArg,
    /// Road input: one axle by its name (front, rear; front, drive_1, drive_2 on a
    /// three-axle truck), or both (every axle: in phase, or each delayed by its distance
    /// behind the front axle at --speed-kmh); for the 3D truck also plates,
    /// comma-separated (front_left,rear_right).
    #[arg(long, default_value = "both")]
    input: String,
    /// Output: seat, cabin, chassis, front_axle, rear_axle, cabin_pitch,
    /// chassis_pitch, or an element group's deflection (GROUP or GROUP.deflection) or
    /// force (GROUP.force, e.g. tyre_front.force); for the 3D truck also any of its
    /// channels (cabin_roll.angle_rad, driver_seat.acceleration_z_m_s2, ...).
    #[arg(long, default_value = "seat")]
    output: String,
    /// Displacement, velocity or acceleration of the output.
    #[arg(long, value_enum, default_value = "displacement")]
    quantity: QuantityArg,
    /// Driving speed for --input both: each axle's input lags the front's by its distance
    /// behind the front axle / speed.
    #[arg(long, value_name = "KMH")]
    speed_kmh: Option<f64>,
    /// Lowest frequency, Hz [default: 0.1; with --rig 0.5].
    #[arg(long)]
    fmin: Option<f64>,
    /// Highest frequency, Hz [default: 20; with --rig 40].
    #[arg(long)]
    fmax: Option<f64>,
    /// Measure the servo rig's own response, command to plate displacement, with the
    /// scene's truck on it (a periodic multisine on the plates of --input, simulated;
    /// beside it the actuator model with the linearised truck): its -3 dB bandwidth and
    /// phase lag at 10 Hz. The scene's rig runs in servo mode whatever its mode.
    #[arg(long)]
    rig: bool,
    /// With --rig: the scene whose truck, rig and time step to use [default:
    /// scenes/iso8608-class-c-60kmh-servo.toml].
    #[arg(long, value_name = "PATH")]
    scene: Option<std::path::PathBuf>,
    /// With --rig: the command's r.m.s., m.
    #[arg(long, default_value_t = 0.001, value_name = "M")]
    amplitude_m: f64,
    /// With --rig: the multisine's period, s (lines every 1 / period).
    #[arg(long, default_value_t = 2.0, value_name = "S")]
    period_s: f64,
    /// Number of frequencies.
    #[arg(long, default_value_t = 500)]
    points: usize,
    /// Frequency spacing.
    #[arg(long, value_enum, default_value = "log")]
    spacing: Spacing,
}

/// The frequencies asked for, checked.
fn frequencies(a: &FrfArgs) -> Result<Vec<f64>> {
    let (fmin, fmax) = band(a, (0.1, 20.0))?;
    if matches!(a.spacing, Spacing::Log) && fmin <= 0.0 {
        bail!("--fmin must be positive for --spacing log");
    }
    if !(2..=MAX_POINTS).contains(&a.points) {
        bail!("--points {}: between 2 and {MAX_POINTS}", a.points);
    }
    Ok(frequency_grid(
        fmin,
        fmax,
        a.points,
        matches!(a.spacing, Spacing::Log),
    ))
}

/// The band asked for, or the default, checked.
fn band(a: &FrfArgs, default: (f64, f64)) -> Result<(f64, f64)> {
    let (fmin, fmax) = (a.fmin.unwrap_or(default.0), a.fmax.unwrap_or(default.1));
    if !(fmin.is_finite() && fmax.is_finite() && fmin >= 0.0 && fmax > fmin) {
        bail!("--fmin {fmin} and --fmax {fmax}: need 0 <= fmin < fmax, both finite");
    }
    if fmax > MAX_FRF_HZ {
        bail!(
            "--fmax {fmax} Hz: at most {MAX_FRF_HZ} Hz (ISO 2631-1 weights to 80 Hz, and the models' bodies are rigid far below a kilohertz)"
        );
    }
    Ok((fmin, fmax))
}

/// `frf --rig`: the servo rig's response with the truck on it.
fn run_rig(a: &FrfArgs) -> Result<()> {
    use truckride::study::rig_frf::{self, RigFrfRequest};
    let path = a.scene.clone().unwrap_or_else(rig_frf::default_scene);
    let (scene, description) = a.truck.scene(Some(&path))?;
    let mut set = truckride::output::OutputSet::new();
    super::register_inputs(&mut set, &description, Some(&scene));
    a.out.declare(&mut set)?;
    let request = RigFrfRequest {
        input: &a.input,
        fmin_hz: a.fmin,
        fmax_hz: a.fmax,
        amplitude_m: a.amplitude_m,
        period_s: a.period_s,
    };
    let (frf, warnings) = rig_frf::on_scene(&scene, &description, &request)?;
    let mut columns: Vec<(String, Vec<f64>)> =
        vec![("frequency_hz".into(), frf.frequency_hz.clone())];
    for p in &frf.plates {
        for (what, v) in [
            ("magnitude", &p.magnitude),
            ("phase_deg", &p.phase_deg),
            ("analytic_magnitude", &p.analytic_magnitude),
            ("analytic_phase_deg", &p.analytic_phase_deg),
        ] {
            columns.push((format!("{}.{what}", p.plate), v.clone()));
        }
    }
    a.out.stage_csv(&mut set, || {
        let refs: Vec<(&str, &[f64])> = columns
            .iter()
            .map(|(n, v)| (n.as_str(), v.as_slice()))
            .collect();
        truckride::output::columns_csv(&refs)
    })?;
    super::commit_with(set, || {
        if a.out.json {
            return print_json(&rig_frf::json(&frf, &scene.path, &warnings));
        }
        outln!(
            "Servo rig, command to plate displacement, truck on the rig ({}): {} m r.m.s. multisine, {}-{} Hz every {} Hz, step {} s",
            scene.path.display(),
            frf.amplitude_m,
            frf.frequency_hz[0],
            frf.frequency_hz[frf.frequency_hz.len() - 1],
            1.0 / a.period_s,
            frf.time_step_s
        );
        let show = |v: Option<f64>, unit: &str| {
            v.map(|x| format!("{x:.2} {unit}"))
                .unwrap_or_else(|| "beyond the band".into())
        };
        outln!(
            "  {:<12} {:>18} {:>18} {:>18} {:>18}",
            "plate",
            "-3 dB bandwidth",
            "(model)",
            "lag at 10 Hz",
            "(model)"
        );
        for p in &frf.plates {
            outln!(
                "  {:<12} {:>18} {:>18} {:>18} {:>18}",
                p.plate,
                show(p.bandwidth_hz, "Hz"),
                show(p.analytic_bandwidth_hz, "Hz"),
                show(p.phase_lag_at_10_hz_deg, "deg"),
                show(p.analytic_phase_lag_at_10_hz_deg, "deg")
            );
        }
        Ok(())
    })
}

/// The FRF the options ask for, with the description it was built from.
struct Computed {
    f: Vec<f64>,
    magnitude: Vec<f64>,
    phase_deg: Vec<f64>,
    unit: String,
    output: String,
    description: truckride::vehicle::Description,
    /// The truck's warnings (its description's and its variant's).
    warnings: Vec<String>,
}

fn compute(a: &FrfArgs) -> Result<Computed> {
    if a.scene.is_some() {
        bail!("--scene applies to --rig");
    }
    let (truck, description) = a.truck.build_with_description()?;
    let f = frequencies(a)?;
    let quantity = match a.quantity {
        QuantityArg::Displacement => Quantity::Displacement,
        QuantityArg::Velocity => Quantity::Velocity,
        QuantityArg::Acceleration => Quantity::Acceleration,
    };
    let answer = truckride::report::frf::frf(
        &truck,
        &truckride::report::frf::FrfRequest {
            model: match a.model {
                ModelArg::Linear => truckride::report::frf::FrfModel::Linear,
                ModelArg::Multibody => truckride::report::frf::FrfModel::Multibody,
            },
            input: &a.input,
            output: &a.output,
            quantity,
            speed_kmh: a.speed_kmh,
            frequency_hz: &f,
        },
    )?;
    let (magnitude, phase_deg, unit, output) = (
        answer.magnitude,
        answer.phase_deg,
        answer.unit,
        answer.output,
    );
    Ok(Computed {
        f,
        magnitude,
        phase_deg,
        unit,
        output,
        warnings: truck.warnings.clone(),
        description,
    })
}

/// Exactly what `truckride frf --json` prints (not for --rig).
pub fn json(a: &FrfArgs) -> Result<serde_json::Value> {
    if a.rig {
        bail!("--rig runs a simulation of the rig; it is not part of this answer");
    }
    Ok(to_json(a, &compute(a)?))
}

fn to_json(a: &FrfArgs, c: &Computed) -> serde_json::Value {
    json!({
        "model": format!("{:?}", a.model).to_lowercase(),
        "input": a.input,
        "output": c.output,
        "quantity": format!("{:?}", a.quantity).to_lowercase(),
        "unit": c.unit,
        "speed_kmh": a.speed_kmh,
        "frequency_hz": c.f,
        "magnitude": c.magnitude,
        "phase_deg": c.phase_deg,
        "warnings": c.warnings,
    })
}

pub fn run(a: FrfArgs) -> Result<()> {
    if a.rig {
        return run_rig(&a);
    }
    let c = compute(&a)?;
    let Computed {
        f,
        magnitude,
        phase_deg,
        unit,
        output,
        description,
        ..
    } = &c;
    let mut set = truckride::output::OutputSet::new();
    super::register_inputs(&mut set, description, None);
    a.out.declare(&mut set)?;
    a.out.stage_csv(&mut set, || {
        truckride::output::columns_csv(&[
            ("frequency_hz", f),
            ("magnitude", magnitude),
            ("phase_deg", phase_deg),
        ])
    })?;
    super::commit_with(set, || {
        if a.out.json {
            return print_json(&to_json(&a, &c));
        }
        let (ipk, pk) =
            magnitude.iter().enumerate().fold(
                (0, 0.0),
                |acc, (i, m)| if *m > acc.1 { (i, *m) } else { acc },
            );
        outln!(
            "FRF {} {} per unit road displacement ({unit}), input {}{}",
            output,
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
    })
}
