//! Printing the `blade` section of `rowdyn analyze` (docs/model.md §8); the
//! section itself is the facade's ([`rowdyn::blade_section`]), shared with
//! the Python package.

pub use rowdyn::{blade_section, BladeSection};

use crate::output::{cell, say};

/// The section as a table.
pub fn print_blade_section(b: &BladeSection) {
    say!();
    say!(
        "blade ({}, fitted on drive samples above {:.0} % of the peak blade force; rower motion: {})",
        b.law.name(),
        100.0 * b.threshold_share,
        b.rower_motion
    );
    if let Some(reason) = &b.skipped {
        say!("  skipped: {reason}");
        return;
    }
    say!("  seat  C2 (N·s²/m²)  pointwise   ± s.e.     R²  samples  mean slip (m/s)  efficiency");
    for r in &b.rowers {
        say!(
            "  {:>4}  {:>13}  {:>9}  {:>7}  {:>5}  {:>7}  {:>15}  {:>10}",
            r.seat.to_string(),
            cell(r.c2_n_s2_per_m2, 1),
            cell(r.c2_pointwise_n_s2_per_m2, 1),
            cell(r.c2_std_error_n_s2_per_m2, 2),
            cell(r.r_squared, 3),
            r.samples.map_or("—".to_owned(), |n| n.to_string()),
            cell(r.mean_slip_mps, 3),
            cell(r.blade_efficiency, 3)
        );
    }
    match (b.speed_factor, &b.speed_factor_skipped) {
        (Some(f), _) => say!(
            "  speed-matching factor {f:.4} ({} strokes simulated): C2 = pointwise × factor reproduces the measured mean speed",
            b.speed_factor_iterations.unwrap_or(0)
        ),
        (None, Some(reason)) => say!("  speed-matching factor skipped: {reason}"),
        _ => {}
    }
    for w in &b.warnings {
        say!("  warning: {w}");
    }
    let closure_share = match (b.closure_j, b.w_handle_j) {
        (Some(c), Some(h)) if h != 0.0 => format!(" ({:+.1} %)", 100.0 * c / h),
        _ => String::new(),
    };
    say!(
        "  energy per stroke (J): W_handle {} W_slip {} W_prop {} W_drag {} W_crew {}",
        cell(b.w_handle_j, 1),
        cell(b.w_slip_j, 1),
        cell(b.w_prop_j, 1),
        cell(b.w_drag_j, 1),
        cell(b.w_crew_j, 1)
    );
    say!("  closure W_handle − W_slip − W_drag − W_crew: {} J{closure_share}", cell(b.closure_j, 1));
}
