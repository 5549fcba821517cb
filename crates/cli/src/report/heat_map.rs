//! Heat maps of a rigging sweep over any two of its axes.

use rowdyn::rigging::{Grid, RiggingModel};

use super::figures::Figure;
use super::svg::HeatMap;

/// The speed and work heat maps of two axes, and the first infeasible cells with their reasons.
pub struct SweepMaps {
    /// Mean boat speed.
    pub speed: Figure,
    /// Crew handle work per stroke.
    pub work: Figure,
    /// `[configuration, reason]` of the first five infeasible cells.
    pub infeasible: Vec<Vec<String>>,
}

/// The index of the axis named `column` (e.g. `r1_inboard`), or an error listing the axes.
pub fn axis_index(grid: &Grid, column: &str) -> anyhow::Result<usize> {
    grid.axes.iter().position(|a| a.column() == column).ok_or_else(|| {
        let names: Vec<String> = grid.axes.iter().map(|a| a.column()).collect();
        anyhow::anyhow!("no sweep axis `{column}` (the axes are: {})", names.join(", "))
    })
}

/// Evaluates every pair of values of axes `x` and `y` (the other axes at
/// their value closest to no change, [`Grid::slice`]) into two heat maps.
pub fn sweep_maps(rigging: &RiggingModel, grid: &Grid, x: usize, y: usize) -> anyhow::Result<SweepMaps> {
    let slice = grid.slice(x, y)?;
    let (ax, ay) = (slice.x, slice.y);
    let mut speed = Vec::new();
    let mut work = Vec::new();
    let mut infeasible = Vec::new();
    for yv in &ay.values {
        let mut speed_row = Vec::new();
        let mut work_row = Vec::new();
        for xv in &ax.values {
            match rigging.evaluate(&slice.change(*xv, *yv)) {
                Ok(o) => {
                    speed_row.push(Some(o.mean_speed_mps));
                    work_row.push(Some(o.rowers.iter().map(|r| r.work_j).sum::<f64>()));
                }
                Err(e) => {
                    speed_row.push(None);
                    work_row.push(None);
                    if infeasible.len() < 5 {
                        infeasible.push(vec![
                            format!("{} {:+.1} cm, {} {:+.1} cm", ax.column(), xv * 100.0, ay.column(), yv * 100.0),
                            e.to_string(),
                        ]);
                    }
                }
            }
        }
        speed.push(speed_row);
        work.push(work_row);
    }
    let label = |a: &rowdyn::rigging::Axis| format!("{} change (cm)", a.column());
    let map = |id: &str, title: &str, values, unit: &str, decimals| HeatMap {
        id: id.to_owned(),
        title: title.to_owned(),
        x_label: label(ax),
        y_label: label(ay),
        x: ax.values.clone(),
        y: ay.values.clone(),
        values,
        unit: unit.to_owned(),
        decimals,
        tick_labels: None,
    };
    let others = if slice.others == 0 { String::new() } else { " (other axes at no change)".to_owned() };
    Ok(SweepMaps {
        speed: Figure::heat_map(
            "sweep-speed",
            &format!(
                "Mean boat speed for every pair of changes of {} and {}{others}; grey ✕ cells are infeasible.",
                ax.column(),
                ay.column()
            ),
            map("sweep-speed", "Mean boat speed (m/s)", speed, "mean speed (m/s)", 3),
        ),
        work: Figure::heat_map(
            "sweep-work",
            "Handle work per stroke of the whole crew on the same grid.",
            map("sweep-work", "Crew handle work per stroke (J)", work, "handle work (J)", 0),
        ),
        infeasible,
    })
}
