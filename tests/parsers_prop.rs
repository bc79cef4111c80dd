//! Property-based tests of every parser: random mutations of the shipped files (bytes
//! deleted, inserted, lines duplicated or swapped, the file cut short) never panic, and
//! either parse or fail with a message that names the file and a place in it (a line, an
//! element, a key).

mod common;

use std::path::{Path, PathBuf};

use proptest::prelude::*;
use truckride::scene::Scene;
use truckride::vehicle::Description;

/// One mutation of a text.
#[derive(Debug, Clone)]
enum Mutation {
    Delete { at: usize, len: usize },
    Insert { at: usize, text: String },
    DuplicateLine { line: usize },
    SwapLines { a: usize, b: usize },
    Truncate { at: usize },
    ReplaceNumber { nth: usize, with: String },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let junk = prop::sample::select(vec![
        "<",
        ">",
        "/",
        "=",
        "\"",
        " ",
        "x",
        "0",
        "-1",
        "nan",
        "1e400",
        "[",
        "]",
        "\n",
        ",",
        "<link>",
        "</joint>",
        "k = ",
        "type = \"bump\"",
        "\u{ff}",
        "#",
        "'",
        "inf",
    ]);
    prop_oneof![
        (any::<usize>(), 1usize..40).prop_map(|(at, len)| Mutation::Delete { at, len }),
        (any::<usize>(), prop::collection::vec(junk.clone(), 1..4)).prop_map(|(at, t)| {
            Mutation::Insert {
                at,
                text: t.concat(),
            }
        }),
        any::<usize>().prop_map(|line| Mutation::DuplicateLine { line }),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines { a, b }),
        any::<usize>().prop_map(|at| Mutation::Truncate { at }),
        (any::<usize>(), junk).prop_map(|(nth, w)| Mutation::ReplaceNumber {
            nth,
            with: w.to_string()
        }),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let boundary = |at: usize| text.floor_char_boundary(at % (text.len() + 1));
    match m {
        Mutation::Delete { at, len } => {
            let a = boundary(*at);
            let b = text.floor_char_boundary((a + len).min(text.len()));
            format!("{}{}", &text[..a], &text[b..])
        }
        Mutation::Insert { at, text: t } => {
            let a = boundary(*at);
            format!("{}{t}{}", &text[..a], &text[a..])
        }
        Mutation::DuplicateLine { line } => {
            let mut lines: Vec<&str> = text.lines().collect();
            if lines.is_empty() {
                return text.to_string();
            }
            let i = line % lines.len().max(1);
            let l = lines[i];
            lines.insert(i, l);
            lines.join("\n")
        }
        Mutation::SwapLines { a, b } => {
            let mut lines: Vec<&str> = text.lines().collect();
            if lines.is_empty() {
                return text.to_string();
            }
            let n = lines.len();
            lines.swap(a % n, b % n);
            lines.join("\n")
        }
        Mutation::Truncate { at } => text[..boundary(*at)].to_string(),
        Mutation::ReplaceNumber { nth, with } => {
            let numbers: Vec<(usize, usize)> = {
                let mut v = Vec::new();
                let bytes = text.as_bytes();
                let mut i = 0;
                while i < bytes.len() {
                    if bytes[i].is_ascii_digit() {
                        let s = i;
                        while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == b'.') {
                            i += 1;
                        }
                        v.push((s, i));
                    } else {
                        i += 1;
                    }
                }
                v
            };
            if numbers.is_empty() {
                return text.to_string();
            }
            let (a, b) = numbers[nth % numbers.len()];
            format!("{}{with}{}", &text[..a], &text[b..])
        }
    }
}

/// The message names `file` and a place in it: a line or column, an element or key in
/// quotes or backquotes, or a `key:` of the file.
fn located(msg: &str, file: &str) -> bool {
    let has_line = msg
        .as_bytes()
        .windows(2)
        .any(|w| w[0] == b':' && w[1].is_ascii_digit())
        || msg.contains("line ");
    let has_name = msg.contains('\'') || msg.contains('`');
    let is_key = |part: &str| {
        !part.is_empty()
            && part
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '.')
    };
    // `file: key: problem` or `file: key = value: problem`.
    let has_key = msg
        .split(": ")
        .skip(1)
        .any(|part| is_key(part) || part.split_once(" = ").is_some_and(|(k, _)| is_key(k)));
    msg.contains(file) && (has_line || has_name || has_key)
}

/// A fixed seed, so that CI runs the same cases every time; `PROPTEST_RNG_SEED=N` explores
/// others.
fn reproducible_seed() -> proptest::test_runner::RngSeed {
    match ProptestConfig::default().rng_seed {
        proptest::test_runner::RngSeed::Random => {
            proptest::test_runner::RngSeed::Fixed(0x7472_7563)
        }
        chosen => chosen,
    }
}

fn scratch_models(name: &str) -> PathBuf {
    let dir = common::scratch(name);
    common::copy_models(&dir);
    dir
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        failure_persistence: None,
        rng_seed: reproducible_seed(),
        ..ProptestConfig::default()
    })]

    #[test]
    fn urdf_mutations_parse_or_fail_with_a_location(ms in prop::collection::vec(mutation(), 1..4)) {
        let shipped = std::fs::read_to_string(common::root().join("models/truck.urdf")).unwrap();
        let text = ms.iter().fold(shipped, |t, m| apply(&t, m));
        let path = Path::new("models/truck.urdf");
        if let Err(e) = truckride::vehicle::parse_urdf(&text, path) {
            let msg = e.to_string();
            prop_assert!(located(&msg, "truck.urdf"), "{msg}");
        }
    }

    #[test]
    fn truck_toml_mutations_parse_or_fail_with_a_location(ms in prop::collection::vec(mutation(), 1..4)) {
        let dir = scratch_models("prop-truck");
        let shipped = std::fs::read_to_string(dir.join("truck.toml")).unwrap();
        let text = ms.iter().fold(shipped, |t, m| apply(&t, m));
        let result = Description::parse(&text, &dir.join("truck.toml"))
            .and_then(|d| d.truck(&Default::default()));
        if let Err(e) = result {
            let msg = e.to_string();
            prop_assert!(located(&msg, "truck.toml") || located(&msg, ".toml") || located(&msg, "truck.urdf"), "{msg}");
        }
    }

    #[test]
    fn scene_mutations_parse_or_fail_with_a_location(
        ms in prop::collection::vec(mutation(), 1..4),
        which in 0usize..7,
    ) {
        let scenes = [
            "bump-10kmh.toml",
            "bump-small-symmetric.toml",
            "iso8608-class-c-60kmh.toml",
            "pothole-front-left.toml",
            "pothole.toml",
            "sine-sweep-symmetric.toml",
            "twist.toml",
        ];
        let name = scenes[which];
        let path = common::root().join("scenes").join(name);
        let shipped = std::fs::read_to_string(&path).unwrap();
        let text = ms.iter().fold(shipped, |t, m| apply(&t, m));
        match Scene::parse(&text, &path) {
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(located(&msg, name), "{msg}");
            }
            Ok(scene) => {
                // A scene that parses also builds its truck and excitation, or says why.
                let d = common::description();
                let built = scene
                    .truck(&d)
                    .and_then(|t| scene.excitation(&t, scene.output_step_s()).map(|_| ()));
                if let Err(e) = built {
                    let msg = e.to_string();
                    prop_assert!(located(&msg, name) || located(&msg, ".toml"), "{msg}");
                }
            }
        }
    }

    #[test]
    fn comfort_csv_mutations_parse_or_fail_with_a_location(ms in prop::collection::vec(mutation(), 1..4)) {
        let mut text = String::from("t,ax,ay,az\n");
        for i in 0..600 {
            let t = i as f64 * 0.002;
            text.push_str(&format!("{t},{},{},{}\n", (t * 7.0).sin(), (t * 5.0).cos(), (t * 11.0).sin()));
        }
        let text = ms.iter().fold(text, |t, m| apply(&t, m));
        let dir = common::scratch("prop-comfort");
        let file = dir.join("measured.csv");
        std::fs::write(&file, &text).unwrap();
        let input = truckride::comfort::MeasuredInput {
            path: file,
            time_column: "t".into(),
            rate_hz: None,
            channels: Vec::new(),
            floor_column: None,
        };
        if let Err(e) = truckride::comfort::evaluate_csv(&input) {
            let msg = e.to_string();
            prop_assert!(located(&msg, "measured.csv"), "{msg}");
        }
    }

    #[test]
    fn replay_csv_mutations_parse_or_fail_with_a_location(ms in prop::collection::vec(mutation(), 1..4)) {
        let mut text = String::from("t,front_left,front_right,rear_left,rear_right\n");
        for i in 0..200 {
            let t = i as f64 * 0.01;
            let z = 0.01 * (t * 3.0).sin();
            text.push_str(&format!("{t},{z},{z},{z},{z}\n"));
        }
        let text = ms.iter().fold(text, |t, m| apply(&t, m));
        let dir = common::scratch("prop-replay");
        let file = dir.join("rig.csv");
        std::fs::write(&file, &text).unwrap();
        if let Err(e) = truckride::excitation::Replay::read(&file, &Default::default()) {
            let msg = e.to_string();
            prop_assert!(located(&msg, "rig.csv"), "{msg}");
        }
    }
}
