//! A small WebDriver client (W3C protocol over HTTP, by ureq) for the explorer's
//! real-browser test and benchmark, and the explorer server itself as a child process.
#![allow(dead_code)]

use std::io::BufRead;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

/// The explorer, started with `--port 0`; killed when dropped.
pub struct Explorer {
    child: Child,
    /// `http://127.0.0.1:PORT`.
    pub url: String,
}

impl Explorer {
    pub fn start(binary: &Path, dir: &Path) -> Self {
        let mut child = Command::new(binary)
            .args(["explore", "--port", "0"])
            .current_dir(dir)
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("truckride explore starts");
        let mut line = String::new();
        std::io::BufReader::new(child.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        let url = line
            .trim()
            .strip_prefix("listening on ")
            .unwrap_or_else(|| panic!("the first line is not 'listening on URL': {line}"))
            .to_string();
        Explorer { child, url }
    }

    /// Stops it with SIGINT and waits: it must exit cleanly (status 0).
    pub fn interrupt(mut self) -> std::process::ExitStatus {
        let _ = Command::new("kill")
            .args(["-INT", &self.child.id().to_string()])
            .status();
        let status = self.child.wait().unwrap();
        std::mem::forget(self);
        status
    }
}

impl Drop for Explorer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// An agent that reads 4xx and 5xx answers instead of failing on them.
pub fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .build()
        .into()
}

/// Chromium and its driver, when this machine has them.
pub fn browser() -> Result<(String, String), String> {
    let find = |names: &[&str]| {
        names.iter().find_map(|n| {
            let out = Command::new("which").arg(n).output().ok()?;
            out.status
                .success()
                .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
        })
    };
    let chromium = find(&["chromium", "chromium-browser", "google-chrome"])
        .ok_or("no chromium on the PATH (Debian: apt-get install chromium)")?;
    let driver = find(&["chromedriver"])
        .ok_or("no chromedriver on the PATH (Debian: apt-get install chromium-driver)")?;
    Ok((chromium, driver))
}

/// A chromedriver and one headless browser session.
pub struct Browser {
    driver: Child,
    base: String,
    agent: ureq::Agent,
}

impl Browser {
    pub fn start(chromium: &str, driver: &str) -> Self {
        let port = std::net::TcpListener::bind("127.0.0.1:0")
            .unwrap()
            .local_addr()
            .unwrap()
            .port();
        let child = Command::new(driver)
            .arg(format!("--port={port}"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("chromedriver starts");
        let root = format!("http://127.0.0.1:{port}");
        let agent = agent();
        let started = Instant::now();
        while agent.get(&format!("{root}/status")).call().is_err() {
            assert!(
                started.elapsed() < Duration::from_secs(30),
                "chromedriver did not answer"
            );
            std::thread::sleep(Duration::from_millis(100));
        }
        let caps = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {
                "binary": chromium,
                "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1600,1500"],
            }
        }}});
        let v = post(&agent, &format!("{root}/session"), &caps);
        let id = v["value"]["sessionId"]
            .as_str()
            .unwrap_or_else(|| panic!("no session: {v}"))
            .to_string();
        Browser {
            driver: child,
            base: format!("{root}/session/{id}"),
            agent,
        }
    }

    fn post(&self, path: &str, body: Value) -> Value {
        post(&self.agent, &format!("{}{path}", self.base), &body)
    }

    pub fn goto(&self, url: &str) {
        self.post("/url", json!({ "url": url }));
    }

    /// Runs `script` in the page (its `return` value).
    pub fn eval(&self, script: &str) -> Value {
        self.post("/execute/sync", json!({"script": script, "args": []}))["value"].clone()
    }

    pub fn find(&self, css: &str) -> String {
        let v = self.post("/element", json!({"using": "css selector", "value": css}));
        v["value"]
            .as_object()
            .and_then(|o| o.values().next())
            .and_then(Value::as_str)
            .unwrap_or_else(|| panic!("no element {css}: {v}"))
            .to_string()
    }

    pub fn click(&self, css: &str) {
        let e = self.find(css);
        self.post(&format!("/element/{e}/click"), json!({}));
    }

    /// Clears a field and types `text` into it, then Tab (the change event).
    pub fn type_into(&self, css: &str, text: &str) {
        let e = self.find(css);
        self.post(&format!("/element/{e}/clear"), json!({}));
        self.post(
            &format!("/element/{e}/value"),
            json!({ "text": format!("{text}\u{E004}") }),
        );
    }

    /// Waits until `script` returns true.
    pub fn wait_for(&self, script: &str, timeout: Duration, what: &str) {
        let started = Instant::now();
        loop {
            if self.eval(script) == json!(true) {
                return;
            }
            if started.elapsed() > timeout {
                let error = self.eval("return document.getElementById('error').textContent");
                panic!("timed out waiting for {what} (page error: {error})");
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    /// A PNG of the page.
    pub fn screenshot(&self) -> Vec<u8> {
        let v = self
            .agent
            .get(&format!("{}/screenshot", self.base))
            .call()
            .unwrap()
            .body_mut()
            .read_json::<Value>()
            .unwrap();
        decode_base64(v["value"].as_str().unwrap())
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        let _ = self.agent.delete(&self.base).call();
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

fn post(agent: &ureq::Agent, url: &str, body: &Value) -> Value {
    let mut r = agent.post(url).send_json(body).unwrap();
    let v: Value = r.body_mut().read_json().unwrap();
    assert!(
        r.status().is_success(),
        "WebDriver {url}: {} {v}",
        r.status()
    );
    v
}

/// The screenshot's standard base64.
fn decode_base64(s: &str) -> Vec<u8> {
    use base64::Engine as _;
    base64::engine::general_purpose::STANDARD
        .decode(s)
        .expect("the screenshot is base64")
}
