//! The time series: both models' seat acceleration in one plot with the running Wk a_w,
//! the cabin's acceleration, pitch and roll, every element's travel against its limits,
//! the tyre loads with the instants a tyre is off its plate, the plates (the rig's
//! command against what the plates did, the actuators' forces and load cells).

use super::*;

/// Sends one or more scalar series that share their times (one line each), with their
/// names and colour, every `every`-th sample.
pub(crate) fn scalar_series(
    rec: &RecordingStream,
    path: &str,
    lines: &[(&str, &[f64])],
    rgba: [u8; 4],
    time_s: &[f64],
    every: usize,
) -> LogResult<()> {
    if lines.is_empty() {
        return Ok(());
    }
    let color = rerun::Color::from_unmultiplied_rgba(rgba[0], rgba[1], rgba[2], rgba[3]);
    rec.log_static(
        path,
        &rerun::SeriesLines::new()
            .with_names(lines.iter().map(|l| l.0.to_string()))
            .with_colors(std::iter::repeat_n(color, lines.len())),
    )?;
    let rows: Vec<usize> = (0..time_s.len()).step_by(every.max(1)).collect();
    let values = rows.iter().flat_map(|&i| lines.iter().map(move |l| l.1[i]));
    rec.send_columns(
        path,
        [time_column(rows.iter().map(|&i| time_s[i]))],
        rerun::Scalars::new(values).columns(std::iter::repeat_n(lines.len(), rows.len()))?,
    )?;
    Ok(())
}

pub(crate) fn as_lines<'a>(v: &'a [(String, &'a [f64])]) -> Vec<(&'a str, &'a [f64])> {
    v.iter().map(|(n, d)| (n.as_str(), *d)).collect()
}

/// Logs a model's series: accelerations at the full output rate, the rest (travel,
/// loads, angles, plates) at `every`-th sample.
pub(crate) fn log_series(
    rec: &RecordingStream,
    truck: &Truck,
    kind: ModelKind,
    s: &Series,
    every: usize,
    with_plates: bool,
) -> LogResult<()> {
    let m = kind.as_str();
    let rgba = model_rgba(kind);
    let t = &s.time_s;
    for (plot, channel, stride) in [
        ("seat_acceleration", names::SEAT_ACCELERATION, 1),
        ("cabin_acceleration", names::CABIN_ACCELERATION, every),
        ("cabin_angles/pitch", names::CABIN_PITCH, every),
        ("cabin_angles/roll", "cabin_roll.angle_rad", every),
    ] {
        if let Some(v) = s.get(channel) {
            scalar_series(rec, &series_entity(plot, kind), &[(m, v)], rgba, t, stride)?;
        }
    }
    if let Some(a) = s.get(names::SEAT_ACCELERATION)
        && let Ok(running) = comfort::running_rms(a, Weighting::Wk, 1.0 / s.step_s())
    {
        scalar_series(
            rec,
            &series_entity("seat_running_a_w", kind),
            &[(m, &running)],
            rgba,
            t,
            every,
        )?;
    }
    // Every element's travel in one entity per model, every tyre's load in another: the
    // half truck has each group, the 3D truck each element.
    let mut travel: Vec<(String, &[f64])> = Vec::new();
    let mut loads: Vec<(String, &[f64])> = Vec::new();
    let mut tyres: Vec<String> = Vec::new();
    for g in truck.groups() {
        if !truck.group(g).all(|e| e.role.is_vertical_spring()) {
            continue;
        }
        let is_tyre = truck.group(g).all(|e| e.role == ElementRole::Tyre);
        let channels: Vec<String> = if kind != ModelKind::Linear {
            truck.group(g).map(|e| e.name.clone()).collect()
        } else {
            vec![g.to_string()]
        };
        for c in channels {
            if let Some(d) = s.get(&names::deflection(&c)) {
                travel.push((format!("{m} {c}"), d));
            }
            if is_tyre {
                if let Some(l) = s.get(&names::tyre_load(&c)) {
                    loads.push((format!("{m} {c}"), l));
                }
                tyres.push(c);
            }
        }
    }
    scalar_series(
        rec,
        &series_entity("travel", kind),
        &as_lines(&travel),
        rgba,
        t,
        every,
    )?;
    scalar_series(
        rec,
        &series_entity("tyre_force", kind),
        &as_lines(&loads),
        rgba,
        t,
        every,
    )?;
    for c in &tyres {
        let Some(contact) = s.get(&format!("tyre.{c}.contact")) else {
            continue;
        };
        let lifted: Vec<usize> = (0..contact.len())
            .step_by(every.max(1))
            .filter(|&i| contact[i] < 0.5)
            .collect();
        if lifted.is_empty() {
            continue;
        }
        let path = format!("plots/tyre_force/lift_off/{c}");
        rec.log_static(
            path.as_str(),
            &rerun::SeriesPoints::new()
                .with_names([format!("{c} off its plate")])
                .with_colors([rerun::Color::from_rgb(220, 30, 30)])
                .with_marker_sizes([3.0f32]),
        )?;
        rec.send_columns(
            path.as_str(),
            [time_column(lifted.iter().map(|&i| t[i]))],
            rerun::Scalars::new(lifted.iter().map(|_| 0.0)).columns_of_unit_batches()?,
        )?;
    }
    if with_plates {
        let plates: Vec<(&str, &[f64])> = (s.plate_names().into_iter())
            .filter_map(|p| s.get(&names::plate(p)).map(|z| (p, z)))
            .collect();
        scalar_series(rec, "plots/plates", &plates, [90, 90, 90, 255], t, every)?;
    }
    log_rig(rec, s, every)
}

/// The rig's channels of a run that has them (the 3D truck's): each plate's command
/// against its displacement, and its actuator's force against its load cell.
fn log_rig(rec: &RecordingStream, s: &Series, every: usize) -> LogResult<()> {
    let t = &s.time_s;
    let mut command: Vec<(String, &[f64])> = Vec::new();
    let mut achieved: Vec<(String, &[f64])> = Vec::new();
    let mut actuator: Vec<(String, &[f64])> = Vec::new();
    let mut cell: Vec<(String, &[f64])> = Vec::new();
    for n in s.plate_names() {
        let (Some(c), Some(x), Some(f), Some(l)) = (
            s.get(&names::plate_command(n)),
            s.get(&names::plate(n)),
            s.get(&names::plate_actuator_force(n)),
            s.get(&names::plate_force(n)),
        ) else {
            continue;
        };
        command.push((format!("{n} command"), c));
        achieved.push((format!("{n} achieved"), x));
        actuator.push((format!("{n} actuator"), f));
        cell.push((format!("{n} load cell"), l));
    }
    scalar_series(
        rec,
        "plots/rig/command",
        &as_lines(&command),
        [150, 150, 150, 255],
        t,
        every,
    )?;
    scalar_series(
        rec,
        "plots/rig/achieved",
        &as_lines(&achieved),
        [230, 120, 20, 255],
        t,
        every,
    )?;
    scalar_series(
        rec,
        "plots/rig_force/actuator",
        &as_lines(&actuator),
        [230, 120, 20, 255],
        t,
        every,
    )?;
    scalar_series(
        rec,
        "plots/rig_force/load_cell",
        &as_lines(&cell),
        [40, 120, 200, 255],
        t,
        every,
    )?;
    Ok(())
}

/// Each element's travel limits, as lines across the run.
pub(crate) fn log_limits(
    rec: &RecordingStream,
    truck: &Truck,
    series: Option<&Series>,
) -> LogResult<()> {
    let Some(s) = series else { return Ok(()) };
    let (Some(&t0), Some(&t1)) = (s.time_s.first(), s.time_s.last()) else {
        return Ok(());
    };
    let mut labels = Vec::new();
    let mut values = Vec::new();
    for g in truck.groups() {
        let Some(travel) = truck.group(g).filter_map(|e| e.travel_m()).reduce(f64::min) else {
            continue;
        };
        for v in [travel, -travel] {
            labels.push(format!("{g} travel limit {v:+.3} m"));
            values.push([v, v]);
        }
    }
    let lines: Vec<(&str, &[f64])> = labels
        .iter()
        .map(String::as_str)
        .zip(values.iter().map(|v| &v[..]))
        .collect();
    scalar_series(rec, "plots/travel/limits", &lines, LIMIT_RGBA, &[t0, t1], 1)?;
    Ok(())
}
