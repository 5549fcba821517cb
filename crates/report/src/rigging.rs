//! The report's rigging section: a sweep file's heat maps (a line for one axis), its fastest
//! configuration and the energy audit.

use rowdyn::rigging::{EnergyAudit, Mode};
use rowdyn::table::change_text;
use rowdyn::{Cell, Column, PreparedSweep, Table};

use crate::heat_map::sweep_figures;
use crate::line_plot::sweep_line_figure;
use crate::{ReportError, Section};

/// The energy audit of the baseline and of the best configuration (docs/model.md §8).
fn audit_table(baseline: Option<&EnergyAudit>, best: Option<&EnergyAudit>) -> Option<Table> {
    let baseline = baseline?;
    let cells_of = |a: &EnergyAudit| {
        vec![
            Cell::number(a.w_handle_j, 1),
            Cell::number(a.w_slip_j, 1),
            Cell::number(a.w_prop_j, 1),
            Cell::number(a.w_drag_j, 1),
            Cell::number(a.w_crew_j, 1),
            Cell::text(format!("{:.2e}", a.closure_j)),
            Cell::number(a.implied_slip_j, 1),
            Cell::text(if a.creates_energy { "yes" } else { "no" }),
            Cell::number(a.blade_law_ratio, 3),
        ]
    };
    let labels = [
        "W_handle (J)",
        "W_slip (J)",
        "W_prop (J)",
        "W_drag (J)",
        "W_crew (J)",
        "closure W_handle − W_slip − W_drag − W_crew (J)",
        "implied slip W_handle − W_drag − W_crew (J)",
        "creates energy",
        "blade-law ratio",
    ];
    let fastest = best.map(cells_of).unwrap_or_else(|| vec![Cell::number(None, 0); labels.len()]);
    Some(Table::new(
        "sweep-audit",
        "Energy per stroke of the baseline and of the fastest configuration (docs/model.md §8)",
        vec![Column::new(""), Column::new("baseline"), Column::new("fastest")],
        labels.iter().zip(cells_of(baseline)).zip(fastest).map(|((l, b), f)| vec![Cell::text(*l), b, f]).collect(),
    ))
}

/// The rigging section of a prepared sweep file. The sweep is prepared as
/// `rowdyn sweep` prepares it (its own session, calibrated when the file says
/// so), so the page and the command agree even when the sweep names another
/// session than the report.
///
/// # Errors
/// The heat maps' axes or the sweep itself fail.
pub fn rigging_section(prepared: &PreparedSweep) -> Result<Section, ReportError> {
    let PreparedSweep { file, grid, rigging, notes, rower_motion, .. } = prepared;
    let seats = rigging.seats();
    let baseline = rigging.baseline_mean_speed_mps();
    let model_text = match file.spec.mode {
        Mode::Hydrodynamic => {
            "the blade slips (docs/model.md §8): each rower keeps her handle force over her drive position, her stroke rate and her work per stroke, \
             and her blade force follows its own speed through the water by the law fitted on the session, so every prediction pays for its speed"
        }
        _ => {
            "thesis ch. 5: each rower keeps her handle path and (force-constrained) her handle force or (power-constrained) her work per stroke; \
             the blade force is whatever the lever demands, so the energy audit below says which configurations the water could deliver"
        }
    };
    let mut text = vec![format!(
        "Rigging model in mode {}: {model_text}. Baseline mean speed {baseline:.4} m/s (rower motion: {rower_motion}). {} configurations in the sweep.",
        file.spec.mode.name(),
        grid.configurations()
    )];
    text.extend(notes.iter().map(|n| format!("Note: {n}.")));
    let mut figures = Vec::new();
    let mut tables = Vec::new();
    if grid.axes.len() == 1 {
        figures.push(sweep_line_figure(&prepared.line(&[])?));
    }
    if grid.axes.len() >= 2 {
        let slice = prepared.slice(0, 1)?;
        figures.extend(sweep_figures(&slice));
        for table in [slice.energy_creating, slice.infeasible] {
            if !table.rows.is_empty() {
                tables.push(table);
            }
        }
    }
    let summary = prepared.run(std::thread::available_parallelism().map_or(1, usize::from), &mut std::io::sink(), &|_| {})?;
    if let Some(best) = &summary.best {
        let mut rows: Vec<Vec<Cell>> =
            grid.axes.iter().zip(&best.values).map(|(a, v)| vec![Cell::text(a.column()), Cell::text(change_text(a.param, *v))]).collect();
        rows.push(vec![
            Cell::text("mean speed"),
            Cell::text(format!("{:.4} m/s ({:+.4} m/s)", best.mean_speed_mps, best.mean_speed_mps - baseline)),
        ]);
        for (seat, w) in seats.iter().zip(&best.work_j) {
            rows.push(vec![Cell::text(format!("handle work seat {seat}")), Cell::text(format!("{w:.0} J"))]);
        }
        let columns = vec![Column::new("change"), Column::new("value")];
        tables.insert(0, Table::new("sweep-best", "Fastest feasible configuration of the sweep", columns, rows));
    }
    text.push(format!("{} of {} configurations are feasible.", summary.feasible, summary.configurations));
    if summary.energy_creating > 0 {
        text.push(format!(
            "{} feasible configurations create energy: their implied blade slip W_handle − W_drag − W_crew is negative, or their energy closure \
             W_handle − W_slip − W_drag − W_crew is beyond 1 % of the handle work, so their speed is not paid for (column creates_energy of the sweep's CSV).",
            summary.energy_creating
        ));
    }
    if let Some(table) = audit_table(summary.baseline_audit.as_ref(), summary.best.as_ref().and_then(|b| b.audit.as_ref())) {
        tables.push(table);
    }
    Ok(Section { title: "Rigging".to_owned(), text, tables, figures })
}
