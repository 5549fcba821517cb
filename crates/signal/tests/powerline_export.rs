//! Reading whole PowerLine CSV exports (docs/formats.md, "PowerLine CSV exports").

use std::collections::BTreeMap;
use std::path::Path;

use rowdyn_signal::{
    is_powerline_export, Channel, ChannelRequest, CrewPosition, MarkerStyle, PowerLineExport, PowerLineExportWriter, PowerLineOptions,
    Seat, SeatRig, SectionKind, SectionStatus, Side, SignalError,
};

fn seat(n: usize) -> Seat {
    Seat::new(n).expect("a seat number")
}

fn ch(name: &str) -> Channel {
    name.parse().expect("a channel name")
}

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The Periodic block of a sweep pair (bow stbd, stroke port): `rows` samples at 50 Hz from 3 900 000 ms.
fn periodic(sep: &str, rows: usize) -> String {
    let names = ["Time", "GateAngle", "GateAngle", "GateForceX", "GateForceX", "GateForceY", "GateForceY", "Speed", "Accel", "Roll Angle"];
    let seats = ["", "1", "2", "1", "2", "1", "2", "Boat", "Boat", "Boat"];
    let mut out = names.join(sep) + sep + "\n" + &seats.join(sep) + sep + "\n";
    for k in 0..rows {
        let x = k as f64;
        let cells = [
            format!("{}", 3_900_000 + 20 * k),
            format!("{:.3}", -50.0 + 0.01 * x),
            format!("{:.3}", -52.0 + 0.01 * x),
            format!("{:.2}", 30.0 + x),
            format!("{:.2}", 31.0 + x),
            format!("{:.2}", -3.0),
            format!("{:.2}", -2.0),
            "0.00".to_owned(),
            format!("{:.3}", 0.1 * x),
            if k % 7 == 3 { String::new() } else { "1.5".to_owned() },
        ];
        out.push_str(&cells.join(sep));
        out.push_str(sep);
        out.push('\n');
    }
    out
}

/// A whole export of a pair in the public layout, every section, with
/// `markers` and separator `sep`; trailing empty cells pad rows to 14 cells.
fn export(markers: MarkerStyle, sep: char) -> String {
    let s = sep.to_string();
    let mut w = PowerLineExportWriter::new(sep, markers, 14);
    w.section(&["File Info"]);
    w.row(&["Filename", "Session Date"]);
    w.row(&["pair.peach", "12 Mar 2024 07:12"]);
    w.section(&["GPS Info"]);
    w.row(&["Lat", "Lon", "UTC"]);
    w.row(&["52.01", "4.36", "07:12:00"]);
    w.section(&["Crew Info"]);
    w.row(&[
        "Position",
        "Name",
        "Abbr",
        "ID",
        "First Name",
        "Last Name",
        "Abbreviation",
        "Squad",
        "Email",
        "Birthdate",
        "Height",
        "Weight",
    ]);
    w.row(&["1", "Bow, Anna", "AB", "", "Anna", "Bow", "AB", "", "", "", "178", "76.4"]);
    w.row(&["2", "Eva Stroke", "ES", "", "Eva", "Stroke", "ES", "", "", "", "183", "85.2"]);
    w.row(&["3", "", "", "", "", "", "", "", "", "", "", ""]);
    w.row(&["Cox", "Carl Cox", "CC", "", "", "", "", "", "", "", "165", "55"]);
    w.row(&["Coach", "Kim Coach"]);
    w.section(&["Rig Info"]);
    w.row(&["Position", "Rig"]);
    w.row(&["1", "Stbd"]);
    w.row(&["2", "Port"]);
    w.section(&["Venue Info"]);
    w.row(&["Venue", "Altitude"]);
    w.row(&["Bosbaan", "0"]);
    w.section(&["Boat Info"]);
    w.row(&["Boat Name", "Seats", "Coxed", "Rig Type"]);
    w.row(&["Aurora", "2", "No", "Sweep"]);
    w.section(&["Parameter Info"]);
    w.row(&["Parameter", "Value"]);
    w.row(&["Oar Length", "372"]);
    w.row(&["Inboard", "116"]);
    w.row(&["Catch Slip Threshold", "30"]);
    w.section(&["Sensor Info"]);
    w.row(&["Channel", "Serial"]);
    w.row(&["GateForceX 1", "A1234"]);
    w.section(&["Piece"]);
    w.row(&["Start", "End", "#", "Duration", "Distance", "Rating", "Pace", "comment", "Wind", "Stream", "Validated"]);
    w.row(&["3900000", "3900600", "warm-up", "00:00.6", "2.7", "30.0", "1:51.1"]);
    w.row(&["Total", "", "", "", "", "", ""]);
    w.row(&["3900800", "3901800", "2016 v GW 1V", "00:01.0", "4.95", "35.5", "1:41.0"]);
    w.section(&["Aperiodic", "0x8013"]);
    w.row(&["Time", "Lat", "Lon"]);
    w.row(&["3900000", "52.01", "4.36"]);
    w.section(&["Aperiodic", "0x800A"]);
    w.row(&[
        "Time",
        "SwivelPower",
        "SwivelPower",
        "MinAngle",
        "MinAngle",
        "MaxAngle",
        "MaxAngle",
        "DriveTime",
        "DriveTime",
        "Rating",
        "AvgBoatSpeed",
        "Mystery",
    ]);
    w.row(&["", "1", "2", "1", "2", "1", "2", "1", "2", "Boat", "Boat", "Boat"]);
    w.row(&["3900100", "310.5", "320.1", "-55.2", "-57.0", "33.1", "34.0", "0.81", "0.80", "34.9", "4.91", "7"]);
    w.row(&["3901900", "305.0", "", "-54.8", "-56.5", "33.4", "33.8", "0.82", "0.79", "35.2", "4.93", "7"]);
    w.section(&["Periodic"]);
    w.raw(&periodic(&s, 100));
    w.section(&["Aperiodic", "0x8001"]);
    w.row(&["Time", "Event"]);
    w.row(&["3900000", "1"]);
    w.finish()
}

/// `str::replace` that fails the test when `from` does not occur.
trait Edit {
    fn edit(&self, from: &str, to: &str) -> String;
}

impl Edit for String {
    fn edit(&self, from: &str, to: &str) -> String {
        assert!(self.contains(from), "`{from}` not in the export");
        self.replace(from, to)
    }
}

fn parse(text: &str) -> Result<PowerLineExport, SignalError> {
    PowerLineExport::parse(Path::new("pair_export.csv"), text.as_bytes().to_vec())
}

fn pair_options() -> PowerLineOptions {
    let mut channels = Vec::new();
    for prefix in ["r1_stbd", "r2_port"] {
        for quantity in ["gate_fx", "gate_fy", "angle"] {
            channels.push(ChannelRequest::required(ch(&format!("{prefix}_{quantity}"))));
        }
    }
    channels.push(ChannelRequest::required(Channel::BOAT_ACCEL));
    PowerLineOptions {
        channels,
        sweep_sides: BTreeMap::from([(seat(1), Side::Starboard), (seat(2), Side::Port)]),
        ..PowerLineOptions::default()
    }
}

#[test]
fn every_section_is_read_or_listed() {
    let e = parse(&export(MarkerStyle::Equals, ',')).expect("export");
    assert_eq!(e.markers, MarkerStyle::Equals);
    assert_eq!(e.separator, ',');
    let listed: Vec<(&str, SectionKind, SectionStatus)> = e.sections.iter().map(|s| (s.name.as_str(), s.kind, s.status)).collect();
    assert_eq!(
        listed,
        [
            ("File Info", SectionKind::FileInfo, SectionStatus::Skipped),
            ("GPS Info", SectionKind::GpsInfo, SectionStatus::Skipped),
            ("Crew Info", SectionKind::CrewInfo, SectionStatus::Read),
            ("Rig Info", SectionKind::RigInfo, SectionStatus::Read),
            ("Venue Info", SectionKind::VenueInfo, SectionStatus::Skipped),
            ("Boat Info", SectionKind::BoatInfo, SectionStatus::Read),
            ("Parameter Info", SectionKind::ParameterInfo, SectionStatus::Read),
            ("Sensor Info", SectionKind::SensorInfo, SectionStatus::Skipped),
            ("Piece", SectionKind::Piece, SectionStatus::Read),
            ("Aperiodic 0x8013", SectionKind::Aperiodic, SectionStatus::Skipped),
            ("Aperiodic 0x800A", SectionKind::StrokeTable, SectionStatus::Read),
            ("Periodic", SectionKind::Periodic, SectionStatus::Read),
            ("Aperiodic 0x8001", SectionKind::Aperiodic, SectionStatus::Skipped),
        ]
    );
    assert_eq!(e.skipped_sections().count(), 6);
    assert!(e.problems.is_empty(), "{:?}", e.problems);
    // Periodic: both header rows and 100 data rows; its marker's line.
    let periodic = e.section(SectionKind::Periodic).expect("periodic");
    assert_eq!(periodic.rows, 102);
    assert_eq!(e.periodic_line(), periodic.line + 1);
    assert_eq!(e.periodic_header.seats.iter().map(|s| s.number()).collect::<Vec<_>>(), [1, 2]);
    assert!(e.periodic_header.sculling_seats.is_empty());

    let crew = e.require_crew().expect("crew");
    let rowers = crew.rowers();
    assert_eq!(rowers.len(), 2, "seat 3 is vacant");
    assert_eq!(rowers[0].name, "Bow, Anna", "a quoted name keeps its comma");
    assert_eq!(rowers[0].weight_kg, Some(76.4));
    assert_eq!(rowers[1].height_cm, Some(183.0));
    assert_eq!(crew.cox().and_then(|c| c.weight_kg), Some(55.0));
    assert!(crew.members.iter().any(|m| m.position == CrewPosition::Coach));
    assert_eq!(crew.rows_skipped.len(), 1);
    assert!(crew.rows_skipped[0].1.contains("seat 3 is vacant"));

    let rig = e.rig.as_ref().expect("rig");
    assert_eq!(rig.seats.get(&seat(1)), Some(&SeatRig::Stbd));
    assert_eq!(rig.seats.get(&seat(2)), Some(&SeatRig::Port));
    let boat = e.boat.as_ref().expect("boat");
    assert_eq!((boat.name.as_deref(), boat.seats, boat.coxed), (Some("Aurora"), Some(2), Some(false)));
    let parameters = e.parameters.as_ref().expect("parameters");
    assert_eq!(parameters.find(&["Oar Length"]).and_then(|p| p.number()), Some(372.0));
    assert_eq!(parameters.parameters.len(), 3);

    // Two pieces; the `Total` row between them is skipped and counted.
    assert_eq!(e.pieces.len(), 2);
    let p2 = e.piece(2).expect("piece 2");
    assert_eq!(p2.label, "2016 v GW 1V");
    assert_eq!(p2.window_s(), (3900.8, 3901.8));
    assert_eq!(p2.duration_s, Some(1.0));
    assert!((p2.mean_speed_mps().expect("speed") - 4.95).abs() < 1e-12);
    assert_eq!(p2.pace_s_per_500m, Some(101.0));
    assert!(e.section(SectionKind::Piece).and_then(|s| s.note.as_deref()).is_some_and(|n| n.contains("1 rows")));
    assert!(matches!(e.piece(3), Err(SignalError::InvalidSetting { .. })));

    let table = e.strokes.as_ref().expect("0x800A");
    assert_eq!(table.strokes.len(), 2);
    assert_eq!(table.columns_ignored, ["Mystery (Boat)"]);
    let s1 = &table.strokes[0];
    assert_eq!(s1.time_ms.to_bits(), 3_900_100.0f64.to_bits());
    assert_eq!(s1.rating_spm, Some(34.9));
    let g2 = s1.gate(seat(2), None).expect("seat 2");
    assert_eq!(
        (g2.swivel_power_w, g2.min_angle_deg, g2.max_angle_deg, g2.drive_time_s),
        (Some(320.1), Some(-57.0), Some(34.0), Some(0.80))
    );
    assert_eq!(table.strokes[1].gate(seat(2), None).and_then(|g| g.swivel_power_w), None, "an empty cell is no value");

    // The Periodic section through the trace reader.
    let recording = e.recording(&pair_options()).expect("recording");
    assert_eq!(recording.len(), 100);
    assert!((recording.time_s[0] - 3900.0).abs() < 1e-12);
    assert!((recording.channel(&ch("r2_port_angle")).expect("angle")[0] - -52.0 * DEG).abs() < 1e-12);
    assert_eq!(recording.empty_cells_ignored, 14, "empty cells of the unused roll channel are counted");
}

#[test]
fn spreadsheet_markers_tabs_and_crlf_read_the_same() {
    let reference = parse(&export(MarkerStyle::Equals, ',')).expect("equals");
    let reference_recording = reference.recording(&pair_options()).expect("recording");
    for (markers, sep, crlf) in
        [(MarkerStyle::Spreadsheet, ',', false), (MarkerStyle::Spreadsheet, '\t', true), (MarkerStyle::Mixed, '\t', false)]
    {
        let mut text = export(markers, sep);
        if crlf {
            text = text.replace('\n', "\r\n");
        }
        assert!(is_powerline_export(text.as_bytes()));
        let e = parse(&text).expect("export");
        assert_eq!(e.markers, markers);
        assert_eq!(e.separator, sep);
        assert_eq!(e.sections, reference.sections, "{markers:?} {sep:?}");
        assert_eq!(e.crew, reference.crew);
        assert_eq!(e.rig, reference.rig);
        assert_eq!(e.boat, reference.boat);
        assert_eq!(e.pieces, reference.pieces);
        assert_eq!(e.strokes, reference.strokes);
        let recording = e.recording(&pair_options()).expect("recording");
        for (name, values) in reference_recording.channels() {
            let other = recording.channel(name).expect("channel");
            assert!(values.iter().zip(other).all(|(a, b)| a.to_bits() == b.to_bits()), "{name}");
        }
    }
    assert!(!is_powerline_export(periodic(",", 3).as_bytes()), "a trace export is not a sectioned export");
}

#[test]
fn an_unknown_section_is_skipped_and_listed() {
    let text = export(MarkerStyle::Equals, ',').edit("===== Venue Info", "===== Weather Info\nWind,3 m/s\n===== Venue Info");
    let e = parse(&text).expect("export");
    let weather = e.sections.iter().find(|s| s.name == "Weather Info").expect("listed");
    assert_eq!((weather.kind, weather.status, weather.rows), (SectionKind::Other, SectionStatus::Skipped, 1));
    assert_eq!(weather.note.as_deref(), Some("not used by rowdyn"));
}

#[test]
fn an_export_without_periodic_data_is_an_error_naming_the_sections() {
    let text = export(MarkerStyle::Equals, ',');
    let cut = text.find("===== Periodic").expect("periodic");
    let error = parse(&text[..cut]).expect_err("no Periodic");
    let message = error.to_string();
    assert!(matches!(error, SignalError::MissingSection { .. }), "{message}");
    assert!(message.contains("no `Periodic` section") && message.contains("`Crew Info` (line 7)"), "{message}");
    let error = parse("Time,GateAngle\n,1\n0,1\n").expect_err("a trace export");
    assert!(error.to_string().contains("format: PowerLineTrace"), "{error}");
}

#[test]
fn a_malformed_crew_info_is_named_with_its_line_and_the_rest_still_reads() {
    let text = export(MarkerStyle::Equals, ',').edit("183,85.2", "183,heavy");
    let e = parse(&text).expect("export");
    let crew = e.section(SectionKind::CrewInfo).expect("listed");
    assert_eq!(crew.status, SectionStatus::Malformed);
    assert!(e.crew.is_none());
    let error = e.require_crew().expect_err("needed").to_string();
    assert!(error.contains("pair_export.csv:10:12") && error.contains("weight `heavy` of seat 2"), "{error}");
    assert!(e.rig.is_some() && e.pieces.len() == 2);
    // Without Crew Info at all the error says so and what to do.
    let start = text.find("===== Crew Info").expect("crew");
    let end = text.find("===== Rig Info").expect("rig");
    let without = format!("{}{}", &text[..start], &text[end..]);
    let error = parse(&without).expect("export").require_crew().expect_err("missing").to_string();
    assert!(error.contains("no `Crew Info` section") && error.contains("manifest"), "{error}");
}

#[test]
fn a_bad_periodic_cell_names_the_files_own_line() {
    let text = export(MarkerStyle::Equals, ',');
    let e = parse(&text).expect("export");
    // The fifth data row of the Periodic section.
    let line = e.periodic_line() + 2 + 4;
    let bad = text.edit("\n3900080,", "\n3900080x,");
    let error = parse(&bad).expect("export").recording(&pair_options()).expect_err("bad time").to_string();
    assert!(error.contains(&format!("pair_export.csv:{line}:1")), "{error}");
}

#[test]
fn nameless_spreadsheet_markers_are_named_from_their_header() {
    // A spreadsheet that swallowed the whole `===== Crew Info` cell leaves `#ERROR!` alone.
    let text =
        export(MarkerStyle::Equals, ',').edit("===== Crew Info", "#ERROR!").edit("===== Periodic", "#NAME?").edit("===== Piece", "Err:509");
    let e = parse(&text).expect("export");
    assert!(e.crew.is_some(), "{:?}", e.sections);
    assert_eq!(e.pieces.len(), 2);
    assert_eq!(e.section(SectionKind::Periodic).map(|s| s.rows), Some(102));
    assert_eq!(e.markers, MarkerStyle::Mixed);
}

#[test]
fn pieces_check_duration_and_refuse_an_end_before_the_start() {
    let text = export(MarkerStyle::Equals, ',').edit("00:01.0,4.95", "00:09.0,4.95");
    let e = parse(&text).expect("export");
    assert_eq!(e.problems.len(), 1);
    assert!(e.problems[0].problem.contains("differs from End − Start"), "{:?}", e.problems);
    let text = export(MarkerStyle::Equals, ',').edit("3900800,3901800", "3901800,3900800");
    let e = parse(&text).expect("export");
    assert_eq!(e.section(SectionKind::Piece).map(|s| s.status), Some(SectionStatus::Malformed));
    assert!(e.pieces.is_empty());
    assert!(e.piece(1).expect_err("malformed").to_string().contains("malformed"));
}

#[test]
fn stroke_table_without_a_seat_row_and_with_times_in_ms() {
    let text = export(MarkerStyle::Equals, ',')
        .edit(",1,2,1,2,1,2,1,2,Boat,Boat,Boat,,\n", "")
        .edit("0.81,0.80", "810,800")
        .edit("0.82,0.79", "820,790");
    let e = parse(&text).expect("export");
    let table = e.strokes.as_ref().expect("table");
    assert!(table.times_in_ms);
    let g = table.strokes[1].gate(seat(2), None).expect("second occurrence is seat 2");
    assert_eq!((g.min_angle_deg, g.drive_time_s), (Some(-56.5), Some(0.79)));
}

#[test]
fn time_stamps_that_jump_back_are_named_as_the_time_axis_in_every_section() {
    // The stroke table: its second row 1 s before the first. A problem of
    // the section (the rest of the export still reads), named as time.
    let text = export(MarkerStyle::Equals, ',').edit("\n3901900,305.0", "\n3899100,305.0");
    let e = parse(&text).expect("export");
    assert!(e.strokes.is_none());
    assert_eq!(e.section(SectionKind::StrokeTable).map(|s| s.status), Some(SectionStatus::Malformed));
    let problem = &e.problems.iter().find(|p| p.section.contains("0x800A")).expect("a stroke-table problem").problem;
    assert!(problem.contains("3899100 ms") && problem.contains("runs backwards"), "{problem}");
    assert!(!problem.to_lowercase().contains("unit"), "{problem}");
    // The Periodic data: one sample 40 ms back is the time axis' error, not a force's.
    let bad = export(MarkerStyle::Equals, ',').edit("\n3900100,", "\n3900060,");
    let error = parse(&bad).expect("export").recording(&pair_options()).expect_err("time back").to_string();
    assert!(error.contains("3900060 ms") && error.contains("must increase strictly"), "{error}");
    assert!(!error.contains("unit"), "{error}");
}

#[test]
fn crew_weights_in_pounds_and_a_transposed_rig_info() {
    let text = export(MarkerStyle::Equals, ',')
        .edit("Height,Weight", "Height,Weight (lb)")
        .edit("Position,Rig,,,,,,,,,,,,\n1,Stbd,,,,,,,,,,,,\n2,Port", "Seat,1,2,,,,,,,,,,,\nSide,S,P");
    let e = parse(&text).expect("export");
    let w = e.require_crew().expect("crew").seat(seat(1)).and_then(|m| m.weight_kg).expect("weight");
    assert!((w - 76.4 * 0.453_592_37).abs() < 1e-12);
    let rig = e.rig.as_ref().expect("rig");
    assert_eq!(rig.seats.get(&seat(1)), Some(&SeatRig::Stbd));
    assert_eq!(rig.seats.get(&seat(2)), Some(&SeatRig::Port));
}
