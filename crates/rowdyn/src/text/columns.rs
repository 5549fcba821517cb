//! Tables for the terminal that keep to a text width: a table with a
//! column per seat (or several) is laid out in blocks of seats, each block
//! repeating the key columns (the stroke, the method), so that an eight
//! reads as two or three short tables instead of one that wraps into
//! noise. Without a width every row is one line.

/// One column: its header and its cells, one per row.
#[derive(Debug, Clone)]
pub struct TextColumn {
    header: String,
    cells: Vec<String>,
    left: bool,
}

impl TextColumn {
    /// A right-aligned column (numbers).
    #[must_use]
    pub fn right(header: impl Into<String>, cells: Vec<String>) -> TextColumn {
        TextColumn { header: header.into(), cells, left: false }
    }

    /// A left-aligned column (names).
    #[must_use]
    pub fn left(header: impl Into<String>, cells: Vec<String>) -> TextColumn {
        TextColumn { header: header.into(), cells, left: true }
    }

    fn width(&self) -> usize {
        self.cells.iter().chain(std::iter::once(&self.header)).map(|c| c.chars().count()).max().unwrap_or(0)
    }

    fn cell(&self, row: Option<usize>, width: usize) -> String {
        let text = row.map_or(self.header.as_str(), |r| self.cells.get(r).map_or("", String::as_str));
        if self.left {
            format!("{text:<width$}")
        } else {
            format!("{text:>width$}")
        }
    }
}

/// A table of key columns (in every block), lead columns (in the first
/// block only) and groups of columns (one per seat) that are never split.
#[derive(Debug, Clone, Default)]
pub struct TextTable {
    key: Vec<TextColumn>,
    lead: Vec<TextColumn>,
    tail: Vec<TextColumn>,
    /// `(label, columns)`: the label names the group in a block's title.
    groups: Vec<(String, Vec<TextColumn>)>,
    /// What the groups are, for a block's title: `seats`.
    noun: String,
}

impl TextTable {
    /// An empty table whose groups are `noun` (`seats`).
    #[must_use]
    pub fn new(noun: &str) -> TextTable {
        TextTable { noun: noun.to_owned(), ..TextTable::default() }
    }

    /// Adds a column repeated in every block.
    #[must_use]
    pub fn key(mut self, column: TextColumn) -> TextTable {
        self.key.push(column);
        self
    }

    /// Adds a column of the first block only.
    #[must_use]
    pub fn lead(mut self, column: TextColumn) -> TextTable {
        self.lead.push(column);
        self
    }

    /// Adds a column after the groups (in the last block, or a block of
    /// its own with the key when it does not fit there).
    #[must_use]
    pub fn tail(mut self, column: TextColumn) -> TextTable {
        self.tail.push(column);
        self
    }

    /// Adds a group of columns kept together (one seat's).
    #[must_use]
    pub fn group(mut self, label: impl Into<String>, columns: Vec<TextColumn>) -> TextTable {
        self.groups.push((label.into(), columns));
        self
    }

    fn rows(&self) -> usize {
        self.key
            .iter()
            .chain(&self.lead)
            .chain(&self.tail)
            .chain(self.groups.iter().flat_map(|(_, c)| c))
            .map(|c| c.cells.len())
            .max()
            .unwrap_or(0)
    }

    /// The lines of the table, two spaces in, in blocks that fit `width`
    /// (`None`: one block). A group wider than the width alone still gets
    /// a block of its own.
    #[must_use]
    pub fn lines(&self, width: Option<usize>) -> Vec<String> {
        let span = |columns: &[&TextColumn]| columns.iter().map(|c| c.width() + 2).sum::<usize>();
        let keys: Vec<&TextColumn> = self.key.iter().collect();
        let mut blocks: Vec<(Vec<&TextColumn>, Vec<&str>)> = vec![(keys.iter().copied().chain(&self.lead).collect(), Vec::new())];
        for (label, columns) in &self.groups {
            let Some((current, labels)) = blocks.last_mut() else { break };
            let extra: Vec<&TextColumn> = columns.iter().collect();
            let fits = width.is_none_or(|w| span(current) + span(&extra) <= w);
            if fits || labels.is_empty() && current.len() == keys.len() {
                current.extend(extra);
                labels.push(label);
            } else {
                blocks.push((keys.iter().copied().chain(extra).collect(), vec![label]));
            }
        }
        if !self.tail.is_empty() {
            let tail: Vec<&TextColumn> = self.tail.iter().collect();
            match blocks.last_mut() {
                Some((current, _)) if width.is_none_or(|w| span(current) + span(&tail) <= w) => current.extend(tail),
                _ => blocks.push((keys.iter().copied().chain(tail).collect(), Vec::new())),
            }
        }
        let several = blocks.len() > 1;
        let mut lines = Vec::new();
        for (columns, labels) in &blocks {
            if several {
                match (labels.first(), labels.last()) {
                    (Some(a), Some(b)) if a != b => lines.push(format!("  {} {a}–{b}:", self.noun)),
                    (Some(a), _) => lines.push(format!("  {} {a}:", self.noun.strip_suffix('s').unwrap_or(&self.noun))),
                    _ => {}
                }
            }
            let widths: Vec<usize> = columns.iter().map(|c| c.width()).collect();
            for row in std::iter::once(None).chain((0..self.rows()).map(Some)) {
                let cells: Vec<String> = columns.iter().zip(&widths).map(|(c, w)| c.cell(row, *w)).collect();
                lines.push(format!("  {}", cells.join("  ")).trim_end().to_owned());
            }
        }
        lines
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eight() -> TextTable {
        let rows = 3;
        let mut table = TextTable::new("seats")
            .key(TextColumn::right("stroke", (1..=rows).map(|k| k.to_string()).collect()))
            .lead(TextColumn::right("speed (m/s)", vec!["4.512".to_owned(); rows]));
        for seat in 1..=8 {
            let cells = vec!["1234".to_owned(); rows];
            table = table.group(
                seat.to_string(),
                vec![TextColumn::right(format!("W{seat} (J)"), cells.clone()), TextColumn::right(format!("F{seat} (N)"), cells.clone())],
            );
        }
        table
    }

    #[test]
    fn an_eight_is_split_into_seat_blocks_that_fit_and_wide_is_one_block() {
        let lines = eight().lines(Some(60));
        assert!(lines.iter().all(|l| l.chars().count() <= 60), "{lines:#?}");
        assert!(lines[0] == "  seats 1–2:" && lines.iter().any(|l| l.starts_with("  seats 6–8:")), "{lines:#?}");
        // Every block repeats the key; the lead column is in the first only.
        assert_eq!(
            lines.iter().filter(|l| l.trim_start().starts_with("stroke")).count(),
            lines.iter().filter(|l| l.ends_with(':')).count()
        );
        assert_eq!(lines.iter().filter(|l| l.contains("speed")).count(), 1);
        let wide = eight().lines(None);
        assert_eq!(wide.len(), 4, "{wide:#?}");
        assert!(wide[0].contains("W1 (J)") && wide[0].contains("F8 (N)"));
    }

    #[test]
    fn a_table_that_fits_has_no_block_titles() {
        let table = TextTable::new("seats")
            .key(TextColumn::left("method", vec!["handle".into()]))
            .group("1", vec![TextColumn::right("x", vec!["1".into()])]);
        assert_eq!(table.lines(Some(100)), ["  method  x", "  handle  1"]);
    }
}
