//! When a built source acts against the run: one that starts after the run has ended is
//! refused; a speed no truck drives, a replay whose times reach well past the run (in
//! ms?), that ends before it, or whose plates start away from their design height is
//! implausible (a warning).

use super::{BuildContext, ExcitationError, KMH_TO_M_S, Signal};

/// Refuses a source that starts only after the run has ended, and warns of one that is
/// implausible: a speed no truck drives, a replay whose times reach well past the run (in
/// ms?), or whose plates start away from their design height.
pub(super) fn check_timing(
    index: usize,
    kind: &'static str,
    signal: &Signal,
    ctx: BuildContext<'_>,
) -> Result<Vec<String>, ExcitationError> {
    let mut warnings = Vec::new();
    let start_s = match signal {
        Signal::Road {
            start_s, speed_m_s, ..
        } => {
            let kmh = speed_m_s / KMH_TO_M_S;
            if kmh > crate::limits::PLAUSIBLE_SPEED_KMH {
                warnings.push(format!(
                    "excitation {index} ({kind}): speed_kmh = {kmh} is faster than a heavy truck drives (over {} km/h)",
                    crate::limits::PLAUSIBLE_SPEED_KMH
                ));
            }
            *start_s
        }
        Signal::Time(t) => t.start_s(),
        Signal::Replay(r) => {
            let (first, last) = (r.time_s[0], r.time_s[r.time_s.len() - 1]);
            if last > 1.5 * ctx.duration_s && last > ctx.duration_s + 1.0 {
                warnings.push(format!(
                    "excitation {index} (replay) {}: its times reach {last} s, but the run ends at {} s: only {:.1} % of it is used (are the times in ms?)",
                    r.path.display(),
                    ctx.duration_s,
                    100.0 * ((ctx.duration_s - first) / (last - first)).clamp(0.0, 1.0)
                ));
            }
            // A replay that ends early leaves the plates where its last row put them.
            let tolerance = 1e-9 * ctx.duration_s.abs().max(1.0);
            if last + tolerance < ctx.duration_s {
                let held = r.displacement_m[r.displacement_m.len() - 1];
                warnings.push(format!(
                    "excitation {index} (replay) {}: it ends at {last} s, before the run does at {} s: the plates hold its last row ({} m) for the last {:.3} s",
                    r.path.display(),
                    ctx.duration_s,
                    held[..ctx.plates.len()]
                        .iter()
                        .map(|z| format!("{z:.4}"))
                        .collect::<Vec<_>>()
                        .join(", "),
                    ctx.duration_s - last
                ));
            }
            if let Some((k, z)) = r.displacement_m[0][..ctx.plates.len()]
                .iter()
                .enumerate()
                .find(|(_, z)| z.abs() > 1e-3)
            {
                warnings.push(format!(
                    "excitation {index} (replay) {}: plate {} starts at {z} m, not at its design height: the plates jump there at t = 0",
                    r.path.display(),
                    ctx.plates.name(crate::vehicle::Plate::at(k))
                ));
            }
            first
        }
    };
    if start_s >= ctx.duration_s {
        return Err(ExcitationError::Invalid {
            index,
            kind,
            key: "start_s",
            problem: format!(
                "it starts at {start_s} s, when the run of {} s has ended: it would never move the plates",
                ctx.duration_s
            ),
        });
    }
    Ok(warnings)
}
