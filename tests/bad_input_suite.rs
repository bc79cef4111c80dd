//! The bad-input suite: mutations of the shipped files (URDF, truck and scene TOML),
//! measured and replay CSV files, and command-line misuse. Every case runs the binary in a
//! folder of its own with copies of `models/` and `scenes/`, and asserts
//! - refused input: exit code 2, a message that names the file and the place (line,
//!   key, element or option), and no file of the folder added, changed or removed;
//! - implausible input: exit code 0, the warning on standard error (and in the JSON's
//!   `warnings[]` where the command has JSON);
//! - and for every case: no crash (no exit code but 0 and 2, no signal) and no temporary
//!   file left.
//!
//! Run with `--nocapture` to see the counts per category.

mod common;
#[path = "common/suite.rs"]
mod suite;

use std::collections::BTreeMap;

use suite::*;

const URDF: &str = "models/truck.urdf";
const TRUCK: &str = "models/truck.toml";
const SCENE: &str = "scenes/bump-10kmh.toml";

/// The command that reads the truck description and writes a file: the FRF.
const FRF: &[&str] = &["frf", "--csv", "out/case.csv"];
/// The command that runs a scene and writes every output.
fn run_scene(scene: &str) -> Vec<&str> {
    vec![
        "run",
        scene,
        "--csv",
        "out/case.csv",
        "--rrd",
        "out/case.rrd",
    ]
}

fn urdf_cases() -> Vec<Case> {
    let c = "urdf";
    let text = shipped(URDF);
    let mut out = Vec::new();
    let links = [
        ("chassis", "2088"),
        ("front_axle", "450"),
        ("rear_axle", "450"),
        ("cabin", "1000"),
        ("driver_seat", "100"),
        ("codriver_seat", "100"),
        ("plate_front_left", "150"),
        ("plate_front_right", "150"),
        ("plate_rear_left", "150"),
        ("plate_rear_right", "150"),
    ];
    for (i, (link, mass)) in links.iter().enumerate() {
        // The nth `<mass value="M"/>` with this value that belongs to this link.
        let from = format!("<mass value=\"{mass}\"/>");
        let nth = links[..i].iter().filter(|(_, m)| m == mass).count();
        for bad in ["-1", "abc", "1e400", "NaN", "1 2", ""] {
            out.push(case(
                c,
                format!("{link} mass '{bad}'"),
                vec![replace_nth(
                    URDF,
                    &from,
                    &format!("<mass value=\"{bad}\"/>"),
                    nth,
                )],
                FRF,
                refused(&["truck.urdf:", &format!("'{link}'")]),
            ));
        }
        out.push(case(
            c,
            format!("{link} mass attribute misspelt"),
            vec![replace_nth(
                URDF,
                &from,
                &format!("<mass valeu=\"{mass}\"/>"),
                nth,
            )],
            FRF,
            refused(&["truck.urdf:", "valeu", "did you mean 'value'"]),
        ));
    }
    // A dynamic link's zero mass.
    for (link, mass) in &links[..6] {
        let nth = links
            .iter()
            .take_while(|(l, _)| l != link)
            .filter(|(_, m)| m == mass)
            .count();
        out.push(case(
            c,
            format!("{link} mass 0"),
            vec![replace_nth(
                URDF,
                &format!("<mass value=\"{mass}\"/>"),
                "<mass value=\"0\"/>",
                nth,
            )],
            FRF,
            refused(&["truck.urdf:", &format!("link '{link}'"), "mass 0 kg"]),
        ));
    }
    // Inertia junk, each link.
    for nth in 0..10 {
        out.push(case(
            c,
            format!("inertia {nth} ixx junk"),
            vec![replace_nth(URDF, "ixx=\"", "ixx=\"x", nth)],
            FRF,
            refused(&["truck.urdf:", "<inertia>", "not a number"]),
        ));
    }
    let joints = [
        "chassis_free",
        "front_axle_guide",
        "rear_axle_guide",
        "cabin_free",
        "driver_seat_slide",
        "codriver_seat_slide",
        "plate_front_left_actuator",
        "plate_front_right_actuator",
        "plate_rear_left_actuator",
        "plate_rear_right_actuator",
    ];
    for (nth, j) in joints.iter().enumerate() {
        let head = format!("<joint name=\"{j}\" type=\"");
        let ty = text[text.find(&head).unwrap() + head.len()..]
            .split('"')
            .next()
            .unwrap()
            .to_string();
        out.push(case(
            c,
            format!("joint {j} type bogus"),
            vec![replace(
                URDF,
                &format!("{head}{ty}\""),
                &format!("{head}hinge\""),
            )],
            FRF,
            refused(&["truck.urdf:", &format!("joint '{j}'"), "hinge", "prismatic"]),
        ));
        out.push(case(
            c,
            format!("joint {j} parent unknown"),
            vec![replace_nth(
                URDF,
                "<parent link=\"",
                "<parent link=\"no_",
                nth,
            )],
            FRF,
            refused(&["truck.urdf:", &format!("joint '{j}'"), "is not declared"]),
        ));
        out.push(case(
            c,
            format!("joint {j} child unknown"),
            vec![replace_nth(
                URDF,
                "<child link=\"",
                "<child link=\"no_",
                nth,
            )],
            FRF,
            refused(&["truck.urdf:", &format!("joint '{j}'")]),
        ));
        out.push(case(
            c,
            format!("joint {j} without parent"),
            vec![replace_nth(
                URDF,
                "<parent link=\"",
                "<parennt link=\"",
                nth,
            )],
            FRF,
            refused(&["truck.urdf:", "<parennt>", "did you mean <parent>"]),
        ));
    }
    for nth in 0..15 {
        out.push(case(
            c,
            format!("origin {nth} misspelt"),
            vec![replace_nth(URDF, "<origin ", "<orgin ", nth)],
            FRF,
            refused(&["truck.urdf:", "<orgin>", "did you mean <origin>"]),
        ));
        out.push(case(
            c,
            format!("origin {nth} junk in xyz"),
            vec![replace_nth(URDF, "<origin xyz=\"", "<origin xyz=\"x ", nth)],
            FRF,
            refused(&["truck.urdf:", "<origin>", "xyz"]),
        ));
    }
    for nth in [0, 2, 5] {
        out.push(case(
            c,
            format!("axis {nth} with two numbers"),
            vec![replace_nth(
                URDF,
                "<axis xyz=\"0 0 1\"/>",
                "<axis xyz=\"0 1\"/>",
                nth,
            )],
            FRF,
            refused(&["truck.urdf:", "<axis>", "needs 3 numbers"]),
        ));
    }
    let cabin_link = {
        let a = text.find("  <link name=\"cabin\">").unwrap();
        let b = a + text[a..].find("</link>").unwrap() + "</link>".len();
        text[a..b].to_string()
    };
    out.push(case(
        c,
        "a link declared twice",
        vec![replace(
            URDF,
            "</robot>",
            &format!("{cabin_link}\n</robot>"),
        )],
        FRF,
        refused(&["truck.urdf:", "a second link named 'cabin'"]),
    ));
    out.push(case(
        c,
        "a joint declared twice",
        vec![replace(
            URDF,
            "<joint name=\"codriver_seat_slide\"",
            "<joint name=\"driver_seat_slide\"",
        )],
        FRF,
        refused(&["truck.urdf:", "a second joint named 'driver_seat_slide'"]),
    ));
    out.push(case(
        c,
        "a loop of joints",
        vec![replace(
            URDF,
            "<child link=\"cabin\"/>",
            "<child link=\"world\"/>",
        )],
        FRF,
        refused(&["truck.urdf:", "loop"]),
    ));
    let cabin_joint = {
        let a = text.find("  <joint name=\"cabin_free\"").unwrap();
        let b = a + text[a..].find("</joint>").unwrap() + "</joint>".len();
        text[a..b].to_string()
    };
    out.push(case(
        c,
        "two roots",
        vec![replace(URDF, &cabin_joint, "")],
        FRF,
        refused(&["truck.urdf:", "2 root links (world, cabin)"]),
    ));
    out.push(case(
        c,
        "wrong root element",
        vec![
            replace(URDF, "<robot name=", "<robbot name="),
            replace(URDF, "</robot>", "</robbot>"),
        ],
        FRF,
        refused(&["truck.urdf:", "robbot", "must be <robot>"]),
    ));
    for fraction in [0.02, 0.25, 0.5, 0.75, 0.99] {
        out.push(case(
            c,
            format!("cut short at {fraction}"),
            vec![Edit::Truncate {
                file: URDF,
                fraction,
            }],
            FRF,
            refused(&["truck.urdf:"]),
        ));
    }
    for (k, at) in [
        "<robot",
        "<link name=\"cabin\"",
        "<joint name=\"cabin_free\"",
        "</robot>",
    ]
    .iter()
    .enumerate()
    {
        let mut bytes = text.as_bytes().to_vec();
        let i = text.find(at).unwrap();
        bytes.insert(i, 0xff);
        out.push(case(
            c,
            format!("invalid UTF-8 {k}"),
            vec![Edit::Write {
                file: URDF.to_string(),
                bytes,
            }],
            FRF,
            refused(&["truck.urdf:", "not UTF-8"]),
        ));
    }
    out.push(case(
        c,
        "empty file",
        vec![write(URDF, "")],
        FRF,
        refused(&["truck.urdf:"]),
    ));
    let deep = format!(
        "<robot name=\"deep\">{}{}</robot>",
        "<link>".repeat(100_000),
        "</link>".repeat(100_000)
    );
    out.push(case(
        c,
        "100 000 nested elements",
        vec![write(URDF, &deep)],
        FRF,
        refused(&["truck.urdf:", "<link>"]),
    ));
    out.push(case(
        c,
        "an entity (DTD)",
        vec![replace(
            URDF,
            "<robot name=",
            "<!DOCTYPE robot [<!ENTITY x \"xx\">]>\n<robot name=",
        )],
        FRF,
        refused(&["truck.urdf:"]),
    ));
    out.push(case(
        c,
        "text inside an element",
        vec![replace(URDF, "<inertial>", "<inertial>heavy")],
        FRF,
        refused(&["truck.urdf:", "unexpected text 'heavy'"]),
    ));
    out.push(case(
        c,
        "a missing mesh",
        vec![replace(
            URDF,
            "<geometry><box size=\"7.6 0.09 0.30\"/></geometry>",
            "<geometry><mesh filename=\"rail.stl\"/></geometry>",
        )],
        FRF,
        refused(&[
            "truck.urdf:",
            "link 'chassis'",
            "mesh file 'rail.stl' does not exist",
        ]),
    ));
    out.push(case(
        c,
        "a geometry with two shapes",
        vec![replace(
            URDF,
            "<geometry><box size=\"7.6 0.09 0.30\"/></geometry>",
            "<geometry><box size=\"7.6 0.09 0.30\"/><sphere radius=\"1\"/></geometry>",
        )],
        FRF,
        refused(&["truck.urdf:", "<geometry>", "exactly one shape"]),
    ));
    out.push(case(
        c,
        "a required link missing",
        vec![replace(
            URDF,
            "name=\"codriver_seat\"",
            "name=\"passenger_seat\"",
        )],
        FRF,
        refused(&["truck.urdf", "codriver_seat"]),
    ));
    out.push(case(
        c,
        "the URDF file missing",
        vec![replace(
            TRUCK,
            "urdf = \"truck.urdf\"",
            "urdf = \"truck2.urdf\"",
        )],
        FRF,
        refused(&["truck2.urdf", "No such file"]),
    ));
    out.push(case(
        c,
        "an unused URDF element",
        vec![replace(
            URDF,
            "</robot>",
            "<gazebo reference=\"cabin\"/>\n</robot>",
        )],
        &["frf", "--json"],
        warned(&["truck.urdf:", "<gazebo>", "ignored"]),
    ));
    out
}

fn truck_cases() -> Vec<Case> {
    let c = "truck-toml";
    let text = shipped(TRUCK);
    let mut out = Vec::new();
    // Every element, by its `name = "..."` line.
    let names: Vec<String> = text
        .lines()
        .filter_map(|l| l.strip_prefix("name = \""))
        .map(|l| l.trim_end_matches('"').to_string())
        .collect();
    assert_eq!(names.len(), 17, "{names:?}");
    for name in &names {
        let head = format!("name = \"{name}\"\n");
        let start = text.find(&head).unwrap();
        let block_end = text[start + head.len()..]
            .find("[[")
            .map_or(text.len(), |i| start + head.len() + i);
        let block = &text[start..block_end];
        let first_value = |key: &str| -> Option<String> {
            block
                .lines()
                .find(|l| l.starts_with(&format!("{key} = ")))
                .map(|l| l.to_string())
        };
        let key = if first_value("k").is_some() {
            "k"
        } else if first_value("k_roll").is_some() {
            "k_roll"
        } else {
            "k_longitudinal"
        };
        let line = first_value(key).unwrap();
        let with = |to: &str| -> Edit {
            let new_block = block.replacen(&line, to, 1);
            replace(TRUCK, block, &new_block)
        };
        let element = format!("element '{name}'");
        if key != "k_longitudinal" {
            out.push(case(
                c,
                format!("{name}: its {key} line deleted"),
                vec![with("")],
                FRF,
                refused(&["truck.toml:", &element, &format!("needs '{key}'")]),
            ));
        }
        out.push(case(
            c,
            format!("{name}: {key} negative"),
            vec![with(&format!("{key} = -1.0"))],
            FRF,
            refused(&["truck.toml:", &element, "must not be negative"]),
        ));
        out.push(case(
            c,
            format!("{name}: {key} not a number"),
            vec![with(&format!("{key} = \"stiff\""))],
            FRF,
            refused(&["truck.toml:", &element, "must be a number"]),
        ));
        out.push(case(
            c,
            format!("{name}: {key} NaN"),
            vec![with(&format!("{key} = nan"))],
            FRF,
            refused(&["truck.toml", &element, "not finite"]),
        ));
        out.push(case(
            c,
            format!("{name}: unknown key"),
            vec![with(&format!("{line}\nstiffness = 1.0"))],
            FRF,
            refused(&["truck.toml:", &element, "unknown key 'stiffness'"]),
        ));
        let parent = block
            .lines()
            .find(|l| l.starts_with("parent = "))
            .unwrap()
            .to_string();
        out.push(case(
            c,
            format!("{name}: parent link unknown"),
            vec![replace(
                TRUCK,
                block,
                &block.replacen(&parent, "parent = \"no_such_link\"", 1),
            )],
            FRF,
            refused(&["truck.toml", &element, "no_such_link"]),
        ));
        out.push(case(
            c,
            format!("{name}: role unknown"),
            vec![{
                let r = block
                    .lines()
                    .find(|l| l.starts_with("role = "))
                    .unwrap()
                    .to_string();
                replace(TRUCK, block, &block.replacen(&r, "role = \"strut\"", 1))
            }],
            FRF,
            refused(&["truck.toml:", &element, "unknown role 'strut'"]),
        ));
    }
    out.push(case(
        c,
        "an element declared twice",
        vec![replace(
            TRUCK,
            "name = \"tyre_front_right\"",
            "name = \"tyre_front_left\"",
        )],
        FRF,
        refused(&["truck.toml", "element 'tyre_front_left'", "declared twice"]),
    ));
    for (g, needle) in [
        ("0.0", "must be a positive"),
        ("-9.81", "must be a positive"),
        ("nan", "must be a positive"),
        ("\"g\"", "line"),
    ] {
        out.push(case(
            c,
            format!("gravity {g}"),
            vec![replace(
                TRUCK,
                "gravity_m_s2 = 9.81",
                &format!("gravity_m_s2 = {g}"),
            )],
            FRF,
            refused(&["truck.toml", needle]),
        ));
    }
    out.push(case(
        c,
        "gravity of the moon",
        vec![replace(TRUCK, "gravity_m_s2 = 9.81", "gravity_m_s2 = 1.62")],
        &["frf", "--json"],
        warned(&["truck.toml", "gravity_m_s2 = 1.62", "not the Earth's"]),
    ));
    out.push(case(
        c,
        "broken TOML",
        vec![replace(TRUCK, "[[element]]", "[[element]")],
        FRF,
        refused(&["truck.toml", "line"]),
    ));
    out.push(case(
        c,
        "presets file missing",
        vec![replace(
            TRUCK,
            "presets = \"presets.toml\"",
            "presets = \"presets2.toml\"",
        )],
        FRF,
        refused(&["presets2.toml"]),
    ));
    out.push(case(
        c,
        "a preset declared twice",
        vec![replace(
            "models/presets.toml",
            "name = \"matlab-listing\"",
            "name = \"table-4.2\"",
        )],
        FRF,
        refused(&["presets.toml", "preset 'table-4.2' is declared twice"]),
    ));
    out.push(case(
        c,
        "a scenario declared twice",
        vec![replace(
            "models/scenarios.toml",
            "number = 2\n",
            "number = 1\n",
        )],
        FRF,
        refused(&["scenarios.toml", "scenario 1 is declared twice", "line"]),
    ));
    out.push(case(
        c,
        "a scenario rate negative",
        vec![replace(
            "models/scenarios.toml",
            "k5 = 90000.0",
            "k5 = -90000.0",
        )],
        FRF,
        refused(&["scenarios.toml", "scenario 2", "k5"]),
    ));
    out.push(case(
        c,
        "a constraint on an unknown link",
        vec![replace(
            TRUCK,
            "link = \"front_axle\"",
            "link = \"front_axel\"",
        )],
        FRF,
        refused(&["truck.toml", "front_axel"]),
    ));
    out.push(case(
        c,
        "a constraint with an unknown DOF",
        vec![replace(
            TRUCK,
            "free = [\"x\", \"z\", \"roll\"]",
            "free = [\"x\", \"heave\"]",
        )],
        FRF,
        refused(&["truck.toml", "line", "heave"]),
    ));
    out.push(case(
        c,
        "a tyre between chassis and axle",
        vec![replace(
            TRUCK,
            "parent = \"plate_front_left\"",
            "parent = \"chassis\"",
        )],
        FRF,
        refused(&["truck.toml", "element 'tyre_front_left'", "shaker plate"]),
    ));
    out.push(case(
        c,
        "a tyre group without rate",
        vec![
            replace_nth(TRUCK, "k = 900000.0", "k = 0.0", 0),
            replace_nth(TRUCK, "k = 900000.0", "k = 0.0", 0),
        ],
        FRF,
        refused(&["truck.toml", "group 'tyre_front'", "k = 0"]),
    ));
    out.push(case(
        c,
        "a stop without its travel",
        vec![replace_nth(TRUCK, "travel_m = 0.04\n", "", 0)],
        FRF,
        refused(&["truck.toml", "element 'cabin_mount_front_left'", "travel_m"]),
    ));
    out
}

fn scene_cases() -> Vec<Case> {
    let c = "scene-toml";
    let mut out = Vec::new();
    let run = run_scene(SCENE);
    let s = |from: &str, to: &str| vec![replace(SCENE, from, to)];
    let cases: Vec<(&str, Vec<Edit>, Vec<&str>)> = vec![
        (
            "duration -1",
            s("duration_s = 10.0", "duration_s = -1.0"),
            vec!["duration_s", "positive"],
        ),
        (
            "duration 0",
            s("duration_s = 10.0", "duration_s = 0.0"),
            vec!["duration_s"],
        ),
        (
            "duration nan",
            s("duration_s = 10.0", "duration_s = nan"),
            vec!["duration_s"],
        ),
        (
            "duration 1e12",
            s("duration_s = 10.0", "duration_s = 1e12"),
            vec!["duration_s", "longer than a run may be"],
        ),
        (
            "duration text",
            s("duration_s = 10.0", "duration_s = \"long\""),
            vec!["line"],
        ),
        (
            "duration missing",
            s("duration_s = 10.0\n", ""),
            vec!["duration_s"],
        ),
        (
            "step 0",
            s("time_step_s = 0.002", "time_step_s = 0.0"),
            vec!["time_step_s"],
        ),
        (
            "step 1e-9",
            s("time_step_s = 0.002", "time_step_s = 1e-9"),
            vec!["time_step_s"],
        ),
        (
            "too many steps",
            vec![
                replace(SCENE, "time_step_s = 0.002", "time_step_s = 0.000002"),
                replace(SCENE, "duration_s = 10.0", "duration_s = 3000.0"),
                replace(SCENE, "output_rate_hz = 500.0", "output_rate_hz = 100.0"),
            ],
            vec!["time_step_s", "physics steps"],
        ),
        (
            "rate 1e9",
            s("output_rate_hz = 500.0", "output_rate_hz = 1e9"),
            vec!["output_rate_hz"],
        ),
        (
            "rate not a multiple",
            s("output_rate_hz = 500.0", "output_rate_hz = 333.0"),
            vec!["output_rate_hz", "whole number"],
        ),
        (
            "rate too coarse",
            vec![
                replace(SCENE, "output_rate_hz = 500.0", "output_rate_hz = 20.0"),
                replace(SCENE, "time_step_s = 0.002", "time_step_s = 0.05"),
            ],
            vec!["output_rate_hz", "does not resolve the bump"],
        ),
        (
            "unknown key",
            s("duration_s = 10.0", "duration_s = 10.0\nduraton = 3"),
            vec!["duraton"],
        ),
        (
            "unknown type",
            s("type = \"bump\"", "type = \"speed_hump\""),
            vec!["speed_hump", "iso8608"],
        ),
        (
            "height nan",
            s("height_m = 0.1", "height_m = nan"),
            vec!["excitation 1", "height_m", "finite"],
        ),
        (
            "length 0",
            s("length_m = 0.5", "length_m = 0.0"),
            vec!["excitation 1", "length_m", "positive"],
        ),
        (
            "speed 0",
            s("speed_kmh = 10.0", "speed_kmh = 0.0"),
            vec!["excitation 1", "speed_kmh"],
        ),
        (
            "speed -5",
            s("speed_kmh = 10.0", "speed_kmh = -5.0"),
            vec!["excitation 1", "speed_kmh"],
        ),
        (
            "start after the end",
            s("start_s = 0.5", "start_s = 100.0"),
            vec!["excitation 1", "start_s", "has ended"],
        ),
        (
            "start negative",
            s("start_s = 0.5", "start_s = -1.0"),
            vec!["excitation 1", "start_s"],
        ),
        (
            "plates empty",
            s("start_s = 0.5", "start_s = 0.5\nplates = []"),
            vec!["excitation 1", "plates"],
        ),
        (
            "plates unknown",
            s("start_s = 0.5", "start_s = 0.5\nplates = [\"middle\"]"),
            vec!["middle"],
        ),
        (
            "models unknown",
            s(
                "models = [\"linear\", \"multibody\"]",
                "models = [\"flexible\"]",
            ),
            vec!["flexible"],
        ),
        (
            "models empty",
            s("models = [\"linear\", \"multibody\"]", "models = []"),
            vec!["models"],
        ),
        (
            "no excitation",
            vec![replace(
                SCENE,
                "[[excitation]]\ntype = \"bump\"\nheight_m = 0.1\nlength_m = 0.5\nspeed_kmh = 10.0\nstart_s = 0.5\n",
                "excitation = []\n",
            )],
            vec!["excitation"],
        ),
        (
            "set unknown field",
            s("# \"cabin_mount_front.k\" = 25000.0", "\"seat.q\" = 1.0"),
            vec!["[set]", "no field 'q'"],
        ),
        (
            "set unknown element",
            s("# \"cabin_mount_front.k\" = 25000.0", "\"seta.k\" = 1.0"),
            vec!["[set]", "seta"],
        ),
        (
            "set text value",
            s(
                "# \"cabin_mount_front.k\" = 25000.0",
                "\"seat.k\" = \"soft\"",
            ),
            vec!["[set]", "seat.k", "number"],
        ),
        (
            "set negative",
            s("# \"cabin_mount_front.k\" = 25000.0", "\"seat.c\" = -5.0"),
            vec!["[set]", "seat.c", "must not be negative"],
        ),
        (
            "set unused field",
            s(
                "# \"cabin_mount_front.k\" = 25000.0",
                "\"cabin_anti_roll_bar.k\" = 5.0",
            ),
            vec!["[set]", "does not use k"],
        ),
        (
            "preset unknown",
            s("preset = \"table-4.2\"", "preset = \"table-9\""),
            vec!["unknown preset 'table-9'", "presets.toml"],
        ),
        (
            "scenario 13",
            s("scenario = 1", "scenario = 13"),
            vec!["unknown design scenario 13", "scenarios.toml"],
        ),
        (
            "scenario -1",
            s("scenario = 1", "scenario = -1"),
            vec!["line"],
        ),
        (
            "truck missing",
            s(
                "scenario = 1",
                "scenario = 1\ntruck = \"../models/lorry.toml\"",
            ),
            vec!["lorry.toml"],
        ),
        (
            "outputs json is the URDF",
            s(
                "# csv = \"out/bump-10kmh.csv\"",
                "json = \"models/truck.urdf\"",
            ),
            vec!["the URDF that this run reads"],
        ),
        (
            "outputs unknown key",
            s("# csv = \"out/bump-10kmh.csv\"", "png = \"x.png\""),
            vec!["png"],
        ),
        (
            "animation faster than the output",
            s(
                "# csv = \"out/bump-10kmh.csv\"",
                "animation_rate_hz = 1000.0",
            ),
            vec!["animation_rate_hz"],
        ),
        (
            "unknown effect",
            s("[outputs]", "[multibody]\nroll = false\n\n[outputs]"),
            vec!["roll"],
        ),
        (
            "stop too stiff",
            s(
                "# \"cabin_mount_front.k\" = 25000.0",
                "\"cabin_mount_front.stop_k\" = 1e10",
            ),
            vec!["cabin_mount_front_left", "stop"],
        ),
        ("broken TOML", s("[outputs]", "[outputs"), vec!["line"]),
        (
            "invalid UTF-8",
            vec![Edit::Write {
                file: SCENE.into(),
                bytes: b"description = \"\xff\"\n".to_vec(),
            }],
            vec!["not UTF-8", ":1:"],
        ),
    ];
    for (name, edits, needles) in cases {
        let mut n = vec!["bump-10kmh.toml"];
        if !needles
            .iter()
            .any(|x| x.contains(".toml") || x.contains("URDF"))
        {
            n.extend(needles.iter().copied());
        } else {
            n = needles.clone();
        }
        out.push(case(c, name, edits, &run, refused(&n)));
    }
    out.push(case(
        c,
        "outputs csv is the scene",
        s(
            "# csv = \"out/bump-10kmh.csv\"",
            "csv = \"scenes/bump-10kmh.toml\"",
        ),
        &["run", SCENE, "--rrd", "out/case.rrd"],
        refused(&["[outputs] csv", "the scene file that this run reads"]),
    ));
    // Each shipped scene: a negative duration, an unknown key, a source after the end.
    for scene in [
        "bump-small-symmetric.toml",
        "iso8608-class-c-60kmh.toml",
        "pothole-front-left.toml",
        "pothole.toml",
        "sine-sweep-symmetric.toml",
        "twist.toml",
    ] {
        let path: &'static str = Box::leak(format!("scenes/{scene}").into_boxed_str());
        let text = shipped(path);
        let duration = text
            .lines()
            .find(|l| l.starts_with("duration_s = "))
            .unwrap()
            .to_string();
        let run = run_scene(path);
        out.push(case(
            c,
            format!("{scene}: duration -3"),
            vec![replace(path, &duration, "duration_s = -3.0")],
            &run,
            refused(&[scene, "duration_s"]),
        ));
        out.push(case(
            c,
            format!("{scene}: unknown key"),
            vec![replace(path, &duration, &format!("{duration}\nspeed = 3"))],
            &run,
            refused(&[scene, "speed"]),
        ));
        let late = match text.lines().find(|l| l.starts_with("start_s = ")) {
            Some(l) => replace(path, l, "start_s = 5000.0"),
            None => replace(
                path,
                "[[excitation]]\n",
                "[[excitation]]\nstart_s = 5000.0\n",
            ),
        };
        out.push(case(
            c,
            format!("{scene}: a source after the end"),
            vec![late],
            &run,
            refused(&[scene, "excitation 1", "has ended"]),
        ));
    }
    out.push(case(
        c,
        "a soft seat",
        vec![replace(
            SCENE,
            "# \"cabin_mount_front.k\" = 25000.0",
            "\"seat.k\" = 3000.0",
        )],
        &[
            "run",
            SCENE,
            "--model",
            "linear",
            "--json",
            "--rrd",
            "out/x.rrd",
        ],
        warned(&["element group 'seat' sags"]),
    ));
    out.push(case(
        c,
        "a bump at 200 km/h",
        vec![
            replace(SCENE, "speed_kmh = 10.0", "speed_kmh = 200.0"),
            replace(SCENE, "output_rate_hz = 500.0", "output_rate_hz = 2000.0"),
            replace(SCENE, "time_step_s = 0.002", "time_step_s = 0.0005"),
        ],
        &[
            "run",
            SCENE,
            "--model",
            "linear",
            "--json",
            "--rrd",
            "out/x.rrd",
        ],
        warned(&["speed_kmh = 200", "faster than a heavy truck"]),
    ));
    out.push(case(
        c,
        "a bump 1 m high",
        vec![replace(SCENE, "height_m = 0.1", "height_m = 1.0")],
        &[
            "run",
            SCENE,
            "--model",
            "linear",
            "--json",
            "--rrd",
            "out/x.rrd",
        ],
        warned(&["plate front_left by 1.000 m", "stroke"]),
    ));
    out.push(case(
        c,
        "a 3 s run",
        vec![replace(SCENE, "duration_s = 10.0", "duration_s = 3.0")],
        &[
            "run",
            SCENE,
            "--model",
            "linear",
            "--json",
            "--rrd",
            "out/x.rrd",
        ],
        warned(&["duration_s = 3 s is too short"]),
    ));
    for scene in [
        "bump-10kmh.toml",
        "bump-small-symmetric.toml",
        "iso8608-class-c-60kmh.toml",
        "pothole-front-left.toml",
        "pothole.toml",
        "twist.toml",
        "bump-10kmh-enveloped.toml",
        "pothole-enveloped.toml",
        "cleat-40kmh.toml",
        "iso8608-class-c-60kmh-servo.toml",
    ] {
        let path: &'static str = Box::leak(format!("scenes/{scene}").into_boxed_str());
        out.push(case(
            c,
            format!("{scene} as shipped"),
            vec![],
            &["run", path, "--json", "--rrd", "out/x.rrd"],
            Expect::Accepted,
        ));
    }
    out
}

/// A replay scene beside its CSV.
fn replay_scene(csv: &str) -> Vec<Edit> {
    vec![
        write("scenes/rig.csv", csv),
        write(
            "scenes/replay.toml",
            "duration_s = 10.0\ntime_step_s = 0.002\noutput_rate_hz = 500.0\nmodels = [\"linear\"]\n\n[[excitation]]\ntype = \"replay\"\nfile = \"rig.csv\"\n",
        ),
    ]
}

fn csv_cases() -> Vec<Case> {
    let mut out = Vec::new();
    let header = "t,front_left,front_right,rear_left,rear_right\n";
    let rows = |n: usize, dt: f64, amp: f64| -> String {
        (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                let z = amp * (t * 3.0).sin();
                format!("{t},{z},{z},{z},{z}\n")
            })
            .collect()
    };
    let good = format!("{header}{}", rows(2001, 0.005, 0.01));
    let run_replay = [
        "run",
        "scenes/replay.toml",
        "--csv",
        "out/case.csv",
        "--rrd",
        "out/case.rrd",
    ];
    let c = "replay-csv";
    let bad: Vec<(&str, String, Vec<&str>)> =
        vec![
        (
            "not a number",
            good.replacen("0.005,", "0.005x,", 1),
            vec!["rig.csv:3", "column 't'", "not a number"],
        ),
        (
            "a value not a number",
            good.replacen(",0.00014", ",abc", 1),
            vec!["rig.csv:", "not a number"],
        ),
        (
            "NaN",
            format!("{header}0,0,0,0,0\n0.01,NaN,0,0,0\n1,0,0,0,0\n"),
            vec!["rig.csv:3", "column 'front_left'", "not finite"],
        ),
        (
            "time not increasing",
            format!("{header}0,0,0,0,0\n1,0,0,0,0\n1,0,0,0,0\n"),
            vec!["rig.csv:4", "does not increase"],
        ),
        (
            "time decreasing",
            format!("{header}0,0,0,0,0\n2,0,0,0,0\n1,0,0,0,0\n"),
            vec!["rig.csv:4", "does not increase"],
        ),
        (
            "a plate column missing",
            "t,front_left,front_right,rear_left\n0,0,0,0\n1,0,0,0\n".into(),
            vec!["rig.csv:1", "rear_right"],
        ),
        (
            "no time column",
            "time,front_left,front_right,rear_left,rear_right\n0,0,0,0,0\n1,0,0,0,0\n".into(),
            vec!["rig.csv:1", "time column"],
        ),
        (
            "duplicate column",
            "t,front_left,front_right,rear_left,rear_right,front_left\n0,0,0,0,0,0\n1,0,0,0,0,0\n"
                .into(),
            vec!["rig.csv:1", "same name"],
        ),
        (
            "one row",
            format!("{header}0,0,0,0,0\n"),
            vec!["rig.csv:2", "at least two rows"],
        ),
        ("header only", header.into(), vec!["rig.csv:1", "at least two rows"]),
        ("empty", String::new(), vec!["rig.csv"]),
        (
            "a short row",
            format!("{header}0,0,0,0,0\n1,0,0\n"),
            vec!["rig.csv:3", "fields"],
        ),
        (
            "blank lines then junk",
            format!("{header}0,0,0,0,0\n\n\n1,0,x,0,0\n"),
            vec!["rig.csv:5", "front_right", "'x' is not a number"],
        ),
        (
            "starts after the run",
            format!("{header}20,0,0,0,0\n21,0,0,0,0\n"),
            vec!["replay.toml", "excitation 1", "start_s"],
        ),
        (
            "a column without name",
            "t,,front_right,rear_left,rear_right,front_left\n0,0,0,0,0,0\n1,0,0,0,0,0\n".into(),
            vec!["rig.csv:1", "no name"],
        ),
    ];
    for (name, text, needles) in bad {
        let mut edits = replay_scene(&text);
        if name == "empty" {
            edits[0] = write("scenes/rig.csv", "");
        }
        out.push(case(c, name, edits, &run_replay, refused(&needles)));
    }
    let mut utf8 = good.as_bytes().to_vec();
    utf8.insert(header.len() + 3, 0xff);
    let mut edits = replay_scene("");
    edits[0] = Edit::Write {
        file: "scenes/rig.csv".into(),
        bytes: utf8,
    };
    out.push(case(
        c,
        "invalid UTF-8",
        edits,
        &run_replay,
        refused(&["rig.csv:2", "UTF-8"]),
    ));
    out.push(case(
        c,
        "the replay file missing",
        vec![write(
            "scenes/replay.toml",
            "duration_s = 10.0\ntime_step_s = 0.002\noutput_rate_hz = 500.0\n\n[[excitation]]\ntype = \"replay\"\nfile = \"gone.csv\"\n",
        )],
        &run_replay,
        refused(&["gone.csv"]),
    ));
    let warn_run = ["run", "scenes/replay.toml", "--json", "--rrd", "out/x.rrd"];
    out.push(case(
        c,
        "a 0.1 m step between samples",
        replay_scene(&format!(
            "{header}0,0,0,0,0\n1,0,0,0,0\n1.002,0.1,0.1,0.1,0.1\n9,0.1,0.1,0.1,0.1\n"
        )),
        &warn_run,
        warned(&[
            "plate front_left",
            "a velocity of 50.00 m/s",
            "beyond the actuator's 2.000 m/s",
        ]),
    ));
    out.push(case(
        c,
        "times in ms",
        replay_scene(&format!("{header}{}", rows(2001, 5.0, 0.01))),
        &warn_run,
        warned(&["rig.csv", "its times reach 10000 s", "in ms"]),
    ));
    // Beyond any rig's stroke but under a metre: a warning; 10 (mm typed as m): refused.
    out.push(case(
        c,
        "values past any stroke",
        replay_scene(&format!("{header}{}", rows(2001, 0.005, 0.7))),
        &[
            "run",
            "scenes/replay.toml",
            "--model",
            "linear",
            "--json",
            "--rrd",
            "out/x.rrd",
        ],
        warned(&["are the values in mm"]),
    ));
    out.push(case(
        c,
        "values in mm",
        replay_scene(&format!("{header}{}", rows(2001, 0.005, 10.0))),
        &[
            "run",
            "scenes/replay.toml",
            "--model",
            "linear",
            "--json",
            "--rrd",
            "out/x.rrd",
        ],
        refused(&["replay.toml", "are the values in mm?", "plate front_left"]),
    ));
    out.push(case(
        c,
        "a replay as prepared",
        replay_scene(&good),
        &warn_run,
        Expect::Accepted,
    ));

    let c = "comfort-csv";
    let fs = 500.0;
    let signal = |n: usize, scale: f64| -> String {
        let mut s = String::from("t,ax,ay,az\n");
        for i in 0..n {
            let t = i as f64 / fs;
            let v = scale * (t * 25.0).sin();
            s.push_str(&format!("{t},{},{},{}\n", 0.3 * v, 0.2 * v, v));
        }
        s
    };
    let good = signal(10_000, 1.0);
    let comfort = ["comfort", "data.csv"];
    let bad: Vec<(&str, String, Vec<&str>, Vec<&str>)> = vec![
        (
            "duplicate column",
            good.replacen("t,ax,ay,az", "t,az,ay,az", 1),
            vec![],
            vec!["data.csv:1", "column 'az'", "same name"],
        ),
        (
            "not a number",
            good.replacen("0.002,", "0.002y,", 1),
            vec![],
            vec!["data.csv:3", "column 't'", "not a number"],
        ),
        (
            "NaN",
            "t,az\n0,0\n0.002,1\n0.004,NaN\n".into(),
            vec![],
            vec!["data.csv:4", "column 'az'", "not finite"],
        ),
        (
            "time not increasing",
            "t,az\n0,0\n0.002,1\n0.002,1\n".into(),
            vec![],
            vec!["data.csv:4", "does not increase"],
        ),
        (
            "step varies",
            "t,az\n0,0\n0.002,1\n0.004,1\n0.007,1\n".into(),
            vec![],
            vec!["data.csv:5", "differs from the first step"],
        ),
        (
            "one row",
            "t,az\n0,1\n".into(),
            vec![],
            vec!["data.csv:2", "at least two"],
        ),
        ("empty", String::new(), vec![], vec!["data.csv"]),
        (
            "no time column",
            good.replacen("t,ax", "time,ax", 1),
            vec![],
            vec!["data.csv:1", "column 't'"],
        ),
        (
            "unknown column",
            good.clone(),
            vec!["--column", "bz"],
            vec!["data.csv:1", "column 'bz'"],
        ),
        (
            "axis unknown",
            good.replacen("ax,", "lateral,", 1),
            vec![],
            vec!["data.csv:1", "column 'lateral'", "axis"],
        ),
        (
            "rate negative",
            "az\n0\n1\n".into(),
            vec!["--rate", "-500"],
            vec!["--rate -500"],
        ),
        (
            "weighting unknown",
            good.clone(),
            vec!["--column", "az", "--weighting", "wz"],
            vec!["--weighting 'wz'"],
        ),
        (
            "a short row",
            "t,ax,az\n0,0,0\n0.002,1\n".into(),
            vec![],
            vec!["data.csv:3", "fields"],
        ),
        (
            "blank lines then junk",
            "t,az\n0,0\n\n\n0.002,q\n".into(),
            vec![],
            vec!["data.csv:5", "'q' is not a number"],
        ),
        (
            "rate too low for the weighting",
            "t,az\n0,0\n0.01,1\n0.02,0\n".into(),
            vec![],
            vec!["80 Hz"],
        ),
    ];
    for (name, text, extra, needles) in bad {
        let mut args: Vec<&str> = comfort.to_vec();
        args.extend(extra);
        out.push(case(
            c,
            name,
            vec![write("data.csv", &text)],
            &args,
            refused(&needles),
        ));
    }
    let mut utf8 = good.as_bytes().to_vec();
    utf8.insert(20, 0xff);
    out.push(case(
        c,
        "invalid UTF-8",
        vec![Edit::Write {
            file: "data.csv".into(),
            bytes: utf8,
        }],
        &comfort,
        refused(&["data.csv:", "UTF-8"]),
    ));
    out.push(case(
        c,
        "missing file",
        vec![],
        &["comfort", "nothing.csv"],
        refused(&["nothing.csv"]),
    ));
    let json = ["comfort", "data.csv", "--json"];
    let spike = {
        let mut lines: Vec<String> = good.lines().map(String::from).collect();
        lines[2001] = "4,0,0,1000000".to_string();
        lines.join("\n") + "\n"
    };
    out.push(case(
        c,
        "a spike of 1e6 m/s^2",
        vec![write("data.csv", &spike)],
        &json,
        warned(&["data.csv:2002", "column 'az'", "spike"]),
    ));
    out.push(case(
        c,
        "values in mm/s^2",
        vec![write("data.csv", &signal(10_000, 1000.0))],
        &json,
        warned(&["column 'az'", "mm/s^2"]),
    ));
    out.push(case(
        c,
        "2 rows of data",
        vec![write("data.csv", "t,az\n0,0.1\n0.002,0.2\n")],
        &json,
        warned(&["data.csv", "too little"]),
    ));
    out.push(case(
        c,
        "a record as measured",
        vec![write("data.csv", &good)],
        &json,
        Expect::Accepted,
    ));
    out
}

fn cli_cases() -> Vec<Case> {
    let c = "cli-outputs";
    let mut out = Vec::new();
    for (set, needles) in [
        ("seatk=5", vec!["--set", "NAME.FIELD"]),
        ("seat.k", vec!["--set", "NAME.FIELD=VALUE"]),
        ("seat.k=", vec!["--set", "not a number"]),
        ("seat.k=abc", vec!["--set", "'abc' is not a number"]),
        ("=5", vec!["--set", "NAME.FIELD"]),
        ("seat.k=1e400", vec!["--set", "finite"]),
        ("seat.k=-1", vec!["--set", "must not be negative"]),
        ("seat.q=1", vec!["--set", "no field 'q'"]),
        ("cabin.mass=-1", vec!["--set", "mass", "positive"]),
        ("cabin.mass=0", vec!["--set", "mass", "positive"]),
        ("cabin.ixy=3", vec!["--set", "no field 'ixy'"]),
        ("plate_front_left.mass=5", vec!["--set", "moved by the rig"]),
        ("nothing.k=1", vec!["--set", "'nothing'"]),
        ("seat.travel_m=nan", vec!["--set", "finite"]),
        (
            "tyre_front.travel_m=0.1",
            vec!["--set", "does not use travel_m"],
        ),
        ("rig_restraint.c=5", vec!["--set", "does not use c"]),
    ] {
        let mut args = FRF.to_vec();
        args.extend(["--set", set]);
        out.push(case(
            c,
            format!("--set {set}"),
            vec![],
            &args,
            refused(&needles),
        ));
    }
    for (args, needles) in [
        (
            vec!["--params", "table-9"],
            vec!["unknown preset 'table-9'", "presets.toml"],
        ),
        (
            vec!["--scenario", "0"],
            vec!["unknown design scenario 0", "scenarios.toml"],
        ),
        (vec!["--scenario", "13"], vec!["unknown design scenario 13"]),
        (vec!["--scenario", "-1"], vec!["--scenario"]),
        (vec!["--scenario", "x"], vec!["--scenario"]),
        (vec!["--points", "0"], vec!["--points"]),
        (vec!["--points", "2000000"], vec!["--points"]),
        (vec!["--fmin", "-1"], vec!["--fmin"]),
        (vec!["--fmin", "0"], vec!["--fmin"]),
        (vec!["--fmin", "5", "--fmax", "2"], vec!["--fmax"]),
        (vec!["--fmax", "nan"], vec!["--fmax"]),
        (vec!["--output", "wheel"], vec!["--output", "wheel"]),
        (vec!["--input", "middle"], vec!["--input"]),
        (vec!["--speed-kmh", "-5"], vec!["speed"]),
        (vec!["--truck", "models/lorry.toml"], vec!["lorry.toml"]),
        (vec!["--truck", "models"], vec!["models"]),
    ] {
        let mut a = FRF.to_vec();
        a.extend(args.iter().copied());
        out.push(case(
            c,
            format!("frf {}", args.join(" ")),
            vec![],
            &a,
            refused(&needles),
        ));
    }
    // Outputs that would destroy an input, or each other.
    for (input, what) in [
        ("models/truck.toml", "the truck file"),
        ("models/truck.urdf", "the URDF"),
        ("models/presets.toml", "the presets file"),
        ("models/scenarios.toml", "the scenarios file"),
        ("scenes/bump-10kmh.toml", "the scene file"),
    ] {
        for option in ["--csv", "--rrd"] {
            let mut args = vec!["run", SCENE, option, input];
            if option == "--csv" {
                args.extend(["--rrd", "out/x.rrd"]);
            }
            out.push(case(
                c,
                format!("{option} {input}"),
                vec![],
                &args,
                refused(&[option, what, "would destroy it"]),
            ));
        }
    }
    out.push(case(
        c,
        "--csv the replay file",
        replay_scene("t,front_left,front_right,rear_left,rear_right\n0,0,0,0,0\n9,0,0,0,0\n"),
        &[
            "run",
            "scenes/replay.toml",
            "--csv",
            "scenes/rig.csv",
            "--rrd",
            "out/x.rrd",
        ],
        refused(&["--csv", "the replay file of excitation 1"]),
    ));
    out.push(case(
        c,
        "--csv through a symbolic link to the truck file",
        vec![Edit::Symlink {
            link: "link.toml",
            target: "models/truck.toml",
        }],
        &["run", SCENE, "--csv", "link.toml", "--rrd", "out/x.rrd"],
        refused(&["--csv", "the truck file"]),
    ));
    out.push(case(
        c,
        "--rrd a hard link to the URDF",
        vec![Edit::HardLink {
            link: "copy.urdf",
            target: "models/truck.urdf",
        }],
        &["run", SCENE, "--rrd", "copy.urdf"],
        refused(&["--rrd", "the URDF"]),
    ));
    out.push(case(
        c,
        "--csv and --rrd the same file",
        vec![],
        &["run", SCENE, "--csv", "out/a", "--rrd", "./out/../out/a"],
        refused(&["--rrd", "also --csv"]),
    ));
    out.push(case(
        c,
        "--csv a folder",
        vec![write("out/keep", "")],
        &["run", SCENE, "--csv", "out", "--rrd", "out/x.rrd"],
        refused(&["--csv", "folder"]),
    ));
    out.push(case(
        c,
        "--rrd below a file",
        vec![write("blocker", "")],
        &["run", SCENE, "--rrd", "blocker/x.rrd"],
        refused(&["--rrd", "blocker", "not a folder"]),
    ));
    out.push(case(
        c,
        "--plot a file",
        vec![write("charts", "")],
        &["scenarios", "--models", "linear", "--plot", "charts"],
        refused(&["--plot", "charts", "not a folder"]),
    ));
    out.push(case(
        c,
        "--csv the scene in a study",
        vec![],
        &[
            "scenarios",
            SCENE,
            "--models",
            "linear",
            "--csv",
            "scenes/bump-10kmh.toml",
        ],
        refused(&["--csv", "the scene file"]),
    ));
    for (args, needles) in [
        (
            vec!["compare", "--heights-m", "-0.1"],
            vec!["bump heights", "-0.1"],
        ),
        (vec!["compare", "--heights-m", "x"], vec!["--heights-m"]),
        (
            vec!["compare", "--speeds-kmh", "0"],
            vec!["speeds", "0 km/h"],
        ),
        (
            vec!["sweep", "--k", "9:2:3", "--c", "1:2:2"],
            vec!["--k", "inverted"],
        ),
        (
            vec!["sweep", "--k", "2:9:0", "--c", "1:2:2"],
            vec!["--k", "empty"],
        ),
        (vec!["sweep", "--k", "2:9", "--c", "1:2:2"], vec!["--k"]),
        (
            vec![
                "sweep", "--k", "2:9:3", "--c", "1:2:2", "--road", "iso8608", "--class", "Z",
            ],
            vec!["'Z'"],
        ),
        (
            vec![
                "sweep",
                "--k",
                "2:9:3",
                "--c",
                "1:2:2",
                "--road",
                "iso8608",
                "--duration-s",
                "-5",
            ],
            vec!["--duration-s"],
        ),
        (
            vec!["scenarios", "--models", "linear,flexible"],
            vec!["unknown model 'flexible'"],
        ),
        (vec!["scenarios", "--only", "13"], vec!["13"]),
        (vec!["run", "--model", "flexible"], vec!["--model"]),
        (vec!["run", "nothing.toml"], vec!["nothing.toml"]),
        (vec!["run", "scenes"], vec!["scenes"]),
        (vec!["bogus"], vec!["bogus"]),
        // Studies over any parameters, shards, merge, the optimiser, Slurm.
        (
            vec!["sweep", "--param", "seat.k=1000:2000"],
            vec!["FROM:TO:N"],
        ),
        (
            vec!["sweep", "--param", "seat.k=2000:1000:3"],
            vec!["inverted"],
        ),
        (
            vec!["sweep", "--param", "seat.k=1000:2000:0"],
            vec!["N = 0"],
        ),
        (
            vec!["sweep", "--param", "seat.k"],
            vec!["NAME.FIELD=FROM:TO"],
        ),
        (
            vec!["sweep", "--param", "seat=1:2:2"],
            vec!["'seat'", "NAME.FIELD"],
        ),
        (
            vec!["sweep", "--param", "nothing.k=1:2:2"],
            vec!["'nothing'"],
        ),
        (
            vec!["sweep", "--param", "seat.q=1:2:2"],
            vec!["no field 'q'"],
        ),
        (vec!["sweep", "--param", "seat.k=-5:2:2"], vec!["negative"]),
        (
            vec!["sweep", "--param", "cabin.mass=0:900:2"],
            vec!["mass", "positive"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "seat.k=1:2:2",
                "--param",
                "seat.k,seat.c=3:4:2",
            ],
            vec!["set the same field"],
        ),
        (
            vec!["sweep", "--param", "seat.k=1000:2000:2", "--design", "lhs"],
            vec!["--samples"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "seat.k=1000:2000",
                "--design",
                "sobol",
                "--samples",
                "0",
            ],
            vec!["--samples 0"],
        ),
        (
            vec!["sweep", "--param", "seat.k=1000:2000:2", "--samples", "4"],
            vec!["--samples"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "seat.k=1000:2000:2",
                "--objective",
                "comfort",
            ],
            vec!["'comfort'", "seat.a_w_m_s2"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "seat.k=1000:2000:2",
                "--constraint",
                "seat.a_w_m_s2<1",
            ],
            vec!["METRIC<=LIMIT"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "seat.k=1000:2000:2",
                "--constraint",
                "seat.a_w_m_s2<=nan",
            ],
            vec!["finite"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "seat.k=1000:2000:2",
                "--constraint",
                "<=1",
            ],
            vec!["no metric"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "seat.k=1000:2000:2",
                "--shard",
                "3/3",
                "--part-out",
                "out/p.json",
            ],
            vec!["--shard '3/3'"],
        ),
        (
            vec![
                "sweep",
                "--param",
                "seat.k=1000:2000:2",
                "--shard",
                "one/3",
                "--part-out",
                "out/p.json",
            ],
            vec!["--shard 'one/3'"],
        ),
        (
            vec!["sweep", "--param", "seat.k=1000:2000:2", "--shard", "0/2"],
            vec!["--part-out"],
        ),
        (
            vec![
                "sweep",
                "--k",
                "20000:40000:2",
                "--c",
                "500:900:2",
                "--shard",
                "0/2",
                "--part-out",
                "out/p.json",
            ],
            vec!["--param"],
        ),
        (vec!["sweep", "--k", "20000:40000:2"], vec!["--c"]),
        (vec!["merge"], vec!["PART"]),
        (
            vec!["merge", "models/truck.toml"],
            vec!["models/truck.toml", "not a truckride part"],
        ),
        (vec!["merge", "nothing.json"], vec!["nothing.json"]),
        (
            vec![
                "optimise",
                "--param",
                "seat.k=1000:2000",
                "--max-evaluations",
                "3",
            ],
            vec!["--max-evaluations 3"],
        ),
        (
            vec!["optimise", "--param", "seat.k=1000:1000"],
            vec!["empty range"],
        ),
        (
            vec![
                "optimise",
                "--param",
                "seat.k=1000:2000",
                "--initial-samples",
                "0",
            ],
            vec!["--initial-samples"],
        ),
        (
            vec!["optimise", "--param", "nothing.c=1:2"],
            vec!["'nothing'"],
        ),
        (
            vec![
                "slurm",
                "sweep",
                "--param",
                "seat.k=1000:2000:2",
                "--out",
                "out/s",
            ],
            vec!["--shards"],
        ),
        (
            vec![
                "slurm",
                "sweep",
                "--param",
                "seat.k=1000:2000:2",
                "--shards",
                "2",
            ],
            vec!["--out"],
        ),
        (
            vec![
                "slurm",
                "sweep",
                "--param",
                "seat.k=1000:2000:2",
                "--shards",
                "0",
                "--out",
                "out/s",
            ],
            vec!["--shards '0'"],
        ),
        (
            vec!["slurm", "run", "--shards", "2", "--out", "out/s"],
            vec!["only `sweep`"],
        ),
        (
            vec![
                "slurm",
                "sweep",
                "--param",
                "nothing.k=1:2:2",
                "--shards",
                "2",
                "--out",
                "out/s",
            ],
            vec!["'nothing'"],
        ),
        (
            vec![
                "slurm",
                "sweep",
                "--param",
                "seat.k=1:2:2",
                "--shard",
                "0/2",
                "--shards",
                "2",
                "--out",
                "out/s",
            ],
            vec!["--shard"],
        ),
        (
            vec![
                "slurm",
                "sweep",
                "--k",
                "20000:40000:2",
                "--c",
                "500:900:2",
                "--shards",
                "2",
                "--out",
                "out/s",
            ],
            vec!["--param"],
        ),
    ] {
        let mut a = args.clone();
        a.extend(["--csv", "out/case.csv"]);
        if args[0] == "run" {
            a.extend(["--rrd", "out/x.rrd"]);
        }
        out.push(case(c, args.join(" "), vec![], &a, refused(&needles)));
    }
    out
}

/// The rig (its file, the scene's `[rig]`, the plates' joints) and the tyre envelope.
fn rig_cases() -> Vec<Case> {
    let c = "rig";
    let mut out = Vec::new();
    let run = |scene: &'static str| -> Vec<&'static str> {
        vec![
            "run",
            scene,
            "--json",
            "--csv",
            "out/case.csv",
            "--rrd",
            "out/case.rrd",
        ]
    };
    let servo = "scenes/iso8608-class-c-60kmh-servo.toml";
    let rig = "models/rig.toml";
    // The rig file's values.
    for (key, bad) in [
        ("supply_pressure_pa = 21.0e6", "supply_pressure_pa = 0.0"),
        ("bulk_modulus_pa = 1.2e9", "bulk_modulus_pa = -1.2e9"),
        ("dead_volume_m3 = 1.0e-3", "dead_volume_m3 = -1.0"),
        (
            "hydraulic_damping_ratio = 0.15",
            "hydraulic_damping_ratio = nan",
        ),
        ("valve_bandwidth_hz = 80.0", "valve_bandwidth_hz = inf"),
        ("position_gain_1_s = 100.0", "position_gain_1_s = 0.0"),
        ("integral_gain_1_s2 = 100.0", "integral_gain_1_s2 = -5.0"),
        (
            "max_acceleration_m_s2 = 200.0",
            "max_acceleration_m_s2 = 0.0",
        ),
    ] {
        let field = key.split(' ').next().unwrap();
        out.push(case(
            c,
            format!("rig file: {bad}"),
            vec![replace(rig, key, bad)],
            &run(servo),
            refused(&["rig.toml", field]),
        ));
    }
    out.push(case(
        c,
        "rig file: a parameter misspelt",
        vec![replace(rig, "bulk_modulus_pa", "bulk_modulos_pa")],
        &run(servo),
        refused(&["rig.toml", "bulk_modulos_pa"]),
    ));
    out.push(case(
        c,
        "rig file: no [limits]",
        vec![replace(rig, "[limits]\nmax_acceleration_m_s2 = 200.0", "")],
        &run(servo),
        refused(&["rig.toml", "limits"]),
    ));
    out.push(case(
        c,
        "rig file: not TOML",
        vec![write(rig, "[servo\nsupply = ")],
        &run(servo),
        refused(&["rig.toml", "line"]),
    ));
    out.push(case(
        c,
        "truck file names a rig file that is not there",
        vec![replace(TRUCK, "rig = \"rig.toml\"", "rig = \"gone.toml\"")],
        &run(SCENE),
        refused(&["truck.toml", "rig", "gone.toml"]),
    ));
    // The scene's [rig].
    for (from, to, needles) in [
        (
            "mode = \"servo\"",
            "mode = \"servos\"",
            vec!["servos", "ideal", "servo"],
        ),
        (
            "mode = \"servo\"",
            "mode = \"servo\"\non_limit = \"stop\"",
            vec!["on_limit", "stop", "abort"],
        ),
        (
            "mode = \"servo\"",
            "mode = \"servo\"\ngain = 3.0",
            vec!["gain"],
        ),
        (
            "mode = \"servo\"",
            "mode = \"servo\"\n[rig.servo]\nposition_gain_1_s = -100.0",
            vec!["[rig]", "servo.position_gain_1_s", "-100"],
        ),
        (
            "mode = \"servo\"",
            "mode = \"servo\"\n[rig.servo]\nposition_gain = 100.0",
            vec!["[rig]", "no parameter 'position_gain'"],
        ),
        (
            "mode = \"servo\"",
            "mode = \"servo\"\n[rig.servo]\nposition_gain_1_s = \"fast\"",
            vec!["[rig]", "position_gain_1_s", "not a number"],
        ),
        (
            "mode = \"servo\"",
            "mode = \"servo\"\nfile = \"nowhere.toml\"",
            vec!["nowhere.toml"],
        ),
    ] {
        out.push(case(
            c,
            format!("servo scene: {}", to.replace('\n', " ")),
            vec![replace(servo, from, to)],
            &run(servo),
            refused(&needles),
        ));
    }
    out.push(case(
        c,
        "servo scene: a step too large for the position loop",
        vec![
            replace(SCENE, "mode = \"ideal\"", "mode = \"servo\""),
            replace(SCENE, "time_step_s = 0.002", "time_step_s = 0.004"),
            replace(SCENE, "output_rate_hz = 500.0", "output_rate_hz = 250.0"),
        ],
        &run(SCENE),
        refused(&[
            "bump-10kmh.toml",
            "servo rig",
            "position_gain_1_s = 100",
            "time_step_s <= 0.00250",
        ]),
    ));
    // The URDF's plate joints.
    for (from, to, needles) in [
        (
            "<limit lower=\"-0.125\" upper=\"0.125\" effort=\"130000\" velocity=\"2.0\"/>",
            "<limit lower=\"-0.125\" upper=\"0.125\" effort=\"0\" velocity=\"2.0\"/>",
            vec![
                "truck.urdf",
                "plate 'front_left'",
                "plate_front_left_actuator",
                "effort",
            ],
        ),
        (
            "<limit lower=\"-0.125\" upper=\"0.125\" effort=\"130000\" velocity=\"2.0\"/>",
            "<limit lower=\"-0.125\" upper=\"0.125\" effort=\"130000\" velocity=\"0\"/>",
            vec!["truck.urdf", "plate 'front_left'", "velocity"],
        ),
        (
            "<axis xyz=\"0 0 1\"/>\n    <limit lower=\"-0.125\"",
            "<axis xyz=\"1 0 0\"/>\n    <limit lower=\"-0.125\"",
            vec!["truck.urdf", "plate 'front_left'", "vertical prismatic"],
        ),
    ] {
        out.push(case(
            c,
            format!("servo on a plate joint: {to}"),
            vec![replace(URDF, from, to)],
            &run(servo),
            refused(&needles),
        ));
    }
    // What a limit does.
    out.push(case(
        c,
        "the 30 km/h bump on an aborting rig",
        vec![replace(
            "scenes/bump-30kmh.toml",
            "on_limit = \"warn\"",
            "on_limit = \"abort\"",
        )],
        &run("scenes/bump-30kmh.toml"),
        refused(&[
            "bump-30kmh.toml",
            "on_limit = \"abort\"",
            "plate front_left's command asks for a velocity of 5.236 m/s",
        ]),
    ));
    out.push(case(
        c,
        "the 30 km/h bump warns",
        vec![],
        &run("scenes/bump-30kmh.toml"),
        warned(&[
            "plate rear_right's command asks for a velocity of",
            "beyond the actuator's 2.000 m/s",
            "an acceleration of",
        ]),
    ));
    out.push(case(
        c,
        "the rigid disc's kinks warn",
        vec![],
        &run("scenes/bump-10kmh-disc.toml"),
        warned(&[
            "plate front_left's command asks for an acceleration of",
            "beyond the actuator's 200.0 m/s^2",
        ]),
    ));
    // The tyre envelope.
    for (from, to, needles) in [
        (
            "tyre_envelope = \"flexible\"",
            "tyre_envelope = \"discs\"",
            vec!["discs", "point", "disc", "flexible"],
        ),
        (
            "start_s = 0.5\n",
            "start_s = 0.5\ntyre_envelope = \"cylinder\"\n",
            vec!["cylinder"],
        ),
    ] {
        out.push(case(
            c,
            format!("envelope: {}", to.replace('\n', " ")),
            vec![replace("scenes/bump-10kmh-enveloped.toml", from, to)],
            &run("scenes/bump-10kmh-enveloped.toml"),
            refused(&needles),
        ));
    }
    out.push(case(
        c,
        "envelope on a rig signal",
        vec![replace(
            "scenes/twist.toml",
            "type = \"sine\"",
            "type = \"sine\"\ntyre_envelope = \"disc\"",
        )],
        &run("scenes/twist.toml"),
        refused(&["twist.toml", "tyre_envelope"]),
    ));
    out.push(case(
        c,
        "a disc on a truck whose wheels have no cylinder",
        vec![replace(
            URDF,
            "<geometry><cylinder radius=\"0.50\" length=\"0.32\"/></geometry>",
            "<geometry><box size=\"1 0.32 1\"/></geometry>",
        )],
        &run("scenes/bump-10kmh-enveloped.toml"),
        refused(&["tyre_envelope", "plate front_left", "no radius"]),
    ));
    // Drive-file iteration and drive files.
    let iterate = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut v = vec![
            "iterate",
            "scenes/iso8608-class-c-60kmh-servo.toml",
            "--target",
            "scenes/target.csv",
            "--json",
        ];
        v.extend_from_slice(extra);
        v
    };
    let target = (0..200)
        .map(|i| format!("{},{}\n", i as f64 * 0.002, (i as f64 * 0.1).sin()))
        .collect::<String>();
    let good_target = format!("t,front_axle.acceleration_m_s2\n{target}");
    out.push(case(
        c,
        "iterate: a target channel the truck does not have",
        vec![write(
            "scenes/target.csv",
            &good_target.replace("front_axle", "front_axel"),
        )],
        &iterate(&[]),
        refused(&["front_axel.acceleration_m_s2", "no channel"]),
    ));
    out.push(case(
        c,
        "iterate: --channels names one the file lacks",
        vec![write("scenes/target.csv", &good_target)],
        &iterate(&["--channels", "seat.acceleration_m_s2"]),
        refused(&["--channels", "seat.acceleration_m_s2", "target.csv"]),
    ));
    out.push(case(
        c,
        "iterate: unequal sample spacing",
        vec![write(
            "scenes/target.csv",
            &good_target.replacen("\n0.2,", "\n0.2013,", 1),
        )],
        &iterate(&[]),
        refused(&["target.csv", "equally spaced"]),
    ));
    out.push(case(
        c,
        "iterate: a target sampled between physics steps",
        vec![write(
            "scenes/target.csv",
            &format!(
                "t,front_axle.acceleration_m_s2\n{}",
                (0..200)
                    .map(|i| format!("{},{}\n", i as f64 * 0.0015, (i as f64 * 0.1).sin()))
                    .collect::<String>()
            ),
        )],
        &iterate(&[]),
        refused(&["0.0015", "whole number", "physics steps"]),
    ));
    for (args, needles) in [
        (vec!["--band-hz", "50:1"], vec!["--band-hz", "LO:HI"]),
        (vec!["--tolerance", "1.5"], vec!["--tolerance"]),
        (vec!["--gain", "0"], vec!["--gain"]),
        (vec!["--max-iterations", "0"], vec!["--max-iterations"]),
    ] {
        let mut a = iterate(&[]);
        a.extend(args.iter().copied());
        out.push(case(
            c,
            format!("iterate: {}", args.join(" ")),
            vec![write("scenes/target.csv", &good_target)],
            &a,
            refused(&needles),
        ));
    }
    out.push(case(
        c,
        "iterate: the target file is not there",
        vec![],
        &iterate(&[]),
        refused(&["target.csv"]),
    ));
    out.push(case(
        c,
        "iterate: the drive would replace the scene",
        vec![write("scenes/target.csv", &good_target)],
        &iterate(&["--drive-out", "scenes/iso8608-class-c-60kmh-servo.toml"]),
        refused(&["--drive-out", "the scene file"]),
    ));
    out.push(case(
        c,
        "run: --response-channels names a channel no model has",
        vec![],
        &[
            "run",
            SCENE,
            "--response-out",
            "out/r.rsp",
            "--response-channels",
            "multibody.front_axle.acceleration_m_s3",
            "--rrd",
            "out/x.rrd",
        ],
        refused(&["--response-channels", "acceleration_m_s3"]),
    ));
    // A multisine.
    out.push(case(
        c,
        "multisine without a line in its band",
        vec![write(
            "scenes/ms.toml",
            "duration_s = 10.0\ntime_step_s = 0.002\noutput_rate_hz = 500.0\n\n[[excitation]]\ntype = \"multisine\"\namplitude_m = 0.001\nstart_hz = 1.1\nend_hz = 1.4\nperiod_s = 2.0\n",
        )],
        &run("scenes/ms.toml"),
        refused(&["ms.toml", "multisine", "end_hz", "no line"]),
    ));
    out
}

fn all_cases() -> Vec<Case> {
    let mut v = urdf_cases();
    v.extend(truck_cases());
    v.extend(rig_cases());
    v.extend(scene_cases());
    v.extend(csv_cases());
    v.extend(cli_cases());
    v
}

fn check(category: &str) {
    suite::check(category, all_cases());
}

/// The suite has at least 300 cases across its categories.
#[test]
fn the_suite_has_at_least_300_cases() {
    let all = all_cases();
    let mut per: BTreeMap<&str, usize> = BTreeMap::new();
    for c in &all {
        *per.entry(c.category).or_default() += 1;
    }
    eprintln!("cases per category: {per:?}, total {}", all.len());
    assert!(all.len() >= 300, "{} cases", all.len());
    assert_eq!(per.len(), 7);
}

#[test]
fn urdf() {
    check("urdf");
}

#[test]
fn truck_toml() {
    check("truck-toml");
}

#[test]
fn scene_toml() {
    check("scene-toml");
}

#[test]
fn replay_csv() {
    check("replay-csv");
}

#[test]
fn comfort_csv() {
    check("comfort-csv");
}

#[test]
fn rig_and_envelope() {
    check("rig");
}

#[test]
fn cli_and_outputs() {
    check("cli-outputs");
}
