//! The full truck (models/full-truck/): a 4x2 tractor with frame torsion, engine on
//! mounts, a cab on a tilt hinge and air-spring modules, leaf springs with friction,
//! twin rear tyres and scissor seats, held on the rig by its wheels alone. Its statics
//! against the weight split its description implies, its frame-torsion and cab modes
//! against hand models, its energy balance, and the 7-DOF half truck derived from it.

mod common;

use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, Matrix3, Vector3};
use truckride::excitation::Excitation;
use truckride::linear::HalfTruck;
use truckride::multibody::{MultibodyModel, NonlinearEffects, Simulation};
use truckride::run::run_scene;
use truckride::scene::{ModelKind, Scene};
use truckride::vehicle::{BodyRole, Description, Override, Truck, Variant};

fn truck_file() -> PathBuf {
    common::root().join("models/full-truck/truck.toml")
}

fn description() -> Description {
    Description::load(&truck_file()).expect("the full truck loads")
}

fn truck(set: &[&str]) -> Truck {
    truck_of(&description(), set)
}

fn truck_of(d: &Description, set: &[&str]) -> Truck {
    let overrides = set
        .iter()
        .map(|s| Override::parse(s, "test").unwrap())
        .collect();
    d.truck(&Variant {
        overrides,
        ..Variant::default()
    })
    .unwrap()
}

fn scene(name: &str) -> Scene {
    Scene::load(&common::root().join("scenes/full-truck").join(name)).unwrap()
}

/// The axle loads the description implies: every body's weight split between the axles
/// by its CG's place along the wheelbase (the truck is symmetric, so left and right
/// share equally), N: (front, rear).
fn weight_split(t: &Truck) -> (f64, f64) {
    let xf = t.body_with_role(BodyRole::Axle(0)).cg_m.x;
    let xr = t.body_with_role(BodyRole::Axle(1)).cg_m.x;
    let mut front = 0.0;
    let mut total = 0.0;
    for b in t.bodies.iter().filter(|b| b.role.is_dynamic()) {
        let w = b.mass_kg * t.gravity_m_s2;
        front += w * (b.cg_m.x - xr) / (xf - xr);
        total += w;
    }
    (front, total - front)
}

/// Static equilibrium: the tyres of each axle carry the weight split of the description
/// (0.1 %) in the 3D truck and in the half truck derived from it; the truck weighs about
/// 7.1 t, as an unladen 4x2 tractor; and, left alone on the rig (no input, friction and
/// stops included), it stays at its design geometry.
#[test]
fn the_axle_loads_are_the_weight_split_and_the_truck_rests_at_its_design_geometry() {
    let t = truck(&[]);
    let mass = t.total_mass_kg();
    assert!((6500.0..8000.0).contains(&mass), "{mass} kg");
    let (front, rear) = weight_split(&t);
    let model = MultibodyModel::from_truck(&t, NonlinearEffects::default()).unwrap();
    let loads = model.static_force_n();
    let axle = |prefix: &str| -> f64 {
        loads
            .iter()
            .filter(|(n, _, _)| n.starts_with(prefix))
            .map(|(_, _, f)| f)
            .sum()
    };
    let (f3, r3) = (axle("tyre_front_"), axle("tyre_rear_"));
    assert_eq!(
        loads
            .iter()
            .filter(|(n, _, _)| n.starts_with("tyre_rear_"))
            .count(),
        4,
        "twin rear tyres"
    );
    assert!(
        common::relative_error(f3, front) < 1e-3,
        "front {f3} N against {front} N"
    );
    assert!(
        common::relative_error(r3, rear) < 1e-3,
        "rear {r3} N against {rear} N"
    );
    // The half truck: one side of the truck.
    let half = HalfTruck::from_truck(&t).unwrap();
    let load = |g: &str| half.static_force_n[half.element_index(g).unwrap()] * 2.0;
    assert!(common::relative_error(load("tyre_front"), front) < 1e-3);
    assert!(common::relative_error(load("tyre_rear"), rear) < 1e-3);
    // Left alone, it stays where it is: every body within a micrometre and a microradian.
    let run = Simulation::new(&model, 0.002)
        .unwrap()
        .run(&Excitation::none(), 2.0, 1, 0)
        .unwrap();
    let mut worst = (0.0f64, String::new());
    for c in &run.series.channels {
        let n = &c.name;
        let position =
            n.ends_with(".displacement_m") || n.ends_with("_pitch_rad") || n.ends_with("_roll_rad");
        if position && !n.starts_with("plate") {
            let m = c.values.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            if m > worst.0 {
                worst = (m, n.clone());
            }
        }
    }
    assert!(worst.0 < 1e-6, "{} moves by {}", worst.1, worst.0);
}

/// The full truck's files in a scratch folder `name`, its truck file and URDF edited by
/// `edit_truck` and `edit_urdf` (the shared scenarios and rig files copied beside them):
/// the truck file there.
fn edited_copy(
    name: &str,
    edit_truck: impl Fn(&str) -> String,
    edit_urdf: impl Fn(&str) -> String,
) -> PathBuf {
    let dir = common::scratch(name);
    let src = common::root().join("models/full-truck");
    std::fs::copy(src.join("presets.toml"), dir.join("presets.toml")).unwrap();
    for f in ["scenarios.toml", "rig.toml"] {
        std::fs::copy(common::root().join("models").join(f), dir.join(f)).unwrap();
    }
    let read = |f: &str| std::fs::read_to_string(src.join(f)).unwrap();
    let text = edit_truck(&read("truck.toml"))
        .replace("../scenarios.toml", "scenarios.toml")
        .replace("../rig.toml", "rig.toml");
    std::fs::write(dir.join("truck.toml"), text).unwrap();
    std::fs::write(dir.join("truck.urdf"), edit_urdf(&read("truck.urdf"))).unwrap();
    dir.join("truck.toml")
}

/// The full truck's truck file as shipped.
fn shipped_text() -> String {
    std::fs::read_to_string(truck_file()).unwrap()
}

/// A copy of the full truck's files with no gravity and no damping: the truck whose
/// modes a hand model gives exactly (no preload, so no pendulum terms; real modes).
fn weightless_undamped_copy(name: &str) -> PathBuf {
    let damping = [
        "c",
        "c_lateral",
        "c_longitudinal",
        "c_roll",
        "c_rebound",
        "c_compression",
        "c_rebound_blow_off",
        "c_compression_blow_off",
    ];
    let weightless = |text: &str| {
        let mut out = String::new();
        for line in text.lines() {
            let key = line.split('=').next().unwrap_or("").trim();
            if damping.contains(&key) {
                out.push_str(&format!("{key} = 0.0"));
            } else if key == "gravity_m_s2" {
                out.push_str("gravity_m_s2 = 1e-9");
            } else {
                out.push_str(line);
            }
            out.push('\n');
        }
        assert!(out.contains("gravity_m_s2 = 1e-9"));
        out
    };
    edited_copy(name, weightless, str::to_string)
}

/// A gravity of 1e-9 m/s^2 is not the Earth's (a warning) but legal: the preloads and
/// their pendulum terms vanish.
fn load_weightless(path: &Path) -> Description {
    let d = Description::load(path).expect("a weightless truck loads");
    assert!(d.warnings().iter().any(|w| w.contains("gravity")));
    d
}

/// Undamped frequencies of `K q = w^2 M q`, Hz, ascending.
fn frequencies_hz(m: &DMatrix<f64>, k: &DMatrix<f64>) -> Vec<f64> {
    let l = m.clone().cholesky().unwrap().l();
    let li = l.clone().try_inverse().unwrap();
    let a = &li * k * li.transpose();
    let mut f: Vec<f64> = a
        .symmetric_eigen()
        .eigenvalues
        .iter()
        .map(|w2| w2.max(0.0).sqrt() / TAU)
        .collect();
    f.sort_by(f64::total_cmp);
    f
}

/// The nearest undamped frequency among the 3D truck's modes, Hz.
fn nearest(model: &MultibodyModel, hz: f64) -> f64 {
    model
        .modes()
        .unwrap()
        .modes
        .iter()
        .map(|m| m.undamped_hz)
        .min_by(|a, b| (a - hz).abs().total_cmp(&(b - hz).abs()))
        .unwrap()
}

/// The stiffness of a point spring (rates `k` along the vehicle axes at `p`) on a rigid
/// body with its CG at `cg`: `T^T k T`, with `u(p) = u + theta x (p - cg)`.
fn point_spring(k: Vector3<f64>, p: Vector3<f64>, cg: Vector3<f64>) -> DMatrix<f64> {
    let r = p - cg;
    // u(p) = u - [r]x theta
    let cross = Matrix3::new(0.0, -r.z, r.y, r.z, 0.0, -r.x, -r.y, r.x, 0.0);
    let mut t = DMatrix::<f64>::zeros(3, 6);
    t.view_mut((0, 0), (3, 3)).copy_from(&Matrix3::identity());
    t.view_mut((0, 3), (3, 3)).copy_from(&(-cross));
    t.transpose() * DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(k.as_slice())) * t
}

/// The frame's first torsion mode and the cab's six modes of the linearised 3D truck
/// against hand models (the issue asks 2 %; they agree within 1e-4), on the truck
/// without gravity and damping (so the hand
/// models are exact: stiffness and mass only):
/// - frame torsion, with the front frame held (its mass made huge): the rear frame rolls
///   about the frame's axis against the torsion spring, and carries the drive axle
///   sideways (the axle's guide) while the axle rolls on its leaf springs and tyres: a
///   two-coordinate model (frame roll, axle roll relative to it);
/// - the cab, with the frame held and the seats made weightless: a rigid body on its two
///   hinge bushings, two air-spring modules, the Panhard rod and the anti-roll bar, each a
///   point spring at its attachment (`K = sum T^T k T`), six coordinates.
#[test]
fn frame_torsion_and_cab_modes_match_hand_models() {
    let d = load_weightless(&weightless_undamped_copy("full-truck-modes"));
    let heavy = |link: &str| {
        ["mass", "ixx", "iyy", "izz"]
            .map(|f| format!("{link}.{f}=1e9"))
            .to_vec()
    };
    let get = |t: &Truck, name: &str, field: &str| -> f64 {
        t.elements
            .iter()
            .find(|e| e.name == name)
            .unwrap()
            .law
            .get(field)
            .unwrap()
    };

    // --- Frame torsion.
    let mut set: Vec<String> = heavy("chassis");
    set.extend(heavy("engine"));
    set.extend(heavy("cabin"));
    let set_ref: Vec<&str> = set.iter().map(|s| s.as_str()).collect();
    let t = truck_of(&d, &set_ref);
    let model = MultibodyModel::from_truck(&t, NonlinearEffects::default()).unwrap();
    let rf = t.body("rear_frame").unwrap();
    let axle = t.body_with_role(BodyRole::Axle(1));
    let axis_z = rf.vehicle_from_link.translation.z; // the joint is at the link's origin
    let axle_below = axis_z - axle.cg_m.z;
    let frame_roll_inertia =
        rf.inertia_kg_m2[(0, 0)] + rf.mass_kg * ((rf.cg_m.z - axis_z).powi(2) + rf.cg_m.y.powi(2));
    let k_torsion = get(&t, "frame_torsion", "k_roll");
    // Leaf springs: vertical rate k + F_c / beta (their tangent), at +-y_leaf.
    let leaf = t
        .elements
        .iter()
        .find(|e| e.name == "suspension_rear_left")
        .unwrap();
    let k_leaf = get(&t, "suspension_rear_left", "k")
        + get(&t, "suspension_rear_left", "friction_n") / get(&t, "suspension_rear_left", "beta_m");
    let y_leaf = leaf.child_point_m.y;
    let leaf_roll = 2.0 * k_leaf * y_leaf * y_leaf;
    // Tyres: vertical at their track, lateral at the axle's centre (where they act).
    let (mut tyre_roll, mut tyre_lateral) = (0.0, 0.0);
    for e in t.elements.iter().filter(|e| e.group == "tyre_rear") {
        tyre_roll += e.law.get("k").unwrap() * e.child_point_m.y.powi(2);
        tyre_lateral += e.law.get("k_lateral").unwrap();
    }
    let ia = axle.inertia_kg_m2[(0, 0)];
    // Coordinates: frame roll phi, axle roll psi relative to the frame. The axle's CG moves
    // sideways by (axis_z - axle z) phi; it turns by phi + psi.
    let m = DMatrix::from_row_slice(
        2,
        2,
        &[
            frame_roll_inertia + axle.mass_kg * axle_below * axle_below + ia,
            ia,
            ia,
            ia,
        ],
    );
    let k = DMatrix::from_row_slice(
        2,
        2,
        &[
            k_torsion + tyre_lateral * axle_below * axle_below + tyre_roll,
            tyre_roll,
            tyre_roll,
            tyre_roll + leaf_roll,
        ],
    );
    let hand = frequencies_hz(&m, &k);
    for f in &hand {
        let f3 = nearest(&model, *f);
        assert!(
            common::relative_error(f3, *f) < 1e-4,
            "frame torsion: hand {f:.4} Hz, 3D {f3:.4} Hz (hand {hand:?})"
        );
        eprintln!("frame torsion: hand {f:.5} Hz, 3D {f3:.5} Hz");
    }
    eprintln!("frame torsion (front frame held): hand {hand:.4?} Hz");

    // --- The cab on its mounts.
    let mut set: Vec<String> = heavy("chassis");
    set.extend(heavy("engine"));
    set.extend(heavy("rear_frame"));
    for seat in [
        "driver_seat",
        "codriver_seat",
        "driver_seat_frame",
        "codriver_seat_frame",
    ] {
        set.extend(["mass", "ixx", "iyy", "izz"].map(|f| format!("{seat}.{f}=1e-6")));
    }
    let set_ref: Vec<&str> = set.iter().map(|s| s.as_str()).collect();
    let t = truck_of(&d, &set_ref);
    let model = MultibodyModel::from_truck(&t, NonlinearEffects::default()).unwrap();
    let cab = t.body_with_role(BodyRole::Cabin);
    let cg = cab.cg_m.coords;
    let mut k = DMatrix::<f64>::zeros(6, 6);
    for e in t
        .elements
        .iter()
        .filter(|e| e.child == cab.name && e.parent == "chassis")
    {
        let rate = |f: &str| e.law.get(f).unwrap_or(0.0);
        match e.law.name() {
            "spring_damper" | "air_spring" => {
                let kz = e.law.vertical_tangent(0.0).0;
                k += point_spring(
                    Vector3::new(rate("k_longitudinal"), rate("k_lateral"), kz),
                    e.child_point_m.coords,
                    cg,
                );
            }
            "torsion_bar" => k[(3, 3)] += rate("k_roll"),
            "end_stop" => {}
            other => panic!("{}: a cab element with the law {other}", e.name),
        }
    }
    let mut m = DMatrix::<f64>::zeros(6, 6);
    for i in 0..3 {
        m[(i, i)] = cab.mass_kg;
    }
    m.view_mut((3, 3), (3, 3)).copy_from(&cab.inertia_kg_m2);
    let hand = frequencies_hz(&m, &k);
    for f in &hand {
        let f3 = nearest(&model, *f);
        assert!(
            common::relative_error(f3, *f) < 1e-4,
            "cab: hand {f:.4} Hz, 3D {f3:.4} Hz (hand {hand:?})"
        );
        eprintln!("cab: hand {f:.5} Hz, 3D {f3:.5} Hz");
    }
    eprintln!("cab on its mounts (frame held): hand {hand:.4?} Hz");
}

/// Energy balance under input, with interleaf and seat friction, air springs, digressive
/// dampers and end stops: the work of the plates equals the dissipated energy plus the
/// change of stored energy within 1 %, over the thesis bump, the twist and a class C road.
#[test]
fn the_full_trucks_energy_balance_closes() {
    let d = description();
    for name in [
        "bump-10kmh.toml",
        "twist.toml",
        "iso8608-class-c-60kmh.toml",
    ] {
        let mut s = scene(name);
        s.duration_s = s.duration_s.min(8.0);
        let out = run_scene(&s, &d, &[ModelKind::Multibody]).unwrap();
        let series = &out.models[0].series;
        let last = |n: &str| *series.get(n).unwrap().last().unwrap();
        let work = last("energy.input_j");
        let residual = series
            .get("energy.residual_j")
            .unwrap()
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(work > 1.0, "{name}: {work} J of work");
        assert!(
            residual < 0.01 * work,
            "{name}: work {work:.2} J, dissipated {:.2} J, off by {residual:.3} J",
            last("energy.dissipated_j")
        );
    }
}

/// The half truck of the full truck lumps what its file says: the chassis is the frame's
/// two parts with the engine (mass, CG, pitch inertia about the common CG by parallel
/// axes, with the axles' pitch riding on it), the seat its frame with its pan; the
/// elements inside a lump (engine mounts, the frame's torsion spring, the cushions) are
/// not in it, and L1 and L3 are measured from the common CG.
#[test]
fn the_half_truck_lumps_what_the_file_says() {
    let t = truck(&[]);
    let half = HalfTruck::from_truck(&t).unwrap();
    let p = half.parameters.as_ref().expect("the thesis layout");
    let parts: Vec<_> = ["chassis", "rear_frame", "engine"]
        .iter()
        .map(|n| t.body(n).unwrap())
        .collect();
    let mass: f64 = parts.iter().map(|b| b.mass_kg).sum();
    let cx = parts.iter().map(|b| b.mass_kg * b.cg_m.x).sum::<f64>() / mass;
    let cz = parts.iter().map(|b| b.mass_kg * b.cg_m.z).sum::<f64>() / mass;
    let iyy: f64 = parts
        .iter()
        .map(|b| {
            b.inertia_kg_m2[(1, 1)]
                + b.mass_kg * ((b.cg_m.x - cx).powi(2) + (b.cg_m.z - cz).powi(2))
        })
        .sum::<f64>()
        + t.body("front_axle").unwrap().inertia_kg_m2[(1, 1)]
        + t.body("rear_axle").unwrap().inertia_kg_m2[(1, 1)];
    assert!(
        common::relative_error(p.m3_kg, mass / 2.0) < 1e-12,
        "{}",
        p.m3_kg
    );
    assert!(
        common::relative_error(p.i3_kg_m2, iyy / 2.0) < 1e-12,
        "{} against {}",
        p.i3_kg_m2,
        iyy / 2.0
    );
    assert!((p.l1_m - (t.body("front_axle").unwrap().cg_m.x - cx)).abs() < 1e-12);
    assert!((p.l3_m - (cx - t.body("rear_axle").unwrap().cg_m.x)).abs() < 1e-12);
    let seat = |n: &str| t.body(n).unwrap().mass_kg;
    assert!(
        common::relative_error(
            p.m5_kg,
            (seat("driver_seat")
                + seat("driver_seat_frame")
                + seat("codriver_seat")
                + seat("codriver_seat_frame"))
                / 2.0
        ) < 1e-12
    );
    for g in [
        "engine_mount",
        "frame_torsion",
        "seat_cushion",
        "cabin_panhard_rod",
    ] {
        assert!(half.element_index(g).is_none(), "{g} in the half truck");
    }
    for g in [
        "damper_front",
        "seat_damper",
        "seat_friction",
        "end_stop_rear",
    ] {
        assert!(half.element_index(g).is_some(), "{g} not in the half truck");
    }
    // The dampers carry no static load, the springs all of it.
    assert_eq!(
        half.static_force_n[half.element_index("damper_front").unwrap()],
        0.0
    );
    assert_eq!(
        half.static_force_n[half.element_index("seat_friction").unwrap()],
        0.0
    );
}

/// A body the half truck cannot place is named: removing the engine's lump leaves its
/// mounts on a body that has no coordinate.
#[test]
fn an_unlumped_body_is_named() {
    let text = shipped_text();
    let start = text.find("[[lump]]\nlink = \"engine\"").unwrap();
    let end = start + text[start..].find("\n\n").unwrap();
    // Lumped twice: refused.
    let twice = format!("{}\n\n{}", &text[..end], &text[start..]);
    let file = edited_copy("full-truck-twice", |_| twice.clone(), str::to_string);
    let e = Description::load(&file).unwrap_err().to_string();
    assert!(e.contains("lumped twice") && e.contains("engine"), "{e}");
    // Not lumped: the half truck names the engine and one of its mounts.
    let cut = format!("{}{}", &text[..start], &text[end..]);
    let file = edited_copy("full-truck-unlumped", |_| cut.clone(), str::to_string);
    let d = Description::load(&file).unwrap();
    let t = d.truck(&Variant::default()).unwrap();
    let e = HalfTruck::from_truck(&t).unwrap_err().to_string();
    assert!(
        e.contains("'engine'") && e.contains("engine_mount_") && e.contains("[[lump]]"),
        "{e}"
    );
}

/// Every scene of `scenes/full-truck/` names the full truck and runs through both models
/// without a false alarm, its 3D energy balance closing within 1 % of the energy that
/// flowed; the roads are enveloped by the tyres, the twist is not a road.
#[test]
fn every_full_truck_scene_runs_on_the_full_truck() {
    let d = description();
    let scenes = common::scene_files("scenes/full-truck");
    assert_eq!(scenes.len(), 12, "{scenes:?}");
    for path in &scenes {
        let scene = Scene::load(path).unwrap();
        assert_eq!(
            scene.truck_file.canonicalize().unwrap(),
            truck_file().canonicalize().unwrap(),
            "{}",
            path.display()
        );
        let out = run_scene(&scene, &d, &[ModelKind::Linear, ModelKind::Multibody])
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let name = path.file_name().unwrap().to_string_lossy();
        let envelope = out.tyre_envelope;
        if name.starts_with("twist") {
            assert_eq!(envelope, "point", "{name}");
        } else {
            assert_ne!(envelope, "point", "{name}");
        }
        let (residual, flow) = common::energy_balance(&out.models[1].series);
        assert!(
            residual < 0.01 * flow,
            "{name}: energy balance off by {residual:.3} J of {flow:.1} J"
        );
    }
}

/// A bump that throws the unladen tractor off its plates (0.1 m at 40 km/h, a plate
/// speed of 7 m/s that no rig plays, but legal): its wheels leave the plates and land
/// again, and the energy balance still closes within 1 %: each tyre takes hold where it
/// lands (a tyre that remembered its old contact point snapped the truck back there and
/// threw it off the rig).
#[test]
fn a_truck_thrown_off_its_plates_lands_and_its_balance_closes() {
    let d = description();
    let mut s = scene("bump-10kmh.toml");
    s.tyre_envelope = truckride::excitation::TyreEnvelope::Point;
    let out = truckride::study::compare::cell_scene(&s, 0.1, 40.0, 0.5, d.base().wheelbase_m());
    let out = run_scene(&out, &d, &[ModelKind::Multibody]).unwrap();
    let series = &out.models[0].series;
    let lifted = series
        .channels
        .iter()
        .filter(|c| c.name.ends_with(".contact") && c.values.contains(&0.0))
        .count();
    assert!(lifted >= 4, "{lifted} tyres left their plates");
    let (residual, flow) = common::energy_balance(series);
    assert!(
        residual < 0.01 * flow,
        "off by {residual:.1} J of {flow:.1} J"
    );
    // It never gains energy without input: the dissipated energy never decreases.
    let dissipated = series.get("energy.dissipated_j").unwrap();
    let worst = dissipated
        .windows(2)
        .map(|w| w[1] - w[0])
        .fold(0.0f64, f64::min);
    assert!(
        worst > -0.01 * flow,
        "the dissipated energy fell by {worst:.1} J in a sample"
    );
}

/// The design studies' rattle-space constraint on the full truck is its cab's end stops'
/// clearance (30 mm, the buffers and straps beside the air-spring modules), as on the
/// thesis truck it is its mounts' own stops' travel (40 mm).
#[test]
fn the_rattle_space_is_the_cabs_end_stops_clearance() {
    use truckride::study::sweep::Constraints;
    let t = truck(&[]);
    let clearance = t
        .elements
        .iter()
        .find(|e| e.name == "cabin_end_stop_rear_left")
        .unwrap()
        .law
        .get("travel_bump_m")
        .unwrap();
    assert_eq!(Constraints::for_truck(&t).max_travel_m, clearance);
    assert_eq!(
        Constraints::for_truck(&common::truck("table-4.2", None, &[])).max_travel_m,
        0.04
    );
}

/// Bad lumps and a loose body are refused with what is wrong and where: a lump into a
/// body the half truck does not have, a lump of one of its own bodies, a lump of a link
/// that does not exist, and a link that nothing holds.
#[test]
fn bad_lumps_and_a_loose_body_are_named() {
    let engine = "[[lump]]\nlink = \"engine\"\ninto = \"chassis\"\n";
    assert!(shipped_text().contains(engine));
    let lump = |replacement: &'static str| move |t: &str| t.replace(engine, replacement);
    let loose = |u: &str| {
        u.replace(
            "</robot>",
            "  <link name=\"spare_wheel\"><inertial><mass value=\"80\"/><inertia ixx=\"5\" ixy=\"0\" ixz=\"0\" iyy=\"5\" iyz=\"0\" izz=\"8\"/></inertial></link>\n  <joint name=\"spare_free\" type=\"floating\"><parent link=\"rear_frame\"/><child link=\"spare_wheel\"/></joint>\n</robot>",
        )
    };
    let cases = [
        (
            edited_copy(
                "full-truck-bad-0",
                lump("[[lump]]\nlink = \"engine\"\ninto = \"rear_frame\"\n"),
                str::to_string,
            ),
            "'rear_frame' is not one of the half truck's bodies",
        ),
        (
            edited_copy(
                "full-truck-bad-1",
                lump("[[lump]]\nlink = \"cabin\"\ninto = \"chassis\"\n"),
                str::to_string,
            ),
            "'cabin' has a coordinate of its own",
        ),
        (
            edited_copy(
                "full-truck-bad-2",
                lump("[[lump]]\nlink = \"gearbox\"\ninto = \"chassis\"\n"),
                str::to_string,
            ),
            "link 'gearbox' does not exist",
        ),
        (
            edited_copy("full-truck-bad-3", str::to_string, loose),
            "link 'spare_wheel'",
        ),
    ];
    for (i, (file, expected)) in cases.iter().enumerate() {
        let e = Description::load(file).unwrap_err().to_string();
        assert!(e.contains(expected), "{i}: {e}");
        if i == 3 {
            assert!(
                e.contains("would fall off") && e.contains("truck.urdf"),
                "{e}"
            );
        }
    }
}

/// `truckride params` writes down what the half truck lumps (each with why) and the
/// elements it has beyond the thesis' seven, per side: the axle dampers at the mean of
/// their two slopes, the seat's friction at its stuck rate.
#[test]
fn params_names_the_lumps_and_the_other_elements() {
    let root = common::root();
    let file = truck_file();
    let (code, out, err) = common::truckride_in(
        &root,
        &["params", "--truck", file.to_str().unwrap(), "--json"],
    );
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let lumps = v["lumps"].as_array().unwrap();
    assert_eq!(lumps.len(), 4);
    assert!(lumps.iter().any(|l| l["link"] == "engine"
        && l["into"] == "chassis"
        && !l["why"].as_str().unwrap().is_empty()));
    let other = |name: &str| {
        v["other_elements"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["name"] == name)
            .unwrap_or_else(|| panic!("{name}: {out}"))
            .clone()
    };
    // Measured on the laws' own forces: the damper's secant slope through a small
    // rebound and compression rate (below its knee), the friction's slope from rest over
    // a deflection far below its Fancher length.
    let t = truck(&[]);
    let force = |element: &str, deflection_m: f64, rate_m_s: f64| {
        let law = &t.elements.iter().find(|e| e.name == element).unwrap().law;
        let mut state = vec![0.0; law.state_len()];
        let x = truckride::elements::LawInput {
            deflection: nalgebra::Vector3::new(0.0, 0.0, deflection_m),
            rate: nalgebra::Vector3::new(0.0, 0.0, rate_m_s),
            ..Default::default()
        };
        law.evaluate(
            &x,
            &nalgebra::Vector3::zeros(),
            &truckride::elements::LawOptions::default(),
            &mut state,
        )
        .force
        .z
    };
    let v = 1e-3;
    let damper =
        (force("damper_front_left", 0.0, -v) - force("damper_front_left", 0.0, v)) / (2.0 * v);
    let lumped = other("damper_front")["damping_n_s_m"].as_f64().unwrap();
    assert!(
        (lumped / damper - 1.0).abs() < 1e-6,
        "{lumped} against {damper} N s/m"
    );
    let d = 1e-7;
    // Extension is resisted: the force on the child is against it.
    let stuck = -force("seat_friction_driver", d, 0.0) / d;
    let lumped = other("seat_friction")["stiffness_n_m"].as_f64().unwrap();
    assert!(
        (lumped / stuck - 1.0).abs() < 1e-3,
        "{lumped} against {stuck} N/m"
    );
}

/// The thesis' scenarios set this truck's cab suspension as they set the thesis truck's:
/// scenario 11's k6 is the rear air-spring modules' rate at their static load in both
/// models, c6 their damper, k5 and c5 the hinge bushings'; and the full truck's modes name
/// its frame's torsion.
#[test]
fn the_scenarios_set_the_cab_and_the_modes_name_the_frames_torsion() {
    let d = description();
    let sc = d.scenario(11).unwrap().clone();
    let t = d
        .truck(&Variant {
            scenario: Some(11),
            ..Variant::default()
        })
        .unwrap();
    let p = HalfTruck::from_truck(&t)
        .unwrap()
        .parameters
        .expect("the thesis layout");
    assert!(common::relative_error(p.k_n_m[4], sc.k5) < 1e-12);
    assert!(common::relative_error(p.c_n_s_m[4], sc.c5) < 1e-12);
    assert!(
        common::relative_error(p.k_n_m[5], sc.k6) < 1e-9,
        "{}",
        p.k_n_m[5]
    );
    assert!(common::relative_error(p.c_n_s_m[5], sc.c6) < 1e-12);
    let model = MultibodyModel::from_truck(&t, NonlinearEffects::default()).unwrap();
    let modes = model.modes().unwrap();
    let names = truckride::report::mode_names::names(&modes);
    let torsion: Vec<f64> = modes
        .modes
        .iter()
        .zip(&names)
        .filter(|(_, n)| *n == "frame torsion")
        .map(|(m, _)| m.undamped_hz)
        .collect();
    assert_eq!(torsion.len(), 1, "{torsion:?}");
    assert!((3.0..10.0).contains(&torsion[0]), "{torsion:?}");
}
