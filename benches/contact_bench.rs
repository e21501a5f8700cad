//! Contact benchmarks (issue 3 targets): table lookup ≤ 100 ns, Hertz solve ≤ 1 µs, Polach
//! ≤ 200 ns, FASTSIM 20 × 20 ≤ 5 µs (≤ 2 µs since issue 18), building a ±12 mm table at
//! 0.1 mm ≤ 50 ms; and FaStrip, one geometry solve, and Hertz load sharing for reference.

use criterion::{criterion_group, criterion_main, Criterion};
use railwear::contact::polach::polach_unchecked;
use railwear::contact::*;
use railwear::profile::standard::{s1002, uic60, RailInclination, DEFAULT_SPACING_M};
use std::hint::black_box;

fn manchester() -> ContactGeometry {
    let w = s1002(DEFAULT_SPACING_M).unwrap();
    let r = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    ContactGeometry::symmetric(
        &w,
        &r,
        GeometryParams::default(),
        0.0,
        GeometryOptions::default(),
    )
    .unwrap()
}

fn problem() -> PatchProblem {
    PatchProblem {
        a: 6e-3,
        b: 4e-3,
        normal_force: 10_000.0,
        creepage: Creepage {
            longitudinal: 5e-4,
            lateral: -2e-4,
            spin: 0.4,
        },
        friction: 0.3,
        material: Material::default(),
        rolling_speed: 1.0,
    }
}

fn table(c: &mut Criterion) {
    let g = manchester();
    let mut group = c.benchmark_group("contact table");
    group.sample_size(10);
    group.bench_function("build ±12 mm at 0.1 mm (241 shifts)", |b| {
        b.iter(|| ContactTable::build(black_box(&g), &ShiftRange::default()).unwrap())
    });
    group.finish();
    let t = ContactTable::build(&g, &ShiftRange::default()).unwrap();
    let mut y = 0.0;
    c.bench_function("table lookup: full sample (both wheels, all points)", |b| {
        b.iter(|| {
            y = if y > 0.0115 { -0.0115 } else { y + 0.000_137 };
            t.sample(black_box(y)).unwrap()
        })
    });
    c.bench_function("table lookup: delta_r", |b| {
        b.iter(|| {
            y = if y > 0.0115 { -0.0115 } else { y + 0.000_137 };
            t.delta_r(black_box(y)).unwrap()
        })
    });
    c.bench_function("geometry solve at one shift (roll search + points)", |b| {
        b.iter(|| g.solve(black_box(3.3e-3), 1.9e-4).unwrap())
    });
    let contact = g.solve(5e-3, 0.0).unwrap();
    c.bench_function("Hertz load sharing, 2 points", |b| {
        b.iter(|| {
            hertz_load_sharing(
                black_box(contact.side(Side::Left)),
                10_000.0,
                &Material::default(),
            )
            .unwrap()
        })
    });
}

fn normal(c: &mut Criterion) {
    let m = Material::default();
    let curvature = RelativeCurvature {
        rolling: 2.17,
        lateral: 4.4,
    };
    c.bench_function("Hertz solve (curvatures → a, b, p0, δ)", |b| {
        b.iter(|| hertz_from_load(black_box(curvature), &m, black_box(10_000.0)).unwrap())
    });
}

fn tangential(c: &mut Criterion) {
    let p = problem();
    let params = PolachParams::default();
    c.bench_function("Polach (validated)", |b| {
        b.iter(|| polach(black_box(&p), &params).unwrap())
    });
    c.bench_function("Polach (unchecked hot path)", |b| {
        b.iter(|| polach_unchecked(black_box(&p), &params))
    });
    let mut local = LocalSolution::new();
    let grid = FastsimOptions::default();
    c.bench_function("FASTSIM 20x20 (with per-element output)", |b| {
        b.iter(|| fastsim(black_box(&p), &grid, &mut local).unwrap())
    });
    let grid = FastripOptions::default();
    c.bench_function("FaStrip 20x20 (with per-element output)", |b| {
        b.iter(|| fastrip(black_box(&p), &grid, &mut local).unwrap())
    });
}

criterion_group!(benches, normal, tangential, table);
criterion_main!(benches);
