mod common;
use rowdyn_calibration::*;
use rowdyn_dynamics::Variant;

#[test]
fn explore2() {
    for name in ["lw2x_32", "w4x_34", "m2-_36"] {
        let (model, truth) = common::model(common::clean(common::spec(name)));
        let map = AffineResiduals::from_model(&model, Variant::Measured, "x").unwrap();
        let n = map.rowers();
        let m = map.samples();
        // eliminate offsets using return equality: o_i = -(c_i + a_gi g_i)/a_oi
        let mut reg = vec![];
        for i in 0..n {
            let ag = map.return_columns[2 * i][i];
            let ao = map.return_columns[2 * i + 1][i];
            let col: Vec<f64> = (0..m).map(|k| map.acc_columns[2 * i][k] - ag / ao * map.acc_columns[2 * i + 1][k]).collect();
            reg.push(col);
        }
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        for i in 0..n {
            for j in 0..i {
                let c = dot(&reg[i], &reg[j]) / (dot(&reg[i], &reg[i]) * dot(&reg[j], &reg[j])).sqrt();
                println!(
                    "{name}: cos(reg{i}, reg{j}) = {c:.6}  norms {:.3} {:.3}",
                    dot(&reg[i], &reg[i]).sqrt() / (m as f64).sqrt(),
                    dot(&reg[j], &reg[j]).sqrt() / (m as f64).sqrt()
                );
            }
        }
        // cross-talk of return: return of i depends on p_j?
        for i in 0..n {
            println!("  ret row {i}: {:?}", (0..2 * n).map(|k| map.return_columns[k][i]).collect::<Vec<_>>());
        }
        let _ = truth;
    }
}
