//! Trucks of any number of axles: the thesis truck with its rear axle made a tandem
//! (`models/truck-3axle.toml`) reduces exactly to its 8-DOF half truck, as the thesis
//! truck reduces to its 7-DOF one; their plates are named after their axles.

mod common;

use nalgebra::Complex;
use truckride::excitation::{KMH_TO_M_S, behind_per_plate};
use truckride::linear::{FrfOutput, HalfTruck, HalfTruckDof, Quantity, RoadInput};
use truckride::multibody::{self, FrfInput, MultibodyModel, NonlinearEffects};
use truckride::series::names;
use truckride::vehicle::{Description, MAX_PLATES, Truck, Variant};

type C64 = Complex<f64>;

fn truck_of(file: &str) -> Truck {
    Description::load(&common::root().join("models").join(file))
        .unwrap()
        .truck(&Variant::default())
        .unwrap()
}

/// The linearised 3D truck without the preloads' geometry (the pendulum terms the half
/// truck does not have).
fn linearised(truck: &Truck) -> MultibodyModel {
    MultibodyModel::from_truck(truck, NonlinearEffects::none()).unwrap()
}

/// For every eigenvalue of the half truck, the relative distance to the nearest of the
/// linearised 3D truck's: the largest, with the eigenvalue it is for.
fn worst_eigenvalue_match(half: &HalfTruck, model: &MultibodyModel) -> (f64, C64) {
    let three_d = &model.linearised.eigenvalues;
    half.modes()
        .unwrap()
        .modes
        .iter()
        .map(|m| {
            let l = m.eigenvalue;
            let d = three_d
                .iter()
                .map(|x| (x - l).norm() / l.norm())
                .fold(f64::INFINITY, f64::min);
            (d, l)
        })
        .fold(
            (0.0, C64::new(0.0, 0.0)),
            |a, b| if b.0 > a.0 { b } else { a },
        )
}

/// The three-axle truck's 8-DOF half truck has its eigenvalues among the linearised 3D
/// truck's to 1e-6 (the 3D truck's others are of its lateral, roll, yaw and fore-aft
/// motions, none of which the half truck has). So has the thesis truck's 7-DOF one with
/// its cabin locator made negligible: as shipped, the locator's chassis end (1.25 m above
/// the chassis CG) couples chassis pitch to cabin surge, 0.1 % on the cabin pitch mode.
#[test]
fn each_half_truck_is_the_linearised_3d_trucks_symmetric_part() {
    let thesis = common::truck(
        "table-4.2",
        None,
        &[
            "cabin_locator.k_longitudinal=0.001",
            "cabin_locator.c_longitudinal=0",
        ],
    );
    let shipped = HalfTruck::from_truck(&common::truck("table-4.2", None, &[])).unwrap();
    let (coupled, _) = worst_eigenvalue_match(
        &shipped,
        &linearised(&common::truck("table-4.2", None, &[])),
    );
    assert!(
        coupled > 1e-4 && coupled < 3e-3,
        "the shipped locator's coupling: {coupled:.2e}"
    );
    for (file, truck, dof) in [
        ("truck.toml", thesis, 7),
        ("truck-3axle.toml", truck_of("truck-3axle.toml"), 8),
    ] {
        let half = HalfTruck::from_truck(&truck).unwrap();
        assert_eq!(half.n_dof(), dof, "{file}");
        let model = linearised(&truck);
        let (worst, at) = worst_eigenvalue_match(&half, &model);
        eprintln!("{file}: the half truck's eigenvalues within {worst:.2e} of the 3D truck's");
        assert!(
            worst < 1e-6,
            "{file}: eigenvalue {at} is {worst:.2e} from any 3D one"
        );
    }
}

/// The linearised 3D truck's seat FRF equals the half truck's where the inputs
/// correspond: each axle's two plates (one axle's road), every plate in phase, and the
/// road at 60 km/h with each axle delayed by its distance behind the front one; to 1e-6
/// from 0.5 to 20 Hz.
#[test]
fn the_three_axle_trucks_frfs_are_the_half_trucks() {
    let truck = truck_of("truck-3axle.toml");
    assert_eq!(
        truck.plates.names(),
        [
            "front_left",
            "front_right",
            "rear_1_left",
            "rear_1_right",
            "rear_2_left",
            "rear_2_right"
        ]
    );
    let half = HalfTruck::from_truck(&truck).unwrap();
    let model = linearised(&truck);
    let f: Vec<f64> = (1..=40).map(|i| 0.5 * i as f64).collect();
    let speed = 60.0 * KMH_TO_M_S;
    let behind = behind_per_plate(&truck.axles_behind_front_m());
    let axle_plates = |a: usize| -> [bool; MAX_PLATES] { std::array::from_fn(|k| k / 2 == a) };
    let all: [bool; MAX_PLATES] = std::array::from_fn(|k| k < truck.plates.len());
    let mut cases: Vec<(String, RoadInput, FrfInput)> = (0..3)
        .map(|a| {
            (
                format!("axle {a}"),
                RoadInput::Axle(a),
                FrfInput::in_phase(axle_plates(a)),
            )
        })
        .collect();
    cases.push((
        "in phase".into(),
        RoadInput::InPhase,
        FrfInput::in_phase(all),
    ));
    cases.push((
        "60 km/h".into(),
        RoadInput::at_speed(speed).unwrap(),
        FrfInput::at_speed(all, &behind, speed),
    ));
    for (what, road, plates) in cases {
        let h = half
            .frequency_response(
                road,
                FrfOutput::Dof(HalfTruckDof::Seat),
                Quantity::Displacement,
                &f,
            )
            .unwrap();
        let g = model
            .frequency_response(
                plates,
                names::SEAT_DISPLACEMENT,
                multibody::Quantity::Displacement,
                &f,
            )
            .unwrap();
        let worst = h
            .iter()
            .zip(&g)
            .map(|(a, b)| (a - b).norm() / a.norm())
            .fold(0.0, f64::max);
        eprintln!("{what}: seat FRF within {worst:.2e}");
        assert!(worst < 1e-6, "{what}: the FRFs differ by {worst:.2e}");
    }
}
