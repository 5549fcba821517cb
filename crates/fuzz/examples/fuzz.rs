//! The fuzz harness (see `rowdyn_fuzz`): `--inputs N` (default 10⁵),
//! `--seed S` (default 1), `--threads T` (default 1), `--save DIR` (where
//! failing inputs are written). Prints the counts per target and exits 1 if
//! any input crashed or gave a non-finite number.
//!
//! ```sh
//! cargo run --release -p rowdyn-fuzz --example fuzz -- --inputs 10000000 --threads 2 --save fuzz-failures
//! ```

use std::path::PathBuf;
use std::process::ExitCode;

use rowdyn_fuzz::{Corpus, Fuzzer, Tally};

fn arg(args: &[String], name: &str) -> Option<String> {
    args.iter().position(|a| a == name).and_then(|k| args.get(k + 1).cloned())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let inputs: u64 = arg(&args, "--inputs").and_then(|v| v.parse().ok()).unwrap_or(100_000);
    let seed: u64 = arg(&args, "--seed").and_then(|v| v.parse().ok()).unwrap_or(1);
    let threads: u64 = arg(&args, "--threads").and_then(|v| v.parse().ok()).unwrap_or(1).max(1);
    let save = arg(&args, "--save").map(PathBuf::from);
    // `--rows R`: data rows of the reader seeds (default 100); `--analyze P`:
    // inputs per 1000 that run analyze as a whole (default 150); `--faults P`:
    // inputs per 1000 that run the sensor-fault checks (default 150).
    let rows: usize = arg(&args, "--rows").and_then(|v| v.parse().ok()).unwrap_or(100);
    let analyze: u32 = arg(&args, "--analyze").and_then(|v| v.parse().ok()).unwrap_or(150);
    let faults: u32 = arg(&args, "--faults").and_then(|v| v.parse().ok()).unwrap_or(150);
    let fixtures = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"));
    let corpus = match Corpus::load_with(&fixtures, rows) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("cannot read the fixtures: {e}");
            return ExitCode::from(1);
        }
    };
    // Panics are counted, not printed.
    std::panic::set_hook(Box::new(|_| {}));
    let started = std::time::Instant::now();
    let tally = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|t| {
                let corpus = &corpus;
                scope.spawn(move || {
                    let fuzzer = Fuzzer::new(corpus, seed).with_analyze_share(analyze).with_faults_share(faults);
                    let mut tally = Tally::default();
                    let mut k = t;
                    while k < inputs {
                        let (target, verdict) = fuzzer.run(k);
                        tally.add(k, target, verdict);
                        if t == 0 && k % 100_000 < threads {
                            eprintln!("{k} inputs, {:.0} s", started.elapsed().as_secs_f64());
                        }
                        k += threads;
                    }
                    tally
                })
            })
            .collect();
        let mut all = Tally::default();
        for w in workers {
            if let Ok(t) = w.join() {
                all.merge(t);
            }
        }
        all
    });
    let seconds = started.elapsed().as_secs_f64();
    println!("seed {seed}, {rows} rows per reader seed, {analyze}/1000 analyze, {faults}/1000 faults: {inputs} inputs in {seconds:.0} s ({:.0} inputs/s) on {threads} threads", inputs as f64 / seconds);
    println!("{:<12} {:>10} {:>10} {:>10} {:>10} {:>8}", "target", "inputs", "accepted", "refused", "non-finite", "crashed");
    for (target, c) in &tally.by_target {
        println!("{:<12} {:>10} {:>10} {:>10} {:>10} {:>8}", target.name(), c[0], c[1], c[2], c[3], c[4]);
    }
    let (n, non_finite, crashed) = tally.totals();
    println!("total {n} inputs, {non_finite} non-finite outputs, {crashed} crashes");
    if let Some(dir) = &save {
        let _ = std::fs::create_dir_all(dir);
        let fuzzer = Fuzzer::new(&corpus, seed).with_analyze_share(analyze).with_faults_share(faults);
        for (k, target, verdict) in &tally.failures {
            let (_, bytes, manifest) = fuzzer.input(*k);
            let _ = std::fs::write(dir.join(format!("{}-{k}.bin", target.name())), &bytes);
            if let Some(m) = manifest {
                let _ = std::fs::write(dir.join(format!("{}-{k}.ron", target.name())), m);
            }
            println!("input {k} ({}): {verdict:?}", target.name());
        }
    }
    for (k, target, verdict) in tally.failures.iter().take(10) {
        println!("input {k} ({}): {verdict:?}", target.name());
    }
    if non_finite + crashed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
