//! The run's summary as a text document, and the blueprint that lays the recording out:
//! the rig in 3D beside the seat comparison, the other plots in tabs, the summary below.

use super::*;

pub(crate) fn summary_markdown(s: &RunSummary) -> String {
    let mut md = format!("# {}\n\n{}\n\n", s.scene, s.description);
    md += &format!("Preset `{}`", s.preset);
    if let Some(n) = s.scenario {
        md += &format!(", design scenario {n}");
    }
    md += &format!(", {} s at {} Hz.\n\n", s.duration_s, s.output_rate_hz);
    md += "| model | seat rms m/s² | a_w m/s² | VDV m/s^1.75 | MTVV m/s² | comfort (ISO 2631-1 Annex C) |\n|---|---|---|---|---|---|\n";
    for (name, m) in &s.models {
        let (aw, vdv, mtvv, band) = match &m.seat.iso {
            Some(i) => (
                format!("{:.4}", i.a_w_m_s2),
                format!("{:.4}", i.vdv_m_s1_75),
                format!("{:.4}", i.mtvv_m_s2),
                comfort::describe(&i.comfort),
            ),
            None => (
                "-".into(),
                "-".into(),
                "-".into(),
                m.seat.iso_note.clone().unwrap_or_default(),
            ),
        };
        md += &format!(
            "| {name} | {:.4} | {aw} | {vdv} | {mtvv} | {band} |\n",
            m.seat.rms_m_s2
        );
    }
    for (name, m) in &s.models {
        if let Some(lift) = &m.lift_off {
            let lifted: Vec<String> = lift
                .iter()
                .filter_map(|(t, l)| l.first_s.map(|s| format!("{t} at {s:.3} s")))
                .collect();
            md += &format!(
                "\n{name}: {}\n",
                if lifted.is_empty() {
                    "every tyre stays on its plate".to_string()
                } else {
                    format!("tyres leave their plates: {}", lifted.join(", "))
                }
            );
        }
    }
    md
}

pub(crate) fn blueprint(out: &RunOutput, targets: bool) -> Blueprint {
    let both = out.models.len() > 1;
    let seat_title = if both {
        "Seat vertical acceleration, m/s²: linear against multibody"
    } else {
        "Seat vertical acceleration, m/s²"
    };
    let mut tabs: Vec<_> = Vec::new();
    if targets {
        tabs.push(
            TimeSeriesView::new("Targets (grey) against achieved")
                .with_origin("plots/target")
                .into(),
        );
    }
    Blueprint::new(Horizontal::new([
        Spatial3DView::new("Truck on the rig")
            .with_origin("world")
            .into(),
        Vertical::new([
            TimeSeriesView::new(seat_title)
                .with_origin("plots/seat_acceleration")
                .into(),
            Tabs::new(
                tabs.into_iter().chain([
                    TimeSeriesView::new("Travel against limits, m")
                        .with_origin("plots/travel")
                        .into(),
                    TimeSeriesView::new("Tyre loads, N (red: off the plate)")
                        .with_origin("plots/tyre_force")
                        .into(),
                    TimeSeriesView::new("Running Wk a_w (1 s), m/s²")
                        .with_origin("plots/seat_running_a_w")
                        .into(),
                    TimeSeriesView::new("Cabin pitch and roll, rad")
                        .with_origin("plots/cabin_angles")
                        .into(),
                    TimeSeriesView::new("Cabin acceleration, m/s²")
                        .with_origin("plots/cabin_acceleration")
                        .into(),
                    TimeSeriesView::new("Plates, m")
                        .with_origin("plots/plates")
                        .into(),
                    TimeSeriesView::new("Rig: command (grey) against plates achieved, m")
                        .with_origin("plots/rig")
                        .into(),
                    TimeSeriesView::new("Rig: actuator force and load cell, N")
                        .with_origin("plots/rig_force")
                        .into(),
                ]),
            )
            .into(),
            TextDocumentView::new("Summary")
                .with_origin("summary")
                .into(),
        ])
        .with_row_shares([0.4, 0.4, 0.2])
        .into(),
    ]))
    .with_time_panel(TimePanel::new().with_timeline(TIMELINE))
}
