//! Studies over any parameters: shards that merge into exactly the unsharded study
//! (linear and 3D, 1, 3 and 7 shards), parts refused by name, the generic
//! frequency-domain evaluation against the cab-mount sweep's own, and the optimiser
//! against the 100 x 100 grid.

mod common;

use truckride::scene::Scene;
use truckride::study::GridAxis;
use truckride::study::design::{self, Constraint, Parameter, Part, Sampling, Shard, StudySpec};
use truckride::study::optimise::{self, OptimiseSpec};
use truckride::study::sweep::{self, Constraints, IsoRoad, Mounts, Road, SweepModel, SweepSpec};

fn scene(name: &str) -> Scene {
    Scene::load(&common::scene_path(name)).expect("the shipped scene loads")
}

fn params(texts: &[&str]) -> Vec<Parameter> {
    texts
        .iter()
        .map(|t| Parameter::parse(t, "--param").unwrap())
        .collect()
}

fn constraints(texts: &[&str]) -> Vec<Constraint> {
    texts
        .iter()
        .map(|t| Constraint::parse(t).unwrap())
        .collect()
}

fn json(r: &design::StudyResult) -> String {
    serde_json::to_string_pretty(r).unwrap()
}

/// The study whole, then cut into `n` shards, each prepared on its own as a cluster task
/// would, written and read back as part files and merged.
fn whole_and_merged(scene: &Scene, spec: &StudySpec, shards: &[usize]) -> (String, Vec<String>) {
    let description = common::description();
    let prepared = design::prepare(scene, &description, spec).unwrap();
    let whole = design::assemble(prepared.header.clone(), prepared.run(Shard::WHOLE)).unwrap();
    let mut merged = Vec::new();
    for &n in shards {
        let mut parts = Vec::new();
        for index in 0..n {
            let shard = Shard { index, count: n };
            let p = design::prepare(scene, &description, spec).unwrap();
            let part = Part::new(p.header.clone(), shard, p.run(shard));
            let text = String::from_utf8(part.to_json().unwrap()).unwrap();
            let name = format!("part-{index}-of-{n}.json");
            parts.push((name.clone(), Part::parse(&text, &name).unwrap()));
        }
        // Any order of the parts.
        parts.reverse();
        merged.push(json(&design::merge(parts).unwrap()));
    }
    (json(&whole), merged)
}

#[test]
fn linear_studies_merge_into_exactly_the_unsharded_study_for_1_3_and_7_shards() {
    // In the frequency domain on an ISO road, three parameters by Sobol.
    let iso = StudySpec {
        parameters: params(&[
            "seat.k=30000:90000",
            "seat.c=500:3000",
            "cabin.mass=700:1100",
        ]),
        sampling: Sampling::Sobol {
            samples: 23,
            seed: 5,
        },
        model: SweepModel::Linear,
        road: Road::Iso8608(IsoRoad::new("C", 60.0)),
        objective: "seat.a_w_m_s2".into(),
        constraints: constraints(&["seat_damped_hz>=1", "seat.max_travel_m<=0.03"]),
    };
    // In time on the thesis bump, a grid.
    let bump = StudySpec {
        parameters: params(&["suspension_front.k=200000:400000:4", "tyre_rear.c=0:2000:3"]),
        sampling: Sampling::Grid,
        model: SweepModel::Linear,
        road: Road::Scene,
        objective: "seat.vdv_m_s1_75".into(),
        constraints: constraints(&["tyre_load_variation<=0.2"]),
    };
    for spec in [iso, bump] {
        let (whole, merged) = whole_and_merged(&scene("bump-10kmh.toml"), &spec, &[1, 3, 7]);
        for (m, n) in merged.iter().zip([1, 3, 7]) {
            assert!(m == &whole, "{n} shards do not merge into the whole study");
        }
        let r: serde_json::Value = serde_json::from_str(&whole).unwrap();
        assert!(r["optimum"]["objective"].as_f64().unwrap() > 0.0);
    }
}

#[test]
fn a_3d_study_merges_into_exactly_the_unsharded_study_for_1_3_and_7_shards() {
    let spec = StudySpec {
        parameters: params(&[
            "cabin_mount_front.k,cabin_mount_rear.k=30000:120000",
            "seat.c=800:2500",
        ]),
        sampling: Sampling::Lhs {
            samples: 7,
            seed: 2,
        },
        model: SweepModel::Multibody,
        road: Road::Scene,
        objective: "seat.a_v_m_s2".into(),
        constraints: constraints(&["cabin_mount_front.max_travel_m<=0.04"]),
    };
    let (whole, merged) = whole_and_merged(&scene("bump-10kmh.toml"), &spec, &[1, 3, 7]);
    for (m, n) in merged.iter().zip([1, 3, 7]) {
        assert!(
            m == &whole,
            "{n} shards do not merge into the whole 3D study"
        );
    }
    let r: serde_json::Value = serde_json::from_str(&whole).unwrap();
    assert_eq!(r["designs"].as_array().unwrap().len(), 7);
    // The 3-axis value counts the seat's fore-aft and lateral motion: above a_w (z).
    for d in r["designs"].as_array().unwrap() {
        let m = &d["metrics"];
        assert!(m["seat.a_v_m_s2"].as_f64().unwrap() > m["seat.a_w_m_s2"].as_f64().unwrap());
    }
}

#[test]
fn merge_refuses_a_missing_a_duplicate_a_foreign_and_an_edited_part_by_name() {
    let description = common::description();
    let s = scene("bump-10kmh.toml");
    let spec = |objective: &str| StudySpec {
        parameters: params(&["seat.k=30000:90000:6"]),
        sampling: Sampling::Grid,
        model: SweepModel::Linear,
        road: Road::Iso8608(IsoRoad::new("C", 60.0)),
        objective: objective.into(),
        constraints: vec![],
    };
    let parts = |objective: &str| -> Vec<(String, Part)> {
        let p = design::prepare(&s, &description, &spec(objective)).unwrap();
        (0..3)
            .map(|index| {
                let shard = Shard { index, count: 3 };
                (
                    format!("{objective}-{index}.json"),
                    Part::new(p.header.clone(), shard, p.run(shard)),
                )
            })
            .collect()
    };
    let ours = parts("seat.a_w_m_s2");
    let error = |parts: Vec<(String, Part)>| design::merge(parts).unwrap_err().to_string();

    let missing = error(vec![ours[0].clone(), ours[2].clone()]);
    assert!(
        missing.contains("1/3") && missing.contains("missing"),
        "{missing}"
    );
    let duplicate = error(vec![
        ours[0].clone(),
        ours[1].clone(),
        ours[1].clone(),
        ours[2].clone(),
    ]);
    assert!(
        duplicate.contains("seat.a_w_m_s2-1.json") && duplicate.contains("both shard 1/3"),
        "{duplicate}"
    );
    let theirs = parts("seat.rms_m_s2");
    let foreign = error(vec![ours[0].clone(), theirs[1].clone(), ours[2].clone()]);
    assert!(
        foreign.contains("seat.rms_m_s2-1.json") && foreign.contains("another study"),
        "{foreign}"
    );

    let text = String::from_utf8(ours[1].1.to_json().unwrap()).unwrap();
    // A design's value changed (the last metric of the file is a design's).
    let at = text.rfind("\"seat.a_w_m_s2\":0.").unwrap();
    let edited = format!("{}\"seat.a_w_m_s2\":1.{}", &text[..at], &text[at + 18..]);
    assert_ne!(edited, text);
    let e = Part::parse(&edited, "edited.json").unwrap_err().to_string();
    assert!(e.contains("edited.json") && e.contains("checksum"), "{e}");
    let header_edited = text.replacen(
        "\"preset\":\"table-4.2\"",
        "\"preset\":\"matlab-listing\"",
        1,
    );
    assert_ne!(header_edited, text);
    let e = Part::parse(&header_edited, "edited.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("edited.json") && e.contains("hash"), "{e}");
    assert!(
        Part::parse("{}", "empty.json")
            .unwrap_err()
            .to_string()
            .contains("empty.json")
    );
}

/// The cab-mount sweep (both mounts alike, the half truck) on `road`.
fn cab_mount_grid(
    s: &Scene,
    description: &truckride::vehicle::Description,
    road: &Road,
    limits: Constraints,
    k: &str,
    c: &str,
) -> sweep::SweepResult {
    sweep::run(
        s,
        description,
        &SweepSpec {
            k: GridAxis::parse(k, "--k").unwrap(),
            c: GridAxis::parse(c, "--c").unwrap(),
            mounts: Mounts::Both,
            model: SweepModel::Linear,
            road: road.clone(),
            constraints: Some(limits),
            cross_check: false,
        },
    )
    .unwrap()
}

/// The cab-mount sweep's constraints written as a study's: both mounts' travel within the
/// rattle space, the seat's frequency at least its limit.
fn cab_mount_constraints(limits: Constraints) -> Vec<Constraint> {
    let travel = limits.max_travel_m;
    constraints(&[
        &format!("cabin_mount_front.max_travel_m<={travel}"),
        &format!("cabin_mount_rear.max_travel_m<={travel}"),
        &format!("seat_damped_hz>={}", limits.min_seat_hz),
    ])
}

#[test]
fn the_generic_frequency_domain_study_agrees_with_the_cab_mount_sweep_design_by_design() {
    let description = common::description();
    let s = scene("bump-10kmh.toml");
    let road = Road::Iso8608(IsoRoad::new("C", 60.0));
    let truck = s.truck(&description).unwrap();
    let limits = Constraints::for_truck(&truck);
    let grid = cab_mount_grid(
        &s,
        &description,
        &road,
        limits,
        "20000:200000:5",
        "500:10000:4",
    );
    let spec = StudySpec {
        parameters: params(&[
            "cabin_mount_front.k,cabin_mount_rear.k=20000:200000:5",
            "cabin_mount_front.c,cabin_mount_rear.c=500:10000:4",
        ]),
        sampling: Sampling::Grid,
        model: SweepModel::Linear,
        road,
        objective: "seat.a_w_m_s2".into(),
        constraints: cab_mount_constraints(limits),
    };
    let p = design::prepare(&s, &description, &spec).unwrap();
    let study = design::assemble(p.header.clone(), p.run(Shard::WHOLE)).unwrap();
    assert_eq!(study.designs.len(), grid.grid.len());
    for (a, b) in study.designs.iter().zip(&grid.grid) {
        let aw = a.verdict.objective.unwrap();
        assert!(
            common::relative_error(aw, b.a_w_m_s2.unwrap()) < 1e-9,
            "{aw} against {:?}",
            b.a_w_m_s2
        );
        let travel = a.metrics["cabin_mount_front.max_travel_m"]
            .max(a.metrics["cabin_mount_rear.max_travel_m"]);
        assert!(common::relative_error(travel, b.max_travel_m.unwrap()) < 1e-9);
        assert_eq!(a.verdict.feasible, b.feasible, "design {}", a.index);
    }
}

#[test]
fn the_optimiser_beats_the_100_by_100_cab_mount_grid_with_fewer_evaluations() {
    let description = common::description();
    let s = scene("bump-10kmh.toml");
    let road = Road::Iso8608(IsoRoad::new("C", 60.0));
    let limits = Constraints::for_truck(&s.truck(&description).unwrap());
    let grid = cab_mount_grid(
        &s,
        &description,
        &road,
        limits,
        "20000:200000:100",
        "500:10000:100",
    );
    let grid_best = grid.optimum.as_ref().unwrap();
    assert!(grid_best.feasible);
    let spec = OptimiseSpec {
        parameters: params(&[
            "cabin_mount_front.k,cabin_mount_rear.k=20000:200000",
            "cabin_mount_front.c,cabin_mount_rear.c=500:10000",
        ]),
        model: SweepModel::Linear,
        road,
        objective: "seat.a_w_m_s2".into(),
        constraints: cab_mount_constraints(limits),
        seed: 1,
        initial_samples: 16,
        max_evaluations: 300,
    };
    let r = optimise::optimise(&s, &description, &spec).unwrap();
    let o = r.optimum.as_ref().unwrap();
    assert!(o.feasible, "{:?}", o.violations);
    assert!(
        o.objective <= grid_best.a_w_m_s2,
        "optimiser {} against the grid's {}",
        o.objective,
        grid_best.a_w_m_s2
    );
    assert!(r.evaluations <= 300 && r.evaluations < grid.grid.len());
    let first_better = r
        .history
        .iter()
        .find(|h| h.best_objective.is_some_and(|b| b <= grid_best.a_w_m_s2))
        .map(|h| h.design.index)
        .unwrap();
    eprintln!(
        "optimiser: a_w {:.5} m/s^2 after {} evaluations (at least as good as the grid's {:.5} from evaluation {first_better}); grid: {} designs",
        o.objective,
        r.evaluations,
        grid_best.a_w_m_s2,
        grid.grid.len()
    );
    // Deterministic with its seed.
    let again = optimise::optimise(&s, &description, &spec).unwrap();
    assert_eq!(again.optimum, r.optimum);
    // The full run in time on a realisation of the road agrees with the frequency domain.
    let c = r.confirmation.as_ref().unwrap();
    assert!(c.difference_percent.unwrap().abs() < 5.0, "{c:?}");
}

fn truckride(args: &[&str], dir: &std::path::Path) -> (i32, String, String) {
    common::truckride_in(dir, args)
}

#[test]
fn the_cli_merges_parts_into_the_unsharded_json_byte_for_byte_and_resumes_from_its_parts() {
    let dir = common::scratch("cli-shards");
    let root = common::root();
    let study = [
        "sweep",
        "--road",
        "iso8608",
        "--param",
        "seat.k=30000:90000:4",
        "--param",
        "seat.c=500:3000:3",
        "--constraint",
        "seat_damped_hz>=1",
    ];
    let (code, whole, err) = truckride(&[&study[..], &["--json"]].concat(), &root);
    assert_eq!(code, 0, "{err}");
    let mut parts = Vec::new();
    for i in 0..3 {
        let p = dir.join(format!("part-{i}.json")).display().to_string();
        let shard = format!("{i}/3");
        let (code, _, err) = truckride(
            &[&study[..], &["--shard", &shard, "--part-out", &p]].concat(),
            &root,
        );
        assert_eq!(code, 0, "{err}");
        parts.push(p);
    }
    let merge: Vec<&str> = std::iter::once("merge")
        .chain(parts.iter().map(String::as_str))
        .chain(["--json"])
        .collect();
    let (code, merged, err) = truckride(&merge, &root);
    assert_eq!(code, 0, "{err}");
    assert!(
        merged == whole,
        "merge --json differs from the unsharded sweep --json"
    );

    // A shard whose part is there is not run again.
    let before = std::fs::read(&parts[1]).unwrap();
    let (code, _, err) = truckride(
        &[&study[..], &["--shard", "1/3", "--part-out", &parts[1]]].concat(),
        &root,
    );
    assert_eq!(code, 0);
    assert!(err.contains("already done"), "{err}");
    assert_eq!(std::fs::read(&parts[1]).unwrap(), before);

    // A missing part, by the shard it lacks.
    let (code, _, err) = truckride(&["merge", &parts[0], &parts[2]], &root);
    assert_eq!(code, 2);
    assert!(err.contains("1/3") && err.contains("missing"), "{err}");
}

#[test]
fn a_parameter_or_metric_the_study_cannot_have_is_refused_before_any_work() {
    let dir = common::scratch("refused");
    let root = common::root();
    let csv = dir.join("out.csv").display().to_string();
    for (args, names) in [
        (
            vec!["sweep", "--param", "seatt.k=1:2:2", "--csv", &csv],
            "'seatt'",
        ),
        (
            vec!["sweep", "--param", "seat.kk=1:2:2", "--csv", &csv],
            "'kk'",
        ),
        (
            vec![
                "sweep",
                "--param",
                "seat.k=1000:2000:2",
                "--objective",
                "seat.a_v_m_s2",
                "--csv",
                &csv,
            ],
            "seat.a_v_m_s2",
        ),
        (
            vec![
                "sweep",
                "--road",
                "iso8608",
                "--param",
                "seat.k=1000:2000:2",
                "--constraint",
                "seat.vdv_m_s1_75<=1",
                "--csv",
                &csv,
            ],
            "seat.vdv_m_s1_75",
        ),
        (
            vec!["sweep", "--param", "seat.k=1000:2000", "--csv", &csv],
            "FROM:TO:N",
        ),
        (
            vec!["sweep", "--param", "seat.k=1000:2000:2", "--shard", "0/2"],
            "--part-out",
        ),
        (
            vec![
                "optimise",
                "--param",
                "seat.k=1000:2000",
                "--constraint",
                "seat_damped_hz=>1",
            ],
            "METRIC<=LIMIT",
        ),
    ] {
        let (code, _, err) = truckride(&args, &root);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(names), "{args:?}: {err}");
        assert!(
            !std::path::Path::new(&csv).exists(),
            "{args:?} wrote its output"
        );
    }
    let not_a_part = dir.join("not-a-part.json");
    std::fs::write(&not_a_part, "{\"grid\": []}").unwrap();
    let (code, _, err) = truckride(&["merge", &not_a_part.display().to_string()], &root);
    assert_eq!(code, 2);
    assert!(
        err.contains("not-a-part.json") && err.contains("not a truckride part"),
        "{err}"
    );
}
