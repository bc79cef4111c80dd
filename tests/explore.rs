//! The design explorer: its API answers what the CLI prints, refuses hundreds of
//! malformed requests with a 4xx and a message and keeps answering, and its page works
//! in a real browser (headless Chromium through WebDriver).

mod common;
#[path = "common/webdriver.rs"]
mod webdriver;

use std::time::Duration;

use serde_json::Value;
use webdriver::{Browser, Explorer, agent, browser};

fn binary() -> &'static std::path::Path {
    std::path::Path::new(env!("CARGO_BIN_EXE_truckride"))
}

fn cli_json(args: &[&str]) -> Value {
    let (code, stdout, stderr) = common::truckride_in(&common::root(), args);
    assert_eq!(code, 0, "{stderr}");
    serde_json::from_str(&stdout).unwrap()
}

fn get(url: &str) -> (u16, Value) {
    let mut r = agent().get(url).call().unwrap();
    let status = r.status().as_u16();
    let text = r.body_mut().read_to_string().unwrap_or_default();
    (
        status,
        serde_json::from_str(&text).unwrap_or(Value::String(text)),
    )
}

#[test]
fn the_api_answers_exactly_what_the_cli_prints_for_the_same_design() {
    let server = Explorer::start(binary(), &common::root());
    let u = &server.url;
    let set = "cabin_mount_front.k=25000";
    let (s, modes) = get(&format!("{u}/api/modes?set={set}&scenario=3"));
    assert_eq!(s, 200, "{modes}");
    assert_eq!(
        modes,
        cli_json(&["modes", "--set", set, "--scenario", "3", "--json"])
    );
    let (s, modes3d) = get(&format!("{u}/api/modes?set={set}&model=multibody"));
    assert_eq!(s, 200, "{modes3d}");
    assert_eq!(
        modes3d,
        cli_json(&["modes", "--set", set, "--model", "multibody", "--json"])
    );
    let (s, frf) = get(&format!(
        "{u}/api/frf?set={set}&input=both&output=seat&quantity=acceleration&fmin=0.5&fmax=15&points=50&speed_kmh=40"
    ));
    assert_eq!(s, 200, "{frf}");
    assert_eq!(
        frf,
        cli_json(&[
            "frf",
            "--set",
            set,
            "--input",
            "both",
            "--output",
            "seat",
            "--quantity",
            "acceleration",
            "--fmin",
            "0.5",
            "--fmax",
            "15",
            "--points",
            "50",
            "--speed-kmh",
            "40",
            "--json",
        ])
    );
    let (s, params) = get(&format!("{u}/api/params?preset=matlab-listing"));
    assert_eq!(s, 200);
    assert_eq!(
        params,
        cli_json(&["params", "--params", "matlab-listing", "--json"])
    );
    // Seat a_w on the scene (the half truck in time) as `run` gives it, and on the ISO
    // road as the sweep's frequency domain gives it.
    let (s, comfort) = get(&format!(
        "{u}/api/comfort?set=seat.c=1500&scene=bump-10kmh.toml&class=C&speed_kmh=60"
    ));
    assert_eq!(s, 200, "{comfort}");
    let run = cli_json(&[
        "run",
        "scenes/bump-10kmh.toml",
        "--model",
        "linear",
        "--set",
        "seat.c=1500",
        "--json",
        "--rrd",
        "/dev/null",
    ]);
    let time = comfort["time_domain"]["a_w_m_s2"].as_f64().unwrap();
    assert_eq!(
        time,
        run["models"]["linear"]["seat"]["a_w_m_s2"]
            .as_f64()
            .unwrap()
    );
    let sweep = cli_json(&[
        "sweep",
        "--road",
        "iso8608",
        "--class",
        "C",
        "--speed-kmh",
        "60",
        "--set",
        "seat.c=1500",
        "--k",
        "20000:40000:2",
        "--c",
        "500:900:2",
        "--no-cross-check",
        "--json",
    ]);
    let iso = comfort["frequency_domain"]["a_w_m_s2"].as_f64().unwrap();
    let base = sweep["base"]["a_w_m_s2"].as_f64().unwrap();
    assert!(
        common::relative_error(iso, base) < 1e-9,
        "{iso} against {base}"
    );
    let status = server.interrupt();
    assert!(
        status.success(),
        "explore did not stop cleanly on SIGINT: {status}"
    );
}

#[test]
fn hundreds_of_malformed_requests_get_a_4xx_with_a_message_and_the_server_keeps_answering() {
    let server = Explorer::start(binary(), &common::root());
    let u = &server.url;
    let endpoints = [
        "modes", "frf", "params", "fields", "comfort", "map", "export",
    ];
    let mut requests: Vec<(&str, String)> = Vec::new();
    let bad_sets = [
        "x",
        "seat.k",
        "seat.k=abc",
        "seat.k=NaN",
        "seat.k=nan",
        "seat.k=inf",
        "seat.k=-1",
        "seat.q=1",
        "nothing.k=1",
        "cabin.mass=0",
        "cabin.mass=-5",
        "=5",
        "seat.k=1e400",
        "plate_front_left.mass=5",
        "seat.travel_m=nan",
    ];
    for e in endpoints.iter().chain(&["run3d"]) {
        let method = if *e == "run3d" { "POST" } else { "GET" };
        for s in bad_sets {
            requests.push((method, format!("/api/{e}?set={}", urlencode(s))));
        }
        for n in ["0", "13", "-1", "abc", "1.5", ""] {
            requests.push((method, format!("/api/{e}?scenario={n}")));
        }
        for p in ["nope", "", "table-4.2&preset=matlab-listing"] {
            requests.push((method, format!("/api/{e}?preset={p}")));
        }
        for k in [
            "bogus=1",
            "csv=/tmp/x.csv",
            "truck=/etc/passwd",
            "json=1",
            "plot=/tmp",
            "rrd=/dev/null",
        ] {
            requests.push((method, format!("/api/{e}?{k}")));
        }
    }
    for q in [
        "points=0",
        "points=10000000",
        "fmin=-1",
        "fmin=nan",
        "fmax=0",
        "fmin=5&fmax=1",
        "input=sideways",
        "output=nothing",
        "quantity=jerk",
        "spacing=x",
        "model=flexible",
        "speed_kmh=-5",
        "points=abc",
        // Round 3: a band far past the ride's.
        "fmax=1e9",
        "fmax=1001",
    ] {
        requests.push(("GET", format!("/api/frf?{q}")));
    }
    // Round 3: a design map of 1e12 points, on every endpoint that takes its axes.
    for e in ["comfort", "map", "export"] {
        for q in ["k=1:2:1000000&c=1:2:1000000", "k=20000:200000:61"] {
            requests.push(("GET", format!("/api/{e}?{q}")));
        }
    }
    for e in ["comfort", "map", "export", "run3d"] {
        let method = if e == "run3d" { "POST" } else { "GET" };
        for q in [
            "scene=../models/truck.toml",
            "scene=/etc/passwd",
            "scene=nothing.toml",
            "scene=..%2Fscenes%2Fbump-10kmh.toml",
            "scene=",
            "class=Z",
            "speed_kmh=-5",
            "speed_kmh=nan",
            "speed_kmh=1e9",
            "speed_kmh=abc",
        ] {
            requests.push((method, format!("/api/{e}?{q}")));
        }
    }
    for q in [
        "k=1:2",
        "k=200000:20000:4",
        "k=20000:200000:1000",
        "c=x",
        "c=500:10000:0",
        "k=-5:10:3",
    ] {
        requests.push(("GET", format!("/api/map?{q}")));
    }
    for p in [
        "/api/jobs/abc",
        "/api/jobs/99999",
        "/api/jobs/99999/rrd",
        "/api/nothing",
        "/etc/passwd",
        "/../Cargo.toml",
    ] {
        requests.push(("GET", p.to_string()));
    }
    requests.push(("POST", "/api/jobs/99999/open".into()));
    let a = agent();
    let mut count = 0;
    for (method, path) in &requests {
        let url = format!("{u}{path}");
        let mut r = match *method {
            "POST" => a.post(&url).send_empty().unwrap(),
            _ => a.get(&url).call().unwrap(),
        };
        let status = r.status().as_u16();
        let body = r.body_mut().read_to_string().unwrap_or_default();
        assert!(
            (400..500).contains(&status),
            "{method} {path}: {status} {body}"
        );
        let v: Value = serde_json::from_str(&body)
            .unwrap_or_else(|_| panic!("{method} {path}: not JSON: {body}"));
        assert!(
            v["error"].as_str().is_some_and(|m| m.len() > 5),
            "{method} {path}: {body}"
        );
        count += 1;
    }
    // Scene files that are not scene files, and a body beyond the limit.
    for body in [
        "this is = not [toml",
        "preset = 5",
        "scenario = \"x\"",
        "scenario = 99",
        "[set]\n\"seat.k\" = \"a\"",
        "[set]\n\"nothing.k\" = 1.0",
        "set = 3",
    ] {
        let mut r = a.post(&format!("{u}/api/load")).send(body).unwrap();
        let status = r.status().as_u16();
        let text = r.body_mut().read_to_string().unwrap_or_default();
        assert!(
            (400..500).contains(&status),
            "load {body:?}: {status} {text}"
        );
        count += 1;
    }
    // Just beyond the limit (a much larger body may still be in flight when the server
    // answers and closes, which the client then sees as a broken connection).
    let huge = "a".repeat(300_000);
    let mut r = a.post(&format!("{u}/api/load")).send(&huge).unwrap();
    assert_eq!(r.status().as_u16(), 413);
    let v: Value = r.body_mut().read_json().unwrap();
    assert!(v["error"].as_str().unwrap().contains("limit"), "{v}");
    count += 1;
    eprintln!("{count} malformed requests, each refused with a 4xx");
    assert!(count >= 250, "{count}");
    let (s, v) = get(&format!("{u}/api/modes"));
    assert_eq!(s, 200, "{v}");
    assert!(v["seat_damped_hz"].as_f64().is_some());
}

fn urlencode(s: &str) -> String {
    s.bytes()
        .map(|b| match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'.' | b'_' | b'-' => (b as char).to_string(),
            _ => format!("%{b:02X}"),
        })
        .collect()
}

#[test]
fn in_a_real_browser_the_page_follows_a_design_picks_scenarios_and_runs_3d() {
    let (chromium, driver) = match browser() {
        Ok(b) => b,
        Err(why) => {
            if std::env::var_os("TRUCKRIDE_REQUIRE_BROWSER").is_some() {
                panic!("TRUCKRIDE_REQUIRE_BROWSER is set but {why}");
            }
            eprintln!("SKIPPED the real-browser test: {why}");
            return;
        }
    };
    let server = Explorer::start(binary(), &common::root());
    let b = Browser::start(&chromium, &driver);
    b.goto(&format!("{}/", server.url));
    let ready = "return document.getElementById('status').textContent === 'ready'";
    b.wait_for(ready, Duration::from_secs(60), "the page to load");
    let before = b.eval("return document.getElementById('frf').toDataURL()");

    // The front cab-mount rate: the seat frequency shown becomes the CLI's.
    let expected =
        cli_json(&["modes", "--set", "cabin_mount_front.k=25000", "--json"])["seat_damped_hz"]
            .as_f64()
            .unwrap();
    b.type_into("#field-cabin_mount_front-k", "25000");
    b.wait_for(
        &format!(
            "return Number(document.getElementById('seat-hz').dataset.value) === {expected:?}"
        ),
        Duration::from_secs(30),
        "the seat frequency of the new design",
    );
    b.wait_for(ready, Duration::from_secs(30), "the redraw");
    let after = b.eval("return document.getElementById('frf').toDataURL()");
    assert_ne!(before, after, "the FRF chart did not change");
    let live_ms = b.eval("return Number(document.getElementById('latency').dataset.ms)");
    let map_ms = b.eval("return Number(document.getElementById('map-latency').dataset.ms)");
    eprintln!(
        "in the browser: live panel redrawn {live_ms} ms after the input; design map (40 x 40) {map_ms} ms"
    );

    // A Table 4.3 scenario button sets the cab mounts to the scenario's values.
    let base = cli_json(&["params", "--json"])["parameters"]["k_n_m"][4]
        .as_f64()
        .unwrap();
    let (n, k5) = (1..=12)
        .map(|n: u32| {
            let v = cli_json(&["params", "--scenario", &n.to_string(), "--json"]);
            (n, v["parameters"]["k_n_m"][4].as_f64().unwrap())
        })
        .find(|(_, k)| *k != 25000.0 && *k != base)
        .expect("a scenario with other front mounts");
    b.click(&format!("#scenario-{n}"));
    b.wait_for(
        &format!(
            "return Number(document.getElementById('field-cabin_mount_front-k').value) === {k5:?}"
        ),
        Duration::from_secs(30),
        "the scenario's front mount rate in its field",
    );
    b.wait_for(ready, Duration::from_secs(30), "the redraw");

    // A click on the design map picks the design under it.
    b.click("#map");
    b.wait_for(
        &format!(
            "return Number(document.getElementById('field-cabin_mount_front-k').value) !== {k5:?}"
        ),
        Duration::from_secs(30),
        "the design picked on the map",
    );
    let picked =
        b.eval("return Number(document.getElementById('field-cabin_mount_front-k').value)");
    let picked = picked.as_f64().unwrap();
    assert!((20000.0..=200000.0).contains(&picked), "{picked}");
    b.wait_for(ready, Duration::from_secs(30), "the redraw");

    // The 3D run of the design, in the background, then both models on the page.
    b.click("#run3d");
    b.wait_for(
        "return ['done', 'failed'].includes(document.getElementById('run-status').dataset.state)",
        Duration::from_secs(300),
        "the 3D run",
    );
    let state = b.eval("return document.getElementById('run-status').textContent");
    assert_eq!(state, Value::String("done".into()));
    let rows = b.eval("return document.querySelectorAll('#run-summary tr').length");
    assert_eq!(rows, Value::from(3), "a header and both models");
    let link = b.eval("return document.getElementById('rrd-link').hidden");
    assert_eq!(link, Value::Bool(false));
    let href = b.eval("return document.getElementById('rrd-link').getAttribute('href')");
    let (s, _) = {
        let mut r = agent()
            .get(&format!("{}{}", server.url, href.as_str().unwrap()))
            .call()
            .unwrap();
        let n = r.body_mut().read_to_vec().unwrap().len();
        (r.status().as_u16(), n)
    };
    assert_eq!(s, 200);

    let png = b.screenshot();
    assert!(png.starts_with(b"\x89PNG"));
    let shot = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("explore-page.png");
    std::fs::write(&shot, &png).unwrap();
    eprintln!("screenshot of the page: {}", shot.display());
}

/// Sends raw bytes on a connection of its own; the answer's status and JSON body, and how
/// long it took.
fn raw(url: &str, request: &[u8], wait: Duration) -> (u16, Value, Duration) {
    use std::io::{Read, Write};
    let addr = url.trim_start_matches("http://");
    let mut s = std::net::TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(wait)).unwrap();
    let started = std::time::Instant::now();
    s.write_all(request).unwrap();
    let mut answer = Vec::new();
    let _ = s.read_to_end(&mut answer);
    let took = started.elapsed();
    let text = String::from_utf8_lossy(&answer).into_owned();
    let status = text
        .split(' ')
        .nth(1)
        .and_then(|c| c.parse().ok())
        .unwrap_or(0);
    let body = text.split("\r\n\r\n").nth(1).unwrap_or_default();
    (
        status,
        serde_json::from_str(body).unwrap_or(Value::String(body.into())),
        took,
    )
}

/// What the HTTP layer refuses before a handler sees it is answered in JSON too (a wrong
/// method, a query or headers too long, a request that is not HTTP, both Content-Length
/// and Transfer-Encoding); a body that never arrives is answered 408 within the body
/// timeout, and the server answers other requests meanwhile.
#[test]
fn the_http_layer_answers_in_json_and_a_body_that_never_arrives_times_out() {
    let server = Explorer::start(binary(), &common::root());
    let u = &server.url;
    let long = Duration::from_secs(30);
    let cases: Vec<(Vec<u8>, u16, &str)> = vec![
        (b"DELETE /api/modes HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n".to_vec(), 405, "DELETE"),
        (
            b"PUT /api/load HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\nConnection: close\r\n\r\n".to_vec(),
            405,
            "PUT",
        ),
        (
            [b"GET /api/modes?set=".as_slice(), &vec![b'x'; 200_000], b" HTTP/1.1\r\nHost: x\r\n\r\n"].concat(),
            414,
            "too long",
        ),
        (
            [b"GET /api/modes HTTP/1.1\r\nHost: x\r\nX-A: ".as_slice(), &vec![b'y'; 600_000], b"\r\n\r\n"].concat(),
            431,
            "headers",
        ),
        (b"NOT HTTP\r\n\r\n".to_vec(), 400, "HTTP"),
        (
            b"POST /api/load HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n".to_vec(),
            400,
            "Transfer-Encoding",
        ),
    ];
    for (request, status, needle) in cases {
        let (s, body, _) = raw(u, &request, long);
        assert_eq!(s, status, "{body}");
        let msg = body["error"]
            .as_str()
            .unwrap_or_else(|| panic!("no JSON error: {body}"));
        assert!(msg.contains(needle), "{msg}");
    }
    // A body announced and never sent: 408 after the body timeout, while a second
    // request on another connection is answered at once.
    let slow = {
        let u = u.clone();
        std::thread::spawn(move || {
            raw(
                &u,
                b"POST /api/load HTTP/1.1\r\nHost: x\r\nContent-Length: 100\r\n\r\nabc",
                Duration::from_secs(60),
            )
        })
    };
    std::thread::sleep(Duration::from_millis(300));
    let (s, _, took) = raw(
        u,
        b"GET /api/info HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n",
        long,
    );
    assert_eq!(s, 200);
    assert!(took < Duration::from_secs(5), "{took:?}");
    let (s, body, took) = slow.join().unwrap();
    assert_eq!(s, 408, "{body}");
    assert!(
        body["error"].as_str().unwrap().contains("did not arrive"),
        "{body}"
    );
    assert!(
        took >= Duration::from_secs(9) && took < Duration::from_secs(30),
        "{took:?}"
    );
    assert!(server.interrupt().success());
}

/// The page's fields, presets and scenarios are the loaded truck's own: on the full truck
/// its presets file's names, its dampers' rebound and compression dampings beside its
/// leaf springs' rates (not a damping on the leaf spring under the damper's name).
/// The keys of the explorer's `/api/fields` answer.
fn field_keys(fields: &Value) -> Vec<&str> {
    fields["fields"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["key"].as_str().unwrap())
        .collect()
}

/// The explorer on a truck and a scene folder of the repository: its process and URL.
fn explorer_on(truck: &std::path::Path, scenes: &str) -> (std::process::Child, String) {
    let mut child = std::process::Command::new(binary())
        .args(["explore", "--port", "0", "--scenes", scenes, "--truck"])
        .arg(truck)
        .current_dir(common::root())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    std::io::BufRead::read_line(
        &mut std::io::BufReader::new(child.stdout.take().unwrap()),
        &mut line,
    )
    .unwrap();
    let url = line.trim().trim_start_matches("listening on ").to_string();
    (child, url)
}

/// On the 6x4 tractor the explorer answers as the CLI does: the 8-DOF half truck's and
/// the 3D truck's modes, the seat's FRF to one drive axle, its fields the tandem's groups,
/// and a scene's seat a_w in time.
#[test]
fn on_a_three_axle_truck_the_api_answers_as_the_cli() {
    let truck = common::root().join("models/tractor-6x4/truck.toml");
    let t = truck.to_str().unwrap();
    let (mut child, u) = explorer_on(&truck, "scenes/tractor-6x4");
    let (s, modes) = get(&format!("{u}/api/modes"));
    let (s3, modes3d) = get(&format!("{u}/api/modes?model=multibody"));
    let (sf, frf) = get(&format!(
        "{u}/api/frf?input=drive_2&output=seat&quantity=acceleration&fmin=0.5&fmax=15&points=40"
    ));
    let (sk, fields) = get(&format!("{u}/api/fields"));
    let (sc, comfort) = get(&format!(
        "{u}/api/comfort?scene=bump-10kmh.toml&class=C&speed_kmh=60"
    ));
    let _ = child.kill();
    let _ = child.wait();
    assert_eq!(
        (s, s3, sf, sk, sc),
        (200, 200, 200, 200, 200),
        "{modes} {frf} {comfort}"
    );
    assert_eq!(modes, cli_json(&["modes", "--truck", t, "--json"]));
    assert_eq!(modes["modes"].as_array().unwrap().len(), 8, "{modes}");
    assert_eq!(
        modes3d,
        cli_json(&["modes", "--truck", t, "--model", "multibody", "--json"])
    );
    assert_eq!(
        frf,
        cli_json(&[
            "frf",
            "--truck",
            t,
            "--input",
            "drive_2",
            "--output",
            "seat",
            "--quantity",
            "acceleration",
            "--fmin",
            "0.5",
            "--fmax",
            "15",
            "--points",
            "40",
            "--json",
        ])
    );
    let keys = field_keys(&fields);
    for k in [
        "suspension_drive_1.k",
        "tyre_drive_2.k",
        "cabin_mount_front.k",
    ] {
        assert!(keys.contains(&k), "{k} not in {keys:?}");
    }
    let run = cli_json(&[
        "run",
        "scenes/tractor-6x4/bump-10kmh.toml",
        "--model",
        "linear",
        "--json",
        "--rrd",
        "/dev/null",
    ]);
    assert_eq!(
        comfort["time_domain"]["a_w_m_s2"].as_f64().unwrap(),
        run["models"]["linear"]["seat"]["a_w_m_s2"]
            .as_f64()
            .unwrap()
    );
}

#[test]
fn the_fields_are_the_loaded_trucks() {
    let truck = common::root().join("models/full-truck/truck.toml");
    let (mut child, url) = explorer_on(&truck, "scenes/full-truck");
    let (s, v) = get(&format!("{url}/api/fields"));
    let _ = child.kill();
    let _ = child.wait();
    assert_eq!(s, 200, "{v}");
    let presets: Vec<&str> = v["presets"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p.as_str().unwrap())
        .collect();
    let d = truckride::vehicle::Description::load(&truck).unwrap();
    let own: Vec<&str> = d.presets().iter().map(|p| p.name.as_str()).collect();
    assert_eq!(presets, own);
    assert!(!presets.contains(&"matlab-listing"), "{presets:?}");
    let keys = field_keys(&v);
    for k in [
        "damper_front.c_rebound",
        "damper_front.c_compression",
        "suspension_front.k",
        "cabin.mass",
    ] {
        assert!(keys.contains(&k), "{k} not in {keys:?}");
    }
    // Every field is one that --set takes on this truck, with its value.
    for f in v["fields"].as_array().unwrap() {
        let key = f["key"].as_str().unwrap();
        let value = f["value"].as_f64().unwrap_or_else(|| panic!("{key}: {f}"));
        let o = truckride::vehicle::Override::parse(&format!("{key}={value}"), "test").unwrap();
        let mut t = d.base().clone();
        o.apply(&mut t).unwrap_or_else(|e| panic!("{key}: {e}"));
    }
}
