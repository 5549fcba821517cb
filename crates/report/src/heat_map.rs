//! Heat maps of a rigging sweep over any two of its axes ([`rowdyn::SweepSlice`]).

use rowdyn::rigging::Axis;
use rowdyn::SweepSlice;

use crate::figures::Figure;
use crate::svg::HeatMap;

/// The speed and the work heat maps of a slice.
pub fn sweep_figures(slice: &SweepSlice) -> [Figure; 2] {
    let (ax, ay) = (&slice.x, &slice.y);
    let label = |a: &Axis| format!("{} change ({})", a.column(), if a.param.is_factor() { "%" } else { "cm" });
    // The tick labels print the change ×100: cm of a length, % of a factor.
    let ticks = |a: &Axis| a.values.iter().map(|v| v - a.param.unchanged()).collect::<Vec<f64>>();
    let map = |id: &str, title: &str, values: &Vec<Vec<Option<f64>>>, unit: &str, decimals| HeatMap {
        id: id.to_owned(),
        title: title.to_owned(),
        x_label: label(ax),
        y_label: label(ay),
        x: ticks(ax),
        y: ticks(ay),
        values: values.clone(),
        unit: unit.to_owned(),
        decimals,
        marked: slice.creates_energy.clone(),
        tick_labels: None,
    };
    let others = if slice.others == 0 { String::new() } else { " (other axes at no change)".to_owned() };
    [
        Figure::heat_map(
            "sweep-speed",
            &format!(
                "Mean boat speed for every pair of changes of {} and {}{others}; grey ✕ cells are infeasible, red-framed ! cells create energy (their implied blade slip is negative or their energy closure beyond 1 % of the handle work, docs/model.md §8).",
                ax.column(),
                ay.column()
            ),
            map("sweep-speed", "Mean boat speed (m/s)", &slice.speed_mps, "mean speed (m/s)", 3),
        ),
        Figure::heat_map(
            "sweep-work",
            "Handle work per stroke of the whole crew on the same grid.",
            map("sweep-work", "Crew handle work per stroke (J)", &slice.work_j, "handle work (J)", 0),
        ),
    ]
}
