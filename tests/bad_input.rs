//! Bad input gets a clear error naming the problem and where it is, exit code 2, and no
//! output file.

mod common;

use std::path::Path;
use std::process::Command;

fn run_in(dir: &Path, args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_truckride"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs, expects exit code 2 with every `needle` in the message, and no CSV written.
fn refused(dir: &Path, args: &[&str], needles: &[&str]) {
    let csv = dir.join("out/should-not-exist.csv");
    let mut all: Vec<&str> = args.to_vec();
    let csv_s = csv.to_str().unwrap().to_string();
    all.extend(["--csv", &csv_s]);
    let (code, err) = run_in(dir, &all);
    assert_eq!(code, 2, "{args:?}: exit {code}, stderr: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: '{n}' not in: {err}");
    }
    assert!(!csv.exists(), "{args:?} wrote {}", csv.display());
    let leftovers: Vec<_> = std::fs::read_dir(dir.join("out"))
        .map(|d| d.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    assert!(leftovers.is_empty(), "left behind: {leftovers:?}");
}

fn with_models(name: &str) -> std::path::PathBuf {
    let dir = common::scratch(name);
    std::fs::create_dir_all(dir.join("models")).unwrap();
    common::copy_models(&dir.join("models"));
    std::fs::create_dir_all(dir.join("scenes")).unwrap();
    {
        let s = "bump-10kmh.toml";
        std::fs::copy(
            common::root().join("scenes").join(s),
            dir.join("scenes").join(s),
        )
        .unwrap();
    }
    dir
}

fn edit(path: &Path, from: &str, to: &str) {
    let text = std::fs::read_to_string(path).unwrap();
    assert!(text.contains(from), "{from} not in {}", path.display());
    std::fs::write(path, text.replacen(from, to, 1)).unwrap();
}

#[test]
fn unknown_preset_scenario_and_element() {
    let dir = with_models("names");
    refused(
        &dir,
        &["run", "--params", "table-9"],
        &["unknown preset 'table-9'", "table-4.2", "matlab-listing"],
    );
    refused(
        &dir,
        &["frf", "--scenario", "13"],
        &["unknown design scenario 13", "1 to 12"],
    );
    refused(
        &dir,
        &["run", "--set", "cabin_mount_middle.k=1"],
        &["cabin_mount_middle", "cabin_mount_front"],
    );
    refused(
        &dir,
        &["frf", "--set", "seat.q=1"],
        &["no field 'q'", "k (vertical rate, N/m)"],
    );
    refused(
        &dir,
        &["run", "--set", "seat.k=-5"],
        &["seat.k=-5", "must not be negative"],
    );
    refused(&dir, &["run", "--set", "seat.k=NaN"], &["finite"]);
    refused(&dir, &["run", "--set", "seat.k=inf"], &["finite"]);
    refused(
        &dir,
        &["run", "--set", "cabin.mass=0"],
        &["mass", "positive"],
    );
    refused(&dir, &["run", "--set", "seatk=5"], &["NAME.FIELD"]);
}

#[test]
fn bad_urdf_values_name_the_link_and_line() {
    let dir = with_models("urdf-mass");
    edit(
        &dir.join("models/truck.urdf"),
        "<mass value=\"1000\"/>",
        "<mass value=\"-1000\"/>",
    );
    refused(
        &dir,
        &["run"],
        &["truck.urdf:", "link 'cabin'", "mass -1000 kg"],
    );

    let dir = with_models("urdf-inertia");
    edit(
        &dir.join("models/truck.urdf"),
        "<inertia ixx=\"700\" ixy=\"0\" ixz=\"0\" iyy=\"374\" iyz=\"0\" izz=\"650\"/>",
        "<inertia ixx=\"700\" ixy=\"0\" ixz=\"0\" iyy=\"386\" iyz=\"0\" izz=\"5000\"/>",
    );
    refused(&dir, &["frf"], &["link 'cabin'", "not physical"]);

    let dir = with_models("urdf-nan");
    edit(
        &dir.join("models/truck.urdf"),
        "<mass value=\"450\"/>",
        "<mass value=\"NaN\"/>",
    );
    refused(
        &dir,
        &["frf"],
        &["truck.urdf:", "link 'front_axle'", "not a finite number"],
    );

    let dir = with_models("urdf-malformed");
    edit(&dir.join("models/truck.urdf"), "</robot>", "");
    refused(
        &dir,
        &["frf"],
        &["truck.urdf:", "ends before its XML is complete"],
    );
}

#[test]
fn missing_link_and_element_on_a_missing_link() {
    let dir = with_models("missing-link");
    let urdf = dir.join("models/truck.urdf");
    let text = std::fs::read_to_string(&urdf).unwrap();
    let a = text.find("  <!-- Co-driver's seat").unwrap();
    let b = text.find("  <!-- The four shaker plates").unwrap();
    std::fs::write(&urdf, format!("{}{}", &text[..a], &text[b..])).unwrap();
    refused(&dir, &["frf"], &["link 'codriver_seat' is missing"]);

    let dir = with_models("element-link");
    edit(
        &dir.join("models/truck.toml"),
        "child = \"driver_seat\"",
        "child = \"drivers_seat\"",
    );
    refused(
        &dir,
        &["frf"],
        &[
            "element 'seat_driver'",
            "link 'drivers_seat' does not exist",
        ],
    );

    let dir = with_models("element-negative");
    edit(
        &dir.join("models/truck.toml"),
        "k = 250000.0",
        "k = -250000.0",
    );
    refused(
        &dir,
        &["frf"],
        &[
            "truck.toml",
            "element 'suspension_rear_left'",
            "k = -250000 must not be negative",
        ],
    );
}

#[test]
fn bad_scenes_name_the_file_and_key() {
    let dir = with_models("scene");
    let scene = dir.join("scenes/bump-10kmh.toml");
    edit(&scene, "type = \"bump\"", "type = \"speed_hump\"");
    refused(
        &dir,
        &["run", "scenes/bump-10kmh.toml"],
        &["bump-10kmh.toml", "speed_hump", "bump", "iso8608"],
    );

    let dir = with_models("scene-missing");
    let scene = dir.join("scenes/bump-10kmh.toml");
    edit(&scene, "duration_s = 10.0\n", "");
    refused(
        &dir,
        &["run", "scenes/bump-10kmh.toml"],
        &["bump-10kmh.toml", "duration_s"],
    );

    let dir = with_models("scene-value");
    let scene = dir.join("scenes/bump-10kmh.toml");
    edit(&scene, "height_m = 0.1", "height_m = nan");
    refused(
        &dir,
        &["run", "scenes/bump-10kmh.toml"],
        &["bump-10kmh.toml", "height_m", "finite"],
    );

    let dir = with_models("scene-unknown-key");
    let scene = dir.join("scenes/bump-10kmh.toml");
    edit(&scene, "height_m = 0.1", "height_m = 0.1\nheigth = 2");
    refused(
        &dir,
        &["run", "scenes/bump-10kmh.toml"],
        &["bump-10kmh.toml", "heigth"],
    );

    let dir = with_models("scene-coarse");
    let scene = dir.join("scenes/bump-10kmh.toml");
    edit(&scene, "output_rate_hz = 500.0", "output_rate_hz = 20.0");
    edit(&scene, "time_step_s = 0.002", "time_step_s = 0.05");
    refused(
        &dir,
        &["run", "scenes/bump-10kmh.toml"],
        &["does not resolve the bump"],
    );

    let dir = with_models("scene-replay");
    std::fs::write(
        dir.join("scenes/rig.csv"),
        "t,front_left,front_right,rear_left,rear_right\n0,0,0,0,0\n0.5,0,x,0,0\n",
    )
    .unwrap();
    let scene = dir.join("scenes/bump-10kmh.toml");
    let text = std::fs::read_to_string(&scene).unwrap();
    let at = text.find("[[excitation]]").unwrap();
    std::fs::write(
        &scene,
        format!(
            "{}[[excitation]]\ntype = \"replay\"\nfile = \"rig.csv\"\n",
            &text[..at]
        ),
    )
    .unwrap();
    refused(
        &dir,
        &["run", "scenes/bump-10kmh.toml"],
        &["rig.csv:3", "front_right", "'x' is not a number"],
    );
}

#[test]
fn unwritable_output_is_refused_before_the_run() {
    let dir = with_models("unwritable");
    std::fs::write(dir.join("blocker"), "a file, not a folder").unwrap();
    let (code, err) = run_in(&dir, &["run", "--csv", "blocker/out.csv"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("blocker/out.csv"), "{err}");
}

#[test]
fn a_step_too_large_for_the_multibody_model_is_refused_with_the_limit() {
    let dir = with_models("step");
    let scene = dir.join("scenes/bump-10kmh.toml");
    edit(&scene, "time_step_s = 0.002", "time_step_s = 0.02");
    edit(&scene, "output_rate_hz = 500.0", "output_rate_hz = 50.0");
    edit(&scene, "speed_kmh = 10.0", "speed_kmh = 0.5");
    refused(
        &dir,
        &["run", "scenes/bump-10kmh.toml", "--model", "multibody"],
        &["time step 0.02 s is too large", "time_step_s <="],
    );
}

#[test]
fn an_unwritable_recording_path_is_refused_before_the_run() {
    let dir = with_models("rrd-blocked");
    std::fs::write(dir.join("blocker"), "a file, not a folder").unwrap();
    let t0 = std::time::Instant::now();
    let (code, err) = run_in(&dir, &["run", "--rrd", "blocker/run.rrd"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("blocker/run.rrd"), "{err}");
    assert!(!dir.join("out").exists());
    // Refused at once, not after a simulation.
    assert!(t0.elapsed().as_secs_f64() < 5.0);
}

/// The studies refuse bad grids, limits, models and parameters before any work, with
/// exit code 2, and write neither the CSV nor the charts' folder.
#[test]
fn studies_refuse_bad_ranges_limits_and_parameters() {
    let dir = with_models("studies");
    let plot = |args: &[&'static str]| -> Vec<&'static str> {
        let mut v = args.to_vec();
        v.extend(["--plot", "charts"]);
        v
    };
    for (args, needles) in [
        (
            vec!["sweep", "--k", "90000:20000:5", "--c", "500:1000:2"],
            vec!["--k", "inverted"],
        ),
        (
            vec!["sweep", "--k", "20000:90000:0", "--c", "500:1000:2"],
            vec!["--k", "empty"],
        ),
        (
            vec!["sweep", "--k", "20000:90000:5", "--c", "7:7:4"],
            vec!["--c", "empty range"],
        ),
        (
            vec![
                "sweep",
                "--k",
                "20000:200000:100",
                "--c",
                "500:10000:100",
                "--model",
                "multibody",
            ],
            vec!["10000 designs exceed the limit of 2500", "--model linear"],
        ),
        (
            vec![
                "sweep",
                "--k",
                "20000:90000:5",
                "--c",
                "500:1000:2",
                "--set",
                "cabin_mount_front.q=3",
            ],
            vec!["no field 'q'"],
        ),
        (
            vec![
                "sweep",
                "--k",
                "20000:90000:5",
                "--c",
                "500:1000:2",
                "--set",
                "cabin_mount_middle.k=3",
            ],
            vec!["cabin_mount_middle"],
        ),
        (
            vec![
                "sweep",
                "--k",
                "20000:90000:5",
                "--c",
                "500:1000:2",
                "--road",
                "iso8608",
                "--class",
                "Z",
            ],
            vec!["'Z'", "ISO 8608"],
        ),
        (
            vec!["scenarios", "--models", "linear,flexible"],
            vec!["unknown model 'flexible'"],
        ),
        (vec!["scenarios", "--only", "13"], vec!["13"]),
        (
            vec!["compare", "--heights-m", "0.1,-0.2"],
            vec!["bump heights", "-0.2"],
        ),
        (
            vec!["compare", "--speeds-kmh", "0"],
            vec!["speeds", "0 km/h"],
        ),
    ] {
        let all = plot(&args);
        refused(&dir, &all, &needles);
        assert!(
            !dir.join("charts").exists(),
            "{args:?} made the charts folder"
        );
    }
}
