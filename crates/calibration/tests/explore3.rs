mod common;
use rowdyn_calibration::*;

#[test]
fn explore3() {
    for name in ["lw2x_32", "w4x_34", "m2-_36"] {
        for fractions in [[0.42, 0.42, 0.42], [0.36, 0.40, 0.44], [0.33, 0.39, 0.45]] {
            for seeds in [[1u64, 2, 3], [4, 5, 6], [7, 8, 9]] {
                let mut models = vec![];
                let mut truth = None;
                let mut singles = vec![];
                for ((rate, seed), df) in [24.0, 28.0, 32.0].iter().zip(seeds).zip(fractions) {
                    let mut s = common::at_rate(common::spec(name), *rate, seed);
                    s.drive_fraction = df;
                    let (m, t) = common::model(s);
                    let c = calibrate(&m, &CalibrationSettings::default()).unwrap();
                    singles.push(common::errors(&c.parameters(), &t));
                    models.push((format!("{rate}"), m));
                    truth = Some(t);
                }
                let refs: Vec<(&str, &rowdyn_dynamics::CrewModel)> = models.iter().map(|(n, m)| (n.as_str(), m)).collect();
                let c = calibrate_joint(&refs, &CalibrationSettings::default()).unwrap();
                let (ge, oe) = common::errors(&c.parameters(), truth.as_ref().unwrap());
                let l = calibrate_joint(&refs, &CalibrationSettings { objective: Objective::LeastSquares, ..Default::default() }).unwrap();
                let (lg, lo) = common::errors(&l.parameters(), truth.as_ref().unwrap());
                println!(
                    "{name} df {fractions:?} seeds {seeds:?}: singles {:?} joint gain {ge:.4} off {oe:.2} | lsq {lg:.4} {lo:.2}",
                    singles.iter().map(|(g, o)| format!("{g:.3}/{o:.1}")).collect::<Vec<_>>()
                );
            }
        }
    }
}
