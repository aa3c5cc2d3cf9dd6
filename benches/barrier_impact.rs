//! Throughput of the study's flexible barrier under impact: `scenarios/xiao2019_flexible.ron`
//! (22 thousand cable and mesh spheres, 22.5 thousand bonds) with the quick debris source of
//! the test suite (800 spheres thrown at 6 m/s from just upstream), outputs off, 20,000 steps
//! (0.085 s: the approach and the first 40 ms of impact into the mesh), on 1 and 2 threads. This is
//! the phase that dominates the full study run. `FLEXDEM_BENCH_STEPS=N` changes the length.

mod common;
#[path = "../tests/common/xiao2019_quick.rs"]
mod xiao2019_quick;

fn main() {
    common::throughput_of(xiao2019_quick::quick_variant("xiao2019_flexible.ron"), 20_000);
}
