//! Which columns a sweep's CSV carries (docs/cli.md `sweep --out`,
//! `--columns`): a default that keeps a row short and still carries every
//! answer's energy verdict and band, every column on request.

use rowdyn_dynamics::Seat;

use crate::error::GridError;
use crate::grid::{Axis, Grid};

/// The energy-audit columns appended to every row, after `reason` (docs/model.md §8).
pub const AUDIT_COLUMNS: [&str; 9] =
    ["w_handle_j", "w_slip_j", "w_prop_j", "w_drag_j", "w_crew_j", "closure_j", "implied_slip_j", "creates_energy", "blade_law_ratio"];

/// The change's band over the mean speed's band (docs/model.md §9), after
/// `rower_motion`: empty when the session's speed has no band.
pub const BAND_COLUMNS: [&str; 2] = ["mean_speed_change_low_mps", "mean_speed_change_high_mps"];

/// One column of a sweep's CSV, in the order [`CsvColumns::all`] writes them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum CsvColumn {
    /// The grid's axis of that index: `r{seat}_{param}`.
    Axis(usize),
    /// `feasible`.
    Feasible,
    /// `mean_speed_mps`.
    MeanSpeed,
    /// `work_r{seat}_j` of the rower of that index (bow first).
    Work(usize),
    /// `reason`.
    Reason,
    /// The audit column of that index in [`AUDIT_COLUMNS`].
    Audit(usize),
    /// `rower_motion`.
    RowerMotion,
    /// The band column of that index in [`BAND_COLUMNS`] (low, high).
    Band(usize),
}

/// The audit columns in the default set: the closure and the verdict.
const DEFAULT_AUDIT: [&str; 2] = ["closure_j", "creates_energy"];

/// The group names `--columns` accepts besides single column names.
pub const COLUMN_GROUPS: [&str; 6] = ["default", "all", "axes", "work", "audit", "band"];

/// A chosen set of a sweep's CSV columns, kept in the canonical order of
/// [`CsvColumns::all`] whatever order they were asked in.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CsvColumns {
    columns: Vec<CsvColumn>,
    names: Vec<String>,
}

impl CsvColumns {
    /// Every column: the axes, `feasible`, `mean_speed_mps`, the rowers'
    /// works, `reason`, the audit ([`AUDIT_COLUMNS`]), `rower_motion` and
    /// the band ([`BAND_COLUMNS`]).
    pub fn all(grid: &Grid, seats: &[Seat]) -> CsvColumns {
        let mut columns: Vec<CsvColumn> = (0..grid.axes.len()).map(CsvColumn::Axis).collect();
        columns.extend([CsvColumn::Feasible, CsvColumn::MeanSpeed]);
        columns.extend((0..seats.len()).map(CsvColumn::Work));
        columns.push(CsvColumn::Reason);
        columns.extend((0..AUDIT_COLUMNS.len()).map(CsvColumn::Audit));
        columns.push(CsvColumn::RowerMotion);
        columns.extend((0..BAND_COLUMNS.len()).map(CsvColumn::Band));
        CsvColumns::of(grid, seats, columns)
    }

    /// The default: the axes, `feasible`, `mean_speed_mps`, the works,
    /// `reason`, `closure_j`, `creates_energy` and the band. About 70 bytes a
    /// row for a double's four axes; the rest of the audit and
    /// `rower_motion` (the same on every row, and in the summary) on request.
    pub fn default_for(grid: &Grid, seats: &[Seat]) -> CsvColumns {
        let keep = |c: &CsvColumn| match c {
            CsvColumn::Audit(k) => DEFAULT_AUDIT.contains(&AUDIT_COLUMNS[*k]),
            CsvColumn::RowerMotion => false,
            _ => true,
        };
        let columns = CsvColumns::all(grid, seats).columns.into_iter().filter(keep).collect();
        CsvColumns::of(grid, seats, columns)
    }

    /// The columns a comma-separated `spec` names: column names (as in
    /// [`CsvColumns::all`]'s header) and the groups `default`, `all`,
    /// `axes`, `work` (every rower's), `audit` and `band`; e.g.
    /// `default,w_handle_j` or `axes,mean_speed_mps`.
    ///
    /// # Errors
    /// [`GridError::UnknownColumn`] for a name that is neither, or an empty spec.
    pub fn parse(spec: &str, grid: &Grid, seats: &[Seat]) -> Result<CsvColumns, GridError> {
        let all = CsvColumns::all(grid, seats);
        let mut chosen: Vec<CsvColumn> = Vec::new();
        for word in spec.split(',').map(str::trim) {
            let group: Vec<CsvColumn> = match word {
                "default" => CsvColumns::default_for(grid, seats).columns,
                "all" => all.columns.clone(),
                "axes" => all.columns.iter().copied().filter(|c| matches!(c, CsvColumn::Axis(_))).collect(),
                "work" => all.columns.iter().copied().filter(|c| matches!(c, CsvColumn::Work(_))).collect(),
                "audit" => all.columns.iter().copied().filter(|c| matches!(c, CsvColumn::Audit(_))).collect(),
                "band" => all.columns.iter().copied().filter(|c| matches!(c, CsvColumn::Band(_))).collect(),
                name => match all.names.iter().position(|n| n == name) {
                    Some(k) => vec![all.columns[k]],
                    None => return Err(GridError::UnknownColumn { name: name.to_owned(), allowed: all.allowed() }),
                },
            };
            chosen.extend(group);
        }
        chosen.sort_unstable();
        chosen.dedup();
        Ok(CsvColumns::of(grid, seats, chosen))
    }

    fn of(grid: &Grid, seats: &[Seat], columns: Vec<CsvColumn>) -> CsvColumns {
        let names = columns.iter().map(|c| name(*c, grid, seats)).collect();
        CsvColumns { columns, names }
    }

    /// What `--columns` accepts, for an error message.
    fn allowed(&self) -> String {
        format!("the groups {} or the columns {}", COLUMN_GROUPS.join(", "), self.names.join(", "))
    }

    /// The columns, in order.
    pub fn columns(&self) -> &[CsvColumn] {
        &self.columns
    }

    /// Their names, in order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Whether any band column is chosen (a band end costs two more
    /// solves a row).
    pub fn has_band(&self) -> bool {
        self.columns.iter().any(|c| matches!(c, CsvColumn::Band(_)))
    }

    /// The CSV header: the names, comma-separated, with its newline.
    pub fn header(&self) -> String {
        let mut header = self.names.join(",");
        header.push('\n');
        header
    }
}

/// A column's name in the header.
fn name(column: CsvColumn, grid: &Grid, seats: &[Seat]) -> String {
    match column {
        CsvColumn::Axis(k) => grid.axes.get(k).map_or_else(String::new, Axis::column),
        CsvColumn::Feasible => "feasible".to_owned(),
        CsvColumn::MeanSpeed => "mean_speed_mps".to_owned(),
        CsvColumn::Work(k) => seats.get(k).map_or_else(String::new, |s| format!("work_r{s}_j")),
        CsvColumn::Reason => "reason".to_owned(),
        CsvColumn::Audit(k) => AUDIT_COLUMNS[k].to_owned(),
        CsvColumn::RowerMotion => "rower_motion".to_owned(),
        CsvColumn::Band(k) => BAND_COLUMNS[k].to_owned(),
    }
}
