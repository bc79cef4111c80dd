//! The design studies: the thesis' scenarios, the cabin-mount sweeps with their
//! constraints and optimum, the frequency-domain evaluation against runs in time, the
//! comparison of the two models, and the charts.

mod common;

use truckride::excitation::TyreEnvelope;

use std::path::Path;

use common::{description, relative_error, root, scratch};
use truckride::dsp::frequency_grid;
use truckride::excitation::TrackCoherence;
use truckride::linear::{FrfOutput, HalfTruck, HalfTruckDof, MountSweep, Quantity, RoadInput};
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};
use truckride::study::compare::{self, CompareSpec};
use truckride::study::sweep::{
    self, Constraints, IsoRoad, Mounts, Road, SweepModel, SweepResult, SweepSpec,
};
use truckride::study::{GridAxis, scenarios};
use truckride::vehicle::Override;

fn bump_scene() -> Scene {
    Scene::load(&root().join("scenes/bump-10kmh.toml")).expect("the thesis bump scene loads")
}

fn axis(text: &str) -> GridAxis {
    GridAxis::parse(text, "test").expect("a valid axis")
}

fn spec(k: &str, c: &str, model: SweepModel, road: Road) -> SweepSpec {
    SweepSpec {
        k: axis(k),
        c: axis(c),
        mounts: Mounts::Both,
        model,
        road,
        constraints: None,
        cross_check: true,
    }
}

/// The seat a_w of a scene run with the cabin mounts set by overrides: the whole
/// pipeline, independent of the sweep's shortcuts (matrix updates, Woodbury).
fn scene_a_w(scene: &Scene, k: f64, c: f64, model: ModelKind) -> f64 {
    let set = |key: &str, v: f64| Override::from_key(key, v, "test").unwrap();
    let s = scene.clone().with_cli(
        None,
        None,
        vec![
            set("cabin_mount_front.k", k),
            set("cabin_mount_front.c", c),
            set("cabin_mount_rear.k", k),
            set("cabin_mount_rear.c", c),
        ],
    );
    let out = run_scene(&s, &description(), &[model]).unwrap();
    out.summary().models[model.as_str()]
        .seat
        .iso
        .as_ref()
        .unwrap()
        .a_w_m_s2
}

/// Table 5.2 through the scenarios study: the linear model's seat r.m.s. over scenario 1
/// within 3 % of the thesis' ratios, scenario 12 the best; the multibody column is there.
#[test]
fn linear_scenarios_reproduce_table_5_2_and_rank_scenario_12_best() {
    let table = [
        1.8356, 1.9373, 1.9103, 1.8948, 1.9020, 1.9263, 1.5840, 1.5870, 1.3641, 1.3578, 1.3138,
        1.2526,
    ];
    let rows = scenarios::run(
        &bump_scene(),
        &description(),
        &[ModelKind::Linear, ModelKind::Multibody],
        &[],
    )
    .unwrap();
    assert_eq!(rows.len(), 12);
    for (row, want) in rows.iter().zip(table) {
        let lin = &row.models["linear"];
        let ratio = 1.0 + lin.rms_change_percent / 100.0;
        assert!(
            relative_error(ratio, want / table[0]) <= 0.03,
            "scenario {}: ratio {ratio:.4}, Table 5.2 {:.4}",
            row.scenario,
            want / table[0]
        );
        assert!(row.models["multibody"].rms_m_s2 > 0.0);
        assert!(
            lin.a_w_m_s2.unwrap() < lin.rms_m_s2,
            "Wk lowers the bump's seat r.m.s."
        );
    }
    let best = rows
        .iter()
        .min_by(|a, b| {
            a.models["linear"]
                .rms_m_s2
                .total_cmp(&b.models["linear"].rms_m_s2)
        })
        .unwrap();
    assert_eq!(best.scenario, 12);
    // Table 4.4's seat frequencies come along (scenario 1: 1.45 Hz, scenario 12: 1.07 Hz,
    // as the thesis prints them, to its two decimals' 0.01).
    for (row, table_hz) in [(&rows[0], 1.45), (&rows[11], 1.07)] {
        let hz = row.seat_damped_hz.unwrap();
        assert!(
            (hz - table_hz).abs() <= 0.01,
            "scenario {}: {hz:.4} Hz, Table 4.4 {table_hz} Hz",
            row.scenario
        );
    }
}

fn check_optimum(r: &SweepResult) {
    let opt = r.optimum.as_ref().expect("an optimum");
    assert!(
        opt.feasible,
        "the grid has feasible designs, so the optimum is one"
    );
    assert!(opt.max_travel_m.unwrap() <= r.constraints.max_travel_m);
    assert!(opt.seat_damped_hz.unwrap() >= r.constraints.min_seat_hz);
    let feasible: Vec<_> = r.grid.iter().filter(|p| p.feasible).collect();
    assert!(
        !feasible.is_empty() && feasible.len() < r.grid.len(),
        "the constraints bind on this grid"
    );
    for p in feasible {
        assert!(
            p.a_w_m_s2.unwrap() >= opt.a_w_m_s2,
            "({}, {}) beats the optimum",
            p.k,
            p.c
        );
    }
    // The unconstrained optimum is no worse, and infeasible here.
    let free = r.unconstrained_optimum.as_ref().unwrap();
    assert!(free.a_w_m_s2 <= opt.a_w_m_s2);
}

/// A linear sweep over the thesis bump: the optimum meets the rattle space and the 1 Hz
/// limit, no feasible design beats it, and its a_w is what a whole run of the scene with
/// those mounts gives.
#[test]
fn bump_sweep_optimum_meets_the_constraints_and_no_feasible_design_beats_it() {
    let scene = bump_scene();
    let r = sweep::run(
        &scene,
        &description(),
        &spec(
            "20000:200000:10",
            "500:10000:8",
            SweepModel::Linear,
            Road::Scene,
        ),
    )
    .unwrap();
    assert_eq!(r.grid.len(), 80);
    assert_eq!(r.method, "time_domain");
    check_optimum(&r);
    let opt = r.optimum.as_ref().unwrap();
    let whole = scene_a_w(&scene, opt.k, opt.c, ModelKind::Linear);
    assert!(
        relative_error(opt.a_w_m_s2, whole) < 1e-6,
        "sweep {} against a run {whole}",
        opt.a_w_m_s2
    );
    // The travel and seat-frequency constraints both cut the grid: the soft, lightly
    // damped corner fails the travel, the softest rate the 1 Hz limit.
    let soft = r.at(0, 0);
    assert!(!soft.feasible && soft.violations.iter().any(|v| v.contains("travel")));
    assert!(soft.seat_damped_hz.unwrap() < 1.0);
    // A looser rattle space cannot give a worse optimum.
    let mut loose = spec(
        "20000:200000:10",
        "500:10000:8",
        SweepModel::Linear,
        Road::Scene,
    );
    loose.constraints = Some(Constraints {
        max_travel_m: 0.2,
        min_seat_hz: 1.0,
    });
    let r2 = sweep::run(&scene, &description(), &loose).unwrap();
    assert!(r2.optimum.as_ref().unwrap().a_w_m_s2 <= opt.a_w_m_s2);
}

/// The Woodbury mount sweep against the direct frequency response of the changed truck.
#[test]
fn mount_sweep_equals_the_direct_frequency_response() {
    let half = common::half_truck("table-4.2", Some(1), &[]);
    let f = frequency_grid(0.2, 40.0, 200, true);
    let input = RoadInput::at_speed(60.0 / 3.6).unwrap();
    let sweep = MountSweep::new(&half, input, &f).unwrap();
    for (k5, c5, k6, c6) in [
        (25000.0, 1500.0, 25000.0, 1500.0),
        (180000.0, 6000.0, 60000.0, 2000.0),
        (90000.0, 0.0, 30000.0, 9000.0),
    ] {
        let r = sweep.response(k5, c5, k6, c6);
        let changed: HalfTruck = half
            .with_element("cabin_mount_front", k5, c5)
            .unwrap()
            .with_element("cabin_mount_rear", k6, c6)
            .unwrap();
        let direct = changed
            .frequency_response(
                input,
                FrfOutput::Dof(HalfTruckDof::Seat),
                Quantity::Acceleration,
                &f,
            )
            .unwrap();
        let i5 = changed.element_index("cabin_mount_front").unwrap();
        let mount = changed
            .frequency_response(input, FrfOutput::Deflection(i5), Quantity::Displacement, &f)
            .unwrap();
        for i in 0..f.len() {
            let scale = direct[i].norm().max(1e-12);
            assert!(
                (r.seat_acceleration[i] - direct[i]).norm() / scale < 1e-8,
                "seat at {} Hz",
                f[i]
            );
            let scale = mount[i].norm().max(1e-12);
            assert!(
                (r.mount_deflection[0][i] - mount[i]).norm() / scale < 1e-8,
                "mount at {} Hz",
                f[i]
            );
        }
    }
}

/// On an ISO 8608 road the linear model's a_w from its FRF and the road PSD agrees with a
/// 1200 s run in time on a realisation of that road within 2 %, for identical and for
/// independent tracks.
#[test]
fn iso8608_frequency_domain_a_w_agrees_with_the_time_domain() {
    for tracks in [TrackCoherence::Identical, TrackCoherence::Independent] {
        let mut road = IsoRoad::new("C", 60.0);
        road.tracks = tracks;
        road.duration_s = 1200.0;
        let r = sweep::run(
            &bump_scene(),
            &description(),
            &spec(
                "60000:60000:1",
                "3000:3000:1",
                SweepModel::Linear,
                Road::Iso8608(road),
            ),
        )
        .unwrap();
        assert_eq!(r.method, "frequency_domain");
        let x = r.cross_check.expect("a cross-check");
        assert!(
            x.difference_percent.abs() < 2.0,
            "{tracks:?}: frequency {} against time {} m/s^2",
            x.frequency_domain_a_w_m_s2,
            x.time_domain_a_w_m_s2
        );
    }
}

/// An ISO 8608 sweep: the optimum meets its constraints, no feasible design beats it,
/// and independent tracks (the axle mean of two) halve the input power of identical ones.
#[test]
fn iso8608_sweep_optimum_and_track_coherence() {
    let grid = |tracks| {
        let mut road = IsoRoad::new("D", 60.0);
        road.tracks = tracks;
        let mut s = spec(
            "20000:200000:12",
            "500:10000:12",
            SweepModel::Linear,
            Road::Iso8608(road),
        );
        s.cross_check = false;
        s.constraints = Some(Constraints {
            max_travel_m: 0.04,
            min_seat_hz: 1.0,
        });
        sweep::run(&bump_scene(), &description(), &s).unwrap()
    };
    let identical = grid(TrackCoherence::Identical);
    check_optimum(&identical);
    let independent = grid(TrackCoherence::Independent);
    for (a, b) in identical.grid.iter().zip(&independent.grid) {
        assert!((b.a_w_m_s2.unwrap() / a.a_w_m_s2.unwrap() - 0.5f64.sqrt()).abs() < 1e-9);
    }
}

/// A 2 x 2 multibody sweep: each design's a_w is that of a whole multibody run.
#[test]
fn multibody_sweep_designs_are_multibody_runs() {
    let scene = bump_scene();
    let r = sweep::run(
        &scene,
        &description(),
        &spec(
            "40000:90000:2",
            "2000:4000:2",
            SweepModel::Multibody,
            Road::Scene,
        ),
    )
    .unwrap();
    let p = r.at(1, 0);
    let whole = scene_a_w(&scene, p.k, p.c, ModelKind::Multibody);
    assert!(relative_error(p.a_w_m_s2.unwrap(), whole) < 1e-9);
    // The 3D truck on the thesis bump is not the half truck (lift-off, bump stops).
    let lin = scene_a_w(&scene, p.k, p.c, ModelKind::Linear);
    assert!(relative_error(whole, lin) > 0.05);
}

/// Grids that are empty, inverted or too large are refused with the reason.
#[test]
fn bad_grids_are_refused() {
    for (text, needle) in [
        ("10:5:3", "inverted"),
        ("10:20:0", "empty"),
        ("5:5:3", "empty range"),
        ("-5:5:3", "negative"),
        ("1:2", "FROM:TO:N"),
        ("a:2:3", "not a finite number"),
    ] {
        let e = GridAxis::parse(text, "--k").unwrap_err().to_string();
        assert!(e.contains(needle) && e.contains("--k"), "{text}: {e}");
    }
    let too_many = spec(
        "20000:200000:100",
        "500:10000:30",
        SweepModel::Multibody,
        Road::Scene,
    );
    let e = sweep::run(&bump_scene(), &description(), &too_many)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("3000 designs exceed the limit of 2500") && e.contains("multibody"),
        "{e}"
    );
    let zero_rate = spec("0:20000:3", "500:1000:2", SweepModel::Linear, Road::Scene);
    let e = sweep::run(&bump_scene(), &description(), &zero_rate)
        .unwrap_err()
        .to_string();
    assert!(e.contains("positive rate"), "{e}");
    let bad_class = spec(
        "20000:20000:1",
        "500:500:1",
        SweepModel::Linear,
        Road::Iso8608(IsoRoad::new("Q", 60.0)),
    );
    let e = sweep::run(&bump_scene(), &description(), &bad_class)
        .unwrap_err()
        .to_string();
    assert!(e.contains("'Q'"), "{e}");
}

/// The comparison: at 10 mm the models agree and no effect beyond the preloads' geometry
/// acts; at the thesis' 0.1 m and 20 km/h the tyres lift off and the mounts hit their
/// stops, and those effects carry the difference.
#[test]
fn compare_says_which_effect_parts_the_models() {
    let spec = CompareSpec {
        heights_m: vec![0.01, 0.10],
        speeds_kmh: vec![20.0],
        length_m: 0.5,
        attribute: true,
        tyre_envelope: TyreEnvelope::Point,
    };
    let r = compare::run(&bump_scene(), &description(), &spec).unwrap();
    let small = &r.cells[0];
    assert!(
        (small.rms_ratio - 1.0).abs() < 0.03,
        "10 mm: ratio {}",
        small.rms_ratio
    );
    assert!(small.events.lift_off.is_empty() && small.events.bump_stop.is_empty());
    assert!(
        small.acting.iter().all(|a| a == "preload_geometry"),
        "{:?}",
        small.acting
    );
    let big = &r.cells[1];
    assert!(big.rms_ratio > 1.5, "0.1 m: ratio {}", big.rms_ratio);
    assert!(!big.events.lift_off.is_empty());
    assert!(
        big.events
            .bump_stop
            .iter()
            .any(|g| g.starts_with("cabin_mount"))
    );
    assert!(
        big.acting.contains(&"tyre_lift_off".to_string())
            && big.acting.contains(&"bump_stops".to_string())
    );
    assert_eq!(big.dominant.as_deref(), Some("tyre_lift_off"));
    // Switching lift-off off lowers the 3D seat r.m.s. towards the linear model's.
    assert!(big.effects["tyre_lift_off"] > 10.0);
}

/// With the 3D truck's tyres enveloping the bump, the envelope is one part of the
/// difference: the 3D truck on the disc against the 3D truck on the point input (the
/// comparison's own run with `point`), in percent of the half truck's, and the parts still
/// add up.
#[test]
fn compare_reports_the_envelopes_share() {
    let spec = |tyre_envelope| CompareSpec {
        heights_m: vec![0.10],
        speeds_kmh: vec![10.0],
        length_m: 0.5,
        attribute: true,
        tyre_envelope,
    };
    let point = compare::run(&bump_scene(), &description(), &spec(TyreEnvelope::Point)).unwrap();
    let disc = compare::run(&bump_scene(), &description(), &spec(TyreEnvelope::Flexible)).unwrap();
    let (p, d) = (&point.cells[0], &disc.cells[0]);
    assert_eq!(d.tyre_envelope, "flexible");
    // The half truck is the thesis' point follower in both.
    assert_eq!(p.linear_rms_m_s2, d.linear_rms_m_s2);
    let e = d.explain.as_ref().unwrap();
    let expected = 100.0 * (d.multibody_rms_m_s2 - p.multibody_rms_m_s2) / p.linear_rms_m_s2;
    let share = e.effects["tyre_envelope_percent"];
    assert!(
        (share - expected).abs() < 1e-9,
        "{share} against {expected}"
    );
    assert!(
        share.abs() > 1.0,
        "the envelope acts on the thesis bump: {share} %"
    );
    let sum = e.structure_percent + e.effects.values().sum::<f64>() + e.interaction_percent;
    assert!((sum - e.total_percent).abs() < 1e-9);
    let point_parts = &p.explain.as_ref().unwrap().effects;
    assert!(!point_parts.contains_key("tyre_envelope_percent"));
}

fn png_size(path: &Path) -> (u32, u32) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder
        .read_info()
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader
        .next_frame(&mut buf)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    // Not a blank picture.
    assert!(buf.iter().any(|b| *b < 128), "{} is blank", path.display());
    (info.width, info.height)
}

fn svg_texts(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(
        text.trim_start().starts_with("<svg") && text.trim_end().ends_with("</svg>"),
        "{} is not a whole SVG",
        path.display()
    );
    text.split("<text")
        .skip(1)
        .filter_map(|t| {
            t.split_once('>')
                .and_then(|(_, rest)| rest.split_once("</text>"))
                .map(|(s, _)| {
                    s.trim()
                        .replace("&lt;", "<")
                        .replace("&gt;", ">")
                        .replace("&amp;", "&")
                })
        })
        .collect()
}

/// Writes rendered charts where they belong and returns their paths.
fn written(charts: Vec<truckride::plot::ChartFile>) -> Vec<std::path::PathBuf> {
    charts
        .into_iter()
        .map(|c| {
            std::fs::write(&c.path, &c.bytes).unwrap();
            c.path
        })
        .collect()
}

fn check_pair(
    files: &[std::path::PathBuf],
    stem: &str,
) -> (std::path::PathBuf, std::path::PathBuf) {
    let png = files
        .iter()
        .find(|f| f.file_name().unwrap() == format!("{stem}.png").as_str())
        .unwrap_or_else(|| panic!("no {stem}.png"));
    let svg = files
        .iter()
        .find(|f| f.file_name().unwrap() == format!("{stem}.svg").as_str())
        .unwrap_or_else(|| panic!("no {stem}.svg"));
    assert_eq!(png_size(png), truckride::plot::SIZE_PX);
    (png.clone(), svg.clone())
}

/// The charts are valid PNG and SVG files with the expected series: a bar per scenario
/// and model, a curve per rate (at most eight), the constraints and the optimum.
#[test]
fn charts_are_valid_png_and_svg_with_the_expected_series() {
    let dir = scratch("study-charts");
    let rows = scenarios::run(
        &bump_scene(),
        &description(),
        &[ModelKind::Linear, ModelKind::Multibody],
        &[1, 12],
    )
    .unwrap();
    let files = written(scenarios::plot(&rows, &dir).unwrap());
    assert_eq!(files.len(), 4);
    let (_, svg) = check_pair(&files, "scenarios-seat-rms");
    let text = std::fs::read_to_string(&svg).unwrap();
    // Two scenarios, two models: two bars of each model's colour, plus its legend swatch.
    assert_eq!(text.matches("fill=\"#1F77B4\"").count(), 3);
    assert_eq!(text.matches("fill=\"#FF7F0E\"").count(), 3);
    let labels = svg_texts(&svg);
    assert!(labels.contains(&"linear".to_string()) && labels.contains(&"multibody".to_string()));
    check_pair(&files, "scenarios-seat-a_w");

    let scene = bump_scene();
    let r = sweep::run(
        &scene,
        &description(),
        &spec(
            "20000:200000:10",
            "500:10000:6",
            SweepModel::Linear,
            Road::Scene,
        ),
    )
    .unwrap();
    let files = written(sweep::plot(&r, &scene, &description(), &dir).unwrap());
    assert_eq!(files.len(), 12);
    let (_, svg) = check_pair(&files, "sweep-a_w-over-damping");
    let labels = svg_texts(&svg);
    let curves = labels.iter().filter(|l| l.starts_with("k = ")).count();
    assert_eq!(curves, sweep::MAX_CURVES, "{labels:?}");
    assert!(labels.iter().any(|l| l.starts_with("optimum")));
    for stem in [
        "sweep-a_w-map",
        "sweep-seat-frequency-map",
        "sweep-travel-map",
    ] {
        let (_, svg) = check_pair(&files, stem);
        let labels = svg_texts(&svg);
        assert!(
            labels
                .iter()
                .any(|l| l.starts_with("cabin-mount travel <=")),
            "{stem}: {labels:?}"
        );
        assert!(
            labels
                .iter()
                .any(|l| l.starts_with("seat damped frequency >=")),
            "{stem}"
        );
    }
    let (_, svg) = check_pair(&files, "sweep-frf-over-rate");
    assert_eq!(
        svg_texts(&svg)
            .iter()
            .filter(|l| l.starts_with("k = "))
            .count(),
        8
    );
    let (_, svg) = check_pair(&files, "sweep-frf-over-damping");
    assert_eq!(
        svg_texts(&svg)
            .iter()
            .filter(|l| l.starts_with("c = "))
            .count(),
        6
    );
    // Nothing half-written is left.
    for f in std::fs::read_dir(&dir).unwrap() {
        let name = f.unwrap().file_name().to_string_lossy().into_owned();
        assert!(!name.contains("partial"), "{name} left behind");
    }
}
