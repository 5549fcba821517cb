//! Writing JSON results to a file or stdout.

/// `println!` that ignores a closed standard output (`rowdyn … | head`)
/// instead of panicking on the broken pipe.
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}
pub(crate) use say;

use std::path::Path;

use anyhow::Context;
use serde::Serialize;

/// Writes `value` as pretty JSON to `target` (`-` = stdout).
pub fn write_json<T: Serialize>(value: &T, target: &Path) -> anyhow::Result<()> {
    let text = serde_json::to_string_pretty(value).context("cannot encode the result as JSON")?;
    if target.as_os_str() == "-" {
        say!("{text}");
    } else {
        std::fs::write(target, text + "\n").with_context(|| format!("{}: cannot write", target.display()))?;
    }
    Ok(())
}

/// Formats an optional number for a table.
pub fn cell(value: Option<f64>, decimals: usize) -> String {
    match value {
        Some(v) => format!("{v:.decimals$}"),
        None => "—".to_owned(),
    }
}
