//! Every example of "never a confident wrong answer": realistic
//! bad data, bad flags and bad output targets each give exit 1 (or 2 for
//! usage) with a message naming the culprit, or a counted exclusion in the
//! output — never exit 0 with confident numbers. docs/cli.md's "When things
//! go wrong" quotes these messages.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn rowdyn() -> Command {
    Command::new(env!("CARGO_BIN_EXE_rowdyn"))
}

fn fixtures() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))
}

/// A copy of the lw2x_32 session in its own folder, to be spoilt.
struct Case {
    dir: PathBuf,
    header: Vec<String>,
    rows: Vec<Vec<String>>,
    manifest: String,
}

/// The spoilt copy goes with the case, whatever the test's outcome.
impl Drop for Case {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

impl Case {
    fn new(test: &str) -> Case {
        let dir = std::env::temp_dir().join(format!("rowdyn-wrong-{}-{test}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("temp dir");
        let src = fixtures().join("sessions/lw2x_32");
        let csv = std::fs::read_to_string(src.join("lw2x_32.csv")).expect("fixture csv");
        let mut lines = csv.lines();
        let header = lines.next().expect("header").split(',').map(str::to_owned).collect();
        let rows = lines.map(|l| l.split(',').map(str::to_owned).collect()).collect();
        let manifest = std::fs::read_to_string(src.join("lw2x_32.ron")).expect("fixture manifest");
        Case { dir, header, rows, manifest }
    }

    fn column(&self, name: &str) -> usize {
        self.header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"))
    }

    fn set(&mut self, name: &str, f: impl Fn(usize, &str) -> String) -> &mut Case {
        let c = self.column(name);
        for (k, row) in self.rows.iter_mut().enumerate() {
            row[c] = f(k, &row[c]);
        }
        self
    }

    fn manifest_edit(&mut self, from: &str, to: &str) -> &mut Case {
        assert!(self.manifest.contains(from), "the manifest has no `{from}`");
        self.manifest = self.manifest.replacen(from, to, 1);
        self
    }

    fn csv_text(&self) -> String {
        let mut text = self.header.join(",");
        text.push('\n');
        for row in &self.rows {
            text.push_str(&row.join(","));
            text.push('\n');
        }
        text
    }

    /// Writes the files; returns the manifest's path.
    fn write(&self) -> PathBuf {
        std::fs::write(self.dir.join("lw2x_32.csv"), self.csv_text()).expect("write csv");
        let path = self.dir.join("lw2x_32.ron");
        std::fs::write(&path, &self.manifest).expect("write manifest");
        path
    }

    fn sweep(&self) -> PathBuf {
        let text = std::fs::read_to_string(fixtures().join("sweeps/lw2x_inboard.ron"))
            .expect("sweep fixture")
            .replace("../sessions/lw2x_32/lw2x_32.ron", "lw2x_32.ron");
        let path = self.dir.join("sweep.ron");
        std::fs::write(&path, text).expect("write sweep");
        path
    }
}

fn run(args: &[&str], paths: &[&Path]) -> Output {
    let mut cmd = rowdyn();
    cmd.args(args);
    for p in paths {
        cmd.arg(p);
    }
    cmd.output().expect("run rowdyn")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Exit status `code` and a message naming every part.
fn fails(out: &Output, code: i32, parts: &[&str]) -> String {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(code), "stderr: {err}\nstdout: {}", String::from_utf8_lossy(&out.stdout));
    assert!(!err.contains("panicked"), "{err}");
    for part in parts {
        assert!(err.contains(part), "`{err}` should name `{part}`");
    }
    err
}

fn json(out: &Output) -> serde_json::Value {
    assert!(out.status.success(), "{}", stderr(out));
    serde_json::from_slice(&out.stdout).expect("JSON")
}

#[test]
fn a_glitched_cell_is_named_with_its_line_column_and_limit() {
    for glitch in ["3.4e38", "1e300"] {
        let mut case = Case::new(&format!("glitch{}", glitch.len()));
        case.set("r1_port_gate_fx", |k, v| if k == 500 { glitch.to_owned() } else { v.to_owned() });
        let manifest = case.write();
        let col = case.column("r1_port_gate_fx") + 1;
        let line = format!("lw2x_32.csv:502:{col}");
        for args in [&["analyze", "--json", "-"][..], &["calibrate", "--objective", "lsq", "--bootstrap", "0"], &["fit-params"]] {
            fails(&run(args, &[&manifest]), 1, &[&line, "`r1_port_gate_fx`", "±5000 N", "limits.force_n", "bad_data: DropStrokes"]);
        }
        let out = run(&["sweep", "--out"], &[&case.dir.join("out.csv"), &case.sweep()]);
        fails(&out, 1, &[&line, "`r1_port_gate_fx`"]);
        assert!(!case.dir.join("out.csv").exists());
    }
}

#[test]
fn a_glitch_under_drop_bad_strokes_is_a_counted_exclusion() {
    let mut case = Case::new("glitch_drop");
    case.set("r1_port_gate_fx", |k, v| if k == 500 { "3.4e38".to_owned() } else { v.to_owned() });
    let manifest = case.write();
    let clean = json(&run(&["analyze", "--json", "-"], &[&fixtures().join("sessions/lw2x_32/lw2x_32.ron")]));
    let v = json(&run(&["analyze", "--drop-bad-strokes", "--json", "-"], &[&manifest]));
    assert_eq!(v["data"]["implausible_samples"], 1);
    assert_eq!(v["data"]["dropped_strokes_by_reason"]["an implausible value in `r1_port_gate_fx`"], 1);
    assert_eq!(v["strokes"]["kept"].as_u64(), clean["strokes"]["kept"].as_u64().map(|k| k - 1));
    let rmse = v["boat_accel"]["m_sys"]["rmse_mps2"].as_f64().expect("a number");
    assert!(rmse < 2.0, "{rmse}");
    // The same through the manifest.
    case.manifest_edit("    rowers:", "    bad_data: DropStrokes,\n    rowers:");
    let manifest = case.write();
    let w = json(&run(&["calibrate", "--bootstrap", "0", "--json", "-"], &[&manifest]));
    assert_eq!(w["data"][0]["implausible_samples"], 1);
    let gain = w["rowers"][0]["gain"].as_f64().expect("gain");
    assert!((gain - 0.99).abs() < 0.02, "{gain}");
}

#[test]
fn a_hole_in_the_time_axis_is_an_error_or_drops_the_strokes_across_it() {
    let mut case = Case::new("hole");
    case.rows.drain(1000..1100); // 2 s of rows missing
    let manifest = case.write();
    fails(&run(&["analyze"], &[&manifest]), 1, &["lw2x_32.csv:1002:1", "a hole in the time axis", "19.98 to 22 s", "100 samples missing"]);
    let v = json(&run(&["analyze", "--drop-bad-strokes", "--json", "-"], &[&manifest]));
    assert_eq!(v["data"]["time_axis_breaks"], 1);
    assert_eq!(v["data"]["dropped_strokes_by_reason"]["a hole in the time axis"], 1);
}

#[test]
fn a_sample_rate_that_disagrees_with_the_time_column_shows_both() {
    let mut case = Case::new("rate");
    case.set("time", |k, _| format!("{:.3}", k as f64 * 0.01));
    fails(&run(&["analyze"], &[&case.write()]), 1, &["shows 100 Hz", "sample_rate_hz says 50 Hz"]);
}

#[test]
fn time_in_milliseconds_is_named() {
    let mut case = Case::new("ms");
    case.set("time", |k, _| format!("{}", k * 20));
    let manifest = case.write();
    fails(&run(&["analyze"], &[&manifest]), 1, &["looks like milliseconds", "0.05 Hz"]);
    fails(&run(&["analyze", "--segments"], &[&manifest]), 1, &["looks like milliseconds"]);
}

/// σ ≈ 1° pseudo-noise in degrees, repeatable.
fn noise(k: usize) -> f64 {
    let x = (k as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15) ^ 0x5DEE_CE66;
    let u = (x.wrapping_mul(0xBF58_476D_1CE4_E5B9) >> 11) as f64 / (1u64 << 53) as f64;
    (u - 0.5) * 3.46
}

#[test]
fn an_angle_of_pure_noise_finds_no_strokes() {
    let mut case = Case::new("noise");
    // Each sensor its own noise: one noise in four columns is a duplicated channel (docs/model.md §2.10).
    for (i, name) in ["r1_port_angle", "r1_stbd_angle", "r2_port_angle", "r2_stbd_angle"].into_iter().enumerate() {
        case.set(name, |k, _| format!("{:.3}", noise(k + 100_003 * i)));
    }
    let manifest = case.write();
    for args in [&["analyze"][..], &["calibrate"], &["fit-params"]] {
        fails(&run(args, &[&manifest]), 1, &["no strokes found in `r2_port_angle`: angle range", "20°"]);
    }
    fails(&run(&["sweep", "--out"], &[&case.dir.join("s.csv"), &case.sweep()]), 1, &["no strokes found"]);
}

#[test]
fn a_pause_invents_no_catches() {
    let mut case = Case::new("pause");
    // 10 s at frontstops: every channel holds the value of row 800.
    let hold = case.rows[800].clone();
    for k in 800..1300 {
        for (c, h) in case.header.iter().enumerate() {
            if h != "time" {
                case.rows[k][c] = hold[c].clone();
            }
        }
    }
    let v = json(&run(&["analyze", "--json", "-"], &[&case.write()]));
    let rate = v["strokes"]["rate_spm"].as_f64().expect("rate");
    assert!((rate - 32.0).abs() < 0.5, "kept strokes are the real ones: {rate}");
    assert!(v["strokes"]["detected"].as_u64().expect("detected") <= 16, "{}", v["strokes"]);
    assert!(v["strokes"]["dropped"].as_u64().expect("dropped") >= 1);
}

#[test]
fn a_sensor_fault_stops_the_segment_paths_too() {
    // One of her two gates reads ×1.8 (docs/model.md §2.10): every steady
    // segment's average is refused as the whole recording's is, so
    // `--segments` fails naming the fault instead of tabulating it.
    let mut case = Case::new("segments_fault");
    for name in ["r1_stbd_gate_fx", "r1_stbd_gate_fy"] {
        case.set(name, |_, v| v.parse::<f64>().map_or_else(|_| v.to_owned(), |x| format!("{}", x * 1.8)));
    }
    let manifest = case.write();
    let named = ["a sensor fault", "a sculler's gates of different work", "r1_stbd"];
    fails(&run(&["analyze"], &[&manifest]), 1, &named);
    let segments = fails(&run(&["analyze", "--segments", "--json", "-"], &[&manifest]), 1, &named);
    assert!(segments.contains("steady segment"), "{segments}");
    fails(&run(&["strokes", "--segments", "--json", "-"], &[&manifest]), 1, &named);
}

#[test]
fn a_dead_accelerometer_skips_what_needs_it_and_calibration_refuses() {
    let mut case = Case::new("dead_accel");
    case.set("boat_accel", |_, _| "0.0".to_owned());
    let manifest = case.write();
    let v = json(&run(&["analyze", "--json", "-"], &[&manifest]));
    for method in ["f_foots", "m_sys"] {
        assert!(v["boat_accel"][method]["rmse_mps2"].is_null());
        assert!(v["boat_accel"][method]["skipped"].as_str().unwrap_or("").contains("`boat_accel` is dead: constant 0 m/s²"), "{v}");
    }
    assert!(v["rower_motion"]["forces"]["skipped"].as_str().unwrap_or("").contains("boat_accel"));
    assert!(v["data"]["dead_channels"]["boat_accel"].is_string());
    fails(&run(&["calibrate"], &[&manifest]), 1, &["cannot be calibrated", "`boat_accel` is dead"]);
}

#[test]
fn a_dead_foot_sensor_skips_the_forces_method_and_calibration_refuses() {
    let mut case = Case::new("dead_foot");
    case.set("r2_foot_fx", |_, _| "0.0".to_owned());
    let manifest = case.write();
    let v = json(&run(&["analyze", "--json", "-"], &[&manifest]));
    assert!(v["rower_motion"]["forces"]["skipped"].as_str().unwrap_or("").contains("`r2_foot_fx` is dead"), "{v}");
    fails(&run(&["calibrate"], &[&manifest]), 1, &["rower 2 (stroke)", "`r2_foot_fx` is dead", "not identifiable"]);
}

#[test]
fn a_foot_sensor_that_reads_inverted_gets_no_calibration_and_is_named() {
    // Mounted the wrong way round: negated, her foot force lines up with her
    // gate force as a foot force does (correlation 1.00, 20 ms ahead), as
    // read it does not (0.37 at the end of the search) — a sensor fault
    // (docs/model.md §2.10) that stops every command before any number.
    let mut case = Case::new("inverted_foot");
    case.set("r2_foot_fx", |_, v| v.strip_prefix('-').map_or_else(|| format!("-{v}"), str::to_owned));
    let manifest = case.write();
    let named = [
        "rower 2 (stroke), channel `r2_foot_fx`",
        "out of line with her gate force",
        "but negated 1.00",
        "reads inverted",
        "negate `r2_foot_fx`",
    ];
    fails(&run(&["analyze", "--json", "-"], &[&manifest]), 1, &named);
    fails(&run(&["calibrate"], &[&manifest]), 1, &named);
    // The sweep that calibrates first refuses as well, rather than sweeping a calibration of nothing.
    let sweep = case.dir.join("sweep.ron");
    let text = format!(
        "Sweep(session: {:?}, calibrate: true, grid: [Axis(rower: 1, param: Inboard, values: [-0.01, 0.0, 0.01])], mode: ForceConstrained)",
        manifest
    );
    std::fs::write(&sweep, text).expect("write");
    fails(&run(&["sweep", "--out"], &[&case.dir.join("out.csv"), &sweep]), 1, &["reads inverted"]);
}

#[test]
fn forces_in_another_unit_than_declared_fail_the_energy_balance_with_the_unit_named() {
    // Every force channel stays within its own range, but a crew pulling
    // 9.8× too little (kgf read as N) cannot move the boat at its speed.
    let mut case = Case::new("force_unit");
    case.manifest_edit("force: Kgf", "force: N");
    let manifest = case.write();
    for command in ["analyze", "calibrate", "strokes"] {
        fails(
            &run(&[command], &[&manifest]),
            1,
            &["the crew's handle power", "× the hull's drag power", "crew_limits.power_balance", "in kgf but read as N?", "units.force"],
        );
    }
    // The speed channel in km/h: the momentum balance of the gate forces
    // contradicts it, so it is named, with the unit, and not used.
    let mut case = Case::new("speed_unit");
    case.set("boat_speed", |_, v| v.parse::<f64>().map_or_else(|_| v.to_owned(), |x| format!("{}", 3.6 * x)));
    let manifest = case.write();
    let v = json(&run(&["analyze", "--json", "-"], &[&manifest]));
    assert_ne!(v["speed"]["source"], "speed_channel", "{}", v["speed"]);
    let named = v["notes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|n| n.as_str())
        .any(|n| n.contains("the Speed channel reads 260 % high") && n.contains("in km/h but read as m/s?") && n.contains("not used"));
    assert!(named, "{}", v["notes"]);
    // A manifest may widen the range, e.g. for a boat towed or coasting.
    let mut case = Case::new("force_unit_widened");
    case.manifest_edit("force: Kgf", "force: N");
    case.manifest_edit("units:", "crew_limits: CrewLimits(power_balance: (0.01, 100.0)),\n    units:");
    let manifest = case.write();
    json(&run(&["analyze", "--json", "-"], &[&manifest]));
}

#[test]
fn an_accelerometer_in_g_is_named_by_the_speed_channel() {
    // In g read as m/s²: its mean is removed anyway and the energy adds up,
    // but the boat's speed would swing 9.8× too little within a stroke.
    let mut case = Case::new("accel_in_g");
    case.set("boat_accel", |_, v| v.parse::<f64>().map_or_else(|_| v.to_owned(), |x| format!("{}", x / 9.80665)));
    let manifest = case.write();
    for command in ["analyze", "calibrate", "strokes"] {
        fails(
            &run(&[command], &[&manifest]),
            1,
            &[
                "the speed channel `boat_speed` swings by",
                "9.8",
                "crew_limits.speed_swing_ratio",
                "in g read as m/s²",
                "×9.80665 would fit",
            ],
        );
    }
    // A manifest may widen the range (a speed channel known to be noise).
    let mut case = Case::new("accel_in_g_widened");
    case.set("boat_accel", |_, v| v.parse::<f64>().map_or_else(|_| v.to_owned(), |x| format!("{}", x / 9.80665)));
    case.manifest_edit("units:", "crew_limits: CrewLimits(speed_swing_ratio: (0.0, 20.0)),\n    units:");
    let manifest = case.write();
    json(&run(&["analyze", "--json", "-"], &[&manifest]));
}

#[test]
fn work_beyond_the_limits_is_refused_clearly() {
    let session = fixtures().join("sessions/lw2x_32/lw2x_32.ron");
    fails(&run(&["calibrate", "--bootstrap", "1000000000"], &[&session]), 1, &["limit of 100000 resamples", "--max-resamples"]);
    fails(&run(&["calibrate", "--bootstrap", "18446744073709551615"], &[&session]), 1, &["limit"]);
    fails(&run(&["calibrate", "--bootstrap", "2"], &[&session]), 2, &["at least 40 resamples"]);
    let dir = std::env::temp_dir().join(format!("rowdyn-wrong-{}-report", std::process::id()));
    fails(&run(&["report", "--resamples", "1000000000", "--out"], &[&dir, &session]), 1, &["--resamples", "limit"]);
    let sweep = fixtures().join("sweeps/lw2x_inboard.ron");
    fails(&run(&["sweep", "--threads", "100000"], &[&sweep]), 1, &["--threads 100000", "--max-threads"]);
    // Synthetic twins: 1 GHz, and a million seconds.
    let twin = std::fs::read_to_string(fixtures().join("twins/m1x_30.ron")).expect("twin");
    let case = Case::new("synth_limits");
    for (edit, part) in [("duration_s: 40.0,\n    sample_rate_hz: 1e9,", "at most 20000 Hz"), ("duration_s: 1e6,", "--max-samples")] {
        let spec = twin.replacen("duration_s: 40.0,", edit, 1);
        let path = case.dir.join("twin.ron");
        std::fs::write(&path, spec).expect("write");
        fails(&run(&["synth", "--out"], &[&case.dir.join("out"), &path]), 1, &[part]);
    }
}

#[test]
fn ctrl_c_leaves_no_complete_looking_file() {
    let case = Case::new("interrupt");
    let sweep = case.dir.join("big.ron");
    let text = format!(
        "Sweep(session: {:?}, calibrate: false, grid: [\
         Axis(rower: 1, param: Inboard, from: -0.04, to: 0.04, steps: 60),\
         Axis(rower: 1, param: FootStretcher, from: -0.05, to: 0.05, steps: 60),\
         Axis(rower: 2, param: Inboard, from: -0.04, to: 0.04, steps: 60),\
         Axis(rower: 2, param: FootStretcher, from: -0.05, to: 0.05, steps: 60)])",
        fixtures().join("sessions/lw2x_32/lw2x_32.ron")
    );
    std::fs::write(&sweep, text).expect("write sweep");
    let out_csv = case.dir.join("out.csv");
    let child =
        rowdyn().args(["sweep", "--threads", "1", "--out"]).arg(&out_csv).arg(&sweep).stderr(Stdio::piped()).spawn().expect("spawn");
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let killed = Command::new("kill").args(["-INT", &child.id().to_string()]).status().expect("kill");
    assert!(killed.success());
    let out = child.wait_with_output().expect("wait");
    let err = fails(&out, 130, &["interrupted"]);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(!out_csv.exists(), "an interrupted table must not look complete");
    let left: Vec<_> = std::fs::read_dir(&case.dir).expect("dir").filter_map(Result::ok).map(|e| e.file_name()).collect();
    assert_eq!(left.len(), 1, "only the sweep file is left: {left:?}");
}

#[test]
fn a_full_disk_on_standard_output_is_an_error() {
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full");
    let Ok(full) = full else { return };
    let out =
        rowdyn().args(["analyze", "--json", "-"]).arg(fixtures().join("sessions/lw2x_32/lw2x_32.ron")).stdout(full).output().expect("run");
    fails(&out, 1, &["cannot write to standard output"]);
}

#[test]
fn outputs_never_overwrite_an_input() {
    let case = Case::new("overwrite");
    let manifest = case.write();
    let csv = case.dir.join("lw2x_32.csv");
    let before = std::fs::read(&csv).expect("csv");
    fails(&run(&["analyze", "--json"], &[&csv, &manifest]), 2, &["refusing to overwrite", "lw2x_32.csv"]);
    fails(&run(&["calibrate", "--bootstrap", "0", "--json"], &[&manifest, &manifest]), 2, &["refusing to overwrite"]);
    fails(&run(&["sweep", "--out"], &[&manifest, &case.sweep()]), 2, &["--out", "refusing to overwrite"]);
    fails(
        &run(&["sweep", "--out"], &[&case.dir.join("a.csv"), &PathBuf::from("--json"), &case.dir.join("a.csv"), &case.sweep()]),
        2,
        &["name the same file"],
    );
    assert_eq!(std::fs::read(&csv).expect("csv"), before, "the recording is intact");
}

#[test]
fn one_machine_readable_stream_per_standard_output() {
    let sweep = fixtures().join("sweeps/lw2x_inboard.ron");
    fails(&run(&["sweep", "--json", "-"], &[&sweep]), 2, &["--json -", "--out FILE.csv"]);
}

#[test]
fn a_bad_heatmap_is_refused_before_the_table_is_written() {
    let case = Case::new("heatmap");
    let out_csv = case.dir.join("t.csv");
    let sweep = fixtures().join("sweeps/lw2x_grid.ron");
    let out = run(
        &["sweep", "--plots"],
        &[&case.dir.join("plots"), &PathBuf::from("--heatmap"), Path::new("r1_inboard,r9_span"), &PathBuf::from("--out"), &out_csv, &sweep],
    );
    assert!(matches!(out.status.code(), Some(1 | 2)), "{}", stderr(&out));
    assert!(stderr(&out).contains("r9_span"), "{}", stderr(&out));
    assert!(!out_csv.exists(), "nothing written before the refusal");
}

#[test]
fn impossible_crew_constants_and_units_are_named() {
    for (test, from, to, parts) in [
        ("rad", "angle: Deg", "angle: Rad", &["`r1_port_angle`", "angle: Deg", "±120 °"][..]),
        ("grams", "mass_kg: 59.0,", "mass_kg: 59000.0,", &["rower 1 (bow)", "`mass_kg` = 59000", "grams"]),
        ("arms", "v_avg:", "arms_m: 100.0, v_avg:", &["`arms_m` = 100", "crew_limits.arms_m", "centimetres"]),
    ] {
        let mut case = Case::new(test);
        case.manifest_edit(from, to);
        fails(&run(&["analyze"], &[&case.write()]), 1, parts);
    }
    let mut case = Case::new("cox");
    case.manifest_edit(r#"class: "2x""#, r#"class: "2+""#);
    case.manifest_edit("Rower(seat: 2,", "Rower(seat: 2, side: Port,");
    fails(&run(&["analyze"], &[&case.write()]), 1, &["`cox_kg` = missing", "carries a cox"]);
}

#[test]
fn filled_gaps_are_reported_in_every_output() {
    let mut case = Case::new("gaps");
    case.set("r1_foot_fx", |k, v| if (700..703).contains(&k) { String::new() } else { v.to_owned() });
    case.manifest_edit("    rowers:", "    gaps: Interpolate,\n    rowers:");
    let manifest = case.write();
    let v = json(&run(&["analyze", "--json", "-"], &[&manifest]));
    assert_eq!(v["data"]["gaps_filled"], 3);
    assert_eq!(v["data"]["gaps_filled_by_channel"]["r1_foot_fx"], 3);
    let text = run(&["analyze"], &[&manifest]);
    assert!(String::from_utf8_lossy(&text.stdout).contains("3 empty cells filled by interpolation (3 in `r1_foot_fx`)"));
    let v = json(&run(&["calibrate", "--bootstrap", "0", "--json", "-"], &[&manifest]));
    assert_eq!(v["data"][0]["gaps_filled"], 3);
    let v = json(&run(&["fit-params", "--json", "-"], &[&manifest]));
    assert_eq!(v["data"]["gaps_filled"], 3);
    let out = case.dir.join("s.csv");
    let v = json(&run(&["sweep", "--out"], &[&out, &PathBuf::from("--json"), Path::new("-"), &case.sweep()]));
    assert_eq!(v["data"]["gaps_filled"], 3);
}

fn utf16(text: &str, little: bool, bom: bool) -> Vec<u8> {
    let mut out = Vec::new();
    if bom {
        out.extend(if little { [0xFF, 0xFE] } else { [0xFE, 0xFF] });
    }
    for u in text.encode_utf16() {
        out.extend(if little { u.to_le_bytes() } else { u.to_be_bytes() });
    }
    out
}

#[test]
fn real_encodings_read_like_plain_utf8() {
    let src = fixtures().join("sessions/m8+_36_gates");
    let reference = json(&run(&["analyze", "--json", "-"], &[&src.join("m8__36_powerline.ron")]));
    let export = std::fs::read_to_string(src.join("m8__36.txt")).expect("export");
    let manifest = std::fs::read_to_string(src.join("m8__36_powerline.ron")).expect("manifest");
    let case = Case::new("encodings");
    for (k, (little, bom)) in [(true, false), (true, true), (false, true), (false, false)].into_iter().enumerate() {
        std::fs::write(case.dir.join("m8__36.txt"), utf16(&export.replace('\n', "\r\n"), little, bom)).expect("write");
        // The manifest: UTF-8 with a BOM, or UTF-16 like the export.
        let path = case.dir.join(format!("m{k}.ron"));
        if k % 2 == 0 {
            std::fs::write(&path, format!("\u{feff}{manifest}")).expect("write");
        } else {
            std::fs::write(&path, utf16(&manifest, little, true)).expect("write");
        }
        let v = json(&run(&["analyze", "--json", "-"], &[&path]));
        assert_eq!(v["strokes"], reference["strokes"], "utf-16 little {little} bom {bom}");
        assert_eq!(v["boat_accel"], reference["boat_accel"]);
    }
    // A CSV with classic-Mac line ends.
    let case = Case::new("cr");
    let manifest = case.write();
    let cr = case.csv_text().replace('\n', "\r");
    std::fs::write(case.dir.join("lw2x_32.csv"), cr).expect("write");
    let v = json(&run(&["analyze", "--json", "-"], &[&manifest]));
    let clean = json(&run(&["analyze", "--json", "-"], &[&fixtures().join("sessions/lw2x_32/lw2x_32.ron")]));
    assert_eq!(v["strokes"], clean["strokes"]);
}

#[test]
fn control_characters_in_a_message_are_escaped() {
    let mut case = Case::new("nul");
    case.set("r1_port_gate_fx", |k, v| if k == 10 { "1\u{0}2\u{1b}[2J".to_owned() } else { v.to_owned() });
    let err = fails(&run(&["analyze"], &[&case.write()]), 1, &["\\0", "\\u{1b}[2J", "not a number"]);
    assert!(!err.contains('\u{0}') && !err.contains('\u{1b}'), "{err:?}");
}

#[test]
fn the_same_session_twice_in_a_joint_fit_is_refused() {
    let session = fixtures().join("sessions/lw2x_32/lw2x_32.ron");
    let case = Case::new("twice");
    let copy = case.write();
    fails(&run(&["calibrate", "--bootstrap", "0"], &[&session, &copy]), 1, &["same averaged stroke", "count strokes twice"]);
}
