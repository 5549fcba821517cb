//! Test helpers for `rowdyn serve`: the server as a child process, a small
//! HTTP/1.1 client over a plain TCP stream (it can send what a polite
//! client would refuse to: lying lengths, 100 MB bodies, broken JSON), and
//! the headless-browser lookups.
#![allow(dead_code, missing_docs)]
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failed unwrap is a failed test

use std::io::{BufRead, BufReader, Write};
use std::net::{SocketAddr, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::Duration;

pub fn rowdyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rowdyn"))
}

pub fn fixture(path: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures")).join(path)
}

/// The pair `m2-_36` taken out of its session into a squad file in `dir`.
pub fn pair_squad(dir: &Path) -> PathBuf {
    let squad = dir.join("pair.ron");
    let out = rowdyn()
        .arg("lineup")
        .arg(fixture("sessions/m2-_36/m2__36.ron"))
        .args(["--class", "2-", "--rate", "36", "--save-squad"])
        .arg(&squad)
        .arg("--json")
        .arg(dir.join("pair.json"))
        .output()
        .expect("run rowdyn lineup");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    squad
}

/// Where tests leave files a person can look at.
pub fn target_dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../target/test-output"))
}

/// The double twin of the README.
pub fn lw2x() -> PathBuf {
    fixture("sessions/lw2x_32/lw2x_32.ron")
}

/// A shipped eight with gate sensors only (no foot-stretcher force) and a
/// speed channel, so that every mode can be built.
pub fn gate_only_eight() -> PathBuf {
    fixture("sessions/m8+_20_gates_blade/m8__20_gates_blade_powerline.ron")
}

/// `rowdyn serve SESSION --port 0` as a child process, killed on drop.
pub struct Served {
    child: Child,
    pub addr: SocketAddr,
    pub url: String,
    stderr: Arc<Mutex<String>>,
}

impl Served {
    /// Starts the server (in `cwd` if given) and waits for its address.
    pub fn start(session: &Path, cwd: Option<&Path>) -> Served {
        Served::start_with(session, cwd, &[])
    }

    /// [`Served::start`] with more flags of `rowdyn serve`.
    pub fn start_with(session: &Path, cwd: Option<&Path>, flags: &[&str]) -> Served {
        let mut command = rowdyn();
        command
            .arg("serve")
            .arg(session)
            .args(["--port", "0"])
            .args(flags)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped());
        if let Some(dir) = cwd {
            command.current_dir(dir);
        }
        let mut child = command.spawn().expect("start rowdyn serve");
        let stdout = child.stdout.take().expect("stdout");
        let stderr = child.stderr.take().expect("stderr");
        let log = Arc::new(Mutex::new(String::new()));
        let sink = Arc::clone(&log);
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                let mut text = sink.lock().unwrap();
                text.push_str(&line);
                text.push('\n');
            }
        });
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let mut lines = BufReader::new(stdout).lines();
            if let Some(Ok(first)) = lines.next() {
                let _ = tx.send(first);
            }
            // Keep draining so the pipe never fills.
            for _ in lines {}
        });
        let first = match rx.recv_timeout(Duration::from_secs(120)) {
            Ok(line) => line,
            Err(_) => {
                let _ = child.kill();
                panic!("rowdyn serve printed no address; stderr:\n{}", log.lock().unwrap());
            }
        };
        let url = first.split_whitespace().last().unwrap_or("").to_owned();
        assert!(first.starts_with("rowdyn serve: listening on http://127.0.0.1:"), "{first}");
        let addr: SocketAddr = url.trim_start_matches("http://").trim_end_matches('/').parse().expect("address");
        Served { child, addr, url, stderr: log }
    }

    pub fn stderr(&self) -> String {
        self.stderr.lock().unwrap().clone()
    }

    /// Whether standard error holds `needle` within 10 s: its lines are
    /// read by a thread of their own, which may not have read a line the
    /// server wrote before it began to listen.
    pub fn stderr_has(&self, needle: &str) -> bool {
        let deadline = std::time::Instant::now() + Duration::from_secs(10);
        while !self.stderr().contains(needle) {
            if std::time::Instant::now() > deadline {
                return false;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        true
    }

    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Waits (bounded) for the process to end; its exit code.
    pub fn wait_exit(&mut self, limit: Duration) -> Option<i32> {
        let start = std::time::Instant::now();
        while start.elapsed() < limit {
            if let Ok(Some(status)) = self.child.try_wait() {
                return status.code();
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        None
    }

    /// Whether the process is still running.
    pub fn alive(&mut self) -> bool {
        matches!(self.child.try_wait(), Ok(None))
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// An HTTP answer.
#[derive(Debug)]
pub struct Response {
    pub status: u16,
    pub headers: Vec<(String, String)>,
    pub body: Vec<u8>,
}

impl Response {
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers.iter().find(|(k, _)| k.eq_ignore_ascii_case(name)).map(|(_, v)| v.as_str())
    }

    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }

    pub fn json(&self) -> serde_json::Value {
        serde_json::from_slice(&self.body).unwrap_or_else(|e| panic!("not JSON ({e}): {}", self.text()))
    }
}

/// A keep-alive HTTP/1.1 client to one address.
pub struct Client {
    addr: SocketAddr,
    stream: Option<BufReader<TcpStream>>,
}

impl Client {
    pub fn new(addr: SocketAddr) -> Client {
        Client { addr, stream: None }
    }

    fn connect(&mut self) -> std::io::Result<&mut BufReader<TcpStream>> {
        if self.stream.is_none() {
            let s = TcpStream::connect_timeout(&self.addr, Duration::from_secs(10))?;
            s.set_read_timeout(Some(Duration::from_secs(30)))?;
            s.set_write_timeout(Some(Duration::from_secs(30)))?;
            s.set_nodelay(true)?;
            self.stream = Some(BufReader::new(s));
        }
        Ok(self.stream.as_mut().expect("connected"))
    }

    /// Sends one request and reads its answer; reconnects once if a kept
    /// connection turns out closed.
    pub fn send(&mut self, method: &str, path: &str, headers: &[(&str, &str)], body: &[u8]) -> std::io::Result<Response> {
        let mut head = format!("{method} {path} HTTP/1.1\r\nHost: {}\r\n", self.addr);
        for (k, v) in headers {
            head.push_str(&format!("{k}: {v}\r\n"));
        }
        if !headers.iter().any(|(k, _)| k.eq_ignore_ascii_case("content-length") || k.eq_ignore_ascii_case("transfer-encoding")) {
            head.push_str(&format!("Content-Length: {}\r\n", body.len()));
        }
        head.push_str("\r\n");
        let mut message = head.into_bytes();
        message.extend_from_slice(body);
        let reused = self.stream.is_some();
        match self.exchange(&message) {
            Ok(r) => Ok(r),
            Err(_) if reused => {
                self.stream = None;
                self.exchange(&message)
            }
            Err(e) => Err(e),
        }
    }

    fn exchange(&mut self, message: &[u8]) -> std::io::Result<Response> {
        let stream = self.connect()?;
        stream.get_mut().write_all(message)?;
        let response = read_response(stream);
        match &response {
            Ok(r) if r.header("connection").is_some_and(|c| c.eq_ignore_ascii_case("close")) => self.stream = None,
            Err(_) => self.stream = None,
            _ => {}
        }
        response
    }

    pub fn get(&mut self, path: &str) -> Response {
        self.send("GET", path, &[], b"").unwrap_or_else(|e| panic!("GET {path}: {e}"))
    }

    pub fn post_json(&mut self, path: &str, body: &str) -> Response {
        self.send("POST", path, &[("Content-Type", "application/json")], body.as_bytes()).unwrap_or_else(|e| panic!("POST {path}: {e}"))
    }
}

/// Reads one HTTP/1.1 response (Content-Length, chunked or until close).
pub fn read_response(stream: &mut impl BufRead) -> std::io::Result<Response> {
    let bad = |what: String| std::io::Error::new(std::io::ErrorKind::InvalidData, what);
    let mut line = String::new();
    if stream.read_line(&mut line)? == 0 {
        return Err(std::io::Error::new(std::io::ErrorKind::UnexpectedEof, "connection closed before a response"));
    }
    let status: u16 = line.split_whitespace().nth(1).and_then(|s| s.parse().ok()).ok_or_else(|| bad(format!("status line {line:?}")))?;
    let mut headers = Vec::new();
    loop {
        line.clear();
        stream.read_line(&mut line)?;
        let l = line.trim_end();
        if l.is_empty() {
            break;
        }
        if let Some((k, v)) = l.split_once(':') {
            headers.push((k.trim().to_owned(), v.trim().to_owned()));
        }
    }
    let find = |name: &str| headers.iter().find(|(k, _): &&(String, String)| k.eq_ignore_ascii_case(name)).map(|(_, v)| v.clone());
    let mut body = Vec::new();
    if status == 100 {
        return Ok(Response { status, headers, body });
    }
    if let Some(len) = find("content-length") {
        let n: usize = len.parse().map_err(|_| bad(format!("content-length {len}")))?;
        body.resize(n, 0);
        stream.read_exact(&mut body)?;
    } else if find("transfer-encoding").is_some_and(|t| t.eq_ignore_ascii_case("chunked")) {
        loop {
            line.clear();
            stream.read_line(&mut line)?;
            let size =
                usize::from_str_radix(line.trim().split(';').next().unwrap_or(""), 16).map_err(|_| bad(format!("chunk {line:?}")))?;
            let start = body.len();
            body.resize(start + size, 0);
            stream.read_exact(&mut body[start..])?;
            line.clear();
            stream.read_line(&mut line)?;
            if size == 0 {
                break;
            }
        }
    } else {
        stream.read_to_end(&mut body)?;
    }
    Ok(Response { status, headers, body })
}

/// A program on the PATH (or the path in `env`).
pub fn program(env: &str, names: &[&str]) -> Option<PathBuf> {
    if let Ok(path) = std::env::var(env) {
        return Some(PathBuf::from(path));
    }
    names.iter().find_map(|name| {
        std::env::var_os("PATH").and_then(|paths| std::env::split_paths(&paths).map(|p| p.join(name)).find(|p| p.is_file()))
    })
}

/// Percentile of sorted samples (nearest rank).
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = ((p / 100.0) * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// `clients` threads, each on its own keep-alive connection, send
/// `requests` `POST /api/evaluate` between them (bodies vary so nothing is
/// cached); every answer must be 200 and feasible. Returns the sorted
/// latencies (ms). Bounded: a fixed count, 30 s socket time-outs.
pub fn load(addr: SocketAddr, clients: usize, requests: usize) -> Vec<f64> {
    let threads: Vec<_> = (0..clients)
        .map(|c| {
            let count = requests / clients + usize::from(c < requests % clients);
            std::thread::spawn(move || {
                let mut client = Client::new(addr);
                let mut latencies = Vec::with_capacity(count);
                for k in 0..count {
                    let mm = ((c * 7919 + k * 31) % 81) as f64 - 40.0;
                    let body = format!(
                        r#"{{"changes": [{{"seat": 1, "inboard_m": {}}}, {{"seat": 2, "foot_stretcher_m": {}}}]}}"#,
                        mm / 1000.0,
                        -(mm / 2000.0)
                    );
                    let start = std::time::Instant::now();
                    let r = client.post_json("/api/evaluate", &body);
                    latencies.push(start.elapsed().as_secs_f64() * 1e3);
                    assert_eq!(r.status, 200, "{}", r.text());
                    // A cheap check: parsing every answer would take the server's cores.
                    assert!(r.body.windows(15).any(|w| w == br#""feasible":true"#), "{body}: {}", r.text());
                }
                latencies
            })
        })
        .collect();
    let mut all: Vec<f64> = threads.into_iter().flat_map(|t| t.join().expect("client thread")).collect();
    all.sort_by(f64::total_cmp);
    all
}
