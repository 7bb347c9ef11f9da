//! Guide strands + automatic growth mesh (`vkhair::hair::prep`) on generated grooms.
//!
//! Run: `cargo bench --bench prep`. The whole of `prep` is timed, quality evaluation
//! (reconstruction errors over every strand, coverage) included. Target: 100k strands × 32
//! points in under 2 s on a 2-core machine.

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion};
use vkhair::geometry::head::HeadShape;
use vkhair::hair::generate::{generate_groom, GroomParams};
use vkhair::hair::prep::{guides_from_growth_mesh, prep, PrepParams};

fn groom(strands: usize, points: usize) -> vkhair::hair::Groom {
    let params = GroomParams {
        strands,
        points_per_strand: points,
        ..Default::default()
    };
    generate_groom(&HeadShape::default(), &params)
}

fn bench_prep(c: &mut Criterion) {
    let params = PrepParams::default();
    let small = groom(10_000, 16);
    let mut g = c.benchmark_group("prep");
    g.sample_size(20);
    g.bench_function("auto 10k x 16, 418 guides", |b| {
        b.iter(|| prep(&small, &params, None).unwrap())
    });
    drop(small);

    // Generating 100k strands takes several seconds; done once, outside the timing.
    let large = groom(100_000, 32);
    g.sample_size(10);
    g.measurement_time(Duration::from_secs(15));
    g.bench_function("auto 100k x 32, 418 guides", |b| {
        b.iter(|| prep(&large, &params, None).unwrap())
    });
    let auto = prep(&large, &params, None).unwrap();
    println!("100k x 32:\n{}", auto.summary);
    let mesh = &auto.growth_mesh;
    g.bench_function("user mesh 100k x 32, 418 vertices", |b| {
        b.iter(|| {
            guides_from_growth_mesh(&large, &mesh.positions, &mesh.triangles, &params, None)
                .unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench_prep);
criterion_main!(benches);
