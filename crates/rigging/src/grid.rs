//! A grid of rigging configurations: its axes, their product (last axis
//! fastest), and how a sweep indexes it rower by rower.

use rowdyn_dynamics::Seat;
use serde::Serialize;

use crate::change::{CrewChange, RiggingChange};
use crate::error::{AxisName, GridError};
use crate::param::Param;
use crate::rowers::RowerGroup;

/// One grid axis: a rower's parameter, or a group's moved together, and
/// its values (changes, m).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axis {
    /// The rower's seat; for a group, its bow-most seat.
    pub seat: Seat,
    /// The parameter.
    pub param: Param,
    /// The values, in order.
    pub values: Vec<f64>,
    /// The group the axis moves together (`None`: the rower in `seat` alone).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub group: Option<AxisGroup>,
}

/// A group an axis moves together, and its seats in the crew.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct AxisGroup {
    /// Which group (`All`, `Port`, `Starboard`).
    pub group: RowerGroup,
    /// Its seats, bow first (never empty).
    pub seats: Vec<Seat>,
}

impl Axis {
    /// The axis of one rower's parameter.
    pub fn new(seat: Seat, param: Param, values: Vec<f64>) -> Axis {
        Axis { seat, param, values, group: None }
    }

    /// The axis moving `group`'s `seats` (bow first) together, `None` when
    /// the group has no seat in the crew.
    pub fn of_group(group: RowerGroup, seats: Vec<Seat>, param: Param, values: Vec<f64>) -> Option<Axis> {
        let seat = *seats.first()?;
        Some(Axis { seat, param, values, group: Some(AxisGroup { group, seats }) })
    }

    /// The seats the axis moves, bow first.
    pub fn seats(&self) -> &[Seat] {
        self.group.as_ref().map_or(std::slice::from_ref(&self.seat), |g| &g.seats)
    }

    /// The axis' name, also its CSV column `r{seat}_{param}` (`all_{param}`
    /// for a group).
    pub fn name(&self) -> AxisName {
        AxisName { seat: self.seat, param: self.param, group: self.group.as_ref().map(|g| g.group) }
    }

    /// The CSV column name `r{seat}_{param}` (`all_{param}`, `port_{param}`, `starboard_{param}`).
    pub fn column(&self) -> String {
        self.name().to_string()
    }

    /// Sets its parameter to `value` in `change` for every seat it moves.
    pub fn set(&self, change: &mut CrewChange, value: f64) {
        for seat in self.seats() {
            change.set(*seat, self.param, value);
        }
    }

    /// The smallest and the largest of its values: the range a search keeps to.
    pub fn range(&self) -> (f64, f64) {
        (self.values.iter().copied().fold(f64::INFINITY, f64::min), self.values.iter().copied().fold(f64::NEG_INFINITY, f64::max))
    }
}

/// A checked grid: the product of its axes, last axis fastest.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Grid {
    /// The axes, in file order.
    pub axes: Vec<Axis>,
}

impl Grid {
    /// Checks `axes` against the crew's `seats`: every rower exists, no
    /// rower's parameter twice, at most `max_configurations` configurations.
    ///
    /// # Errors
    /// A [`GridError`] naming the axis, or the grid's size and the cap.
    pub fn new(axes: Vec<Axis>, seats: &[Seat], max_configurations: u64) -> Result<Grid, GridError> {
        let mut total: u64 = 1;
        if axes.is_empty() {
            return Err(GridError::NoAxes);
        }
        for (k, a) in axes.iter().enumerate() {
            if let Some(seat) = a.seats().iter().find(|s| !seats.contains(s)) {
                return Err(GridError::UnknownSeat { axis: AxisName { seat: *seat, ..a.name() }, rowers: seats.len() });
            }
            // A rower's parameter on one axis only, also through a group.
            if axes[..k].iter().any(|b| b.param == a.param && b.seats().iter().any(|s| a.seats().contains(s))) {
                return Err(GridError::Duplicate { axis: a.name() });
            }
            if a.values.is_empty() {
                return Err(GridError::Empty { axis: a.name() });
            }
            total = total.saturating_mul(a.values.len() as u64);
        }
        if total > max_configurations {
            return Err(GridError::TooLarge { configurations: total, cap: max_configurations });
        }
        Ok(Grid { axes })
    }

    /// Every axis names a seat of the crew with `seats`.
    ///
    /// # Errors
    /// [`GridError::UnknownSeat`] for the first axis that does not.
    pub fn check_seats(&self, seats: &[Seat]) -> Result<(), GridError> {
        for a in &self.axes {
            if let Some(seat) = a.seats().iter().find(|s| !seats.contains(s)) {
                return Err(GridError::UnknownSeat { axis: AxisName { seat: *seat, ..a.name() }, rowers: seats.len() });
            }
        }
        Ok(())
    }

    /// Every axis' range ([`Axis::range`]), in axis order.
    pub fn ranges(&self) -> Vec<(f64, f64)> {
        self.axes.iter().map(Axis::range).collect()
    }

    /// Number of configurations.
    pub fn configurations(&self) -> u64 {
        self.axes.iter().map(|a| a.values.len() as u64).product()
    }

    /// The crew's change at axis `values` (one per axis, in axis order).
    pub fn change(&self, values: &[f64]) -> CrewChange {
        let mut change = CrewChange::none();
        for (a, v) in self.axes.iter().zip(values) {
            a.set(&mut change, *v);
        }
        change
    }

    /// The axes on which the configuration at `values` sits at an end of
    /// the axis' range (the optimum may lie beyond the grid there). Axes of
    /// one value have no end.
    pub fn ends_on_bounds(&self, values: &[f64]) -> Vec<(AxisName, AxisEnd)> {
        self.axes
            .iter()
            .zip(values)
            .filter(|(axis, _)| axis.values.len() > 1)
            .filter_map(|(axis, v)| {
                let (lo, hi) = axis.range();
                let close = |b: f64| (v - b).abs() <= 1e-12 * (1.0 + b.abs());
                if close(hi) {
                    Some((axis.name(), AxisEnd::Upper))
                } else if close(lo) {
                    Some((axis.name(), AxisEnd::Lower))
                } else {
                    None
                }
            })
            .collect()
    }

    /// The 2-D slice of the grid through axes `x` and `y` (indices): every
    /// other axis at its value closest to no change.
    ///
    /// # Errors
    /// [`GridError::NoAxes`] when `x` or `y` is not an axis index, or both are the same.
    pub fn slice(&self, x: usize, y: usize) -> Result<GridSlice<'_>, GridError> {
        if x == y || x >= self.axes.len() || y >= self.axes.len() {
            return Err(GridError::NoAxes);
        }
        let mut rest = CrewChange::none();
        for (_, a) in self.axes.iter().enumerate().filter(|(k, _)| *k != x && *k != y) {
            // Closest to no change: 0 m for a length, 1 for a factor.
            let none = a.param.unchanged();
            let nearest =
                a.values.iter().copied().fold(f64::INFINITY, |best, v| if (v - none).abs() < (best - none).abs() { v } else { best });
            a.set(&mut rest, nearest);
        }
        Ok(GridSlice { x: &self.axes[x], y: &self.axes[y], rest, others: self.axes.len() - 2 })
    }

    /// The axis values of configuration `index`.
    pub fn values(&self, index: u64) -> Vec<f64> {
        let mut rest = index;
        let mut out = vec![0.0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            let n = a.values.len() as u64;
            out[k] = a.values[(rest % n) as usize];
            rest /= n;
        }
        out
    }
}

/// Which end of an axis' range a value sits on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum AxisEnd {
    /// The smallest value.
    Lower,
    /// The largest value.
    Upper,
}

/// Two axes of a grid with every other axis held at its value closest to no
/// change ([`Grid::slice`]): what a heat map shows.
#[derive(Debug, Clone)]
pub struct GridSlice<'a> {
    /// The horizontal axis.
    pub x: &'a Axis,
    /// The vertical axis.
    pub y: &'a Axis,
    rest: CrewChange,
    /// How many other axes are held fixed.
    pub others: usize,
}

impl GridSlice<'_> {
    /// The crew's change at `x = x_value`, `y = y_value`.
    pub fn change(&self, x_value: f64, y_value: f64) -> CrewChange {
        let mut change = self.rest.clone();
        self.x.set(&mut change, x_value);
        self.y.set(&mut change, y_value);
        change
    }
}

/// One item per rower of a configuration, on the stack up to an eight and
/// its cox: a sweep makes several per row, millions of rows.
pub(crate) type PerRower<T> = smallvec::SmallVec<[T; 9]>;

/// One axis as a sweep indexes it.
#[derive(Debug, Clone)]
pub(crate) struct AxisIndex {
    /// Its stride in the full grid.
    pub(crate) stride: u64,
    /// Its number of values.
    pub(crate) size: u64,
    /// Every rower it moves: `(her index, 0 = bow; its stride in her own
    /// sub-grid)`. One for a rower's axis; a group's axis is a digit of each
    /// of its rowers' sub-grids, the same value for all.
    pub(crate) rowers: PerRower<(usize, usize)>,
}

/// A grid indexed for a crew: every configuration is a number, and so is
/// every combination of one rower's own axes (her sub-grid), so that a
/// sweep evaluates each rower's combinations once and a configuration
/// combines one of each rower's.
#[derive(Debug, Clone)]
pub(crate) struct GridIndex<'a> {
    pub(crate) grid: &'a Grid,
    /// Per grid axis, in axis order.
    pub(crate) axes: Vec<AxisIndex>,
    /// Per rower, the size of her sub-grid.
    pub(crate) combinations: Vec<usize>,
    /// Per rower: `(her sub-grid stride, axis)` of her own axes.
    own: Vec<Vec<(usize, &'a Axis)>>,
}

impl<'a> GridIndex<'a> {
    /// `grid` over a crew with `seats` (bow first).
    ///
    /// # Errors
    /// [`GridError::UnknownSeat`] for an axis of a seat the crew lacks.
    pub(crate) fn new(grid: &'a Grid, seats: &[Seat]) -> Result<GridIndex<'a>, GridError> {
        grid.check_seats(seats)?;
        // Strides: last axis fastest, in the full grid and in each rower's sub-grid.
        let mut axes = Vec::with_capacity(grid.axes.len());
        let mut stride = 1u64;
        let mut rower_stride = vec![1usize; seats.len()];
        for a in grid.axes.iter().rev() {
            let mut rowers = PerRower::new();
            for seat in a.seats() {
                let rower = seats.iter().position(|s| s == seat).unwrap_or(0);
                rowers.push((rower, rower_stride[rower]));
                rower_stride[rower] *= a.values.len();
            }
            axes.push(AxisIndex { stride, size: a.values.len() as u64, rowers });
            stride *= a.values.len() as u64;
        }
        axes.reverse();
        let own = (0..seats.len())
            .map(|i| {
                axes.iter()
                    .zip(&grid.axes)
                    .filter_map(|(x, a)| x.rowers.iter().find(|(r, _)| *r == i).map(|(_, rower_stride)| (*rower_stride, a)))
                    .collect()
            })
            .collect();
        Ok(GridIndex { grid, axes, combinations: rower_stride, own })
    }

    /// Number of configurations.
    pub(crate) fn configurations(&self) -> u64 {
        self.axes.first().map_or(1, |a| a.stride * a.size)
    }

    /// Number of rowers.
    pub(crate) fn rowers(&self) -> usize {
        self.combinations.len()
    }

    /// The digit (value index) of configuration `index` on every axis, in axis order.
    /// Axis `axis`'s value index in configuration `index`.
    pub(crate) fn digit(&self, index: u64, axis: usize) -> usize {
        let a = &self.axes[axis];
        ((index / a.stride) % a.size) as usize
    }

    pub(crate) fn digits(&self, index: u64) -> impl Iterator<Item = usize> + '_ {
        self.axes.iter().map(move |a| ((index / a.stride) % a.size) as usize)
    }

    /// Every rower's sub-grid combination in configuration `index`, bow first.
    pub(crate) fn combination(&self, index: u64) -> PerRower<usize> {
        let mut combo: PerRower<usize> = smallvec::smallvec![0usize; self.rowers()];
        for a in &self.axes {
            let digit = ((index / a.stride) % a.size) as usize;
            for (rower, rower_stride) in &a.rowers {
                combo[*rower] += digit * rower_stride;
            }
        }
        combo
    }

    /// Rower `i`'s change in her sub-grid combination `c`.
    pub(crate) fn rower_change(&self, i: usize, c: usize) -> RiggingChange {
        let mut change = RiggingChange::NONE;
        for (rower_stride, a) in &self.own[i] {
            change.set(a.param, a.values[(c / rower_stride) % a.values.len()]);
        }
        change
    }

    /// Where a warm start for configuration `index` comes from, among the
    /// configurations `find` knows: its neighbour one step back along the
    /// innermost axis on which it has one (the last axis, or at the start of
    /// the last axis the one before…), shifted by what is known of the
    /// step to `index`. When the one two steps back along that axis is known
    /// too, the shift extrapolates linearly from the two to `index`'s
    /// value; else, when another axis has the configurations one step back
    /// from `index` and from the neighbour (a parallelogram's corners), the
    /// shift is that step's own change one line over, `x(p) ≈ x(p − a) +
    /// x(p − b) − x(p − a − b)` (an error of the mixed second derivative
    /// instead of the first). `None` when no neighbour is known.
    pub(crate) fn warm_start<'s, T>(&self, index: u64, find: impl Fn(u64) -> Option<&'s T>) -> Option<WarmStart<'s, T>> {
        for (a, axis) in self.axes.iter().zip(&self.grid.axes).rev() {
            let digit = (index / a.stride) % a.size;
            if digit == 0 {
                continue;
            }
            let Some(near) = find(index - a.stride) else { continue };
            if digit >= 2 {
                if let Some(far) = find(index - 2 * a.stride) {
                    let (p, p1, p2) = (axis.values[digit as usize], axis.values[digit as usize - 1], axis.values[digit as usize - 2]);
                    if (p1 - p2).abs() > 0.0 {
                        return Some(WarmStart { near, shift: Some((far, near, (p - p1) / (p1 - p2))) });
                    }
                }
            }
            // The innermost other axis with both corners known.
            let corners = self
                .axes
                .iter()
                .rev()
                .filter(|b| b.stride != a.stride && (index / b.stride) % b.size >= 1)
                .find_map(|b| Some((find(index - a.stride - b.stride)?, find(index - b.stride)?)));
            return Some(WarmStart { near, shift: corners.map(|(corner, side)| (corner, side, 1.0)) });
        }
        None
    }
}

/// A warm start's source ([`GridIndex::warm_start`]): a solved neighbour,
/// and the shift to add to its unknowns, `factor·(to − from)` for
/// `Some((from, to, factor))`.
#[derive(Debug)]
pub(crate) struct WarmStart<'s, T> {
    pub(crate) near: &'s T,
    pub(crate) shift: Option<(&'s T, &'s T, f64)>,
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 3 × 3 grid of two rowers' inboards, indexed; configuration `k` is `k`.
    fn three_by_three() -> (Grid, Vec<Seat>) {
        let seats: Vec<Seat> = [1, 2].iter().map(|&n| Seat::new(n).expect("a seat")).collect();
        let axes = seats.iter().map(|&s| Axis::new(s, Param::Inboard, vec![-0.01, 0.0, 0.02])).collect();
        (Grid::new(axes, &seats, 100).expect("grid"), seats)
    }

    #[test]
    fn a_warm_start_extrapolates_along_its_axis_else_takes_a_parallelogram() {
        let (grid, seats) = three_by_three();
        let index = GridIndex::new(&grid, &seats).expect("index");
        let all: Vec<u64> = (0..9).collect();
        let all = &all;
        let known_below = |limit: u64| move |k: u64| all.get(k as usize).filter(|_| k < limit);
        let view = |w: Option<WarmStart<'_, u64>>| w.map(|w| (*w.near, w.shift.map(|(f, t, x)| (*f, *t, x))));
        // (1, 2): along the last axis from (1, 1) and (1, 0), a factor 2 on.
        assert_eq!(view(index.warm_start(5, known_below(5))), Some((4, Some((3, 4, 2.0)))));
        // (1, 1): (1, 0) plus the step (0, 0) → (0, 1) one line over.
        assert_eq!(view(index.warm_start(4, known_below(4))), Some((3, Some((0, 1, 1.0)))));
        // Without that line: the neighbour alone.
        let only_three = |k: u64| all.get(k as usize).filter(|_| k == 3);
        assert_eq!(view(index.warm_start(4, only_three)), Some((3, None)));
        // (1, 0): from (0, 0) along the first axis; no other axis has a step back.
        assert_eq!(view(index.warm_start(3, known_below(3))), Some((0, None)));
        // (2, 1): (2, 0) plus the step (1, 0) → (1, 1).
        assert_eq!(view(index.warm_start(7, known_below(7))), Some((6, Some((3, 4, 1.0)))));
        assert_eq!(view(index.warm_start(0, known_below(9))), None);
    }
}
