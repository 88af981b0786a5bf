//! The shape bake's peak memory per texel on each stress profile: a counting allocator measures
//! the bytes held at once during a bake (its output map included) beyond those held before.
//!
//! The goal is 64 bytes per texel at any content. Where sites are dense the bake holds 24
//! bytes per edge site, the stamps' tiles and the output map and, for the sites bordering open
//! space, the Delaunay triangulation and the Voronoi walk's tables (a few hundred bytes per
//! site): the vase, noise and the photo-like field are within the goal, blocks near it (68
//! bytes for the float bake), text is not (`docs/performance.md`). Each profile's bound here sits
//! about 1.3 × above its measured figure, so a change that holds more memory fails.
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

/// Measured at 512² (float bake, RGBA8 bake, bytes per texel): vase 21.7 / 8.2, noise 50.9 /
/// 42.6, blocks 68.1 / 59.8, text 121.0 / 109.0, photo 41.3 / 29.3.
const BOUNDS: [(StressProfile, f64); 5] = [
    (StressProfile::Vase, 28.0),
    (StressProfile::Noise, 66.0),
    (StressProfile::Blocks, 89.0),
    (StressProfile::Text, 158.0),
    (StressProfile::Photo, 54.0),
];

#[test]
fn the_bakes_peak_memory_per_texel_stays_within_its_measured_bounds() {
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
            float.max(rgba8) <= bound,
            "{kind:?}: {float:.1} / {rgba8:.1} bytes per texel, bound {bound}"
        );
    }
}
