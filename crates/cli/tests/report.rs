//! `rowdyn report` and `analyze --plots`: every figure holds its series, and
//! the page renders in headless Chromium with every figure loaded.

use std::path::{Path, PathBuf};
use std::process::Command;

fn rowdyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rowdyn"))
}

fn fixture(path: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures")).join(path)
}

/// Where tests leave files a person can look at.
fn target_dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../target/test-output"))
}

fn write_report(name: &str) -> PathBuf {
    let dir = target_dir().join(name);
    let _ = std::fs::remove_dir_all(&dir);
    let out = rowdyn()
        .arg("report")
        .arg(fixture("sessions/lw2x_32/lw2x_32.ron"))
        .arg("--out")
        .arg(&dir)
        .arg("--sweep")
        .arg(fixture("sweeps/lw2x_grid.ron"))
        .args(["--resamples", "50"])
        .output()
        .expect("run rowdyn report");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    dir
}

fn svg(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(format!("{name}.svg"))).unwrap_or_else(|e| panic!("{name}.svg: {e}"))
}

/// The series `id` is in the figure and has points (lines) or a shape (bands, cells).
fn assert_series(figure: &str, text: &str, id: &str) {
    let at = text.find(&format!("id=\"{id}\"")).unwrap_or_else(|| panic!("{figure}: no series `{id}`"));
    let element = &text[at..text[at..].find("/>").map_or(text.len(), |e| at + e)];
    if let Some(p) = element.find("data-points=\"") {
        let n: usize = element[p + 13..].split('"').next().and_then(|v| v.parse().ok()).unwrap_or(0);
        assert!(n > 10, "{figure}: series `{id}` has only {n} points");
    } else {
        assert!(element.contains("d=\"M") && element.matches('L').count() > 10, "{figure}: series `{id}` is empty");
    }
}

#[test]
fn every_figure_contains_its_series() {
    let dir = write_report("report-series");
    let gate = svg(&dir, "gate-force");
    for id in ["gate-force-r1", "gate-force-r2", "gate-force-r1-sd", "gate-force-r2-sd"] {
        assert_series("gate-force", &gate, id);
    }
    assert!(gate.contains("class=\"span drive\"") && gate.contains("class=\"span recovery\""));
    let angle = svg(&dir, "gate-angle");
    for id in ["gate-angle-r1", "gate-angle-r2", "gate-angle-r1-sd"] {
        assert_series("gate-angle", &angle, id);
    }
    let signature = svg(&dir, "signature");
    for id in ["signature-r1-drive", "signature-r1-recovery", "signature-r2-drive", "signature-r2-recovery"] {
        assert_series("signature", &signature, id);
    }
    let force = svg(&dir, "force-displacement");
    for id in ["force-displacement-r1-foot", "force-displacement-r1-handle", "force-displacement-r2-foot"] {
        assert_series("force-displacement", &force, id);
    }
    let accel = svg(&dir, "boat-accel");
    for id in ["boat-accel-measured", "boat-accel-f-foots", "boat-accel-m-sys", "boat-accel-calibrated"] {
        assert_series("boat-accel", &accel, id);
    }
    for seat in [1, 2] {
        let motion = svg(&dir, &format!("rower-motion-r{seat}"));
        for method in ["forces", "system", "handle", "seat", "calibrated", "handle-path"] {
            assert_series("rower-motion", &motion, &format!("rower-motion-r{seat}-{method}"));
        }
    }
    let speed = svg(&dir, "boat-speed");
    for id in ["boat-speed-measured", "boat-speed-m-sys", "boat-speed-calibrated"] {
        assert_series("boat-speed", &speed, id);
    }
    for heat in ["sweep-speed", "sweep-work"] {
        let text = svg(&dir, heat);
        // The first two axes of lw2x_grid.ron: 9 × 11 cells, feasible or marked.
        // (A cell that creates energy has its red frame on top: a second rect.)
        let cells = text.matches("class=\"cell").count() - text.matches("class=\"cell creates-energy\"").count();
        assert_eq!(cells, 99, "{heat}: {cells} cells");
        assert!(text.matches("data-value=").count() > 50, "{heat}: too few feasible cells");
    }
    let page = std::fs::read_to_string(dir.join("index.html")).expect("index.html");
    for table in ["crew", "boat-methods", "rower-methods", "calibration", "calibration-effect", "sweep-best"] {
        assert!(page.contains(&format!("<table id=\"{table}\"")), "table {table}");
    }
    // Self-contained: nothing is fetched from a network.
    assert!(!page.contains("http://") && !page.contains("https://"));
}

#[test]
fn analyze_plots_writes_the_figures() {
    let dir = target_dir().join("analyze-plots");
    let _ = std::fs::remove_dir_all(&dir);
    let out = rowdyn().arg("analyze").arg(fixture("sessions/w4x_34/w4x_34.ron")).arg("--plots").arg(&dir).output().expect("run");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for seat in 1..=4 {
        assert_series("gate-force", &svg(&dir, "gate-force"), &format!("gate-force-r{seat}"));
        assert_series("rower-motion", &svg(&dir, &format!("rower-motion-r{seat}")), &format!("rower-motion-r{seat}-forces"));
    }
}

fn chromium() -> Option<PathBuf> {
    if let Ok(path) = std::env::var("ROWDYN_CHROMIUM") {
        return Some(PathBuf::from(path));
    }
    ["chromium", "chromium-browser", "google-chrome"].iter().find_map(|name| {
        std::env::var_os("PATH").and_then(|paths| std::env::split_paths(&paths).map(|p| p.join(name)).find(|p| p.is_file()))
    })
}

fn headless(browser: &Path, profile: &Path) -> Command {
    let mut command = Command::new(browser);
    command.args([
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
        "--virtual-time-budget=5000",
    ]);
    command.arg(format!("--user-data-dir={}", profile.display()));
    command
}

#[test]
fn the_report_renders_in_headless_chromium() {
    let Some(browser) = chromium() else {
        // CI installs Debian's chromium (.ci/run); there a missing browser is a failure.
        assert!(std::env::var_os("CI").is_none(), "CI must have chromium (see .ci/run)");
        eprintln!("note: no chromium on this machine; the browser check is skipped (install Debian's `chromium`)");
        return;
    };
    let dir = write_report("report-browser");
    let page = dir.join("index.html");
    let url = format!("file://{}", page.canonicalize().expect("page path").display());
    let images = std::fs::read_to_string(&page).expect("page").matches("<img ").count();
    assert!(images >= 10, "{images} figures on the page");
    let profile = target_dir().join("chromium-profile");
    let dom = headless(&browser, &profile).arg("--dump-dom").arg(&url).output().expect("run chromium");
    let dom = String::from_utf8_lossy(&dom.stdout);
    let body = dom.find("<body").map(|b| &dom[b..dom[b..].find('>').map_or(dom.len(), |e| b + e)]).unwrap_or("");
    assert!(body.contains("data-figures=\"ok\""), "not every figure loaded: {body}");
    assert!(body.contains(&format!("data-figures-loaded=\"{images}/{images}\"")), "{body}");
    assert!(body.contains("data-errors=\"0\""), "errors on the page: {body}");

    let shot = target_dir().join("report-screenshot.png");
    let _ = std::fs::remove_file(&shot);
    let status = headless(&browser, &profile)
        .arg(format!("--screenshot={}", shot.display()))
        .arg("--window-size=1000,2400")
        .arg(&url)
        .output()
        .expect("run chromium");
    assert!(shot.exists(), "no screenshot: {}", String::from_utf8_lossy(&status.stderr));
    eprintln!("screenshot of the report: {}", shot.display());
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&shot).expect("open screenshot")));
    let mut reader = decoder.read_info().expect("PNG header");
    let mut buffer = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buffer).expect("PNG frame");
    let pixels = &buffer[..info.buffer_size()];
    let channels = info.color_type.samples();
    // Non-blank: a good share of the pixels is not white, and there is ink.
    let not_white = pixels.chunks(channels).filter(|p| p.iter().take(3).any(|c| *c < 235)).count();
    let dark = pixels.chunks(channels).filter(|p| p.iter().take(3).all(|c| *c < 80)).count();
    let total = pixels.len() / channels;
    assert!(not_white * 50 > total, "screenshot nearly blank: {not_white} of {total} pixels not white");
    assert!(dark > 1000, "no text or lines in the screenshot ({dark} dark pixels)");
}

/// Every figure and table of the report renders for a gate-only
/// eight (PowerLine layout, no foot or seat sensors), with the skipped
/// methods explained in place, and the page loads in headless Chromium.
#[test]
fn the_report_of_a_gate_only_crew_renders_with_the_skips_explained() {
    let dir = target_dir().join("report-gates");
    let _ = std::fs::remove_dir_all(&dir);
    let out = rowdyn()
        .arg("report")
        .arg(fixture("sessions/m8+_20_gates/m8__20_gates_powerline.ron"))
        .arg("--out")
        .arg(&dir)
        .arg("--sweep")
        .arg(fixture("sweeps/m8_20_gates_inboard.ron"))
        .output()
        .expect("run rowdyn report");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let page = std::fs::read_to_string(dir.join("index.html")).expect("index.html");
    for table in ["crew", "boat-methods", "rower-methods", "crew-check", "kinematic-fit", "sweep-best", "blades", "blade-energy"] {
        assert!(page.contains(&format!("<table id=\"{table}\"")), "table {table}");
    }
    // This twin's blades are slower than the water: the coach reads why
    // there is no Hydrodynamic sweep, next to the fit.
    assert!(page.contains("Warning: rowers 1, 2, 3, 4, 5, 6, 7, 8: the recorded blade moves slower than the water"), "blade warning");
    assert!(page.contains("No speed-matching factor, so no Hydrodynamic sweep"), "speed factor reason");
    // The methods a gate-only crew cannot run say why, where they would be.
    assert!(page.contains("skipped: the recording has no `r1_foot_fx` channel"), "no reason for the forces method");
    assert!(page.contains("skipped: the recording has no `r1_seat_pos` channel"), "no reason for the seat method");
    assert!(page.contains("No foot-stretcher force for 8 seats"), "force-displacement caption");
    for seat in 1..=8 {
        assert_series("gate-force", &svg(&dir, "gate-force"), &format!("gate-force-r{seat}"));
        let motion = svg(&dir, &format!("rower-motion-r{seat}"));
        for method in ["handle", "crew", "kinematic"] {
            assert_series("rower-motion", &motion, &format!("rower-motion-r{seat}-{method}"));
        }
        assert_series("force-displacement", &svg(&dir, "force-displacement"), &format!("force-displacement-r{seat}-handle"));
    }
    let accel = svg(&dir, "boat-accel");
    for id in ["boat-accel-measured", "boat-accel-m-sys"] {
        assert_series("boat-accel", &accel, id);
    }
    let images = page.matches("<img ").count();
    assert!(images >= 10, "{images} figures on the page");
    let Some(browser) = chromium() else {
        assert!(std::env::var_os("CI").is_none(), "CI must have chromium (see .ci/run)");
        eprintln!("note: no chromium on this machine; the browser check is skipped");
        return;
    };
    let url = format!("file://{}", dir.join("index.html").canonicalize().expect("page path").display());
    let profile = target_dir().join("chromium-profile-gates");
    let dom = headless(&browser, &profile).arg("--dump-dom").arg(&url).output().expect("run chromium");
    let dom = String::from_utf8_lossy(&dom.stdout);
    let body = dom.find("<body").map(|b| &dom[b..dom[b..].find('>').map_or(dom.len(), |e| b + e)]).unwrap_or("");
    assert!(body.contains(&format!("data-figures-loaded=\"{images}/{images}\"")) && body.contains("data-errors=\"0\""), "{body}");
}
