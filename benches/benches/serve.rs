//! `rowdyn serve`: one `POST /api/evaluate` of the double without the HTTP
//! layer (parse the body, evaluate through the rigging library, encode the
//! answer with every curve the page draws), and the evaluation alone.

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use rowdyn_explorer::api::parse_request;
use rowdyn_explorer::Explorer;

fn bench_serve(c: &mut Criterion) {
    let session = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fixtures/sessions/lw2x_32/lw2x_32.ron");
    let explorer = Explorer::open(&session).expect("explorer");
    let body = br#"{"changes": [{"seat": 1, "inboard_m": 0.02}, {"seat": 2, "foot_stretcher_m": -0.01}]}"#;
    let request = parse_request(body).expect("request");
    c.bench_function("serve_evaluate_double", |b| b.iter(|| explorer.evaluate(&request).expect("answer")));
    c.bench_function("serve_request_double_parse_evaluate_encode", |b| {
        b.iter(|| {
            let request = parse_request(body).expect("request");
            let answer = explorer.evaluate(&request).expect("answer");
            rowdyn_explorer::api::encode(&answer)
        })
    });
}

criterion_group!(benches, bench_serve);
criterion_main!(benches);
