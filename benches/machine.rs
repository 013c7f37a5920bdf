//! Criterion bench `machine`: what this machine's core does at the moment of a run, so that
//! the other benches can be read against it (the project's machine is a virtual one whose
//! speed drifts). Run with `cargo bench -p covib-benches --bench machine` just before or
//! after the bench being read.
//!
//! - `machine/fma_peak_4lanes`: ten independent chains of four-lane multiply-adds held in
//!   registers (no memory traffic); criterion's throughput is the number of four-lane
//!   multiply-adds per second, the ceiling of the coupling kernels (whose inner loops are
//!   such multiply-adds, one design per lane). On x86-64 the loop is compiled for AVX2 and
//!   FMA when the CPU has them, as the kernels are.
//! - `machine/fma_peak_8lanes`: the same with eight lanes, compiled for AVX-512 F where the
//!   CPU has it (one 512-bit register per accumulator; elsewhere two 256-bit ones): the
//!   ceiling of the quad products' wide build. Throughput in eight-lane multiply-adds.
//! - `machine/l1_load_store_4lanes`: the same multiply-adds streaming through a 16 KiB
//!   buffer (one load and one store per multiply-add, as in the Gauss-Jordan update), the
//!   ceiling for kernels that keep their operands in the first-level cache.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

/// Four-lane multiply-adds per timed call.
const ROUNDS: usize = 100_000;
/// Independent accumulators (enough to cover the latency of a multiply-add on current
/// cores).
const CHAINS: usize = 10;

type Lane = [f64; 4];

#[inline(always)]
fn fma(a: Lane, b: Lane, c: Lane) -> Lane {
    std::array::from_fn(|l| a[l].mul_add(b[l], c[l]))
}

#[inline(always)]
fn peak_body<const W: usize>(b: [f64; W], c: [f64; W]) -> [f64; W] {
    let mut acc = [[1.0f64; W]; CHAINS];
    for (k, a) in acc.iter_mut().enumerate() {
        a[0] += k as f64;
    }
    for _ in 0..ROUNDS / CHAINS {
        for a in acc.iter_mut() {
            *a = std::array::from_fn(|l| a[l].mul_add(b[l], c[l]));
        }
    }
    acc.iter()
        .fold([0.0; W], |s, a| std::array::from_fn(|l| s[l] + a[l]))
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
fn peak_avx512(b: [f64; 8], c: [f64; 8]) -> [f64; 8] {
    peak_body(b, c)
}

fn peak8(b: [f64; 8], c: [f64; 8]) -> [f64; 8] {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx512f") {
        // SAFETY: the CPU executes AVX-512 F instructions (checked just above); AVX2 and
        // FMA come with it.
        return unsafe { peak_avx512(b, c) };
    }
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        #[target_feature(enable = "avx2,fma")]
        fn peak_avx2_8(b: [f64; 8], c: [f64; 8]) -> [f64; 8] {
            peak_body(b, c)
        }
        // SAFETY: the CPU executes AVX2 and FMA instructions (checked just above).
        return unsafe { peak_avx2_8(b, c) };
    }
    peak_body(b, c)
}

#[inline(always)]
fn stream_body(buf: &mut [Lane], b: Lane, c: Lane) {
    for _ in 0..ROUNDS / buf.len() {
        for x in buf.iter_mut() {
            *x = fma(*x, b, c);
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn peak_avx2(b: Lane, c: Lane) -> Lane {
    peak_body(b, c)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn stream_avx2(buf: &mut [Lane], b: Lane, c: Lane) {
    stream_body(buf, b, c)
}

fn peak(b: Lane, c: Lane) -> Lane {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: the CPU executes AVX2 and FMA instructions (checked just above).
        return unsafe { peak_avx2(b, c) };
    }
    peak_body(b, c)
}

fn stream(buf: &mut [Lane], b: Lane, c: Lane) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: as in `peak`.
        return unsafe { stream_avx2(buf, b, c) };
    }
    stream_body(buf, b, c)
}

fn machine(c: &mut Criterion) {
    let (b, add) = ([0.999_999_9; 4], [1e-9; 4]);
    let mut g = c.benchmark_group("machine");
    g.throughput(Throughput::Elements(ROUNDS as u64));
    g.bench_function("fma_peak_4lanes", |bch| {
        bch.iter(|| black_box(peak(black_box(b), black_box(add))))
    });
    let (b8, add8) = ([0.999_999_9; 8], [1e-9; 8]);
    g.bench_function("fma_peak_8lanes", |bch| {
        bch.iter(|| black_box(peak8(black_box(b8), black_box(add8))))
    });
    // 16 KiB: 512 entries of four lanes
    let mut buf = vec![[1.0f64; 4]; 512];
    g.bench_function("l1_load_store_4lanes", |bch| {
        bch.iter(|| {
            stream(black_box(&mut buf), black_box(b), black_box(add));
            black_box(&buf);
        })
    });
    g.finish();
}

criterion_group!(benches, machine);
criterion_main!(benches);
