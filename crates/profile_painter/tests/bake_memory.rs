//! The shape bake's peak memory per texel on each stress profile: a counting allocator measures
//! the bytes held at once during a bake (its output map included) beyond those held before.
//!
//! The goal is 64 bytes per texel at any content, and every profile is held to it, most to a
//! bound below it. Where sites
//! are dense the bake holds 24 bytes per edge site, the near-edge stamps (4 bytes a texel near
//! the edge) and the output map and, for the sites whose feet the far field needs, the
//! Delaunay triangulation and the Voronoi walk's tables (a few hundred bytes per site, given
//! back part by part as each is done with: `docs/performance.md`).
//!
//! One test function only: the count is global, and tests in parallel would share it.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use profile_painter::bake::{ShapeBakeOptions, ShapeBaker, ShapeMap, ShapeMapRgba8};
use profile_painter::stress::StressProfile;

struct Counting;

static HELD: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(bytes: usize) {
    let held = HELD.fetch_add(bytes, Ordering::Relaxed) + bytes;
    PEAK.fetch_max(held, Ordering::Relaxed);
}

// SAFETY: every call is passed on to the system allocator unchanged; only sizes are counted.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        grew(layout.size());
        // SAFETY: the caller's layout, as `GlobalAlloc::alloc` requires.
        unsafe { System.alloc(layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        grew(layout.size());
        // SAFETY: as above.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        HELD.fetch_sub(layout.size(), Ordering::Relaxed);
        // SAFETY: `ptr` was allocated by `System` with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // Both blocks may be held at once while the contents move.
        grew(new_size);
        // SAFETY: as `GlobalAlloc::realloc` requires.
        let moved = unsafe { System.realloc(ptr, layout, new_size) };
        HELD.fetch_sub(layout.size(), Ordering::Relaxed);
        moved
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The most bytes per texel held at once while `bake` runs, beyond those held before it.
fn peak_bytes_per_texel(texels: usize, bake: impl FnOnce()) -> f64 {
    let before = HELD.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    bake();
    (PEAK.load(Ordering::Relaxed) - before) as f64 / texels as f64
}

/// The goal, bytes per texel.
const GOAL_BYTES_PER_TEXEL: f64 = 64.0;

/// Each profile's bound: about 1.3 × its figure measured at 512² (float bake / RGBA8 bake,
/// bytes per texel: vase 21.2 / 7.6, noise 42.9 / 41.5, blocks 35.9 / 25.8, text 54.5 / 54.5,
/// photo 38.1 / 26.1), so that a change holding more memory fails, and never above the goal.
const BOUNDS: [(StressProfile, f64); 5] = [
    (StressProfile::Vase, 28.0),
    (StressProfile::Noise, 56.0),
    (StressProfile::Blocks, 47.0),
    (StressProfile::Text, GOAL_BYTES_PER_TEXEL),
    (StressProfile::Photo, 50.0),
];

#[test]
fn the_bakes_peak_memory_stays_within_64_bytes_per_texel() {
    // Rayon's threads and their stacks are made once, before anything is counted.
    rayon::broadcast(|_| ());
    for (kind, bound) in BOUNDS {
        let profile = kind.profile(512).unwrap();
        let texels = 512 * 512;
        let float = peak_bytes_per_texel(texels, || {
            let mut map = ShapeMap { domain: Default::default(), texels: Vec::new() };
            ShapeBaker::default().bake_into(&profile, ShapeBakeOptions::default(), &mut map);
        });
        let rgba8 = peak_bytes_per_texel(texels, || {
            let mut map = ShapeMapRgba8::default();
            ShapeBaker::default().bake_rgba8_into(&profile, ShapeBakeOptions::default(), &mut map);
        });
        println!("{:>6} 512²: float bake {float:.1} B/texel, RGBA8 bake {rgba8:.1} B/texel", kind.name());
        assert!(
            float.max(rgba8) <= bound.min(GOAL_BYTES_PER_TEXEL),
            "{kind:?}: {float:.1} / {rgba8:.1} bytes per texel, bound {bound}"
        );
    }
}
