//! The rig's own frequency response: from the command to the plate's displacement, with
//! the truck on the rig. Measured as a lab does, with a periodic multisine command
//! (every line `k / period` in a band, Schroeder phases) played on the servo rig under the
//! simulated (nonlinear) truck; after the transient, the ratio of the plate's spectrum to
//! the command's on each line over whole periods (no leakage, no window). Beside it the
//! actuator model's analytic response with the linearised truck as its load: per line the
//! four actuators' equations (`crate::rig::ServoActuator::loop_terms`) coupled through
//! the truck's dynamic stiffness at the plates (the tyre forces' response to each plate's
//! displacement), solved together.
//!
//! Reported per plate: the -3 dB bandwidth (the first line where the gain falls below
//! `1 / sqrt 2`, interpolated) and the phase lag at 10 Hz.

use std::f64::consts::TAU;

use nalgebra::{Complex, DMatrix, DVector};
use serde::Serialize;

use crate::excitation::{Excitation, TimeSignal, multisine_components};
use crate::multibody::{FrfInput, MultibodyError, MultibodyModel, Quantity, Simulation};
use crate::rig::{Rig, RigMode};
use crate::series::names;
use crate::vehicle::{MAX_PLATES, PerPlate, Plate};

type C64 = Complex<f64>;

/// How to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct RigFrfOptions {
    /// R.m.s. of the command, m.
    pub amplitude_m: f64,
    /// Lowest line, Hz.
    pub start_hz: f64,
    /// Highest line, Hz.
    pub end_hz: f64,
    /// Period of the multisine, s (lines every `1 / period_s`).
    pub period_s: f64,
    /// Periods let pass before measuring (the first is tapered in).
    pub settle_periods: usize,
    /// Periods measured.
    pub periods: usize,
    /// The plates commanded (in phase), in the rig's order (the entries past the rig's
    /// plates are not looked at).
    pub plates: PerPlate<bool>,
}

impl Default for RigFrfOptions {
    /// 1 mm r.m.s. on every plate, 0.5-30 Hz every 0.5 Hz, two periods of settling and
    /// four measured.
    fn default() -> Self {
        RigFrfOptions {
            amplitude_m: 0.001,
            start_hz: 0.5,
            end_hz: 30.0,
            period_s: 2.0,
            settle_periods: 2,
            periods: 4,
            plates: [true; MAX_PLATES],
        }
    }
}

/// One plate's response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlateFrf {
    /// The plate.
    pub plate: String,
    /// Measured gain, m/m, per line.
    pub magnitude: Vec<f64>,
    /// Measured phase, degrees (negative: the plate lags), per line.
    pub phase_deg: Vec<f64>,
    /// The actuator model's gain with the linearised truck.
    pub analytic_magnitude: Vec<f64>,
    /// Its phase, degrees.
    pub analytic_phase_deg: Vec<f64>,
    /// Measured -3 dB bandwidth, Hz (none within the band).
    pub bandwidth_hz: Option<f64>,
    /// Measured phase lag at 10 Hz, degrees (positive: the plate lags).
    pub phase_lag_at_10_hz_deg: Option<f64>,
    /// The analytic model's -3 dB bandwidth, Hz.
    pub analytic_bandwidth_hz: Option<f64>,
    /// The analytic model's phase lag at 10 Hz, degrees.
    pub analytic_phase_lag_at_10_hz_deg: Option<f64>,
}

/// The rig's frequency response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RigFrf {
    /// The lines, Hz.
    pub frequency_hz: Vec<f64>,
    /// The command's r.m.s., m.
    pub amplitude_m: f64,
    /// The physics (and controller) step, s.
    pub time_step_s: f64,
    /// Each commanded plate.
    pub plates: Vec<PlateFrf>,
}

/// Measures the rig's frequency response by simulation and sets the analytic one beside
/// it. The rig must be a servo rig.
pub fn measure(
    model: &MultibodyModel,
    rig: &Rig,
    time_step_s: f64,
    options: &RigFrfOptions,
) -> Result<RigFrf, MultibodyError> {
    if rig.mode != RigMode::Servo {
        return Err(MultibodyError::BadArgument(
            "the rig's frequency response needs a servo rig (an ideal rig's is 1 at every frequency)".into(),
        ));
    }
    let o = options;
    if !(o.amplitude_m > 0.0 && o.period_s > 0.0 && o.periods > 0 && o.start_hz > 0.0) {
        return Err(MultibodyError::BadArgument(format!(
            "amplitude {} m, period {} s and {} periods must be positive, the band start {} Hz too",
            o.amplitude_m, o.period_s, o.periods, o.start_hz
        )));
    }
    let components = multisine_components(o.amplitude_m, o.start_hz, o.end_hz, o.period_s, None);
    if components.is_empty() {
        return Err(MultibodyError::BadArgument(format!(
            "no line k / {} s between {} and {} Hz",
            o.period_s, o.start_hz, o.end_hz
        )));
    }
    // The multisine's peak within every measured plate's stroke: beyond it the servo
    // meets its end stops, and what is measured is not the rig's response.
    let peak_m = multisine_peak_m(&components, o.period_s);
    for (k, a) in rig.actuators.iter().enumerate() {
        if !o.plates[k] {
            continue;
        }
        let room = a.limits.upper_m.min(-a.limits.lower_m);
        if peak_m > room {
            return Err(MultibodyError::BadArgument(format!(
                "amplitude {} m (r.m.s.) peaks at {peak_m:.4} m, beyond plate {}'s stroke of +-{room} m: lower the amplitude (about {:.4} m r.m.s. fits)",
                o.amplitude_m,
                rig.plates.name(a.plate),
                o.amplitude_m * room / peak_m
            )));
        }
    }
    let frequency_hz: Vec<f64> = components.iter().map(|c| c.1).collect();
    let command = Excitation::signal(
        TimeSignal::Multisine {
            components: std::sync::Arc::new(components),
            start_s: 0.0,
            taper_s: o.period_s,
        },
        &(rig.plates.iter())
            .filter(|p| o.plates[p.index()])
            .collect::<Vec<_>>(),
    );
    let duration = (o.settle_periods + o.periods) as f64 * o.period_s;
    let run = Simulation::on_rig(model, rig, time_step_s)?.run(&command, duration, 1, 0)?;
    let series = &run.series;
    let t = &series.time_s;
    let from = t
        .iter()
        .position(|&x| x >= o.settle_periods as f64 * o.period_s - 1e-9)
        .unwrap_or(0);
    let per_period = (o.period_s / time_step_s).round() as usize;
    let to = (from + o.periods * per_period).min(t.len());
    let dft = |x: &[f64], f: f64| -> C64 {
        (from..to)
            .map(|i| C64::from_polar(x[i], -TAU * f * t[i]))
            .sum()
    };
    let analytic = analytic(model, rig, &frequency_hz, o.plates)?;
    let mut plates = Vec::new();
    for p in rig.plates.iter() {
        if !o.plates[p.index()] {
            continue;
        }
        let name = rig.plates.name(p);
        let x = series
            .channel("multibody", &names::plate(&name))
            .map_err(|e| MultibodyError::BadArgument(e.to_string()))?;
        let c = series
            .channel("multibody", &names::plate_command(&name))
            .map_err(|e| MultibodyError::BadArgument(e.to_string()))?;
        let h: Vec<C64> = frequency_hz
            .iter()
            .map(|&f| dft(x, f) / dft(c, f))
            .collect();
        let a = &analytic[p.index()];
        plates.push(PlateFrf {
            plate: name,
            magnitude: h.iter().map(|z| z.norm()).collect(),
            phase_deg: unwrap_deg(&h),
            analytic_magnitude: a.iter().map(|z| z.norm()).collect(),
            analytic_phase_deg: unwrap_deg(a),
            bandwidth_hz: bandwidth_hz(&frequency_hz, &h),
            phase_lag_at_10_hz_deg: phase_lag_deg(&frequency_hz, &h, 10.0),
            analytic_bandwidth_hz: bandwidth_hz(&frequency_hz, a),
            analytic_phase_lag_at_10_hz_deg: phase_lag_deg(&frequency_hz, a, 10.0),
        });
    }
    Ok(RigFrf {
        frequency_hz,
        amplitude_m: o.amplitude_m,
        time_step_s,
        plates,
    })
}

/// The actuator model's response of each plate to a unit command on the `commanded`
/// plates (in phase), with the linearised truck as the load: per frequency, the
/// actuators' equations with the truck's dynamic stiffness `Z_ij` (the dynamic force of
/// the tyres on plate `i` per unit displacement of plate `j`) between them.
pub fn analytic(
    model: &MultibodyModel,
    rig: &Rig,
    frequency_hz: &[f64],
    commanded: PerPlate<bool>,
) -> Result<Vec<Vec<C64>>, MultibodyError> {
    // The plates on a servo that the model has.
    let active: Vec<usize> = (0..rig.actuators.len())
        .filter(|&k| {
            rig.actuators[k].servo.is_some() && !model.tyres_on_plate(Plate::at(k)).is_empty()
        })
        .collect();
    let n = active.len();
    // z[i][j][f]: tyres on plate active[i] per unit displacement of plate active[j].
    let mut z = vec![vec![vec![C64::new(0.0, 0.0); frequency_hz.len()]; n]; n];
    for (j, &pj) in active.iter().enumerate() {
        let mut plates = [false; MAX_PLATES];
        plates[pj] = true;
        let input = FrfInput::in_phase(plates);
        for (i, &pi) in active.iter().enumerate() {
            for tyre in model.tyres_on_plate(Plate::at(pi)) {
                let h = model.frequency_response(
                    input,
                    &names::force(&tyre),
                    Quantity::Displacement,
                    frequency_hz,
                )?;
                for (f, v) in h.into_iter().enumerate() {
                    z[i][j][f] += v;
                }
            }
        }
    }
    let mut out: Vec<Vec<C64>> = vec![Vec::new(); rig.actuators.len()];
    for (f, &hz) in frequency_hz.iter().enumerate() {
        let w = TAU * hz;
        let mut a = DMatrix::<C64>::zeros(n, n);
        let mut b = DVector::<C64>::zeros(n);
        for (i, &pi) in active.iter().enumerate() {
            let servo = rig.actuators[pi].servo.expect("a servo plate");
            let t = servo.loop_terms(w);
            for j in 0..n {
                a[(i, j)] = z[i][j][f] * t.compliance;
            }
            a[(i, i)] += t.mass * t.compliance + t.flow + t.drive;
            if commanded[pi] {
                b[i] = t.drive;
            }
        }
        let x = a.lu().solve(&b).ok_or_else(|| {
            MultibodyError::BadArgument(format!("the rig's equations are singular at {hz} Hz"))
        })?;
        for (i, &pi) in active.iter().enumerate() {
            out[pi].push(x[i]);
        }
    }
    Ok(out)
}

/// The phases of a response in degrees, unwrapped along the lines.
fn unwrap_deg(h: &[C64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(h.len());
    for z in h {
        let mut p = z.arg().to_degrees();
        if let Some(&prev) = out.last() {
            while p - prev > 180.0 {
                p -= 360.0;
            }
            while p - prev < -180.0 {
                p += 360.0;
            }
        }
        out.push(p);
    }
    out
}

/// The first frequency where the gain falls below `1 / sqrt 2` (-3 dB), interpolated
/// between lines in dB.
pub fn bandwidth_hz(f: &[f64], h: &[C64]) -> Option<f64> {
    let db = |z: &C64| 20.0 * z.norm().log10();
    let target = -10.0 * 2f64.log10();
    for i in 1..h.len() {
        let (a, b) = (db(&h[i - 1]), db(&h[i]));
        if a >= target && b < target {
            return Some(f[i - 1] + (f[i] - f[i - 1]) * (a - target) / (a - b));
        }
    }
    None
}

/// The phase lag (degrees, positive when the plate lags) at `at_hz`, interpolated between
/// lines of the unwrapped phase.
pub fn phase_lag_deg(f: &[f64], h: &[C64], at_hz: f64) -> Option<f64> {
    let p = unwrap_deg(h);
    let i = f.iter().position(|&x| x >= at_hz)?;
    if i == 0 {
        return (f[0] == at_hz).then(|| -p[0]);
    }
    let u = (at_hz - f[i - 1]) / (f[i] - f[i - 1]);
    Some(-(p[i - 1] + u * (p[i] - p[i - 1])))
}

/// What `frf --rig` asks for, as a user gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct RigFrfRequest<'a> {
    /// The plates commanded: `front`, `rear`, `both` or a comma-separated list.
    pub input: &'a str,
    /// Lowest line, Hz (default 0.5; never below one line, `1 / period_s`).
    pub fmin_hz: Option<f64>,
    /// Highest line, Hz (default 40).
    pub fmax_hz: Option<f64>,
    /// The command's r.m.s., m.
    pub amplitude_m: f64,
    /// The multisine's period, s.
    pub period_s: f64,
}

/// The scene `frf --rig` uses when none is named: the class C road on the servo rig.
pub fn default_scene() -> std::path::PathBuf {
    crate::scene::Scene::default_path().with_file_name("iso8608-class-c-60kmh-servo.toml")
}

/// `frf --rig`: the scene's truck on its rig, run in servo mode whatever the scene's mode,
/// measured as `request` asks. Returns the response and the truck's warnings.
pub fn on_scene(
    scene: &crate::scene::Scene,
    description: &crate::vehicle::Description,
    request: &RigFrfRequest,
) -> Result<(RigFrf, Vec<String>), super::StudyError> {
    use super::StudyError::Argument;
    let (fmin, fmax) = (
        request.fmin_hz.unwrap_or(0.5),
        request.fmax_hz.unwrap_or(40.0),
    );
    if !(fmin.is_finite() && fmax.is_finite() && fmin >= 0.0 && fmax > fmin) {
        return Err(Argument(format!(
            "fmin {fmin} Hz and fmax {fmax} Hz: need 0 <= fmin < fmax, both finite"
        )));
    }
    let nyquist = 0.5 / scene.time_step_s;
    if fmax > nyquist {
        return Err(Argument(format!(
            "fmax {fmax} Hz: above the physics step's Nyquist frequency ({nyquist} Hz at time_step_s = {} s), the rig's response is not measured",
            scene.time_step_s
        )));
    }
    let (amplitude_m, period_s) = (request.amplitude_m, request.period_s);
    if !(amplitude_m.is_finite() && amplitude_m > 0.0) {
        return Err(Argument(format!(
            "amplitude {amplitude_m} m: must be positive"
        )));
    }
    if !(period_s.is_finite() && period_s > 0.0 && period_s <= 100.0) {
        return Err(Argument(format!(
            "period {period_s} s: must be positive and at most 100 s"
        )));
    }
    let mut scene = scene.clone();
    scene.rig.mode = RigMode::Servo;
    let truck = scene
        .truck(description)
        .map_err(crate::run::RunError::from)?;
    let options = RigFrfOptions {
        amplitude_m,
        start_hz: fmin.max(1.0 / period_s),
        end_hz: fmax,
        period_s,
        plates: crate::report::frf::plates_of(request.input, &truck.plates)
            .map_err(|e| Argument(e.to_string()))?,
        ..RigFrfOptions::default()
    };
    let rig = scene
        .rig(&truck, description)
        .map_err(crate::run::RunError::from)?;
    let model =
        MultibodyModel::from_truck(&truck, scene.effects).map_err(crate::run::RunError::from)?;
    let frf =
        measure(&model, &rig, scene.time_step_s, &options).map_err(crate::run::RunError::from)?;
    Ok((frf, truck.warnings.clone()))
}

/// The largest displacement of a multisine (amplitude, frequency, phase of each line)
/// over one period, m, sampled finely enough for its highest line.
fn multisine_peak_m(components: &[(f64, f64, f64)], period_s: f64) -> f64 {
    let fmax = components.iter().map(|c| c.1).fold(0.0, f64::max);
    let n = ((period_s * fmax * 32.0).ceil() as usize).clamp(64, 1 << 20);
    (0..n)
        .map(|i| {
            let t = period_s * i as f64 / n as f64;
            components
                .iter()
                .map(|(a, f, ph)| a * (std::f64::consts::TAU * f * t + ph).sin())
                .sum::<f64>()
                .abs()
        })
        .fold(0.0, f64::max)
}

/// `frf --rig --json`: the response, the scene and the truck's warnings.
pub fn json(frf: &RigFrf, scene: &std::path::Path, warnings: &[String]) -> serde_json::Value {
    let mut v = serde_json::to_value(frf).unwrap_or_default();
    v["scene"] = serde_json::json!(scene.display().to_string());
    v["warnings"] = serde_json::json!(warnings);
    v
}
