//! Figures (SVG) and the HTML report.

pub mod command;
pub mod figures;
pub mod page;
pub mod svg;
