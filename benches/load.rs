//! Groom loading (`vkhair::hair`): parsing the committed default groom (10k x 16 points, every
//! array) from memory and from disk, and, when ../shared is present, the TressFX ponytail.
//!
//! Run: `cargo bench --bench load`.

use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;
use vkhair::hair::format::HairFile;
use vkhair::hair::import::read_groom;

fn bench_load(c: &mut Criterion) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let default = dir.join("assets/default.hair");
    let bytes = std::fs::read(&default).expect("assets/default.hair");
    let mut g = c.benchmark_group("load");
    g.sample_size(30);
    g.bench_function("parse default.hair (10k x 16, 4.5 MB) from memory", |b| {
        b.iter(|| HairFile::parse(&bytes, &default).unwrap().to_groom())
    });
    g.bench_function("read default.hair from disk", |b| {
        b.iter(|| read_groom(&default).unwrap())
    });
    let tfx = dir.join("../shared/data/tressfx/original/side.tfx");
    if tfx.exists() {
        g.bench_function("read TressFX side.tfx (3066 x 16)", |b| {
            b.iter(|| read_groom(&tfx).unwrap())
        });
    } else {
        eprintln!("skipping the .tfx benchmark: {} not found", tfx.display());
    }
    g.finish();
}

criterion_group!(benches, bench_load);
criterion_main!(benches);
