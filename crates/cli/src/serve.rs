//! `rowdyn serve SESSION.ron`: the live rigging explorer (`rowdyn-explorer`)
//! on a local web page, until Ctrl-C.

use std::net::{IpAddr, SocketAddr};
use std::path::PathBuf;

use anyhow::Context;
use rowdyn::rigging::lineup::{CommonRate, LineupOptions};
use rowdyn_explorer::Explorer;

use crate::output::say;

/// Arguments of `serve`.
#[derive(Debug, clap::Args)]
pub struct ServeArgs {
    /// The session manifest (RON, docs/formats.md).
    session: PathBuf,
    /// TCP port (0 = any free port; the address is printed on stdout).
    #[arg(long, default_value_t = 8015, value_name = "N")]
    port: u16,
    /// Open the page in the desktop's browser.
    #[arg(long)]
    open: bool,
    /// Address to listen on; anything but a loopback address lets other
    /// machines use the explorer (there is no login), with a warning.
    #[arg(long, default_value = "127.0.0.1", value_name = "ADDR")]
    bind: IpAddr,
    /// Seconds a request body may take to arrive (then 408, connection closed).
    #[arg(long, value_name = "S", default_value_t = rowdyn_explorer::ServeOptions::DEFAULT_BODY_TIMEOUT.as_secs_f64(), value_parser = body_timeout)]
    body_timeout_s: f64,
    /// The line-up panel's candidates: sessions (manifests or exports, any
    /// classes; every rower of each) and squad files (`Squad(...)`, as
    /// `lineup --save-squad` writes them), told apart by their start ([`rowdyn::is_squad_file`]).
    #[arg(long, value_name = "FILE_OR_SESSION", num_args = 1..)]
    candidates: Vec<PathBuf>,
    /// The line-up panel's boat, e.g. `4x` (default: the served session's class).
    #[arg(long, value_name = "CLASS", requires = "candidates")]
    lineup_class: Option<String>,
    /// The line-up panel's common rate (str/min; default: the rate of the rower in the stroke seat).
    #[arg(long, value_name = "SPM", requires = "candidates")]
    lineup_rate: Option<f64>,
    /// Rowers whose rate differs from the common one by more than this (str/min) cannot row in the panel's boat.
    #[arg(long, value_name = "SPM", default_value_t = 4.0, requires = "candidates")]
    lineup_max_rate_difference: f64,
}

/// `--body-timeout-s`: a positive number of seconds, at most an hour.
fn body_timeout(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(s) if s.is_finite() && s > 0.0 && s <= 3600.0 => Ok(s),
        Ok(s) => Err(format!("{s} is not a time above 0 s and at most 3600 s")),
        Err(e) => Err(format!("`{text}` is not a number of seconds: {e}")),
    }
}

/// Runs `serve` until interrupted (Ctrl-C).
///
/// # Errors
///
/// The session cannot be loaded, analysed or calibrated, or the address
/// cannot be bound.
pub fn run(args: &ServeArgs) -> anyhow::Result<()> {
    let mut explorer = Explorer::open(&args.session)?;
    if !args.candidates.is_empty() {
        let class = args.lineup_class.clone().unwrap_or_else(|| explorer.info().boat.class.clone());
        let options = LineupOptions {
            rate: args.lineup_rate.map_or(CommonRate::StrokeSeat, CommonRate::Given),
            max_rate_difference_spm: args.lineup_max_rate_difference,
            ..LineupOptions::default()
        };
        let racing = rowdyn::SeatRacing::open(&args.candidates, &class, options)?;
        for u in racing.unavailable_sessions() {
            eprintln!("warning: line-up panel: {} has no candidates: {}", u.name, u.reason);
        }
        eprintln!("line-up panel: {} candidates for a {}", racing.rowers().len(), racing.boat().class.name());
        explorer = explorer.with_seat_racing(racing);
    }
    for note in explorer.notes() {
        eprintln!("{note}");
    }
    let info = explorer.info();
    eprintln!(
        "{}: {} rowers, {:.1} str/min, calibrated ({}) baseline {:.4} m/s",
        info.name,
        info.rowers.len(),
        info.rate_spm,
        info.calibration.objective,
        info.baseline_mean_speed_mps
    );
    if let Some(warning) = bind_warning(args.bind) {
        eprintln!("warning: {warning}");
    }
    let runtime = tokio::runtime::Builder::new_multi_thread().enable_all().build().context("starting the server's runtime")?;
    runtime.block_on(async {
        let address = SocketAddr::new(args.bind, args.port);
        let listener = tokio::net::TcpListener::bind(address).await.with_context(|| format!("cannot listen on {address}"))?;
        let local = listener.local_addr().context("the listening address")?;
        let url = format!("http://{local}/");
        say!("rowdyn serve: listening on {url}");
        eprintln!("open {url} in a browser; Ctrl-C stops the server");
        if args.open {
            open_browser(&url);
        }
        let options = rowdyn_explorer::ServeOptions { body_timeout: std::time::Duration::from_secs_f64(args.body_timeout_s) };
        rowdyn_explorer::serve(listener, explorer, options, stopped()).await.context("serving")
    })
}

/// Resolves on Ctrl-C (SIGINT) or, on Unix, SIGTERM: the server then
/// finishes the requests in flight and exits 0.
async fn stopped() {
    #[cfg(unix)]
    {
        if let Ok(mut term) = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            tokio::select! {
                _ = tokio::signal::ctrl_c() => {}
                _ = term.recv() => {}
            }
            return;
        }
    }
    let _ = tokio::signal::ctrl_c().await;
}

/// The warning `--bind` gives for an address other machines can reach.
pub fn bind_warning(address: IpAddr) -> Option<String> {
    if address.is_loopback() {
        None
    } else {
        Some(format!(
            "listening on {address}, not a loopback address: anyone who can reach this machine can use the explorer (it has no login)"
        ))
    }
}

fn open_browser(url: &str) {
    let opener = if cfg!(target_os = "macos") { "open" } else { "xdg-open" };
    if let Err(e) = std::process::Command::new(opener).arg(url).spawn() {
        eprintln!("warning: --open: cannot start `{opener}` ({e}); open {url} by hand");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_non_loopback_addresses_warn() {
        assert_eq!(bind_warning("127.0.0.1".parse().expect("ip")), None);
        assert_eq!(bind_warning("::1".parse().expect("ip")), None);
        let w = bind_warning("0.0.0.0".parse().expect("ip")).expect("warns");
        assert!(w.contains("0.0.0.0") && w.contains("no login"), "{w}");
        assert!(bind_warning("192.0.2.7".parse().expect("ip")).is_some());
    }
}
