//! The bad-input cases of trucks with any number of axles: a description whose axles or
//! wheel stations do not make a rig (too many or too few axles, one named twice or out of
//! order, two at one place, an axle with one wheel station, a tyre on another axle's
//! plate, a plate on the wrong side, a missing plate or group), and the consumers of
//! plates given a plate the truck lacks or a file made for another rig (scenes, replay
//! CSV and RPC III, `frf --input`, iteration targets, response channels, the FMU export).
//! Same harness as `bad_input_suite.rs`: each case in a folder of its own, refused with
//! exit code 2, a message naming the file and the place, and no file added, changed or
//! removed.

mod common;
#[path = "common/suite.rs"]
mod suite;

use suite::*;
use truckride::rpc3::{Channel, DataType, Rpc3, TimeType};

const TRACTOR: &str = "models/tractor-6x4/truck.toml";
const TRACTOR_URDF: &str = "models/tractor-6x4/truck.urdf";
const TWIST: &str = "scenes/tractor-6x4/twist.toml";
const SIX_PLATES: &str =
    "front_left, front_right, drive_1_left, drive_1_right, drive_2_left, drive_2_right";
const FOUR_PLATES: &str = "front_left, front_right, rear_left, rear_right";

fn modes() -> &'static [&'static str] {
    &["modes", "--truck", TRACTOR]
}

/// The tractor's description made wrong, one way per case.
fn description_cases() -> Vec<Case> {
    let c = "description";
    let axles = "axles = [\"front\", \"drive_1\", \"drive_2\"]";
    let with_axles = |list: &str| vec![replace(TRACTOR, axles, &format!("axles = [{list}]"))];
    vec![
        case(
            c,
            "five axles",
            with_axles("\"front\", \"drive_1\", \"drive_2\", \"drive_3\", \"drive_4\""),
            modes(),
            refused(&["truck.toml: line 32: axles", "5 axle(s)", "2 to 4 axles"]),
        ),
        case(
            c,
            "one axle",
            with_axles("\"front\""),
            modes(),
            refused(&["truck.toml: line 32: axles", "1 axle(s)", "2 to 4 axles"]),
        ),
        case(
            c,
            "no axle",
            with_axles(""),
            modes(),
            refused(&["truck.toml: line 32: axles", "0 axle(s)"]),
        ),
        case(
            c,
            "an axle named twice",
            with_axles("\"front\", \"drive_1\", \"drive_1\""),
            modes(),
            refused(&["line 32: axles", "axle 'drive_1' is named twice"]),
        ),
        case(
            c,
            "an axle name that cannot name a link",
            with_axles("\"front\", \"drive 1\", \"drive_2\""),
            modes(),
            refused(&["line 32: axles", "'drive 1' cannot name an axle"]),
        ),
        case(
            c,
            "the axles listed out of order",
            with_axles("\"front\", \"drive_2\", \"drive_1\""),
            modes(),
            refused(&[
                "truck.urdf:195: link 'drive_1_axle'",
                "ahead of drive_2_axle",
                "list the axles front first",
            ]),
        ),
        case(
            c,
            "the axles key forgotten on a three-axle URDF",
            vec![replace(TRACTOR, axles, "")],
            modes(),
            refused(&[
                "truck.urdf: link 'rear_axle' is missing",
                "the axle links drive_1_axle, drive_2_axle",
                "`axles = [...]`",
            ]),
        ),
        case(
            c,
            "two axles at one place",
            vec![replace(
                TRACTOR_URDF,
                "<origin xyz=\"-2.447 0 -0.45\"",
                "<origin xyz=\"-1.1 0 -0.45\"",
            )],
            modes(),
            refused(&[
                "truck.urdf:242: link 'drive_2_axle'",
                "where drive_1_axle stands",
                "two axles at one place",
            ]),
        ),
        case(
            c,
            "a left plate on the right",
            vec![replace(
                TRACTOR_URDF,
                "<origin xyz=\"-1.077 0.925 0\"",
                "<origin xyz=\"-1.077 -0.925 0\"",
            )],
            modes(),
            refused(&[
                "truck.urdf:448: link 'plate_drive_1_left'",
                "y = -0.925 m",
                "a left plate stands at y > 0",
            ]),
        ),
        case(
            c,
            "an axle with one wheel station",
            vec![
                replace_nth(
                    TRACTOR,
                    "parent = \"plate_drive_2_right\"",
                    "parent = \"plate_drive_2_left\"",
                    0,
                ),
                replace_nth(
                    TRACTOR,
                    "parent = \"plate_drive_2_right\"",
                    "parent = \"plate_drive_2_left\"",
                    0,
                ),
            ],
            modes(),
            refused(&[
                "truck.urdf:495: link 'plate_drive_2_right'",
                "the drive_2 axle has one wheel station",
            ]),
        ),
        case(
            c,
            "a tyre on another axle's plate",
            vec![replace(
                TRACTOR,
                "parent = \"plate_drive_2_right\"",
                "parent = \"plate_drive_1_right\"",
            )],
            modes(),
            refused(&[
                "truck.toml:174: element 'tyre_drive_2_right_outer'",
                "stands on plate_drive_1_right but carries drive_2_axle",
            ]),
        ),
        case(
            c,
            "a plate link missing",
            vec![
                replace(
                    TRACTOR_URDF,
                    "name=\"plate_drive_2_left\"",
                    "name=\"plate_drive_2_lft\"",
                ),
                replace(
                    TRACTOR_URDF,
                    "link=\"plate_drive_2_left\"",
                    "link=\"plate_drive_2_lft\"",
                ),
            ],
            modes(),
            refused(&["truck.urdf: link 'plate_drive_2_left' is missing"]),
        ),
        case(
            c,
            "an axle's suspension group missing",
            vec![
                replace_nth(
                    TRACTOR,
                    "group = \"suspension_drive_2\"",
                    "group = \"susp_drive_2\"",
                    0,
                ),
                replace_nth(
                    TRACTOR,
                    "group = \"suspension_drive_2\"",
                    "group = \"susp_drive_2\"",
                    0,
                ),
            ],
            modes(),
            refused(&["truck.toml", "group 'suspension_drive_2'", "drive_2 axle"]),
        ),
        case(
            c,
            "the FMU export of a truck with its axles out of order",
            with_axles("\"front\", \"drive_2\", \"drive_1\""),
            &["fmu", "--truck", TRACTOR, "--out", "out/tractor.fmu"],
            refused(&["truck.urdf:195", "list the axles front first"]),
        ),
    ]
}

/// A two-channel RPC III drive file of a four-poster's plates.
fn four_channel_drive() -> Vec<u8> {
    Rpc3 {
        delta_t_s: 0.002,
        time_type: TimeType::Drive,
        channels: ["front_left", "front_right", "rear_left", "rear_right"]
            .iter()
            .map(|p| Channel {
                name: p.to_string(),
                unit: "m".into(),
                values: (0..500).map(|i| 0.001 * (i as f64 * 0.05).sin()).collect(),
            })
            .collect(),
    }
    .to_bytes(DataType::FloatingPoint)
    .unwrap()
}

/// A scene of replay from `file` for `truck`.
fn replay_scene(truck: &str, file: &str) -> String {
    format!(
        "truck = \"{truck}\"\nduration_s = 1.0\ntime_step_s = 0.002\noutput_rate_hz = 500.0\n\n[[excitation]]\ntype = \"replay\"\nfile = \"{file}\"\n"
    )
}

/// A CSV of `columns` (comma-separated) beside `t`, 1 s at 100 Hz of a 1-mm sine.
fn csv_of(columns: &str) -> String {
    let n = columns.split(',').count();
    let mut s = format!("t,{columns}\n");
    for i in 0..100 {
        let v = 0.001 * (i as f64 * 0.3).sin();
        s += &format!("{}{}\n", i as f64 * 0.01, format!(",{v}").repeat(n));
    }
    s
}

/// The trucks as a scene in `scenes/` names them.
const TRACTOR_FROM_SCENES: &str = "../models/tractor-6x4/truck.toml";
const THESIS_FROM_SCENES: &str = "../models/truck.toml";

/// A replay of a CSV of `columns` (beside `t`) on `truck`, run through `model`, refused
/// with `needles`.
fn replay_csv_case(
    name: &str,
    file: &str,
    columns: &str,
    truck: &str,
    model: &str,
    needles: &[&str],
) -> Case {
    case(
        "plates",
        name,
        vec![
            write(&format!("scenes/{file}"), &csv_of(columns)),
            write("scenes/replay.toml", &replay_scene(truck, file)),
        ],
        &["run", "scenes/replay.toml", "--model", model],
        refused(needles),
    )
}

/// Consumers of plates given a plate the truck lacks or a file for another rig.
fn consumer_cases() -> Vec<Case> {
    let c = "plates";
    let tandem_right = "plates = [\"front_left\", \"drive_1_right\", \"drive_2_right\"]";
    let run_twist = &["run", TWIST, "--model", "linear"][..];
    vec![
        case(
            c,
            "a scene naming a plate of no axle",
            vec![replace(
                TWIST,
                tandem_right,
                "plates = [\"front_left\", \"drive_3_right\"]",
            )],
            run_twist,
            refused(&[
                "twist.toml: excitation 1 (sine): plates",
                "'drive_3_right' is not a plate of this truck",
                SIX_PLATES,
            ]),
        ),
        case(
            c,
            "a two-axle plate name on the tractor",
            vec![replace(
                TWIST,
                tandem_right,
                "plates = [\"front_left\", \"rear_right\"]",
            )],
            run_twist,
            refused(&["excitation 1 (sine): plates", "'rear_right'", SIX_PLATES]),
        ),
        case(
            c,
            "a tractor plate name on the thesis truck",
            vec![replace(
                "scenes/twist.toml",
                "\"rear_right\"",
                "\"drive_1_right\"",
            )],
            &["run", "scenes/twist.toml", "--model", "linear"],
            refused(&["twist.toml: excitation", "'drive_1_right'", FOUR_PLATES]),
        ),
        replay_csv_case(
            "a four-column replay CSV on the six-post rig",
            "four.csv",
            &FOUR_PLATES.replace(' ', ""),
            TRACTOR_FROM_SCENES,
            "multibody",
            &["four.csv:1", "no column 'drive_1_left'", SIX_PLATES],
        ),
        replay_csv_case(
            "a six-column replay CSV on the four-post rig",
            "six.csv",
            &SIX_PLATES.replace(' ', ""),
            THESIS_FROM_SCENES,
            "linear",
            &["six.csv:1", "no column 'rear_left'", FOUR_PLATES],
        ),
        replay_csv_case(
            "a four-post replay CSV with the tandem's columns too",
            "more.csv",
            &format!("{FOUR_PLATES},drive_1_left").replace(' ', ""),
            THESIS_FROM_SCENES,
            "linear",
            &[
                "more.csv:1",
                "column 'drive_1_left' is not a plate of this truck",
                FOUR_PLATES,
            ],
        ),
        case(
            c,
            "a four-channel RPC III drive on the six-post rig",
            vec![
                Edit::Write {
                    file: "scenes/four.drv".into(),
                    bytes: four_channel_drive(),
                },
                write(
                    "scenes/replay.toml",
                    &replay_scene(TRACTOR_FROM_SCENES, "four.drv"),
                ),
            ],
            &["run", "scenes/replay.toml", "--model", "multibody"],
            refused(&[
                "four.drv",
                "no channel is described 'drive_1_left'",
                "'rear_left'",
            ]),
        ),
        case(
            c,
            "an RPC III channel map naming a plate the truck lacks",
            vec![
                Edit::Write {
                    file: "scenes/four.drv".into(),
                    bytes: four_channel_drive(),
                },
                write(
                    "scenes/replay.toml",
                    &(replay_scene(TRACTOR_FROM_SCENES, "four.drv")
                        + "channels = { rear_left = 3 }\n"),
                ),
            ],
            &["run", "scenes/replay.toml", "--model", "multibody"],
            refused(&[
                "replay.toml: excitation 1 (replay): channels",
                "'rear_left' is not a plate of this truck",
            ]),
        ),
        case(
            c,
            "frf --input an axle the truck lacks",
            vec![],
            &["frf", "--truck", TRACTOR, "--input", "drive_3"],
            refused(&["--input 'drive_3'", "its axles (front, drive_1, drive_2)"]),
        ),
        case(
            c,
            "frf --input the rear axle of a tractor without one",
            vec![],
            &["frf", "--truck", TRACTOR, "--input", "rear"],
            refused(&["--input 'rear'", "its axles (front, drive_1, drive_2)"]),
        ),
        case(
            c,
            "frf --input a plate the 3D tractor lacks",
            vec![],
            &[
                "frf",
                "--truck",
                TRACTOR,
                "--model",
                "multibody",
                "--input",
                "drive_3_left",
            ],
            refused(&["--input 'drive_3_left'", SIX_PLATES]),
        ),
        case(
            c,
            "an iteration target of the rear axle on the tractor",
            vec![write(
                "scenes/target.csv",
                &csv_of("multibody.rear_axle.acceleration_m_s2"),
            )],
            &[
                "iterate",
                "scenes/tractor-6x4/iso8608-class-b-60kmh.toml",
                "--target",
                "scenes/target.csv",
            ],
            refused(&[
                "no channel 'rear_axle.acceleration_m_s2'",
                "drive_1_axle.acceleration_m_s2, drive_2_axle.acceleration_m_s2",
            ]),
        ),
        case(
            c,
            "a response channel of the rear axle on the tractor",
            vec![],
            &[
                "run",
                "scenes/tractor-6x4/bump-10kmh.toml",
                "--model",
                "multibody",
                "--response-out",
                "out/r.rsp",
                "--response-channels",
                "multibody.rear_axle.acceleration_m_s2",
            ],
            refused(&["--response-channels", "'rear_axle.acceleration_m_s2'"]),
        ),
    ]
}

fn all_cases() -> Vec<Case> {
    let mut all = description_cases();
    all.extend(consumer_cases());
    all
}

#[test]
fn the_classes_have_their_cases() {
    let all = all_cases();
    for (class, least) in [("description", 14), ("plates", 13)] {
        let n = all.iter().filter(|c| c.category == class).count();
        assert!(n >= least, "{class}: {n} cases");
    }
}

#[test]
fn descriptions_that_do_not_make_a_rig() {
    check("description", all_cases());
}

#[test]
fn plates_the_truck_lacks() {
    check("plates", all_cases());
}
