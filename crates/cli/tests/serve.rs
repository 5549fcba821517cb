//! `rowdyn serve` over HTTP: the API's answers are the library's own
//! evaluation, "Save" gives a sweep file `rowdyn sweep` runs, hostile
//! requests get a 4xx and the server keeps answering, and a bounded load.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed unwrap is a failed test
mod common;

use std::io::{BufReader, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::time::Duration;

use common::{gate_only_eight, lw2x, percentile, read_response, rowdyn, target_dir, Client, Served};
use rowdyn::dynamics::Seat;
use rowdyn::rigging::{CrewChange, Mode, RiggingChange, RiggingError};
use rowdyn::PreparedSweep;
use serde_json::Value;

fn out_dir(name: &str) -> PathBuf {
    let dir = target_dir().join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("test output dir");
    dir
}

/// A one-configuration sweep file on `session` in `mode`, as a user would write it.
fn sweep_file(dir: &Path, session: &Path, mode: Mode) -> PathBuf {
    let path = dir.join(format!("{}.ron", mode.name()));
    let session = session.canonicalize().expect("session path");
    let text = format!(
        "Sweep(session: {:?}, calibrate: true, mode: {}, grid: [Axis(rower: 1, param: Inboard, values: [0.0])])\n",
        session.display().to_string(),
        mode.name()
    );
    std::fs::write(&path, text).expect("write sweep file");
    path
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array().unwrap_or_else(|| panic!("not an array: {v}")).iter().map(|x| x.as_f64().expect("number")).collect()
}

#[test]
fn the_page_and_the_session_are_served_from_the_binary() {
    let server = Served::start(&lw2x(), None);
    let mut client = Client::new(server.addr);
    let page = client.get("/");
    assert_eq!(page.status, 200);
    assert!(page.header("content-type").is_some_and(|t| t.starts_with("text/html")));
    assert!(page.header("content-security-policy").is_some_and(|c| c.contains("default-src 'self'")));
    assert!(page.text().contains("explorer.js"));
    for (path, kind) in [("/explorer.js", "text/javascript"), ("/explorer.css", "text/css")] {
        let r = client.get(path);
        assert_eq!(r.status, 200, "{path}");
        assert!(r.header("content-type").is_some_and(|t| t.starts_with(kind)), "{path}: {:?}", r.header("content-type"));
        assert!(r.body.len() > 1000, "{path}");
    }
    let s = client.get("/api/session").json();
    assert_eq!(s["name"], "lw2x_32");
    assert_eq!(s["boat"]["class"], "2x");
    assert_eq!(s["rowers"].as_array().map(Vec::len), Some(2));
    assert_eq!(s["rowers"][0]["inboard_m"].as_f64(), Some(0.88));
    assert_eq!(s["samples"].as_u64(), Some(94));
    // The one default mode, the sweep files' too; the §7 modes when asked for.
    assert_eq!(s["default_mode"], "Hydrodynamic");
    assert_eq!(s["default_mode"], Mode::default().name());
    assert_eq!(s["rower_motion"], "forces");
    assert_eq!(s["calibration"]["objective"], "balanced");
    for mode in ["Hydrodynamic", "ForceConstrained", "PowerConstrained", "PeriodicDrag"] {
        assert!(s["modes"].as_array().expect("modes").iter().any(|m| m == mode), "{mode}");
    }
    for key in ["inboard_m", "oar_length_m", "span_m", "foot_stretcher_m"] {
        assert!(s["parameters"].as_array().expect("parameters").iter().any(|p| p["key"] == key), "{key}");
    }
    // The balanced calibration finds the twin's sensor error (README).
    let gain = floats(&s["calibration"]["gain"]);
    assert!((gain[0] - 0.990).abs() < 0.005 && (gain[1] - 0.947).abs() < 0.005, "{gain:?}");
}

#[test]
fn every_answer_equals_the_librarys_own_evaluation() {
    let dir = out_dir("serve-library");
    let server = Served::start(&lw2x(), None);
    let mut client = Client::new(server.addr);
    let cases: [(f64, f64, f64, f64); 6] = [
        (0.0, 0.0, 0.0, 0.0),
        (0.02, 0.0, 0.0, 0.0),
        (-0.03, 0.01, 0.02, -0.015),
        (0.0, -0.05, 0.0, 0.04),
        (2.12, 0.0, 0.0, 0.0),    // inboard longer than the oar
        (0.0, 0.0, -0.12, -0.30), // out of reach and the spaces close
    ];
    for mode in [Mode::ForceConstrained, Mode::PowerConstrained, Mode::PeriodicDrag] {
        // What `rowdyn sweep` builds for a sweep file on this session.
        let prepared = PreparedSweep::load(&sweep_file(&dir, &lw2x(), mode)).expect("prepare");
        let rig = &prepared.rigging;
        for (inboard, oar, span, foot) in cases {
            let changes = CrewChange::none()
                .with(Seat::BOW, RiggingChange { inboard_m: inboard, oar_length_m: oar, ..RiggingChange::NONE })
                .with(Seat::new(2).expect("seat 2"), RiggingChange { span_m: span, foot_stretcher_m: foot, ..RiggingChange::NONE });
            let body = format!(
                r#"{{"mode": "{}", "changes": [{{"seat": 1, "inboard_m": {inboard:?}, "oar_length_m": {oar:?}}}, {{"seat": 2, "span_m": {span:?}, "foot_stretcher_m": {foot:?}}}]}}"#,
                mode.name()
            );
            let r = client.post_json("/api/evaluate", &body);
            assert_eq!(r.status, 200, "{}", r.text());
            let a = r.json();
            assert_eq!(a["mode"], mode.name());
            let violations = rig.violations(&changes).expect("seats of the crew");
            match rig.evaluate(&changes) {
                Ok(o) => {
                    assert_eq!(a["feasible"], true, "{body}: {a}");
                    assert!(violations.is_empty());
                    // Exactly the library's numbers (JSON keeps every bit of an f64).
                    assert_eq!(a["mean_speed_mps"].as_f64().map(f64::to_bits), Some(o.mean_speed_mps.to_bits()), "{body}");
                    assert_eq!(floats(&a["boat_velocity_mps"]), o.boat_velocity);
                    assert_eq!(floats(&a["handle_work_j"]), o.rowers.iter().map(|r| r.work_j).collect::<Vec<_>>());
                    for (i, r) in o.rowers.iter().enumerate() {
                        assert_eq!(floats(&a["rowers"][i]["angle_rad"]), r.angle_rad);
                        assert_eq!(floats(&a["rowers"][i]["handle_force_n"]), r.handle_force_n);
                    }
                    let base = rig.evaluate(&CrewChange::none()).expect("baseline");
                    let change = a["mean_speed_change_mps"].as_f64().expect("change");
                    assert_eq!(change.to_bits(), (o.mean_speed_mps - base.mean_speed_mps).to_bits());
                    assert!(a["reasons"].as_array().is_some_and(Vec::is_empty));
                }
                Err(RiggingError::Infeasible(e)) => {
                    assert_eq!(a["feasible"], false, "{body}: {a}");
                    assert!(a["mean_speed_mps"].is_null() && a["handle_work_j"].is_null() && a["boat_velocity_mps"].is_null(), "{a}");
                    let messages: Vec<&str> =
                        a["reasons"].as_array().expect("reasons").iter().filter_map(|r| r["message"].as_str()).collect();
                    assert!(messages.contains(&e.to_string().as_str()), "{e} not in {messages:?}");
                    for v in &violations {
                        assert!(messages.contains(&v.to_string().as_str()), "{v} not in {messages:?}");
                    }
                }
                Err(other) => panic!("{body}: {other}"),
            }
        }
    }
    // The default mode is the sweep file's default.
    let r = client.post_json("/api/evaluate", r#"{"changes": []}"#).json();
    assert_eq!(r["mode"], Mode::default().name());
    assert_eq!(r["mode"], "Hydrodynamic");
}

#[test]
fn creates_energy_agrees_with_the_closure() {
    // The thesis' lever with +4 cm of inboard for both: the kept drag and
    // start speed leave the stroke's energy unbalanced (the closure), and the
    // audit says so; the unchanged rigging and Hydrodynamic close.
    let server = Served::start(&lw2x(), None);
    let mut client = Client::new(server.addr);
    let both = r#""changes": [{"seat": 1, "inboard_m": 0.04}, {"seat": 2, "inboard_m": 0.04}]"#;
    for (body, flagged) in [
        (format!(r#"{{"mode": "ForceConstrained", {both}}}"#), true),
        (r#"{"mode": "ForceConstrained"}"#.to_owned(), false),
        (format!(r#"{{"mode": "Hydrodynamic", {both}}}"#), false),
    ] {
        let a = client.post_json("/api/evaluate", &body).json();
        let audit = &a["audit"];
        let closure = audit["closure_j"].as_f64().expect("closure");
        let handle = audit["w_handle_j"].as_f64().expect("w_handle_j");
        assert_eq!(audit["creates_energy"], flagged, "{body}: {audit}");
        assert_eq!(closure.abs() > 0.01 * handle, flagged, "{body}: {audit}");
    }
}

#[test]
fn a_gate_only_crew_is_explored_in_every_mode_on_the_crew_rower_motion() {
    // No foot-stretcher force: `rowdyn sweep` takes the rowers' motion from
    // the `crew` method, and the explorer the same, in every mode.
    let dir = out_dir("serve-gates");
    let gates = gate_only_eight();
    let server = Served::start(&gates, None);
    let mut client = Client::new(server.addr);
    let s = client.get("/api/session").json();
    assert_eq!(s["rowers"].as_array().map(Vec::len), Some(8));
    assert_eq!(s["default_mode"], "Hydrodynamic");
    assert_eq!(s["rower_motion"], "crew");
    assert_eq!(s["calibration"]["objective"], "none");
    assert_eq!(s["modes"], serde_json::json!(["Hydrodynamic", "ForceConstrained", "PowerConstrained", "PeriodicDrag"]));
    assert!(server.stderr_has("no foot-stretcher force"), "{}", server.stderr());
    let changes = CrewChange::none().with(Seat::BOW, RiggingChange { inboard_m: 0.02, ..RiggingChange::NONE });
    for mode in [Mode::Hydrodynamic, Mode::ForceConstrained, Mode::PowerConstrained, Mode::PeriodicDrag] {
        let prepared = PreparedSweep::load(&sweep_file(&dir, &gates, mode)).expect("prepare");
        assert_eq!(prepared.rower_motion, rowdyn::dynamics::RowerMotionMethod::Crew);
        let own = prepared.rigging.evaluate(&changes).expect("feasible");
        let body = format!(r#"{{"mode": "{}", "changes": [{{"seat": 1, "inboard_m": 0.02}}]}}"#, mode.name());
        let a = client.post_json("/api/evaluate", &body).json();
        assert_eq!(a["feasible"], true, "{mode:?}: {a}");
        assert_eq!(a["mean_speed_mps"].as_f64().map(f64::to_bits), Some(own.mean_speed_mps.to_bits()), "{mode:?}");
        assert_eq!(a["audit"]["creates_energy"], own.audit.creates_energy, "{mode:?}");
    }
    // No mode named: the default.
    let a = client.post_json("/api/evaluate", r#"{"changes": [{"seat": 1, "inboard_m": 0.02}]}"#).json();
    assert_eq!(a["mode"], "Hydrodynamic");
}

#[test]
fn the_hydrodynamic_mode_has_blade_area_and_power_and_every_answer_its_audit() {
    let dir = out_dir("serve-hydro");
    let server = Served::start(&lw2x(), None);
    let mut client = Client::new(server.addr);
    let s = client.get("/api/session").json();
    assert!(s["modes"].as_array().expect("modes").iter().any(|m| m == "Hydrodynamic"), "{}", s["modes"]);
    for key in ["blade_area", "power"] {
        let p = s["parameters"].as_array().expect("parameters").iter().find(|p| p["key"] == key).unwrap_or_else(|| panic!("{key}"));
        assert_eq!(p["unit"], "factor");
        assert!(p["min_change_m"].as_f64().expect("min") < 0.0 && p["max_change_m"].as_f64().expect("max") > 0.0);
    }
    let prepared = PreparedSweep::load(&sweep_file(&dir, &lw2x(), Mode::Hydrodynamic)).expect("prepare");
    let rig = &prepared.rigging;
    let base = client.post_json("/api/evaluate", r#"{"mode": "Hydrodynamic"}"#).json();
    assert_eq!(base["feasible"], true, "{base}");
    let audit = &base["audit"];
    let handle = audit["w_handle_j"].as_f64().expect("w_handle_j");
    assert!(audit["closure_j"].as_f64().expect("closure").abs() < 1e-4 * handle, "{audit}");
    assert_eq!(audit["creates_energy"], false);
    // More blade area for the bow: faster with less slip, the library's numbers exactly.
    let body = r#"{"mode": "Hydrodynamic", "changes": [{"seat": 1, "blade_area": 1.1}, {"seat": 2, "power": 1.03}]}"#;
    let a = client.post_json("/api/evaluate", body).json();
    assert_eq!(a["feasible"], true, "{a}");
    let changes = CrewChange::none()
        .with(Seat::BOW, RiggingChange { blade_area: 1.1, ..RiggingChange::NONE })
        .with(Seat::new(2).expect("seat 2"), RiggingChange { power: 1.03, ..RiggingChange::NONE });
    let o = rig.evaluate(&changes).expect("feasible");
    assert_eq!(a["mean_speed_mps"].as_f64().map(f64::to_bits), Some(o.mean_speed_mps.to_bits()));
    assert!(a["mean_speed_change_mps"].as_f64().expect("change") > 0.0);
    assert!(a["audit"]["w_slip_j"].as_f64().expect("slip") < audit["w_slip_j"].as_f64().expect("slip") * 1.03);
    assert_eq!(a["audit"]["w_handle_j"].as_f64().map(f64::to_bits), Some(o.audit.w_handle_j.to_bits()));
    assert_eq!(a["changes"][0]["blade_area"].as_f64(), Some(1.1));
    assert_eq!(a["changes"][1]["power"].as_f64(), Some(1.03));
    assert_eq!(a["changes"][1]["blade_area"].as_f64(), Some(1.0));
    // "Save" keeps the factors; `rowdyn sweep` gives the same speed.
    let saved = client.post_json("/api/sweep-file", body);
    assert_eq!(saved.status, 200, "{}", saved.text());
    let text = saved.text();
    assert!(text.contains("param: BladeArea, values: [1.1]") && text.contains("param: Power, values: [1.03]"), "{text}");
    let path = dir.join("saved.ron");
    std::fs::write(&path, saved.body.as_slice()).expect("write");
    let out = rowdyn().arg("sweep").arg(&path).args(["--json", "-", "--out"]).arg(dir.join("saved.csv")).output().expect("run");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let sweep: Value = serde_json::from_slice(&out.stdout).expect("sweep JSON");
    let best = sweep["best"]["mean_speed_mps"].as_f64().expect("best");
    assert!((best - o.mean_speed_mps).abs() < 1e-6, "sweep {best} vs serve {}", o.mean_speed_mps);
    // A §7 mode has no blade law: the factor is a reason at its field, and
    // a feasible answer carries the §7 audit with its blade-law ratio.
    let f = client.post_json("/api/evaluate", r#"{"mode": "ForceConstrained", "changes": [{"seat": 1, "blade_area": 1.1}]}"#).json();
    assert_eq!(f["feasible"], false, "{f}");
    let reason = &f["reasons"][0];
    assert_eq!(reason["field"], "blade_area", "{reason}");
    assert_eq!(reason["seats"][0].as_u64(), Some(1));
    assert!(reason["message"].as_str().is_some_and(|m| m.contains("only Hydrodynamic")), "{reason}");
    let f = client.post_json("/api/evaluate", r#"{"mode": "ForceConstrained", "changes": [{"seat": 1, "inboard_m": 0.04}]}"#).json();
    let ratio = f["audit"]["blade_law_ratio"].as_f64().expect("ratio");
    assert!(ratio > 0.0 && f["audit"]["implied_slip_j"].is_number(), "{f}");
    // Bad factors: a 400 naming the field, or the model's reason.
    let r = client.post_json("/api/evaluate", r#"{"mode": "Hydrodynamic", "changes": [{"seat": 2, "power": 1e6}]}"#);
    assert_eq!(r.status, 400);
    assert!(r.text().contains("changes[0].power"), "{}", r.text());
    let r = client.post_json("/api/evaluate", r#"{"mode": "Hydrodynamic", "changes": [{"seat": 2, "blade_area": 0}]}"#).json();
    assert_eq!(r["feasible"], false);
    assert_eq!(r["reasons"][0]["field"], "blade_area", "{r}");
    assert_eq!(r["reasons"][0]["seats"][0].as_u64(), Some(2));
}

#[test]
fn save_gives_a_sweep_file_that_rowdyn_sweep_runs() {
    let dir = out_dir("serve-save");
    let server = Served::start(&lw2x(), None);
    let mut client = Client::new(server.addr);
    for mode in ["ForceConstrained", "PowerConstrained", "PeriodicDrag"] {
        let body = format!(
            r#"{{"mode": "{mode}", "changes": [{{"seat": 1, "inboard_m": 0.02}}, {{"seat": 2, "foot_stretcher_m": 0.01, "span_m": -0.005}}]}}"#
        );
        let answer = client.post_json("/api/evaluate", &body).json();
        let saved = client.post_json("/api/sweep-file", &body);
        assert_eq!(saved.status, 200, "{}", saved.text());
        assert!(saved.header("content-disposition").is_some_and(|d| d.contains("attachment") && d.contains("lw2x_32-rigging.ron")));
        let path = dir.join(format!("{mode}.ron"));
        std::fs::write(&path, saved.body.as_slice()).expect("write");
        let out =
            rowdyn().arg("sweep").arg(&path).args(["--json", "-", "--out"]).arg(dir.join(format!("{mode}.csv"))).output().expect("run");
        assert!(out.status.success(), "{}\n{}", saved.text(), String::from_utf8_lossy(&out.stderr));
        let sweep: Value = serde_json::from_slice(&out.stdout).expect("sweep JSON");
        assert_eq!(sweep["configurations"].as_u64(), Some(1));
        assert_eq!(sweep["feasible"].as_u64(), Some(1));
        let best = sweep["best"]["mean_speed_mps"].as_f64().expect("best speed");
        let served = answer["mean_speed_mps"].as_f64().expect("served speed");
        // The sweep sums per-rower scalars, the server evaluates the crew: the same number to rounding.
        assert!((best - served).abs() < 1e-12, "{mode}: sweep {best} vs serve {served}");
        assert_eq!(format!("{best:.4}"), format!("{served:.4}"));
        for (w, s) in floats(&sweep["best"]["work_j"]).iter().zip(floats(&answer["handle_work_j"])) {
            assert!((w - s).abs() < 1e-9 * s.abs(), "{mode}: work {w} vs {s}");
        }
        let text = saved.text();
        assert!(text.contains(&format!("mode: {mode}")) && text.contains("Axis(rower: 1, param: Inboard, values: [0.02])"), "{text}");
    }
}

#[test]
fn a_bad_session_or_a_busy_port_is_exit_1_with_a_message() {
    let out = rowdyn().args(["serve", "no/such/session.ron", "--port", "0"]).output().expect("run");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no/such/session.ron") && !err.contains("panicked"), "{err}");
    let busy = std::net::TcpListener::bind("127.0.0.1:0").expect("bind");
    let port = busy.local_addr().expect("address").port().to_string();
    let out = rowdyn().arg("serve").arg(lw2x()).args(["--port", &port]).output().expect("run");
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(&format!("cannot listen on 127.0.0.1:{port}")), "{err}");
    let out = rowdyn().arg("serve").arg(lw2x()).args(["--bind", "not-an-address"]).output().expect("run");
    assert_eq!(out.status.code(), Some(2), "bad usage");
}

#[cfg(unix)]
#[test]
fn sigterm_stops_the_server_cleanly() {
    let mut server = Served::start(&lw2x(), None);
    assert_eq!(Client::new(server.addr).get("/api/session").status, 200);
    let status = std::process::Command::new("kill").arg("-TERM").arg(server.pid().to_string()).status().expect("kill");
    assert!(status.success());
    let code = server.wait_exit(Duration::from_secs(20));
    assert_eq!(code, Some(0), "{}", server.stderr());
}

/// Sends `request` bytes on a fresh connection and reads the answer.
fn raw(addr: std::net::SocketAddr, request: &[u8]) -> common::Response {
    let mut s = TcpStream::connect(addr).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(30))).expect("timeout");
    s.write_all(request).expect("write");
    read_response(&mut BufReader::new(s)).expect("response")
}

fn assert_refused(r: &common::Response, status: u16, text: &str, what: &str) {
    assert_eq!(r.status, status, "{what}: {}", r.text());
    let error = r.json()["error"].as_str().unwrap_or_default().to_owned();
    assert!(error.contains(text), "{what}: `{error}` does not say `{text}`");
}

#[test]
fn hostile_requests_get_a_4xx_and_the_server_keeps_answering() {
    // In an empty folder: afterwards it must still be empty (the server never writes files).
    let cwd = out_dir("serve-hostile-cwd");
    let mut server = Served::start(&lw2x(), Some(&cwd));
    let addr = server.addr;
    let mut client = Client::new(addr);
    let good = r#"{"changes": [{"seat": 1, "inboard_m": 0.02}]}"#;
    let still_answering = |client: &mut Client, what: &str| {
        let r = client.post_json("/api/evaluate", good);
        assert_eq!(r.status, 200, "after {what}: {}", r.text());
        assert_eq!(r.json()["feasible"], true);
        assert_eq!(client.get("/api/session").status, 200, "after {what}");
    };
    let many: String = format!(r#"{{"changes": [{}]}}"#, vec![r#"{"seat": 1}"#; 4000].join(","));
    let bodies: Vec<(&str, String, u16, &str)> = vec![
        ("malformed JSON", r#"{"changes": [{"seat": 1, "#.to_owned(), 400, "EOF"),
        ("not an object", "[1, 2, 3]".to_owned(), 400, "must be a JSON object"),
        ("an empty array", "[]".to_owned(), 400, "must be a JSON object"),
        ("trailing bytes", format!("{good} {good}"), 400, "more after the JSON"),
        ("NaN", r#"{"changes": [{"seat": 1, "inboard_m": NaN}]}"#.to_owned(), 400, "changes[0].inboard_m"),
        ("infinity", r#"{"changes": [{"seat": 1, "span_m": 1e999}]}"#.to_owned(), 400, "changes[0].span_m"),
        ("absurd change", r#"{"changes": [{"seat": 2, "oar_length_m": 1e300}]}"#.to_owned(), 400, "changes[0].oar_length_m"),
        ("10⁹ rowers", r#"{"rowers": 1000000000}"#.to_owned(), 400, "unknown field `rowers`"),
        ("seat 10⁹", r#"{"changes": [{"seat": 1000000000}]}"#.to_owned(), 400, "seat 1000000000"),
        ("seat 9 of a double", r#"{"changes": [{"seat": 9}]}"#.to_owned(), 400, "no seat 9"),
        ("seat 0", r#"{"changes": [{"seat": 0}]}"#.to_owned(), 400, "changes[0].seat"),
        ("more changes than rowers", many, 400, "the crew has 2 rowers"),
        ("a seat twice", r#"{"changes": [{"seat": 2}, {"seat": 2}]}"#.to_owned(), 400, "changed twice"),
        ("negative seat", r#"{"changes": [{"seat": -1}]}"#.to_owned(), 400, "changes[0].seat"),
        ("unknown field", r#"{"changes": [{"seat": 1, "inboard": 0.02}]}"#.to_owned(), 400, "unknown field `inboard`"),
        ("path as a mode", r#"{"mode": "../../../etc/passwd"}"#.to_owned(), 400, "unknown variant"),
        ("path as a seat", r#"{"changes": [{"seat": "/etc/passwd"}]}"#.to_owned(), 400, "changes[0].seat"),
        ("path as a value", r#"{"changes": [{"seat": 1, "inboard_m": "../x.ron"}]}"#.to_owned(), 400, "changes[0].inboard_m"),
        ("session field", r#"{"session": "/etc/passwd"}"#.to_owned(), 400, "unknown field `session`"),
    ];
    for (what, body, status, text) in &bodies {
        for path in ["/api/evaluate", "/api/sweep-file"] {
            let r = client.post_json(path, body);
            assert_refused(&r, *status, text, &format!("{what} on {path}"));
        }
        still_answering(&mut client, what);
    }
    // Not JSON by its content type.
    let r = client.send("POST", "/api/evaluate", &[("Content-Type", "text/plain")], good.as_bytes()).expect("send");
    assert_refused(&r, 415, "application/json", "text/plain");
    // Wrong method, unknown pages, paths that try to leave the page.
    assert_refused(&client.get("/api/evaluate"), 405, "GET is not allowed", "GET evaluate");
    for path in
        ["/nope", "/../../Cargo.toml", "/%2e%2e/%2e%2e/etc/passwd", "/api/session/../../../etc/passwd", "/explorer.js/..%2f..%2fCargo.toml"]
    {
        let r = client.get(path);
        assert!(r.status == 404 || r.status == 400, "{path}: {}", r.status);
        assert!(!r.text().contains("[workspace]") && !r.text().contains("root:"), "{path} leaked a file");
    }
    still_answering(&mut client, "the paths");
    // 100 MB announced (curl's `Expect: 100-continue`): refused before a byte of it is sent.
    let announced = format!(
        "POST /api/evaluate HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nExpect: 100-continue\r\n\r\n",
        100_000_000
    );
    assert_refused(&raw(addr, announced.as_bytes()), 413, "larger than the limit", "100 MB announced");
    // 100 MB actually sent (the writer stops when the server hangs up).
    for chunked in [false, true] {
        let mut s = TcpStream::connect(addr).expect("connect");
        s.set_read_timeout(Some(Duration::from_secs(30))).expect("timeout");
        s.set_write_timeout(Some(Duration::from_secs(30))).expect("timeout");
        let framing = if chunked { "Transfer-Encoding: chunked".to_owned() } else { format!("Content-Length: {}", 100_000_000) };
        write!(s, "POST /api/evaluate HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\n{framing}\r\n\r\n").expect("head");
        let mut writer = s.try_clone().expect("clone");
        let sender = std::thread::spawn(move || {
            let block = vec![b' '; 1 << 20];
            for _ in 0..100 {
                let sent = if chunked {
                    write!(writer, "{:x}\r\n", block.len()).and_then(|()| writer.write_all(&block)).and_then(|()| writer.write_all(b"\r\n"))
                } else {
                    writer.write_all(&block)
                };
                if sent.is_err() {
                    return false;
                }
            }
            true
        });
        let r = read_response(&mut BufReader::new(s));
        let _ = sender.join();
        // The answer is a 413 unless the server's reset overtook it on the wire.
        match r {
            Ok(r) => assert_refused(&r, 413, "larger than the limit", "100 MB sent"),
            Err(e) => eprintln!(
                "note: 100 MB {}: the connection was reset before the 413 was read ({e})",
                if chunked { "chunked" } else { "with a length" }
            ),
        }
        still_answering(&mut Client::new(addr), "a 100 MB body");
    }
    still_answering(&mut client, "everything");
    assert!(server.alive(), "the server died");
    let stderr = server.stderr();
    assert!(!stderr.contains("panicked"), "{stderr}");
    let left: Vec<_> = std::fs::read_dir(&cwd).expect("cwd").collect();
    assert!(left.is_empty(), "the server wrote into its folder: {left:?}");
}

#[test]
fn a_small_load_gets_every_answer() {
    let server = Served::start(&lw2x(), None);
    let latencies = common::load(server.addr, 32, 640);
    assert_eq!(latencies.len(), 640);
    eprintln!(
        "640 POST /api/evaluate from 32 clients (test build): median {:.2} ms, p99 {:.2} ms",
        percentile(&latencies, 50.0),
        percentile(&latencies, 99.0)
    );
}

/// The closing note's numbers: `cargo test --release -p rowdyn-cli --test serve -- --ignored --nocapture`.
#[test]
#[ignore = "load test, 10 000 requests; run with --release --ignored --nocapture"]
fn load_of_ten_thousand_requests_from_32_clients() {
    let server = Served::start(&lw2x(), None);
    let start = std::time::Instant::now();
    let latencies = common::load(server.addr, 32, 10_000);
    let elapsed = start.elapsed().as_secs_f64();
    assert_eq!(latencies.len(), 10_000);
    let (median, p99) = (percentile(&latencies, 50.0), percentile(&latencies, 99.0));
    eprintln!(
        "10 000 POST /api/evaluate from 32 clients on {} cores: median {median:.2} ms, p99 {p99:.2} ms, max {:.2} ms, {:.0} requests/s",
        std::thread::available_parallelism().map_or(1, usize::from),
        latencies[latencies.len() - 1],
        10_000.0 / elapsed
    );
    assert!(p99 < 20.0, "p99 {p99:.2} ms over the 20 ms target");
}

#[test]
fn only_requests_for_this_machine_are_answered() {
    let server = Served::start(&lw2x(), None);
    let (addr, port) = (server.addr, server.addr.port());
    for host in [format!("127.0.0.1:{port}"), format!("localhost:{port}"), format!("LOCALHOST:{port}")] {
        let r = raw(addr, format!("GET /api/session HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n").as_bytes());
        assert_eq!(r.status, 200, "{host}: {}", r.text());
    }
    // DNS rebinding: a page of evil.example whose name now resolves to 127.0.0.1.
    for host in
        ["evil.example".to_owned(), format!("evil.example:{port}"), format!("127.0.0.1:{}", port.wrapping_add(1)), "localhost".to_owned()]
    {
        for request in [
            format!("GET /api/session HTTP/1.1\r\nHost: {host}\r\nConnection: close\r\n\r\n"),
            format!(
                "POST /api/evaluate HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json\r\nContent-Length: 14\r\nConnection: close\r\n\r\n{{\"changes\":[]}}"
            ),
        ] {
            let r = raw(addr, request.as_bytes());
            assert_refused(&r, 421, "this explorer answers requests for 127.0.0.1", &host);
            assert!(r.json()["error"].as_str().is_some_and(|e| e.contains(&host) && e.contains("DNS rebinding")), "{}", r.text());
        }
    }
    // HTTP/1.0 without a Host header: refused too.
    let r = raw(addr, b"GET /api/session HTTP/1.0\r\n\r\n");
    assert_refused(&r, 421, "no Host header", "HTTP/1.0 without Host");
    assert_eq!(Client::new(addr).get("/api/session").status, 200, "still answering");
}

#[test]
fn a_half_sent_body_is_cut_off_in_time() {
    let server = Served::start_with(&lw2x(), None, &["--body-timeout-s", "1"]);
    let addr = server.addr;
    let mut s = TcpStream::connect(addr).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(20))).expect("timeout");
    let body = r#"{"changes": [{"seat": 1, "inboard_m": 0.02}]}"#;
    write!(s, "POST /api/evaluate HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n", body.len())
        .expect("head");
    s.write_all(&body.as_bytes()[..body.len() / 2]).expect("half the body");
    let sent = std::time::Instant::now();
    let mut reader = BufReader::new(s);
    let r = read_response(&mut reader).expect("an answer before the body is complete");
    assert_refused(&r, 408, "did not arrive within 1 s", "half a body");
    // The server closes the connection: the next read sees its end.
    let mut rest = Vec::new();
    let closed = std::io::Read::read_to_end(&mut reader, &mut rest);
    let waited = sent.elapsed();
    assert!(closed.is_ok(), "the connection was not closed: {closed:?}");
    assert!(waited < Duration::from_secs(8), "cut off after {waited:?} with a 1 s limit");
    assert!(waited >= Duration::from_millis(900), "cut off after {waited:?}, before the limit");
    // A whole body in time is answered as ever.
    assert_eq!(Client::new(addr).post_json("/api/evaluate", body).status, 200);
}

#[test]
fn a_gate_only_session_with_an_estimated_speed_gives_the_band_of_every_change() {
    // No foot-stretcher force, an impeller that reads nothing: the mean
    // speed is estimated with a band (docs/model.md §9), the explorer defaults to
    // Hydrodynamic and every answer carries the change's band.
    let session = common::fixture("sessions/m8+_20_real/m8__20_real_powerline.ron");
    let server = Served::start(&session, None);
    let mut client = Client::new(server.addr);
    let s = client.get("/api/session").json();
    assert_eq!(s["default_mode"], "Hydrodynamic", "{}", server.stderr());
    assert_eq!(s["rower_motion"], "crew");
    let (low, high) = (s["speed_band"]["low_mps"].as_f64(), s["speed_band"]["high_mps"].as_f64());
    assert!(low.zip(high).is_some_and(|(l, h)| l < h), "{}", s["speed_band"]);
    let a = client.post_json("/api/evaluate", r#"{"changes": [{"seat": 1, "inboard_m": 0.02}]}"#).json();
    assert_eq!(a["mode"], "Hydrodynamic");
    assert_eq!(a["feasible"], true, "{a}");
    let change = a["mean_speed_change_mps"].as_f64().expect("change");
    let band = &a["mean_speed_change_band"];
    let (lo, hi) = (band["low_mps"].as_f64().expect("low"), band["high_mps"].as_f64().expect("high"));
    assert!(lo <= change && change <= hi && lo < hi, "{change} not within {band}");
    assert_eq!(a["resolved"], serde_json::json!(lo > 0.0 || hi < 0.0));
    // A session with a measured speed has none.
    let measured = Served::start(&lw2x(), None);
    let mut client = Client::new(measured.addr);
    assert!(client.get("/api/session").json()["speed_band"].is_null());
    let a = client.post_json("/api/evaluate", r#"{"changes": [{"seat": 1, "inboard_m": 0.02}]}"#).json();
    assert!(a["mean_speed_change_band"].is_null() && a["resolved"].is_null(), "{a}");
}
