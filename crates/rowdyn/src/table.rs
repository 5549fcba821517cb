//! Tables as data: what a result shows in rows and columns, with units and
//! notes, built once here and only rendered by the terminal, the HTML
//! report, the explorer and Python. A [`Cell`] keeps its number and how many
//! decimals it means; [`Cell`]'s `Display` is the one text of it (padding
//! and alignment honoured, so a terminal can line it up).

use std::fmt;

use rowdyn_dynamics::{Spread, NEGATIVE_SKILL_NOTE};
use rowdyn_rigging::Param;
use serde::ser::{Serialize, SerializeStruct, Serializer};

/// A table: an id, a caption, columns, rows of cells and notes.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct Table {
    /// A stable name (the HTML `id`, a key for programs).
    pub id: String,
    /// What the table shows.
    pub caption: String,
    /// The columns.
    pub columns: Vec<Column>,
    /// The rows, each with one cell per column.
    pub rows: Vec<Vec<Cell>>,
    /// What a reader should know about the numbers.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub notes: Vec<String>,
}

impl Table {
    /// A table without notes.
    pub fn new(id: impl Into<String>, caption: impl Into<String>, columns: Vec<Column>, rows: Vec<Vec<Cell>>) -> Table {
        Table { id: id.into(), caption: caption.into(), columns, rows, notes: Vec::new() }
    }
}

/// A column: its name and the unit of its numbers.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Column {
    /// The name, e.g. `RMSE`.
    pub label: String,
    /// The unit, e.g. `m/s²`; none for text, counts and ratios.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub unit: Option<String>,
}

impl Column {
    /// A column without a unit.
    pub fn new(label: impl Into<String>) -> Column {
        Column { label: label.into(), unit: None }
    }

    /// A column of numbers in `unit`.
    pub fn with_unit(label: impl Into<String>, unit: impl Into<String>) -> Column {
        Column { label: label.into(), unit: Some(unit.into()) }
    }
}

/// `label (unit)`, or the label alone.
impl fmt::Display for Column {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.unit {
            Some(unit) => f.pad(&format!("{} ({unit})", self.label)),
            None => f.pad(&self.label),
        }
    }
}

/// One cell: what it holds, so that each front end can show it its way.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Cell {
    /// Nothing.
    Empty,
    /// Text as it is.
    Text(String),
    /// A number in its column's unit with `decimals`; `—` when there is none.
    Number {
        /// The value.
        value: Option<f64>,
        /// Decimals it is given to.
        decimals: usize,
    },
    /// A difference or change, always with its sign.
    Signed {
        /// The value.
        value: Option<f64>,
        /// Decimals.
        decimals: usize,
    },
    /// A mean ± SD.
    Spread {
        /// The spread.
        value: Option<Spread>,
        /// Decimals of both.
        decimals: usize,
    },
    /// A mean ± SD of a quantity whose sign goes without saying (an angle, a
    /// force, a time), written without a `+`.
    Average {
        /// The spread.
        value: Option<Spread>,
        /// Decimals of both.
        decimals: usize,
    },
    /// A skill `1 − RMSE/SD`: negative means worse than a constant.
    Skill(Option<f64>),
    /// A count, with a remark such as `3 skipped`.
    Count {
        /// The count.
        value: usize,
        /// The remark.
        note: Option<String>,
    },
    /// A method of the model: `ident` is its JSON key (`f_foots`), `symbol`
    /// its name in docs/model.md (`F_foots`), `detail` what sets this row
    /// apart (` (m_hull*)`).
    Method {
        /// The JSON key.
        ident: &'static str,
        /// The model's symbol.
        symbol: &'static str,
        /// The variant of the method.
        detail: &'static str,
    },
    /// A method that could not run, and why.
    Skipped(String),
    /// No number, and why there is none (e.g. `by construction`).
    Dash(&'static str),
}

impl Cell {
    /// A text cell.
    pub fn text(text: impl Into<String>) -> Cell {
        Cell::Text(text.into())
    }

    /// A number with `decimals` (`—` when `None` or not finite).
    pub fn number(value: impl Into<Option<f64>>, decimals: usize) -> Cell {
        Cell::Number { value: value.into(), decimals }
    }

    /// A signed number with `decimals`.
    pub fn signed(value: impl Into<Option<f64>>, decimals: usize) -> Cell {
        Cell::Signed { value: value.into(), decimals }
    }

    /// A spread scaled by `scale` (e.g. rad → °), with `decimals`.
    pub fn spread(value: Option<Spread>, scale: f64, decimals: usize) -> Cell {
        Cell::Spread { value: value.map(|s| Spread { mean: s.mean * scale, sd: s.sd * scale, ..s }), decimals }
    }

    /// An average (mean ± SD, no `+`) scaled by `scale`, with `decimals`.
    pub fn average(value: Option<Spread>, scale: f64, decimals: usize) -> Cell {
        Cell::Average { value: value.map(|s| Spread { mean: s.mean * scale, sd: s.sd * scale, ..s }), decimals }
    }

    /// The number a cell holds, if it holds one.
    pub fn value(&self) -> Option<f64> {
        match self {
            Cell::Number { value, .. } | Cell::Signed { value, .. } | Cell::Skill(value) => *value,
            Cell::Count { value, .. } => Some(*value as f64),
            _ => None,
        }
    }
}

/// The cell as text: `—` for a missing number, a negative skill with its
/// note in parentheses, a skipped method as `skipped: why`.
impl fmt::Display for Cell {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = match self {
            Cell::Empty => String::new(),
            Cell::Text(text) => text.clone(),
            Cell::Number { value, decimals } => number(*value, *decimals),
            Cell::Signed { value: Some(v), decimals } => format!("{v:+.decimals$}"),
            Cell::Spread { value: Some(s), decimals } => format!("{:+.decimals$} ± {:.decimals$}", s.mean, s.sd),
            Cell::Average { value: Some(s), decimals } => format!("{:.decimals$} ± {:.decimals$}", s.mean, s.sd),
            Cell::Signed { value: None, .. } | Cell::Spread { value: None, .. } | Cell::Average { value: None, .. } => "—".to_owned(),
            Cell::Skill(Some(s)) if *s < 0.0 => format!("{s:.2} ({NEGATIVE_SKILL_NOTE})"),
            Cell::Skill(skill) => number(*skill, 2),
            Cell::Count { value, note: Some(note) } => format!("{value} ({note})"),
            Cell::Count { value, note: None } => value.to_string(),
            Cell::Method { symbol, detail, .. } => format!("{symbol}{detail}"),
            Cell::Skipped(why) => format!("skipped: {why}"),
            Cell::Dash(why) => format!("— ({why})"),
        };
        f.pad(&text)
    }
}

/// For programs: numbers as numbers (`null` when missing), a spread as
/// `{mean, sd}`, everything else as its text.
impl Serialize for Cell {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            Cell::Empty => serializer.serialize_none(),
            Cell::Number { value, .. } | Cell::Signed { value, .. } | Cell::Skill(value) => value.serialize(serializer),
            Cell::Count { value, .. } => serializer.serialize_u64(*value as u64),
            Cell::Spread { value: Some(s), .. } | Cell::Average { value: Some(s), .. } => {
                let mut out = serializer.serialize_struct("Spread", 2)?;
                out.serialize_field("mean", &s.mean)?;
                out.serialize_field("sd", &s.sd)?;
                out.end()
            }
            Cell::Spread { value: None, .. } | Cell::Average { value: None, .. } => serializer.serialize_none(),
            other => serializer.serialize_str(&other.to_string()),
        }
    }
}

/// A number with `decimals`, `—` for none or a non-finite one.
pub fn number(value: Option<f64>, decimals: usize) -> String {
    match value {
        Some(v) if v.is_finite() => format!("{v:.decimals$}"),
        _ => "—".to_owned(),
    }
}

/// The value of a rigging change in its own unit: cm for lengths, % for
/// factors, ms for a catch shift.
pub fn change_text(param: Param, value: f64) -> String {
    if param.is_factor() {
        format!("{:+.1} %", (value - 1.0) * 100.0)
    } else if param == Param::CatchShift {
        format!("{value:+.1} ms")
    } else {
        format!("{:+.2} cm", value * 100.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn changes_are_written_in_their_own_units() {
        assert_eq!(change_text(Param::Inboard, 0.01), "+1.00 cm");
        assert_eq!(change_text(Param::Power, 1.05), "+5.0 %");
        assert_eq!(change_text(Param::CatchShift, -30.0), "-30.0 ms");
    }

    #[test]
    fn cells_pad_and_say_what_is_missing() {
        assert_eq!(format!("{:>6}", Cell::Skill(Some(0.4123))), "  0.41");
        assert_eq!(format!("{:>6}", Cell::Skill(None)), "     —");
        assert_eq!(Cell::Skill(Some(-0.5)).to_string(), format!("-0.50 ({NEGATIVE_SKILL_NOTE})"));
        assert_eq!(Cell::number(f64::NAN, 3).to_string(), "—");
        let spread = Spread::of(&[1.0, 3.0]);
        assert_eq!(Cell::spread(spread, 10.0, 1).to_string(), "+20.0 ± 14.1");
        assert_eq!(Cell::average(spread, 10.0, 1).to_string(), "20.0 ± 14.1");
        assert_eq!(Cell::average(Spread::of(&[-2.0, -4.0]), 1.0, 0).to_string(), "-3 ± 1");
        assert_eq!(Column::with_unit("RMSE", "m/s²").to_string(), "RMSE (m/s²)");
    }
}
