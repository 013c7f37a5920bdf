//! A one-hour ride run at 120 km/h works, and its heap stays bounded: the statistics are
//! streamed, the road under the inputs is generated block by block. The heap is measured
//! by a counting global allocator (this test binary only).

use covib_road::{RideConfig, RideModel, RoadClass, simulate};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;

static CURRENT: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            let now = CURRENT.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        CURRENT.fetch_sub(layout.size(), Ordering::Relaxed);
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn one_hour_at_120_kmh_in_bounded_memory() {
    // 3.6e6 steps; the road is 120 km long, K = 338 294 components per track. Kept whole,
    // the road under the six tyres and the two histories would take
    // 8 × 3.6e6 × (6 + 2) = 230 MB (and the whole-record FFTs as much again). Streamed,
    // the heap holds the road (K amplitudes and 2K phases, 8 MB), one chirp-z plan and its
    // buffers of length ≈ 2K (complex, ≈ 50 MB with the FFT scratch) and one block of
    // heights (6 × K × 8 B = 16 MB): bounded by 120 MB here, independent of the duration
    // but for K.
    let truck = covib_vehicle::model();
    let model = RideModel::from_system(truck, &truck.parameters.baseline()).unwrap();
    let cfg = RideConfig {
        duration: 3600.0,
        ..RideConfig::kmh(RoadClass::C, 120.0)
    };
    let base = CURRENT.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let stats = simulate(&model, &cfg).unwrap();
    let peak = PEAK.load(Ordering::Relaxed) - base;
    eprintln!(
        "peak heap of a one-hour run at 120 km/h: {:.1} MB",
        peak as f64 / 1e6
    );
    assert!(peak < 120_000_000, "{peak} bytes");
    for p in &stats.points {
        assert!(
            p.rms.is_finite() && p.rms > 0.0 && p.wk_rms < p.rms,
            "{p:?}"
        );
        assert_eq!(p.samples, cfg.settled_samples());
    }
}
