//! The explorer's line-up panel over HTTP (`rowdyn serve --candidates`,
//! docs/cli.md): `GET /api/lineup` lists the candidates and seats, `POST
//! /api/lineup` gives `rowdyn lineup`'s own numbers for that line-up, a
//! rower in a seat she cannot row is named with the reason, and requests
//! that name no line-up get a 4xx naming the field.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed unwrap is a failed test
mod common;

use std::io::{BufReader, Write};
use std::net::TcpStream;
use std::path::{Path, PathBuf};
use std::time::Duration;

use common::{fixture, lw2x, pair_squad, read_response, rowdyn, target_dir, Client, Response, Served};
use serde_json::{json, Value};

/// The shipped eight (36 str/min) whose rowers, with a pair's, are the candidates.
fn eight() -> PathBuf {
    fixture("sessions/m8+_36/m8__36.ron")
}

fn out_dir(name: &str) -> PathBuf {
    let dir = target_dir().join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("test output dir");
    dir
}

/// A line-up of the eight from its own rowers and the pair's, bow first, every seat on its side.
fn names() -> Vec<String> {
    ["bow", "seat 2", "seat 3", "seat 4", "seat 5", "seat 6", "seat 7", "stroke"].map(str::to_owned).to_vec()
}

/// `rowdyn lineup` of the same squad with every seat of `seats` fixed: its one line-up.
fn cli_lineup(squad: &Path, seats: &[String]) -> Value {
    let mut command = rowdyn();
    command.arg("lineup").arg(eight()).arg("--squad").arg(squad).args(["--class", "8+", "--json", "-"]);
    for (k, name) in seats.iter().enumerate() {
        command.arg("--fix").arg(format!("{}={name}", k + 1));
    }
    let out = command.output().expect("run rowdyn lineup");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    v["lineups"][0].clone()
}

fn refused(r: &Response, status: u16, field: Option<&str>, says: &str) {
    assert_eq!(r.status, status, "{says}: {}", r.text());
    let v = r.json();
    assert_eq!(v["field"].as_str(), field, "{}", r.text());
    assert!(v["error"].as_str().is_some_and(|e| e.contains(says)), "expected `{says}` in {}", r.text());
}

fn raw(addr: std::net::SocketAddr, request: &[u8]) -> Response {
    let mut s = TcpStream::connect(addr).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(60))).expect("timeout");
    s.write_all(request).expect("send");
    read_response(&mut BufReader::new(s)).expect("an answer")
}

#[test]
fn the_lineup_endpoint_gives_rowdyn_lineups_numbers_and_names_every_problem() {
    let dir = out_dir("serve-lineup");
    let squad = pair_squad(&dir);
    let gates = fixture("sessions/m8+_20_gates/m8__20_gates_powerline.ron");
    let (e, s, g) = (eight(), squad.clone(), gates.clone());
    let flags = ["--candidates", e.to_str().unwrap(), s.to_str().unwrap(), g.to_str().unwrap()];
    let server = Served::start_with(&eight(), None, &flags);
    let mut client = Client::new(server.addr);
    let info = client.get("/api/lineup").json();
    assert_eq!(info["enabled"], true, "{info}");
    // The served session's class, its seats on the standard rig.
    assert_eq!(info["class"], "8+");
    let sides: Vec<&str> = info["seats"].as_array().unwrap().iter().map(|s| s["side"].as_str().unwrap()).collect();
    assert_eq!(sides, ["Starboard", "Port", "Starboard", "Port", "Starboard", "Port", "Starboard", "Port"]);
    let candidates = info["candidates"].as_array().unwrap();
    assert_eq!(candidates.len(), 10, "{info}");
    for c in candidates {
        for key in ["name", "session", "seat", "side", "rate_spm", "mass_kg", "work_j"] {
            assert!(!c[key].is_null(), "{key} of {c}");
        }
        assert!(c["unavailable"].is_null(), "{c}");
    }
    // A session without a blade fit is named, not fatal.
    let unavailable = info["unavailable_sessions"].as_array().unwrap();
    assert_eq!(unavailable.len(), 1, "{info}");
    assert!(unavailable[0]["name"].as_str().unwrap().ends_with("m8__20_gates_powerline.ron"));
    assert!(unavailable[0]["reason"].as_str().unwrap().contains("no blade fit"), "{}", unavailable[0]);
    assert!(server.stderr_has("has no candidates"), "{}", server.stderr());

    // The line-up's numbers are `rowdyn lineup`'s with every seat fixed.
    let seats = names();
    let a = client.post_json("/api/lineup", &json!({ "seats": seats }).to_string());
    assert_eq!(a.status, 200, "{}", a.text());
    let a = a.json();
    let cli = cli_lineup(&squad, &seats);
    let l = &a["lineup"];
    assert_eq!(l["rowers"], cli["rowers"]);
    assert_eq!(l["mean_speed_mps"].as_f64(), cli["mean_speed_mps"].as_f64(), "{l}");
    assert_eq!(l["contribution_mps"], cli["contribution_mps"]);
    assert_eq!(l["work_j"], cli["work_j"]);
    assert!(a["problem"].is_null() && a["seats"].as_array().unwrap().iter().all(|s| s["problem"].is_null()), "{a}");
    assert!((a["rate_spm"].as_f64().unwrap() - 36.0).abs() < 0.5, "{a}");
    // Each rower's contribution is there; the kept timing's cost when asked.
    assert_eq!(l["contribution_mps"].as_array().map(Vec::len), Some(8));
    let timed = client.post_json("/api/lineup", &json!({ "seats": seats, "keep_timing": true }).to_string()).json();
    assert!(timed["keep_timing"] == true && timed["lineup"]["asynchrony_cost_mps"].is_number(), "{timed}");

    // A port rower in a starboard seat and the reverse: named at their seats, no speed.
    let mut swapped = seats.clone();
    swapped.swap(0, 1);
    let w = client.post_json("/api/lineup", &json!({ "seats": swapped }).to_string());
    assert_eq!(w.status, 200);
    let w = w.json();
    assert!(w["lineup"].is_null(), "{w}");
    assert!(w["problem"].as_str().unwrap().contains("2 of the 8 seats cannot be rowed"), "{w}");
    let p0 = w["seats"][0]["problem"].as_str().unwrap();
    assert!(p0.contains("seat 1 of the 8+ is a starboard seat") && p0.contains("she rows port"), "{p0}");
    assert!(w["seats"][1]["problem"].as_str().unwrap().contains("is a port seat"), "{w}");
    assert!(w["seats"][2]["problem"].is_null());
    // A common rate too far from everyone's.
    let far = client.post_json("/api/lineup", &json!({ "seats": seats, "rate_spm": 30 }).to_string()).json();
    assert!(far["lineup"].is_null());
    assert!(far["seats"][7]["problem"].as_str().unwrap().contains("is 6.0 from the common 30.0 (limit ±4.0)"), "{far}");

    // Requests that name no line-up: 4xx naming the field.
    let mut seven = seats.clone();
    seven.pop();
    let mut unknown = seats.clone();
    unknown[3] = "nobody".to_owned();
    let mut twice = seats.clone();
    twice[2] = "bow".to_owned();
    for (body, status, field, says) in [
        ("{\"seats\": [\"bow\"".to_owned(), 400, Some("seats"), "EOF while parsing a list"),
        ("[\"bow\"]".to_owned(), 400, None, "must be a JSON object"),
        (json!({ "seats": seven }).to_string(), 400, Some("seats"), "must name one rower for each of its 8 seats"),
        (json!({ "seats": unknown }).to_string(), 400, Some("seats[3]"), "`nobody` is no candidate's name"),
        (json!({ "seats": twice }).to_string(), 400, Some("seats[2]"), "is already in seat 1"),
        (json!({ "seats": seats, "rate_spm": -2 }).to_string(), 400, Some("rate_spm"), "must be > 0"),
        (json!({ "seats": seats, "rate": 30 }).to_string(), 400, Some("rate"), "unknown field `rate`"),
        (json!({ "seats": [1, 2] }).to_string(), 400, Some("seats[0]"), "invalid type"),
        (json!({ "seats": vec!["bow"; 65] }).to_string(), 400, Some("seats"), "more than any boat has"),
    ] {
        refused(&client.post_json("/api/lineup", &body), status, field, says);
    }
    let r = client.send("POST", "/api/lineup", &[("Content-Type", "text/plain")], b"{}").expect("send");
    refused(&r, 415, None, "must be JSON");
    // The guards of every endpoint: the host, the body's size.
    let port = server.addr.port();
    let body = json!({ "seats": seats }).to_string();
    let r = raw(
        server.addr,
        format!(
            "POST /api/lineup HTTP/1.1\r\nHost: evil.example:{port}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
            body.len()
        )
        .as_bytes(),
    );
    assert_eq!(r.status, 421, "{}", r.text());
    let r = raw(
        server.addr,
        format!("POST /api/lineup HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nContent-Type: application/json\r\nContent-Length: 10000000\r\nConnection: close\r\n\r\n")
            .as_bytes(),
    );
    assert_eq!(r.status, 413, "{}", r.text());
    assert_eq!(client.post_json("/api/lineup", &body).status, 200, "still answering");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn without_candidates_the_panel_says_how_to_get_them() {
    let server = Served::start(&lw2x(), None);
    let mut client = Client::new(server.addr);
    let info = client.get("/api/lineup").json();
    assert_eq!(info["enabled"], false);
    assert!(info["note"].as_str().unwrap().contains("--candidates"), "{info}");
    refused(&client.post_json("/api/lineup", "{\"seats\": []}"), 404, None, "--candidates");
    // Flags of the panel need its candidates.
    let out = rowdyn().arg("serve").arg(lw2x()).args(["--lineup-class", "4x", "--port", "0"]).output().expect("run");
    assert_eq!(out.status.code(), Some(2), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--candidates"));
    // A rate that is not one is refused at the start.
    let out =
        rowdyn().arg("serve").arg(lw2x()).arg("--candidates").arg(lw2x()).args(["--lineup-rate=-3", "--port", "0"]).output().expect("run");
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("rate_spm = -3 must be > 0"), "{}", String::from_utf8_lossy(&out.stderr));
}
