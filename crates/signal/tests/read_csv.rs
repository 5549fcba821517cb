//! The canonical CSV reader (docs/formats.md, "CSV"): units, time axis, windows,
//! gaps, and an error that names the culprit for every bad input.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use rowdyn_signal::{read_csv, ChannelRequest, GapPolicy, ReadOptions, Recording, SignalError, Units, NEWTONS_PER_KGF};

/// A channel by its canonical name.
fn ch(name: &str) -> rowdyn_signal::Channel {
    name.parse().expect("a canonical channel name")
}

/// Writes `contents` to a fresh file named `name` in a per-process temp folder.
fn temp_file(name: &str, contents: &[u8]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("rowdyn-read-csv-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let path = dir.join(name);
    std::fs::write(&path, contents).expect("write temp file");
    path
}

fn required(names: &[&str]) -> Vec<ChannelRequest> {
    names.iter().map(|n| ChannelRequest::required(ch(n))).collect()
}

fn options(names: &[&str]) -> ReadOptions {
    ReadOptions { channels: required(names), ..ReadOptions::default() }
}

fn read(name: &str, contents: &str, options: &ReadOptions) -> Result<Recording, SignalError> {
    read_csv(&temp_file(name, contents.as_bytes()), options)
}

fn values(rec: &Recording, channel: &str) -> Vec<f64> {
    rec.channel(&ch(channel)).expect("channel present").to_vec()
}

fn assert_close(a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    for (x, y) in a.iter().zip(b) {
        assert!((x - y).abs() <= 1e-12 * y.abs().max(1.0), "{a:?} vs {b:?}");
    }
}

/// The error's message, checked to name every culprit in `parts`.
fn message_names(err: &SignalError, parts: &[&str]) -> String {
    let msg = err.to_string();
    for part in parts {
        assert!(msg.contains(part), "message `{msg}` should name `{part}`");
    }
    msg
}

const TINY: &str = "time,r1_port_gate_fx,r1_port_angle,r1_seat_pos,r1_seat_vel,boat_accel\n\
                    0.00,1.0,90,1000,-250,2.5\n\
                    0.02,2.5,-45,500,100,-1\n";

#[test]
fn units_convert_kgf_deg_mm_to_si() {
    let opts = options(&["r1_port_gate_fx", "r1_port_angle", "r1_seat_pos", "r1_seat_vel", "boat_accel"]);
    let rec = read("units.csv", TINY, &opts).expect("reads");
    let fx = values(&rec, "r1_port_gate_fx");
    // kgf → N is exactly one multiplication by 9.80665.
    assert_eq!(fx[0].to_bits(), NEWTONS_PER_KGF.to_bits());
    assert_eq!(fx[1].to_bits(), (2.5 * NEWTONS_PER_KGF).to_bits());
    assert_close(&values(&rec, "r1_port_angle"), &[std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_4]);
    assert_close(&values(&rec, "r1_seat_pos"), &[1.0, 0.5]);
    assert_close(&values(&rec, "r1_seat_vel"), &[-0.25, 0.1]);
    // Acceleration is always m/s².
    assert_close(&values(&rec, "boat_accel"), &[2.5, -1.0]);
    assert_close(&rec.time_s, &[0.0, 0.02]);
    assert!((rec.sample_rate_hz - 50.0).abs() < 1e-9);
    assert_eq!(rec.first_row, 0);

    let si = ReadOptions { units: Units::SI, ..opts };
    let rec = read("units_si.csv", TINY, &si).expect("reads");
    assert_close(&values(&rec, "r1_port_gate_fx"), &[1.0, 2.5]);
    assert_close(&values(&rec, "r1_port_angle"), &[90.0, -45.0]);
    assert_close(&values(&rec, "r1_seat_pos"), &[1000.0, 500.0]);
}

#[test]
fn sample_rate_is_the_median_time_step_or_the_given_one() {
    let csv = "time,boat_accel\n0,1\n0.02,1\n0.04,1\n0.07,1\n0.09,1\n";
    let rec = read("median.csv", csv, &options(&["boat_accel"])).expect("reads");
    assert!((rec.sample_rate_hz - 50.0).abs() < 1e-9, "{}", rec.sample_rate_hz);
    assert_close(&rec.time_s, &[0.0, 0.02, 0.04, 0.07, 0.09]);

    let given = ReadOptions { sample_rate_hz: Some(100.0), ..options(&["boat_accel"]) };
    let rec = read("given.csv", csv, &given).expect("reads");
    assert!((rec.sample_rate_hz - 100.0).abs() < 1e-12);
}

#[test]
fn without_a_time_column_samples_are_row_over_rate() {
    let csv = "boat_accel\n1\n2\n3\n";
    let opts = ReadOptions { sample_rate_hz: Some(50.0), ..options(&["boat_accel"]) };
    let rec = read("notime.csv", csv, &opts).expect("reads");
    assert_close(&rec.time_s, &[0.0, 0.02, 0.04]);

    let err = read("notime_norate.csv", csv, &options(&["boat_accel"])).expect_err("no rate");
    assert!(matches!(err, SignalError::Time { .. }), "{err:?}");
    message_names(&err, &["notime_norate.csv", "sample_rate_hz", "time"]);
}

#[test]
fn window_keeps_from_to_inclusive_and_reports_the_first_row() {
    let mut csv = String::from("time,boat_accel\n");
    for k in 0..12 {
        csv.push_str(&format!("{:.2},{k}\n", k as f64 * 0.02));
    }
    let opts = ReadOptions { window_s: Some((0.02, 0.2)), ..options(&["boat_accel"]) };
    let rec = read("window.csv", &csv, &opts).expect("reads");
    assert_eq!(rec.first_row, 1);
    assert_eq!(rec.len(), 10);
    assert_close(&values(&rec, "boat_accel"), &(1..=10).map(f64::from).collect::<Vec<_>>());
    assert!((rec.time_s[0] - 0.02).abs() < 1e-15);

    // A window after the recording keeps nothing.
    let late = ReadOptions { window_s: Some((10.0, 20.0)), ..options(&["boat_accel"]) };
    let err = read("window_late.csv", &csv, &late).expect_err("empty window");
    message_names(&err, &["window_late.csv", "window_s", "keeps no samples"]);

    // from ≥ to is a setting error.
    let backwards = ReadOptions { window_s: Some((0.2, 0.02)), ..options(&["boat_accel"]) };
    let err = read("window_back.csv", &csv, &backwards).expect_err("from > to");
    assert!(matches!(err, SignalError::InvalidSetting { .. }), "{err:?}");
    message_names(&err, &["window_s", "from < to"]);
}

#[test]
fn window_without_time_column_uses_row_over_rate() {
    let csv = "boat_accel\n0\n1\n2\n3\n4\n";
    let opts = ReadOptions { sample_rate_hz: Some(10.0), window_s: Some((0.15, 0.35)), ..options(&["boat_accel"]) };
    let rec = read("window_notime.csv", csv, &opts).expect("reads");
    assert_eq!(rec.first_row, 2);
    assert_close(&values(&rec, "boat_accel"), &[2.0, 3.0]);
}

#[test]
fn mapped_column_names_are_looked_up() {
    let csv = "Time,Accel,GateForceX P1\n0,1,2\n0.02,3,4\n";
    let mut columns = BTreeMap::new();
    columns.insert(ch("time"), "Time".to_owned());
    columns.insert(ch("boat_accel"), "Accel".to_owned());
    columns.insert(ch("r1_port_gate_fx"), "GateForceX P1".to_owned());
    let opts = ReadOptions { columns, units: Units::SI, ..options(&["boat_accel", "r1_port_gate_fx"]) };
    let rec = read("mapped.csv", csv, &opts).expect("reads");
    assert_close(&values(&rec, "boat_accel"), &[1.0, 3.0]);
    assert_close(&values(&rec, "r1_port_gate_fx"), &[2.0, 4.0]);
    assert_close(&rec.time_s, &[0.0, 0.02]);
    assert!(rec.extras().next().is_none(), "mapped columns are stored as their channels, nothing else");

    // A mapping that matches no header names both the header and the channel.
    let mut columns = BTreeMap::new();
    columns.insert(ch("boat_accel"), "Acceleration".to_owned());
    let opts = ReadOptions { columns, ..options(&["boat_accel"]) };
    let err = read("mapped_missing.csv", csv, &opts).expect_err("missing");
    message_names(&err, &["mapped_missing.csv", "`Acceleration`", "`boat_accel`", "`Accel`"]);

    // An explicitly mapped time column must exist.
    let mut columns = BTreeMap::new();
    columns.insert(ch("time"), "Zeit".to_owned());
    let opts = ReadOptions { columns, sample_rate_hz: Some(50.0), ..options(&[]) };
    let err = read("mapped_time.csv", csv, &opts).expect_err("missing time");
    message_names(&err, &["mapped_time.csv", "`Zeit`", "`time`"]);
}

#[test]
fn crlf_bom_whitespace_and_trailing_empty_lines_are_tolerated() {
    let csv = "\u{feff}time , boat_accel,\"r1_foot_fx\"\r\n 0.00 , 1.5 ,2\r\n0.02,\t2.5,3\r\n\r\n\r\n";
    let opts = ReadOptions { units: Units::SI, ..options(&["boat_accel", "r1_foot_fx"]) };
    let rec = read("crlf_bom.csv", csv, &opts).expect("reads");
    assert_close(&values(&rec, "boat_accel"), &[1.5, 2.5]);
    assert_close(&values(&rec, "r1_foot_fx"), &[2.0, 3.0]);
    assert_close(&rec.time_s, &[0.0, 0.02]);

    // Without a final newline at all.
    let rec = read("no_final_newline.csv", "time,boat_accel\r\n0,1\r\n0.02,2", &options(&["boat_accel"])).expect("reads");
    assert_close(&values(&rec, "boat_accel"), &[1.0, 2.0]);
}

#[test]
fn optional_channels_are_skipped_and_unused_columns_never_parsed() {
    let csv = "time,boat_accel,Unused,notes\n0,1,x,hello\n0.02,2,,\n0.04,3,NaN,inf\n";
    let opts = ReadOptions {
        channels: vec![ChannelRequest::required(ch("boat_accel")), ChannelRequest::optional(ch("boat_speed"))],
        ..ReadOptions::default()
    };
    let rec = read("unused.csv", csv, &opts).expect("junk in unused columns is ignored");
    assert!(!rec.has(&ch("boat_speed")));
    assert_eq!(rec.channels().map(|(c, _)| c.to_string()).collect::<Vec<_>>(), vec!["boat_accel"]);
    assert_eq!(rec.empty_cells_ignored, 2);
}

#[test]
fn a_channel_asked_for_twice_is_read_once() {
    let csv = "time,boat_accel\n0,1\n0.02,2\n";
    let opts = ReadOptions {
        channels: vec![ChannelRequest::optional(ch("boat_accel")), ChannelRequest::required(ch("boat_accel"))],
        ..ReadOptions::default()
    };
    let rec = read("twice.csv", csv, &opts).expect("reads");
    assert_close(&values(&rec, "boat_accel"), &[1.0, 2.0]);
}

#[test]
fn missing_required_column_names_column_channel_and_headers() {
    let err = read("missing.csv", TINY, &options(&["boat_accel", "r2_stbd_gate_fy"])).expect_err("missing");
    assert!(matches!(err, SignalError::MissingColumn { .. }), "{err:?}");
    message_names(&err, &["missing.csv", "`r2_stbd_gate_fy`", "`r1_port_gate_fx`", "6 columns"]);

    // A near miss in case or spacing is suggested.
    let err = read("near.csv", "time,Boat_Accel\n0,1\n", &options(&["boat_accel"])).expect_err("missing");
    message_names(&err, &["did you mean `Boat_Accel`"]);
}

#[test]
fn bad_cells_name_file_line_column_and_header() {
    let opts = options(&["boat_accel", "r1_foot_fx"]);
    let cases = [
        ("empty.csv", "time,boat_accel,r1_foot_fx\n0,1,2\n0.02,,3\n0.04,1,1\n", "empty.csv:3:2", "`boat_accel`", "empty cell"),
        ("nan.csv", "time,boat_accel,r1_foot_fx\n0,1,2\n0.02,1,3\n0.04,1,NaN\n", "nan.csv:4:3", "`r1_foot_fx`", "NaN"),
        ("inf.csv", "time,boat_accel,r1_foot_fx\n0,1,-inf\n0.02,1,3\n", "inf.csv:2:3", "`r1_foot_fx`", "infinite"),
        ("word.csv", "time,boat_accel,r1_foot_fx\n0,1,2\n0.02,1.2.3,3\n", "word.csv:3:2", "`boat_accel`", "not a number"),
        ("letters.csv", "time,boat_accel,r1_foot_fx\n0,1,2\n0.02,abc,3\n", "letters.csv:3:2", "`abc`", "not a number"),
        ("badtime.csv", "time,boat_accel,r1_foot_fx\n0,1,2\nx,1,3\n", "badtime.csv:3:1", "`time`", "not a number"),
    ];
    for (name, csv, at, header, problem) in cases {
        let err = read(name, csv, &opts).expect_err(name);
        assert!(matches!(err, SignalError::BadCell { .. }), "{err:?}");
        message_names(&err, &[at, header, problem]);
    }
}

#[test]
fn truncated_rows_name_the_line() {
    let opts = options(&["boat_accel", "r1_foot_fx"]);
    // The logger stopped in the middle of the last line.
    let err = read("cut.csv", "time,boat_accel,r1_foot_fx\n0,1,2\n0.02,1,3\n0.04,1", &opts).expect_err("cut");
    assert!(matches!(err, SignalError::TruncatedRow { line: 4, found: 2, expected: 3, .. }), "{err:?}");
    message_names(&err, &["cut.csv:4", "truncated"]);
    // Cut in the middle of a number of a used column: still a truncated row.
    let err = read("cut_sign.csv", "time,boat_accel,r1_foot_fx,x\n0,1,2,0\n0.02,1,-", &opts).expect_err("cut");
    assert!(matches!(err, SignalError::TruncatedRow { line: 3, .. }), "{err:?}");
    // An empty line inside the data.
    let err = read("hole.csv", "time,boat_accel,r1_foot_fx\n0,1,2\n\n0.04,1,3\n", &opts).expect_err("hole");
    assert!(matches!(err, SignalError::TruncatedRow { line: 3, .. }), "{err:?}");
}

#[test]
fn extra_cells_are_errors_but_a_trailing_separator_is_not() {
    let opts = options(&["boat_accel"]);
    let rec = read("trailing_sep.csv", "time,boat_accel\n0,1,\n0.02,2,\n", &opts).expect("trailing separator");
    assert_close(&values(&rec, "boat_accel"), &[1.0, 2.0]);
    let err = read("decimal_comma.csv", "time,boat_accel\n0,1\n0,02,1,5\n", &opts).expect_err("extra cells");
    assert!(matches!(err, SignalError::Malformed { .. }), "{err:?}");
    message_names(&err, &["decimal_comma.csv:3:3", "decimal mark"]);
}

#[test]
fn empty_files_and_missing_files() {
    let opts = options(&["boat_accel"]);
    for (name, csv, what) in [("empty_file.csv", "", "no header"), ("header_only.csv", "time,boat_accel\r\n\r\n", "no data rows")] {
        let err = read(name, csv, &opts).expect_err(name);
        assert!(matches!(err, SignalError::Empty { .. }), "{err:?}");
        message_names(&err, &[name, what]);
    }
    let path = std::env::temp_dir().join("rowdyn-read-csv-does-not-exist.csv");
    let err = read_csv(&path, &opts).expect_err("no file");
    assert!(matches!(err, SignalError::Io { .. }), "{err:?}");
    message_names(&err, &["rowdyn-read-csv-does-not-exist.csv"]);
}

#[test]
fn time_must_increase_strictly() {
    let err = read("backwards.csv", "time,boat_accel\n0,1\n0.02,1\n0.02,1\n", &options(&["boat_accel"])).expect_err("repeat");
    assert!(matches!(err, SignalError::Time { .. }), "{err:?}");
    message_names(&err, &["backwards.csv", "line 4", "increase strictly"]);
}

#[test]
fn bad_sample_rate_setting() {
    let opts = ReadOptions { sample_rate_hz: Some(0.0), ..options(&["boat_accel"]) };
    let err = read("rate0.csv", "boat_accel\n1\n", &opts).expect_err("zero rate");
    message_names(&err, &["sample_rate_hz", "> 0"]);
}

#[test]
fn interpolate_fills_short_interior_gaps_and_counts_them() {
    let csv = "time,boat_accel,r1_foot_fx,Unused\n\
               0.00,0,10,\n\
               0.02,,10,\n\
               0.04,,,\n\
               0.06,3,40,\n\
               0.08,4,50,\n";
    let opts = ReadOptions { gaps: GapPolicy::Interpolate, units: Units::SI, ..options(&["boat_accel", "r1_foot_fx"]) };
    let rec = read("gaps.csv", csv, &opts).expect("fills");
    assert_close(&values(&rec, "boat_accel"), &[0.0, 1.0, 2.0, 3.0, 4.0]);
    assert_close(&values(&rec, "r1_foot_fx"), &[10.0, 10.0, 25.0, 40.0, 50.0]);
    assert_eq!(rec.gaps_filled.get(&ch("boat_accel")), Some(&2));
    assert_eq!(rec.gaps_filled.get(&ch("r1_foot_fx")), Some(&1));
    assert_eq!(rec.empty_cells_ignored, 5);

    // Counted only inside the window.
    let windowed = ReadOptions { window_s: Some((0.03, 0.1)), ..opts.clone() };
    let rec = read("gaps_window.csv", csv, &windowed).expect("fills");
    assert_eq!(rec.first_row, 2);
    assert_eq!(rec.gaps_filled.get(&ch("boat_accel")), Some(&1));
    assert_close(&values(&rec, "boat_accel"), &[2.0, 3.0, 4.0]);

    // The same file is an error when gaps are rejected.
    let err = read("gaps_reject.csv", csv, &options(&["boat_accel", "r1_foot_fx"])).expect_err("reject");
    message_names(&err, &["gaps_reject.csv:3:2", "`boat_accel`", "empty cell"]);
}

#[test]
fn interpolate_rejects_long_gaps_edge_gaps_and_time_gaps() {
    let opts = ReadOptions { gaps: GapPolicy::Interpolate, ..options(&["boat_accel"]) };
    let gap_of = |n: usize| {
        let mut csv = String::from("time,boat_accel\n0,1\n");
        for k in 1..=n {
            csv.push_str(&format!("{},\n", k as f64 * 0.02));
        }
        csv.push_str(&format!("{},2\n", (n + 1) as f64 * 0.02));
        csv
    };
    let err = read("long_gap.csv", &gap_of(6), &opts).expect_err("6 empty cells");
    message_names(&err, &["long_gap.csv:3:2", "`boat_accel`", "6 empty cells", "at most 5"]);

    // Five is still filled.
    let rec = read("five_gap.csv", &gap_of(5), &opts).expect("five empty cells are filled");
    assert_eq!(rec.gaps_filled.get(&ch("boat_accel")), Some(&5));
    assert_close(&values(&rec, "boat_accel"), &[1.0, 7.0 / 6.0, 8.0 / 6.0, 1.5, 10.0 / 6.0, 11.0 / 6.0, 2.0]);

    let err = read("edge_gap.csv", "time,boat_accel\n0,\n0.02,1\n0.04,1\n", &opts).expect_err("edge");
    message_names(&err, &["edge_gap.csv:2:2", "start of the file"]);
    let err = read("end_gap.csv", "time,boat_accel\n0,1\n0.02,1\n0.04,\n", &opts).expect_err("edge");
    message_names(&err, &["end_gap.csv:4:2", "end of the file"]);
    let err = read("time_gap.csv", "time,boat_accel\n0,1\n,1\n0.04,1\n", &opts).expect_err("time gap");
    message_names(&err, &["time_gap.csv:3:1", "`time`", "empty cell"]);
}

#[test]
fn the_shared_canonical_example_reads() {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/examples/canonical"));
    assert!(dir.is_dir(), "{} (the format examples) is missing", dir.display());
    let mut columns = BTreeMap::new();
    columns.insert(ch("time"), "Time".to_owned());
    columns.insert(ch("boat_accel"), "Accel".to_owned());
    columns.insert(ch("r2_stbd_angle"), "GateAngle S2".to_owned());
    let opts = ReadOptions { columns, ..options(&["boat_accel", "r2_stbd_angle"]) };
    let rec = read_csv(&dir.join("data.csv"), &opts).expect("the format example reads");
    assert_eq!(rec.len(), 12);
    assert!((rec.sample_rate_hz - 50.0).abs() < 1e-9);
    assert!((rec.channel(&ch("r2_stbd_angle")).expect("angle")[0] - (-60.257f64).to_radians()).abs() < 1e-12);
}

/// Parse throughput on a PowerLine-sized recording (270 000 rows × 21
/// columns, ~45 MB). Run with
/// `cargo test --release -p rowdyn-signal --test read_csv -- --ignored --nocapture throughput`.
#[test]
#[ignore = "timing, run by hand in release mode"]
fn throughput() {
    use std::fmt::Write as _;
    use std::time::Instant;

    const ROWS: usize = 270_000;
    let mut names = vec!["time".to_owned(), "boat_accel".to_owned()];
    for seat in 1..=2 {
        for side in ["port", "stbd"] {
            for ch in ["gate_fx", "gate_fy", "angle"] {
                names.push(format!("r{seat}_{side}_{ch}"));
            }
        }
        for ch in ["foot_fx", "foot_fz", "seat_pos"] {
            names.push(format!("r{seat}_{ch}"));
        }
    }
    names.push("Unused".to_owned());
    let mut csv = names.join(",");
    csv.push('\n');
    for r in 0..ROWS {
        let t = r as f64 / 50.0;
        write!(csv, "{t:.2}").expect("write");
        for c in 1..names.len() - 1 {
            let v = 60.0 * (t * 2.0 + c as f64).sin();
            write!(csv, ",{v:.3}").expect("write");
        }
        csv.push_str(",0\n");
    }
    let path = temp_file("throughput.csv", csv.as_bytes());
    let channels: Vec<&str> = names[1..names.len() - 1].iter().map(String::as_str).collect();
    let opts = options(&channels);
    let cells = ROWS * names.len();

    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let start = Instant::now();
        let rec = read_csv(&path, &opts).expect("reads");
        best = best.min(start.elapsed().as_secs_f64());
        assert_eq!(rec.len(), ROWS);
    }
    println!(
        "read_csv: {ROWS} rows × {} columns, {:.1} MB: {:.1} ms, {:.1} M cells/s, {:.0} MB/s",
        names.len(),
        csv.len() as f64 / 1e6,
        best * 1e3,
        cells as f64 / best / 1e6,
        csv.len() as f64 / best / 1e6
    );

    let data = std::fs::read(&path).expect("read");
    let mut best_mem = f64::INFINITY;
    for _ in 0..15 {
        let start = Instant::now();
        let rec = rowdyn_signal::parse_csv(&path, &data, &opts).expect("parses");
        best_mem = best_mem.min(start.elapsed().as_secs_f64());
        assert_eq!(rec.len(), ROWS);
    }
    println!("parse_csv (in memory): {:.1} ms, {:.1} M cells/s", best_mem * 1e3, cells as f64 / best_mem / 1e6);

    // The same work with the csv crate's ByteRecord reading, for comparison.
    let mut best_csv = f64::INFINITY;
    for _ in 0..3 {
        let start = Instant::now();
        let data = std::fs::read(&path).expect("read");
        let mut reader = csv::ReaderBuilder::new().has_headers(true).from_reader(data.as_slice());
        let mut record = csv::ByteRecord::new();
        let mut columns: Vec<Vec<f64>> = (0..names.len()).map(|_| Vec::with_capacity(ROWS)).collect();
        while reader.read_byte_record(&mut record).expect("record") {
            for (c, column) in columns.iter_mut().enumerate().take(names.len() - 1) {
                let cell = record.get(c).expect("cell").trim_ascii();
                let v: f64 = std::str::from_utf8(cell).expect("utf8").parse().expect("number");
                column.push(v * NEWTONS_PER_KGF);
            }
        }
        best_csv = best_csv.min(start.elapsed().as_secs_f64());
        assert_eq!(columns[0].len(), ROWS);
    }
    println!("csv crate ByteRecord + str::parse: {:.1} ms, {:.1} M cells/s", best_csv * 1e3, cells as f64 / best_csv / 1e6);

    // The csv crate's splitting alone, without any parsing.
    let mut best_split = f64::INFINITY;
    for _ in 0..5 {
        let start = Instant::now();
        let mut reader = csv::ReaderBuilder::new().has_headers(true).from_reader(data.as_slice());
        let mut record = csv::ByteRecord::new();
        let mut bytes = 0usize;
        while reader.read_byte_record(&mut record).expect("record") {
            bytes += record.get(1).map_or(0, <[u8]>::len);
        }
        best_split = best_split.min(start.elapsed().as_secs_f64());
        assert!(bytes > 0);
    }
    println!("csv crate ByteRecord, splitting only: {:.1} ms", best_split * 1e3);
}

/// A file large enough to be parsed in two halves at once (read.rs,
/// `PARALLEL_BYTES`): `rows` rows of time, two used channels and an unused
/// column that is empty on every 7th row; `edit(row, cells)` may change a row.
fn big_file(rows: usize, edit: impl Fn(usize, &mut Vec<String>)) -> String {
    let mut text = String::from("time,boat_accel,r1_port_angle,note\n");
    for k in 0..rows {
        let mut cells = vec![
            format!("{:.2}", k as f64 * 0.02),
            format!("{:.5}", ((k * 37) % 1000) as f64 / 7.0 - 60.0),
            format!("{:.3}", ((k * 11) % 900) as f64 * 0.1 - 45.0),
            if k % 7 == 0 { String::new() } else { "x".to_owned() },
        ];
        edit(k, &mut cells);
        text.push_str(&cells.join(","));
        text.push('\n');
    }
    text
}

#[test]
fn a_big_file_in_two_halves_reads_as_in_one_pass() {
    let rows = 12_000;
    let text = big_file(rows, |_, _| {});
    assert!(text.len() > 256 * 1024, "{} bytes", text.len());
    let opts = options(&["boat_accel", "r1_port_angle"]);
    let rec = read("big.csv", &text, &opts).expect("reads");
    assert_eq!(rec.len(), rows);
    assert_eq!(rec.empty_cells_ignored, rows.div_ceil(7));
    // Every value as `str::parse` reads its cell, bit for bit, in row order.
    for (column, channel, factor) in [(1, "boat_accel", 1.0), (2, "r1_port_angle", 1f64.to_radians())] {
        let expected: Vec<u64> = text
            .lines()
            .skip(1)
            .map(|l| (l.split(',').nth(column).and_then(|c| c.parse::<f64>().ok()).unwrap_or(f64::NAN) * factor).to_bits())
            .collect();
        let got: Vec<u64> = values(&rec, channel).iter().map(|v| v.to_bits()).collect();
        assert!(got == expected, "{channel} differs from the one-pass reading");
    }
}

#[test]
fn a_big_file_names_its_first_bad_cell_in_either_half() {
    let rows = 12_000;
    let opts = options(&["boat_accel", "r1_port_angle"]);
    // In the second half only: its own line number.
    let text = big_file(rows, |k, c| {
        if k == 10_000 {
            c[2] = "1.5.3".to_owned()
        }
    });
    let err = read("bad2.csv", &text, &opts).expect_err("a bad cell");
    message_names(&err, &["bad2.csv:10002:3", "r1_port_angle", "1.5.3"]);
    // In both halves: the first in the file.
    let text = big_file(rows, |k, c| {
        if k == 1_000 || k == 10_000 {
            c[1] = "abc".to_owned();
        }
    });
    let err = read("bad12.csv", &text, &opts).expect_err("a bad cell");
    message_names(&err, &["bad12.csv:1002:2", "boat_accel"]);
    // A cut-off row in the second half.
    let text = big_file(rows, |k, c| {
        if k == 11_000 {
            c.truncate(2)
        }
    });
    let err = read("cut.csv", &text, &opts).expect_err("a truncated row");
    message_names(&err, &["cut.csv:11002"]);
}

#[test]
fn a_big_file_fills_a_gap_across_its_halves() {
    let rows = 12_000;
    // Five empty cells around the middle row, where the file is split.
    let text = big_file(rows, |k, c| {
        if (5_998..6_003).contains(&k) {
            c[1].clear()
        }
    });
    let opts = ReadOptions { gaps: GapPolicy::Interpolate, ..options(&["boat_accel", "r1_port_angle"]) };
    let rec = read("gap.csv", &text, &opts).expect("a short gap is filled");
    assert_eq!(rec.gaps_filled.get(&ch("boat_accel")), Some(&5));
    let v = values(&rec, "boat_accel");
    let (a, b) = (v[5_997], v[6_003]);
    assert!((v[6_000] - (a + (b - a) * 3.0 / 6.0)).abs() < 1e-9);
}
