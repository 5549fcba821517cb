//! The report's sections of one session's analysis: the crew, every method,
//! the blades and the foot-force calibration.

use rowdyn::calibration::Calibration;
use rowdyn::dynamics::{CrewModel, Variant};
use rowdyn::{AnalysisReport, BladeSection, Cell, Column, Table};

use crate::Section;

/// The crew and its rigging, with each rower's catch and finish angle.
pub fn crew_table(model: &CrewModel) -> Table {
    let crew = &model.crew;
    let rows = crew
        .rowers
        .iter()
        .zip(&model.rowers)
        .map(|(r, k)| {
            let min = k.angle_rad.iter().cloned().fold(f64::INFINITY, f64::min).to_degrees();
            let max = k.angle_rad.iter().cloned().fold(f64::NEG_INFINITY, f64::max).to_degrees();
            vec![
                Cell::text(r.seat.to_string()),
                Cell::text(r.name.clone()),
                Cell::number(r.mass_kg, 1),
                Cell::number(r.rigging.inboard_m, 3),
                Cell::number(r.rigging.span_m, 3),
                Cell::number(crew.oar_length_m(r), 3),
                Cell::number(min, 1),
                Cell::number(max, 1),
            ]
        })
        .collect();
    let columns = vec![
        Column::new("seat"),
        Column::new("name"),
        Column::with_unit("mass", "kg"),
        Column::with_unit("inboard", "m"),
        Column::with_unit(if crew.rowers.iter().any(|r| r.side.is_some()) { "spread" } else { "span" }, "m"),
        Column::with_unit("oar", "m"),
        Column::with_unit("catch angle", "°"),
        Column::with_unit("finish angle", "°"),
    ];
    Table::new("crew", "Crew and rigging", columns, rows)
}

/// Thesis tables 6.1/6.2 and the two methods of a crew without body sensors.
pub fn methods_tables(report: &AnalysisReport, model: &CrewModel) -> Vec<Table> {
    vec![report.boat_methods_table(), report.rower_methods_table(), crew_check_table(report), kinematic_table(report, model)]
}

/// The `crew` method's check of the data: the crew's return error and what closes it.
fn crew_check_table(report: &AnalysisReport) -> Table {
    let a = &report.analysis;
    let row = |check: &str, value: String| vec![Cell::text(check), Cell::text(value)];
    let mut rows = Vec::new();
    if let Some(t) = &a.rower_motion.crew.crew_total {
        rows.push(row("crew centre of mass at the next catch", format!("{:+.1} cm", t.return_error_m * 100.0)));
        if let Some(c) = &t.return_check {
            let verdict = if c.within { "within its bound at that speed".to_owned() } else { c.message.clone() };
            rows.push(row("its bound per stroke (docs/model.md §9)", format!("±{:.1} cm: {verdict}", c.bound_m * 100.0)));
        }
        rows.push(row("its speed relative to the boat there", format!("{:+.3} m/s", t.return_velocity_mps)));
        rows.push(row(
            "C1 that closes it",
            t.closing_drag_c1.map_or("none > 0".to_owned(), |c| format!("{c:.3} N·s²/m² (model {:.3})", t.drag_c1)),
        ));
        rows.push(row(
            "v_avg that closes it",
            t.closing_v_avg_mps.map_or("none > 0".to_owned(), |v| format!("{v:.3} m/s (model {:.3})", t.v_avg_mps)),
        ));
    }
    let b = &a.accel_bias;
    rows.push(row(
        "accelerometer bias",
        format!(
            "{:+.3} ± {:.3} m/s² over {} strokes, {}",
            b.stroke_mean_mps2,
            b.standard_error_mps2,
            b.strokes,
            if b.removed() { "removed" } else { "not distinguishable from 0, left in" }
        ),
    ));
    if let (Some(p), Some(g)) = (b.pitch_deg, b.pitch_bias_mps2) {
        rows.push(row("pitch channel", format!("{p:.2}° (g·sin pitch = {g:+.3} m/s²)")));
    }
    Table::new(
        "crew-check",
        "The crew's motion from the boat (crew method): the crew must come back each stroke",
        vec![Column::new("check"), Column::new("value")],
        rows,
    )
}

/// The fitted kinematic rower model: its parameters and cross-validated skill.
fn kinematic_table(report: &AnalysisReport, model: &CrewModel) -> Table {
    let k = &report.analysis.rower_motion.kinematic;
    let mut rows = Vec::new();
    match (&k.parameters, &k.fit) {
        (Some(p), Some(fit)) => {
            for (rower, shape) in model.crew.rowers.iter().zip(&p.rowers) {
                rows.push(vec![
                    Cell::text(format!("seat {} ({})", rower.seat, rower.name)),
                    Cell::number(shape.share, 3),
                    Cell::signed(shape.early, 3),
                    Cell::signed(shape.late, 3),
                    Cell::number(shape.arms_m, 3),
                    Cell::number(p.window_s, 2),
                ]);
            }
            let cv = match (fit.cross_validated_skill, &fit.cross_validation_skipped) {
                (Some(_), _) => Cell::Skill(fit.cross_validated_skill).to_string(),
                (None, Some(why)) => format!("not cross-validated: {why}"),
                (None, None) => "—".to_owned(),
            };
            rows.push(vec![
                Cell::text(format!("skill ({} parameters)", fit.sharing)),
                Cell::text(format!("in sample {}", Cell::Skill(fit.in_sample_skill))),
                Cell::text(format!("cross-validated {cv}")),
                Cell::Empty,
                Cell::Empty,
                Cell::Empty,
            ]);
        }
        _ => rows.push(vec![
            Cell::text("skipped"),
            Cell::text(k.skipped.clone().unwrap_or_default()),
            Cell::Empty,
            Cell::Empty,
            Cell::Empty,
            Cell::Empty,
        ]),
    }
    Table::new(
        "kinematic-fit",
        "Kinematic rower model: CoM = share·h + R·(early·3s(1−s)² + late·3s²(1−s)) − arms·w(t), fitted to the boat, \
         cross-validated on every other stroke",
        vec![
            Column::new("rower"),
            Column::new("share"),
            Column::new("early"),
            Column::new("late"),
            Column::with_unit("arms", "m"),
            Column::with_unit("back-arms window", "s"),
        ],
        rows,
    )
}

/// The blade law fitted on the session (docs/model.md §8, `analyze`'s `blade`):
/// what mode Hydrodynamic predicts with, and its warnings where a coach
/// reads them.
pub fn blade_section(b: &BladeSection) -> Section {
    let mut text = vec![format!(
        "{} law F = C2·shape(v_n), fitted on the drive samples above {:.0} % of each rower's peak blade force, then scaled by one \
         crew-wide factor so that the forward simulation with no change reproduces the measured mean speed (rower motion: {}).",
        b.law.name(),
        100.0 * b.threshold_share,
        b.rower_motion
    )];
    if let Some(reason) = &b.skipped {
        text.push(format!("Not possible: {reason}"));
        return Section::text("Blades", text);
    }
    text.push(match (b.speed_factor, &b.speed_factor_skipped) {
        (Some(f), _) => format!("Speed-matching factor {f:.4} ({} strokes simulated).", b.speed_factor_iterations.unwrap_or(0)),
        (None, Some(reason)) => format!("No speed-matching factor, so no Hydrodynamic sweep: {reason}"),
        (None, None) => "No speed-matching factor.".to_owned(),
    });
    text.extend(b.warnings.iter().map(|w| format!("Warning: {w}.")));
    let rows = b
        .rowers
        .iter()
        .map(|r| {
            vec![
                Cell::text(format!("seat {}", r.seat)),
                Cell::number(r.c2_n_s2_per_m2, 1),
                Cell::number(r.c2_pointwise_n_s2_per_m2, 1),
                Cell::number(r.c2_std_error_n_s2_per_m2, 2),
                Cell::number(r.r_squared, 3),
                Cell::number(r.mean_slip_mps, 3),
                Cell::number(r.blade_efficiency, 3),
            ]
        })
        .collect();
    let energy = Table::new(
        "blade-energy",
        "The measured stroke's energy per stroke (J): W_handle = W_slip + W_drag + W_crew + closure",
        ["W_handle", "W_slip", "W_prop", "W_drag", "W_crew", "closure"].into_iter().map(Column::new).collect(),
        vec![[b.w_handle_j, b.w_slip_j, b.w_prop_j, b.w_drag_j, b.w_crew_j, b.closure_j].into_iter().map(|v| Cell::number(v, 1)).collect()],
    );
    let table = Table::new(
        "blades",
        "Blade coefficient C2 (N·s²/m², one blade), the pointwise fit's R², mean slip over the drive and blade efficiency W_prop/W_handle",
        vec![
            Column::new("rower"),
            Column::new("C2"),
            Column::new("pointwise"),
            Column::new("± s.e."),
            Column::new("R²"),
            Column::with_unit("mean slip", "m/s"),
            Column::new("efficiency"),
        ],
        rows,
    );
    Section { title: "Blades".to_owned(), text, tables: vec![table, energy], ..Section::default() }
}

fn interval(ci: Option<[f64; 2]>, decimals: usize) -> String {
    match ci {
        Some([lo, hi]) => format!("[{lo:.decimals$}, {hi:.decimals$}]"),
        None => "—".to_owned(),
    }
}

fn variant_name(v: Variant) -> &'static str {
    match v {
        Variant::Measured => "measured",
        Variant::Modelled => "modelled",
    }
}

/// The foot-force correction per rower and what it changes.
pub fn calibration_section(model: &CrewModel, c: &Calibration) -> Section {
    let bound = |at: bool| if at { " (bound)" } else { "" };
    let rows = c
        .rowers
        .iter()
        .zip(&model.crew.rowers)
        .map(|(r, rower)| {
            vec![
                Cell::text(format!("{} ({})", r.seat, rower.name)),
                Cell::text(format!("{:.4}{}", r.gain, bound(r.gain_at_bound))),
                Cell::text(interval(r.gain_ci, 4)),
                Cell::text(format!("{:.1}{}", r.offset_n, bound(r.offset_at_bound))),
                Cell::text(interval(r.offset_n_ci, 1)),
                Cell::signed(r.foot_force_change_pct, 1),
            ]
        })
        .collect();
    let table = Table::new(
        "calibration",
        format!("Correction F' = gain·F_measured + offset ({} objective, {} variant)", c.objective_kind.name(), variant_name(c.variant)),
        vec![
            Column::new("seat"),
            Column::new("gain"),
            Column::new("gain 95 % CI"),
            Column::with_unit("offset", "N"),
            Column::with_unit("offset 95 % CI", "N"),
            Column::with_unit("foot-force change", "%"),
        ],
        rows,
    );
    let mut columns = vec![Column::new(""), Column::with_unit("boat RMSE", "m/s²")];
    columns.extend(model.crew.rowers.iter().map(|r| Column::with_unit(format!("return error seat {}", r.seat), "cm")));
    let row = |label: &str, rmse: f64, errors: &[f64]| {
        let mut row = vec![Cell::text(label), Cell::number(rmse, 3)];
        row.extend(errors.iter().map(|e| Cell::number(e * 100.0, 1)));
        row
    };
    let summary = Table::new(
        "calibration-effect",
        "Before and after the calibration (m_sys with the forces rower motion)",
        columns,
        vec![row("before", c.rmse_mps2_before, &c.return_error_m_before), row("after", c.rmse_mps2_after, &c.return_error_m_after)],
    );
    Section {
        title: "Foot-force calibration".to_owned(),
        text: vec![format!(
            "clarabel: {} in {} iterations, objective {:.4}. The calibrated model is drawn in the boat-acceleration, rower-motion and speed figures above.",
            c.solver.status, c.solver.iterations, c.objective
        )],
        tables: vec![table, summary],
        ..Section::default()
    }
}
