//! The explorer's speed as a user meets it, measured in a real browser (headless
//! Chromium through WebDriver): from the input of a field to the redrawn live panel
//! (modes, both FRFs, comfort on the scene and the ISO road), and the design map of
//! 40 x 40 cab-mount designs in the frequency domain. Targets (the explorer issue): the
//! live panel within 100 ms, the map within 200 ms. Needs chromium and chromedriver.

#[path = "../tests/common/webdriver.rs"]
mod webdriver;

use std::time::Duration;

fn main() {
    let (chromium, driver) = match webdriver::browser() {
        Ok(b) => b,
        Err(why) => {
            println!("explore bench skipped: {why}");
            return;
        }
    };
    let server = webdriver::Explorer::start(
        std::path::Path::new(env!("CARGO_BIN_EXE_truckride")),
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")),
    );
    let b = webdriver::Browser::start(&chromium, &driver);
    b.goto(&format!("{}/", server.url));
    let ready = "return document.getElementById('status').textContent === 'ready'";
    b.wait_for(ready, Duration::from_secs(60), "the page");
    let (mut live, mut map) = (Vec::new(), Vec::new());
    for i in 0..20 {
        // A cab-mount rate: the live panel only (the map sweeps the mounts).
        b.type_into(
            "#field-cabin_mount_front-k",
            &format!("{}", 30000 + 5000 * i),
        );
        b.wait_for(&format!("return document.getElementById('status').textContent === 'ready' && document.getElementById('set-options').textContent.includes('cabin_mount_front.k={}')", 30000 + 5000 * i), Duration::from_secs(30), "the live panel");
        live.push(
            b.eval("return Number(document.getElementById('latency').dataset.ms)")
                .as_f64()
                .unwrap(),
        );
        // The seat rate: the live panel and a new design map.
        let before = b.eval("return document.getElementById('map-latency').textContent");
        b.type_into("#field-seat-k", &format!("{}", 9000 + 100 * i));
        b.wait_for(
            &format!("return document.getElementById('map-latency').textContent !== {before}"),
            Duration::from_secs(30),
            "the design map",
        );
        b.wait_for(ready, Duration::from_secs(30), "the redraw");
        map.push(
            b.eval("return Number(document.getElementById('map-latency').dataset.ms)")
                .as_f64()
                .unwrap(),
        );
    }
    let stats = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        (v[v.len() / 2], v[v.len() * 9 / 10], v[v.len() - 1])
    };
    let (lm, l90, lmax) = stats(&mut live);
    let (mm, m90, mmax) = stats(&mut map);
    println!(
        "live panel, input to redrawn page: median {lm:.0} ms, 90 % {l90:.0} ms, max {lmax:.0} ms (target 100 ms)"
    );
    println!(
        "design map 40 x 40, request to painted map: median {mm:.0} ms, 90 % {m90:.0} ms, max {mmax:.0} ms (target 200 ms)"
    );
}
