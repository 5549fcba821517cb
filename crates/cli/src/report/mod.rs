//! Figures (SVG) and the HTML report.

pub mod command;
pub mod crew;
pub mod figures;
pub mod heat_map;
pub mod page;
pub mod svg;
