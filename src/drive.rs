//! Drive and response files of a run, as a rig lab keeps them (MTS RPC III,
//! [`crate::rpc3`]): the plates' commands as a drive file (`TIME_TYPE = DRIVE`, one
//! channel per plate named as the plate, in m) and chosen response channels as a response
//! file (named as in the run's CSV, `MODEL.CHANNEL`, in SI units).

use crate::excitation::PlateSamples;
use crate::rpc3::{Channel, Rpc3, TimeType};
use crate::series::{MissingChannel, Series};

/// The drive file of the plates' commands.
pub fn drive_file(plates: &PlateSamples) -> Rpc3 {
    Rpc3 {
        delta_t_s: plates.step_s,
        time_type: TimeType::Drive,
        channels: (plates.plates.iter())
            .map(|p| Channel {
                name: plates.plates.name(p),
                unit: "m".into(),
                values: plates.displacement_m.iter().map(|d| d[p.index()]).collect(),
            })
            .collect(),
    }
}

/// A response file of `channels`, each `MODEL.CHANNEL` as in the run's CSV
/// (`multibody.front_axle.acceleration_m_s2`), from the models' series.
pub fn response_file(
    models: &[(&str, &Series)],
    channels: &[String],
) -> Result<Rpc3, MissingChannel> {
    let mut out = Vec::with_capacity(channels.len());
    let mut step = 0.0;
    for name in channels {
        let (model, channel) = name.split_once('.').unwrap_or(("", name));
        let series = models
            .iter()
            .find(|(m, _)| *m == model)
            .map(|(_, s)| *s)
            .ok_or_else(|| MissingChannel {
                model: model.to_string(),
                channel: channel.to_string(),
            })?;
        step = series.step_s();
        out.push(Channel {
            name: name.clone(),
            unit: crate::series::unit_of(channel).to_string(),
            values: series.channel(model, channel)?.to_vec(),
        });
    }
    Ok(Rpc3 {
        delta_t_s: step,
        time_type: TimeType::Response,
        channels: out,
    })
}

/// The responses a lab measures on the road by default: each axle's and the cabin floor's
/// vertical accelerations, from the 3D truck when it ran, else the half truck's axles and
/// seat.
pub fn default_response_channels(models: &[(&str, &Series)]) -> Vec<String> {
    let has = |m: &str| models.iter().any(|(n, _)| *n == m);
    if has("multibody") {
        [
            "front_axle.acceleration_m_s2",
            "rear_axle.acceleration_m_s2",
            "cabin_floor_driver.acceleration_z_m_s2",
            "cabin_floor_codriver.acceleration_z_m_s2",
        ]
        .iter()
        .map(|c| format!("multibody.{c}"))
        .collect()
    } else {
        let m = models.first().map_or("linear", |(n, _)| n);
        [
            "front_axle.acceleration_m_s2",
            "rear_axle.acceleration_m_s2",
            "seat.acceleration_m_s2",
        ]
        .iter()
        .map(|c| format!("{m}.{c}"))
        .collect()
    }
}
