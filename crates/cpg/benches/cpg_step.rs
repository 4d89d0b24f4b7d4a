//! Latency of one step of each CPG (issue 3 goal: 11-oscillator RK4 step ≤ 1 µs).
use std::time::Duration;

use bioavoid_cpg::{ChaoticCpg, GaitOptions, HexapodGait, HopfNetwork, Integrator, NetworkSpec};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn bench(c: &mut Criterion) {
    let mut cpg = ChaoticCpg::new(Some(4)).unwrap();
    for _ in 0..3000 {
        cpg.step();
    }
    assert!(cpg.locked());
    c.bench_function("chaotic_step/p4_locked", |b| {
        b.iter(|| black_box(cpg.step()))
    });
    let mut free = ChaoticCpg::new(None).unwrap();
    c.bench_function("chaotic_step/free", |b| b.iter(|| black_box(free.step())));

    for (substeps, turn) in [(1u32, 10_000.0), (8, 600.0)] {
        let opts = GaitOptions {
            substeps,
            ..GaitOptions::default()
        };
        let mut gait = HexapodGait::with_options(4, opts).unwrap();
        for _ in 0..3000 * substeps {
            gait.step(turn).unwrap();
        }
        c.bench_function(
            &format!("hexapod_gait_step/p4_substeps{substeps}_turn{turn}"),
            |b| {
                b.iter(|| {
                    gait.step(black_box(turn)).unwrap();
                    black_box(gait.joint_angles()[0][0])
                })
            },
        );
    }

    for (name, integ) in [("rk4", Integrator::Rk4), ("euler", Integrator::Euler)] {
        let mut net = HopfNetwork::new(NetworkSpec::gecko(), integ).unwrap();
        net.randomize(1);
        c.bench_function(&format!("hopf_step/gecko11_{name}"), |b| {
            b.iter(|| net.step(black_box(1e-3)).unwrap())
        });
    }
    let mut net = HopfNetwork::gecko();
    let mut out = [0.0; 11];
    c.bench_function("hopf_step/gecko11_rk4_plus_joint_angles", |b| {
        b.iter(|| {
            net.step(black_box(1e-3)).unwrap();
            net.joint_angles_into(&mut out);
            black_box(out[0])
        })
    });
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(30)
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench
}
criterion_main!(benches);
