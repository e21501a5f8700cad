//! The per-step hot paths do not allocate once their buffers exist: FASTSIM and FaStrip with a
//! reused `LocalSolution`, Polach, SHE, Hertz, Hertz load sharing and table lookups. Checked
//! with a counting global allocator (the test suite's; it counts per thread).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use railwear::contact::*;
use railwear::profile::standard::{s1002, uic60, RailInclination, DEFAULT_SPACING_M};

struct Counting;

thread_local! {
    // Per thread: the suite runs its tests in parallel threads of one binary, and only the
    // allocations of the thread under test count. A const-initialised `Cell` needs no
    // allocation of its own.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: during a thread's teardown the counter may be gone; nothing to count.
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn hot_paths_do_not_allocate() {
    let p = PatchProblem {
        a: 6e-3,
        b: 4e-3,
        normal_force: 1e4,
        creepage: Creepage {
            longitudinal: 5e-4,
            lateral: -2e-4,
            spin: 0.4,
        },
        friction: 0.3,
        material: Material::default(),
        rolling_speed: 20.0,
    };
    let mut local = LocalSolution::new();
    fastsim(&p, &FastsimOptions::default(), &mut local).unwrap();
    fastrip(&p, &FastripOptions::default(), &mut local).unwrap();
    let w = s1002(DEFAULT_SPACING_M).unwrap();
    let r = uic60(RailInclination::OneIn40, DEFAULT_SPACING_M).unwrap();
    let g = ContactGeometry::symmetric(
        &w,
        &r,
        GeometryParams::default(),
        0.0,
        GeometryOptions::default(),
    )
    .unwrap();
    let table = ContactTable::build(
        &g,
        &ShiftRange {
            from_m: -0.008,
            to_m: 0.008,
            step_m: 1e-4,
        },
    )
    .unwrap();
    let count = allocations_during(|| {
        for k in 0..100 {
            let mut q = p;
            q.creepage.longitudinal += k as f64 * 1e-6;
            fastsim(&q, &FastsimOptions::default(), &mut local).unwrap();
            fastrip(&q, &FastripOptions::default(), &mut local).unwrap();
            polach(&q, &PolachParams::default()).unwrap();
            shen_hedrick_elkins(&q).unwrap();
            let y = -0.007 + 1.4e-4 * k as f64;
            let s = table.sample(y).unwrap();
            table.delta_r(y).unwrap();
            let point = s.side(Side::Left).primary();
            hertz_from_load(point.curvature, &q.material, 1e4).unwrap();
            hertz_load_sharing(s.side(Side::Right), 1e4, &q.material).unwrap();
        }
    });
    assert_eq!(count, 0, "{count} allocations in the hot paths");
}
