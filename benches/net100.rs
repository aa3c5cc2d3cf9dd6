//! Throughput of the bonded-net scene `scenarios/net100.ron` (100 × 100 spheres, 19,800
//! parallel bonds, rim fixed, sagging under gravity, 20,000 steps) on 1 and 2 threads.
//! `FLEXDEM_BENCH_STEPS=N` shortens it.

mod common;

fn main() {
    common::throughput("scenarios/net100.ron");
}
