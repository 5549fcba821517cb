//! The rigging explorer in headless Chromium, driven over WebDriver
//! (Debian's `chromium` and `chromium-driver`; `.ci/run` installs both).
//!
//! WebDriver is spoken as plain JSON over HTTP to `chromedriver` with the
//! tests' own small HTTP client: the dozen commands used here (session,
//! navigate, find, keys, pointer actions, script, screenshot) are a few lines
//! each, and a client crate would add a second HTTP stack and an async
//! runtime to the test build for no gain in what is checked.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed unwrap is a failed test
mod common;

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use base64::Engine as _;
use common::{gate_only_eight, lw2x, program, rowdyn, target_dir, Client, Served};
use serde_json::{json, Value};

/// The W3C name of an element reference.
const ELEMENT: &str = "element-6066-11e4-a52e-4f735466cecf";

/// A Chromium session driven by `chromedriver`; both end on drop.
struct Browser {
    driver: Child,
    client: Client,
    session: String,
}

impl Browser {
    /// Starts Chromium with a fresh profile `profile` (one per test: tests run in parallel).
    fn start(chromedriver: &Path, chromium: &Path, downloads: &Path, profile: &str) -> Browser {
        let port = std::net::TcpListener::bind("127.0.0.1:0").and_then(|l| l.local_addr()).expect("free port").port();
        let driver = Command::new(chromedriver)
            .arg(format!("--port={port}"))
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("start chromedriver");
        let addr = std::net::SocketAddr::from(([127, 0, 0, 1], port));
        let mut client = Client::new(addr);
        let start = Instant::now();
        loop {
            if let Ok(r) = client.send("GET", "/status", &[], b"") {
                if r.status == 200 && r.json()["value"]["ready"] == true {
                    break;
                }
            }
            assert!(start.elapsed() < Duration::from_secs(30), "chromedriver did not become ready");
            std::thread::sleep(Duration::from_millis(100));
        }
        // A fresh profile, by a path without `..` (Chromium and chromedriver
        // resolve it differently otherwise).
        let profile = target_dir().join(profile);
        let _ = std::fs::remove_dir_all(&profile);
        std::fs::create_dir_all(&profile).expect("profile dir");
        let profile = profile.canonicalize().expect("profile path");
        let capabilities = json!({"capabilities": {"alwaysMatch": {
            "browserName": "chrome",
            "goog:chromeOptions": {
                "binary": chromium.display().to_string(),
                "args": [
                    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                    "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
                    "--window-size=1400,1700", format!("--user-data-dir={}", profile.display()),
                ],
                "prefs": {
                    "download.default_directory": downloads.display().to_string(),
                    "download.prompt_for_download": false,
                    "download.directory_upgrade": true,
                },
            },
        }}});
        let r = client.post_json("/session", &capabilities.to_string());
        let mut browser = Browser { driver, client, session: String::new() };
        assert_eq!(r.status, 200, "new session: {}", r.text());
        browser.session = r.json()["value"]["sessionId"].as_str().expect("session id").to_owned();
        browser
    }

    fn command(&mut self, method: &str, path: &str, body: &Value) -> Value {
        let url = format!("/session/{}{path}", self.session);
        let r = if method == "GET" { self.client.get(&url) } else { self.client.post_json(&url, &body.to_string()) };
        assert_eq!(r.status, 200, "{method} {path}: {}", r.text());
        r.json()["value"].clone()
    }

    fn go(&mut self, url: &str) {
        self.command("POST", "/url", &json!({ "url": url }));
    }

    fn script(&mut self, source: &str) -> Value {
        self.command("POST", "/execute/sync", &json!({ "script": source, "args": [] }))
    }

    fn find(&mut self, css: &str) -> String {
        let v = self.command("POST", "/element", &json!({ "using": "css selector", "value": css }));
        v[ELEMENT].as_str().unwrap_or_else(|| panic!("no element {css}: {v}")).to_owned()
    }

    fn text(&mut self, css: &str) -> String {
        let id = self.find(css);
        self.command("GET", &format!("/element/{id}/text"), &Value::Null).as_str().unwrap_or_default().to_owned()
    }

    fn actions(&mut self, actions: Value) {
        self.command("POST", "/actions", &json!({ "actions": actions }));
    }

    /// Waits until the page has shown the answer to its latest request.
    fn settle(&mut self, what: &str) {
        let start = Instant::now();
        loop {
            let s = self.script("return [document.body.dataset.state, document.getElementById('status').textContent];");
            match s[0].as_str() {
                Some("ready") => return,
                Some("error") => panic!("{what}: the page reports an error: {}", s[1]),
                _ => {}
            }
            assert!(start.elapsed() < Duration::from_secs(30), "{what}: the page did not settle ({s})");
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    fn screenshot(&mut self, path: &Path) -> Vec<u8> {
        let data = self.command("GET", "/screenshot", &Value::Null);
        let png = base64::engine::general_purpose::STANDARD.decode(data.as_str().expect("base64")).expect("decode screenshot");
        std::fs::write(path, &png).expect("write screenshot");
        png
    }
}

impl Drop for Browser {
    fn drop(&mut self) {
        if !self.session.is_empty() {
            let _ = self.client.send("DELETE", &format!("/session/{}", self.session), &[], b"");
        }
        let _ = self.driver.kill();
        let _ = self.driver.wait();
    }
}

/// Non-blank: a good share of the pixels is not white, and there is ink.
fn assert_not_blank(png_bytes: &[u8]) {
    let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let mut reader = decoder.read_info().expect("PNG header");
    let mut buffer = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buffer).expect("PNG frame");
    let pixels = &buffer[..info.buffer_size()];
    let channels = info.color_type.samples();
    let not_white = pixels.chunks(channels).filter(|p| p.iter().take(3).any(|c| *c < 235)).count();
    let dark = pixels.chunks(channels).filter(|p| p.iter().take(3).all(|c| *c < 80)).count();
    let total = pixels.len() / channels;
    assert!(not_white * 10 > total, "screenshot nearly blank: {not_white} of {total} pixels not white");
    assert!(dark > 2000, "no text or lines in the screenshot ({dark} dark pixels)");
}

/// What `rowdyn sweep` gives for `values` of one axis of `session`, in the
/// default mode (a sweep file without `mode`), as the page displays it.
fn sweep_speed(dir: &Path, session: &Path, name: &str, axis: &str) -> String {
    let path = dir.join(format!("{name}.ron"));
    let session = session.canonicalize().expect("session");
    std::fs::write(&path, format!("Sweep(session: {:?}, calibrate: true, grid: [{axis}])\n", session.display().to_string()))
        .expect("write");
    run_sweep(&path)
}

fn run_sweep(path: &Path) -> String {
    // The table goes to a file beside the sweep file, never to `/dev/null`
    // as a path (see the output rule in crates/cli/src/output.rs).
    let table = path.with_extension("csv");
    let out = rowdyn().arg("sweep").arg(path).arg("--json").arg("-").arg("--out").arg(&table).output().expect("run rowdyn sweep");
    let _ = std::fs::remove_file(&table);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).expect("sweep JSON");
    format!("{:.4}", v["best"]["mean_speed_mps"].as_f64().expect("a feasible configuration"))
}

fn oar_ends(browser: &mut Browser) -> Vec<String> {
    let v = browser.script(
        "return ['oar-r1-port', 'oar-r2-stbd'].flatMap((id) => { const e = document.getElementById(id); return ['x1', 'y1', 'x2', 'y2'].map((a) => e.getAttribute(a)); });",
    );
    v.as_array().expect("oar ends").iter().map(|x| x.as_str().unwrap_or_default().to_owned()).collect()
}

fn wait_for_file(path: &Path) -> bool {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(20) {
        if std::fs::metadata(path).is_ok_and(|m| m.len() > 0) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    false
}

#[test]
fn the_explorer_in_headless_chromium() {
    let (Some(chromium), Some(driver)) =
        (program("ROWDYN_CHROMIUM", &["chromium", "chromium-browser", "google-chrome"]), program("ROWDYN_CHROMEDRIVER", &["chromedriver"]))
    else {
        // CI installs Debian's chromium and chromium-driver (.ci/run); there a missing browser is a failure.
        assert!(std::env::var_os("CI").is_none(), "CI must have chromium and chromedriver (see .ci/run)");
        eprintln!("note: no chromium/chromedriver on this machine; the explorer's browser test is skipped (install Debian's `chromium` and `chromium-driver`)");
        return;
    };
    let dir = target_dir().join("serve-browser");
    let downloads = dir.join("downloads");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&downloads).expect("download dir");
    let server = Served::start(&lw2x(), None);
    let mut browser = Browser::start(&driver, &chromium, &downloads.canonicalize().expect("download dir"), "serve-chromium-profile");
    browser.go(&server.url);
    browser.settle("loading");
    // The page starts in the one default mode, the sweep files' too.
    assert_eq!(browser.script("return document.getElementById('mode').value;"), "Hydrodynamic");
    let baseline = browser.text("#mean-speed");
    assert_eq!(baseline, sweep_speed(&dir, &lw2x(), "baseline", "Axis(rower: 1, param: Inboard, values: [0.0])"), "baseline speed");
    assert_eq!(browser.script("return document.querySelectorAll('.rower').length;"), 2);

    // Seat 1's inboard slider +2 cm, by keyboard (1 mm a step, as a user nudges it).
    browser.script("document.getElementById('r1-inboard_m-range').focus();");
    let keys: Vec<Value> =
        (0..20).flat_map(|_| [json!({"type": "keyDown", "value": "\u{E014}"}), json!({"type": "keyUp", "value": "\u{E014}"})]).collect();
    browser.actions(json!([{ "type": "key", "id": "keyboard", "actions": keys }]));
    browser.settle("inboard +2 cm");
    assert_eq!(browser.script("return document.getElementById('r1-inboard_m-range').value;"), "20");
    assert_eq!(browser.script("return document.getElementById('r1-inboard_m-number').value;"), "90.0");
    let moved = browser.text("#mean-speed");
    let expected = sweep_speed(&dir, &lw2x(), "inboard+2", "Axis(rower: 1, param: Inboard, values: [0.02])");
    assert_eq!(moved, expected, "the page's mean speed against rowdyn sweep for seat 1 inboard +2 cm");
    assert_ne!(moved, baseline, "+2 cm of inboard must change the speed at the displayed precision");
    // The change's sign is the sweep's (with the work kept, a longer inboard
    // is slower in Hydrodynamic: docs/model.md §8).
    let sign = if moved.parse::<f64>().expect("speed") > baseline.parse::<f64>().expect("speed") { '+' } else { '−' };
    assert!(browser.text("#mean-speed-change").starts_with(sign), "{} (expected {sign})", browser.text("#mean-speed-change"));

    let shot = browser.screenshot(&target_dir().join("serve-screenshot.png"));
    assert_not_blank(&shot);
    eprintln!("screenshot of the explorer: {}", target_dir().join("serve-screenshot.png").display());

    // Save downloads the rigging as a sweep file that rowdyn sweep runs to the same speed.
    let save = browser.find("#save");
    browser.command("POST", &format!("/element/{save}/click"), &json!({}));
    let saved = downloads.join("lw2x_32-rigging.ron");
    assert!(wait_for_file(&saved), "no download in {}", downloads.display());
    assert_eq!(run_sweep(&saved), moved, "the saved file in rowdyn sweep");

    // Drag the Drive/Recovery slider: every oar moves.
    let before = oar_ends(&mut browser);
    let phase = browser.find("#phase");
    let width = browser.script("return document.getElementById('phase').getBoundingClientRect().width;").as_f64().expect("width");
    let from = -(width / 2.0 - 8.0).round() as i64;
    let mut origin = serde_json::Map::new();
    origin.insert(ELEMENT.to_owned(), Value::String(phase));
    browser.actions(json!([{ "type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"}, "actions": [
        {"type": "pointerMove", "duration": 0, "origin": origin, "x": from, "y": 0},
        {"type": "pointerDown", "button": 0},
        {"type": "pointerMove", "duration": 200, "origin": "pointer", "x": (width * 0.35).round() as i64, "y": 0},
        {"type": "pointerUp", "button": 0},
    ]}]));
    let k = browser.script("return Number(document.getElementById('phase').value);").as_f64().expect("phase");
    assert!(k > 10.0, "the slider did not move: {k}");
    let after = oar_ends(&mut browser);
    for (i, (a, b)) in before.chunks(4).zip(after.chunks(4)).enumerate() {
        assert_ne!(a, b, "oar {i} did not move");
    }
    let part = browser.script("return document.getElementById('phase-label').dataset.part;");
    assert!(part == "drive" || part == "recovery", "{part}");

    // An inboard longer than the oar: the named warning at the field, and no speed.
    let field = browser.find("#r1-inboard_m-number");
    browser.command("POST", &format!("/element/{field}/clear"), &json!({}));
    browser.command("POST", &format!("/element/{field}/value"), &json!({"text": "300\u{E004}"}));
    browser.settle("inboard 300 cm");
    let warning = browser.text("#warn-r1-inboard_m");
    assert!(
        warning.contains("rower 1") && warning.contains("inboard = 3 m") && warning.contains("shorter than the oar (2.88 m)"),
        "{warning}"
    );
    assert_eq!(browser.text("#mean-speed"), "—", "an infeasible set-up shows no speed");
    assert!(browser.text("#mean-speed-change").contains("cannot be rowed"));
    assert_eq!(browser.script("return document.getElementById('r1-inboard_m').classList.contains('invalid');"), true);
    assert!(browser.text("#warnings").contains("limits crossed"), "{}", browser.text("#warnings"));
    let _ = browser.screenshot(&target_dir().join("serve-screenshot-infeasible.png"));
    let errors = browser.script("return document.body.dataset.state;");
    assert_eq!(errors, "ready");

    // A crew with gate sensors only (no foot-stretcher force): the explorer
    // runs on the `crew` rower motion, as `rowdyn sweep` does, and starts in
    // the default mode.
    let gates = gate_only_eight();
    let served = Served::start(&gates, None);
    browser.go(&served.url);
    browser.settle("loading the gate-only eight");
    assert_eq!(browser.script("return document.querySelectorAll('.rower').length;"), 8);
    assert_eq!(browser.script("return document.getElementById('mode').value;"), "Hydrodynamic");
    assert_eq!(browser.script("return window.rowdynExplorer.state.session.default_mode;"), "Hydrodynamic");
    let modes = browser.script("return Array.from(document.getElementById('mode').options).map((o) => o.value);");
    assert_eq!(modes, json!(["Hydrodynamic", "ForceConstrained", "PowerConstrained", "PeriodicDrag"]));
    assert!(browser.text("#session-line").contains("gate sensors only"), "{}", browser.text("#session-line"));
    let eight = browser.text("#mean-speed");
    assert_eq!(eight, sweep_speed(&dir, &gates, "eight", "Axis(rower: 1, param: Inboard, values: [0.0])"), "the eight's baseline speed");
    // The whole crew's inboard slider +1 cm moves every seat: the speed of a
    // sweep file's `Axis(rower: All, …)`.
    browser.script("const r = document.getElementById('crew-inboard_m-range'); r.value = '10'; r.dispatchEvent(new Event('input'));");
    browser.settle("every seat's inboard +1 cm");
    let seats = browser.script("return [1,2,3,4,5,6,7,8].map((s) => document.getElementById(`r${s}-inboard_m-range`).value);");
    assert_eq!(seats, json!(["10", "10", "10", "10", "10", "10", "10", "10"]));
    let all = sweep_speed(&dir, &gates, "eight-all", "Axis(rower: All, param: Inboard, values: [0.01])");
    assert_eq!(browser.text("#mean-speed"), all, "the page's whole-crew control against rowdyn sweep's whole-crew axis");
    assert_ne!(all, eight, "+1 cm on every seat must change the eight's speed at the displayed precision");
    let _ = browser.screenshot(&target_dir().join("serve-screenshot-gates.png"));
    assert_eq!(browser.script("return document.body.dataset.state;"), "ready");
    drop(served);

    // A one-axis sweep's line plot (`sweep --plots`) renders as a drawing.
    let plots = dir.join("line-plot");
    std::fs::create_dir_all(&plots).expect("plots dir");
    let file = dir.join("line.ron");
    let session = gates.canonicalize().expect("session");
    std::fs::write(
        &file,
        format!(
            "Sweep(session: {:?}, calibrate: false, grid: [Axis(rower: All, param: Inboard, from: -0.02, to: 0.02, steps: 5)])\n",
            session.display().to_string()
        ),
    )
    .expect("write");
    let out = rowdyn().arg("sweep").arg(&file).arg("--out").arg(dir.join("line.csv")).arg("--plots").arg(&plots).output().expect("sweep");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let svg = plots.join("sweep-line.svg").canonicalize().expect("sweep-line.svg");
    browser.go(&format!("file://{}", svg.display()));
    let drawn = browser.script(
        "const l = document.getElementById('sweep-line-Hydrodynamic'); return l ? [l.getTotalLength(), document.documentElement.getBBox().width] : null;",
    );
    assert!(drawn[0].as_f64().is_some_and(|len| len > 100.0) && drawn[1].as_f64().is_some_and(|w| w > 300.0), "{drawn}");
    // (Mostly white paper by design: the line's length is the check; the picture is for a person.)
    let _ = browser.screenshot(&target_dir().join("sweep-line.png"));

    // A gate-only eight whose mean speed is estimated (no impeller, no
    // distance): the page says so and shows every change with its band.
    let real = common::fixture("sessions/m8+_20_real/m8__20_real_powerline.ron");
    let served = Served::start(&real, None);
    browser.go(&served.url);
    browser.settle("loading the gate-only eight with an estimated speed");
    assert_eq!(browser.script("return document.getElementById('mode').value;"), "Hydrodynamic");
    assert!(browser.text("#session-line").contains("mean speed estimated: band"), "{}", browser.text("#session-line"));
    browser.script("document.getElementById('r1-inboard_m-range').focus();");
    browser.actions(json!([{ "type": "key", "id": "keyboard", "actions": keys }]));
    browser.settle("inboard +2 cm on the estimated speed");
    let change = browser.text("#mean-speed-change");
    assert!(change.contains("· band ") && change.contains(" to "), "{change}");
    let _ = browser.screenshot(&target_dir().join("serve-screenshot-band.png"));
    assert_eq!(browser.script("return document.body.dataset.state;"), "ready");
    drop(served);
}

/// Waits until the line-up panel shows the answer to line-up number `evaluations`.
fn lineup_settled(browser: &mut Browser, evaluations: u64, what: &str) {
    let start = Instant::now();
    loop {
        let s = browser.script("const p = document.getElementById('lineup'); return [p.dataset.state, Number(p.dataset.evaluations), document.getElementById('lineup-status').textContent, document.getElementById('lineup-errors').textContent];");
        match s[0].as_str() {
            Some("ready") if s[1].as_u64() >= Some(evaluations) => return,
            Some("error") => panic!("{what}: the panel reports an error: {s}"),
            _ => {}
        }
        assert!(start.elapsed() < Duration::from_secs(60), "{what}: the panel did not settle ({s})");
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Picks `name` in seat `seat`'s list, as a keyboard or mouse user does (a click on the option).
fn pick(browser: &mut Browser, seat: usize, name: &str) {
    let option = browser.find(&format!("#lineup-seat-{seat}-select option[value=\"{name}\"]"));
    browser.command("POST", &format!("/element/{option}/click"), &json!({}));
}

#[test]
fn the_lineup_panel_in_headless_chromium() {
    let (Some(chromium), Some(driver)) =
        (program("ROWDYN_CHROMIUM", &["chromium", "chromium-browser", "google-chrome"]), program("ROWDYN_CHROMEDRIVER", &["chromedriver"]))
    else {
        assert!(std::env::var_os("CI").is_none(), "CI must have chromium and chromedriver (see .ci/run)");
        eprintln!("note: no chromium/chromedriver on this machine; the line-up panel's browser test is skipped");
        return;
    };
    let dir = target_dir().join("serve-browser-lineup");
    let downloads = dir.join("downloads");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&downloads).expect("download dir");
    // Candidates: the shipped eight's rowers and a pair's, from its squad file.
    let eight = common::fixture("sessions/m8+_36/m8__36.ron");
    let squad = common::pair_squad(&dir);
    let served = Served::start_with(&eight, None, &["--candidates", eight.to_str().expect("path"), squad.to_str().expect("path")]);
    let mut browser = Browser::start(&driver, &chromium, &downloads.canonicalize().expect("download dir"), "serve-chromium-profile-lineup");
    browser.go(&served.url);
    browser.settle("loading the eight");
    let start = Instant::now();
    while browser.script("return document.getElementById('lineup').dataset.state;") != "incomplete" {
        assert!(start.elapsed() < Duration::from_secs(30), "the line-up panel did not load: {}", browser.text("#lineup-status"));
        std::thread::sleep(Duration::from_millis(50));
    }
    assert_eq!(browser.script("return document.querySelectorAll('#lineup-candidates tbody tr').length;"), 10);
    assert_eq!(browser.script("return document.querySelectorAll('#lineup-seats li').length;"), 8);
    assert!(browser.text("#lineup-seat-2").contains("seat 2 · port"), "{}", browser.text("#lineup-seat-2"));
    let row = browser.text("#lineup-cand-8");
    assert!(row.contains("bow") && row.contains("starboard") && row.contains("36.0"), "the pair's bow: {row}");

    // Seats 1 to 7 by each seat's list, seat 8 by drag and drop of the pair's stroke.
    let seats = ["bow", "seat 2", "seat 3", "seat 4", "seat 5", "seat 6", "seat 7", "stroke"];
    for (k, name) in seats.iter().take(7).enumerate() {
        pick(&mut browser, k + 1, name);
    }
    assert!(browser.text("#lineup-status").contains("7 of 8 seats filled"), "{}", browser.text("#lineup-status"));
    assert_eq!(browser.text("#lineup-speed"), "—");
    // WebDriver's pointer actions do not start an HTML5 drag in Chromium:
    // the page's own drag and drop handlers get the events a drag gives.
    browser.script(
        "const from = document.querySelector('#lineup-candidates tr[data-name=\"stroke\"]'); \
         const to = document.getElementById('lineup-seat-8'); const data = new DataTransfer(); \
         from.dispatchEvent(new DragEvent('dragstart', { bubbles: true, dataTransfer: data })); \
         to.dispatchEvent(new DragEvent('dragover', { bubbles: true, cancelable: true, dataTransfer: data })); \
         to.dispatchEvent(new DragEvent('drop', { bubbles: true, cancelable: true, dataTransfer: data }));",
    );
    lineup_settled(&mut browser, 1, "every seat filled");
    let speed = browser.text("#lineup-speed");
    let mut command = rowdyn();
    command.arg("lineup").arg(&eight).arg("--squad").arg(&squad).args(["--class", "8+", "--json", "-"]);
    for (k, name) in seats.iter().enumerate() {
        command.arg("--fix").arg(format!("{}={name}", k + 1));
    }
    let out = command.output().expect("run rowdyn lineup");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let cli: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let expected = format!("{:.4}", cli["lineups"][0]["mean_speed_mps"].as_f64().expect("speed"));
    assert_eq!(speed, expected, "the panel's speed against rowdyn lineup's for the same line-up");
    let contribution = format!("{:.4}", cli["lineups"][0]["contribution_mps"][7].as_f64().expect("contribution").abs());
    assert!(browser.text("#lineup-seat-8-contribution").contains(&contribution), "{}", browser.text("#lineup-seat-8-contribution"));
    assert!(browser.text("#lineup-band").contains("500 m in"), "{}", browser.text("#lineup-band"));
    assert_eq!(browser.text("#lineup-errors"), "");
    // The panel is on screen, drawn (the screenshot is for a person).
    browser.script("document.getElementById('lineup').scrollIntoView();");
    let height = browser.script("return document.getElementById('lineup').getBoundingClientRect().height;").as_f64().expect("height");
    assert!(height > 300.0, "the panel is {height} px high");
    let _ = browser.screenshot(&target_dir().join("serve-screenshot-lineup.png"));

    // Seat 2's rower picked for seat 1: she swaps with the bow, both on the wrong side.
    pick(&mut browser, 1, "seat 2");
    lineup_settled(&mut browser, 2, "a port rower in the bow seat");
    assert_eq!(browser.script("return document.getElementById('lineup-seat-2-select').value;"), "bow");
    assert_eq!(browser.text("#lineup-speed"), "—", "a line-up that cannot be rowed shows no speed");
    let problem = browser.text("#lineup-seat-1-problem");
    assert!(problem.contains("seat 1 of the 8+ is a starboard seat") && problem.contains("she rows port"), "{problem}");
    assert!(browser.text("#lineup-errors").contains("2 of the 8 seats cannot be rowed as asked"), "{}", browser.text("#lineup-errors"));
    assert_eq!(browser.script("return document.getElementById('lineup-seat-1').classList.contains('invalid');"), true);
    let _ = browser.screenshot(&target_dir().join("serve-screenshot-lineup-wrong-side.png"));
    // Back in order: the speed again.
    pick(&mut browser, 1, "bow");
    lineup_settled(&mut browser, 3, "back in order");
    assert_eq!(browser.text("#lineup-speed"), expected);
    drop(served);
}
