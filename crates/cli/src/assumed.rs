//! The "assumed" block of every command's text: each value nobody gave,
//! once, with why (docs/cli.md, "Assumed values").

use rowdyn::Assumed;

/// The block's lines, empty when nothing was assumed: a heading, then one
/// aligned `field = value  why` line per value.
pub fn lines(assumed: &[Assumed]) -> Vec<String> {
    if assumed.is_empty() {
        return Vec::new();
    }
    let mut lines = vec![format!(
        "assumed ({} values not in the files; give them in the manifest, `rowdyn init` writes one for a trace export):",
        assumed.len()
    )];
    // Aligned, but a long list of per-seat values does not push every reason off the screen.
    let width = (assumed.iter().map(|a| a.field.chars().count() + a.value.chars().count()).max().unwrap_or(0) + 3).min(36);
    lines.extend(assumed.iter().map(|a| {
        let pair = format!("{} = {}", a.field, a.value);
        format!("  {pair:<width$}  {}", a.why)
    }));
    lines
}

/// The block on standard output.
pub fn print(assumed: &[Assumed]) {
    for line in lines(assumed) {
        crate::output::say!("{line}");
    }
}
