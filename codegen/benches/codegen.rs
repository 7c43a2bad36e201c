//! Wall time of derive + optimise + emit for models/paper.toml, in one process and one thread
//! (Symbolica without a licence key allows one thread per user). Run:
//! `cargo bench -p biped-codegen --bench codegen`.

use std::hint::black_box;

use biped_codegen::{Model, generate, optimize::Settings};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    biped_codegen::hide_banner();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/paper.toml");
    let model = Model::from_path(&path).expect("the paper model");
    let mut g = c.benchmark_group("codegen");
    g.sample_size(10);
    g.bench_function("derive + optimise + emit, models/paper.toml", |b| {
        b.iter(|| generate(black_box(&model), &Settings::default()).expect("generates"))
    });
    g.bench_function("derive only", |b| {
        b.iter(|| biped_codegen::ir::derive(black_box(&model)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
