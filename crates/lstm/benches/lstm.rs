//! Latency of the seed 000 controller (2-16-1, sigmoid head): one step, a
//! 1000-step sequence, and one BPTT iteration (loss + gradient) on the seed 000
//! reference workload (10 trajectories, 22530 samples). Issue goals: step ≤ 300 ns;
//! 1000 iterations ≤ 60 s on one core.
use bioavoid_lstm::{Bptt, HeadActivation, Isa, Loss, Lstm, Sequence};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use std::time::Duration;

fn values(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed | 1;
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            0.5 + 0.5 * ((s >> 11) as f64 / (1u64 << 53) as f64)
        })
        .collect()
}

/// Ten trajectory lengths summing to 22530 (seed 000 §4.1).
pub fn seed000_lengths() -> [usize; 10] {
    [2253; 10]
}

fn bench(c: &mut Criterion) {
    for isa in [Isa::Generic, Isa::Avx2Fma] {
        let mut m = Lstm::new(2, 16, 1, HeadActivation::Sigmoid, 0).unwrap();
        m.set_isa(isa);
        if m.isa() != isa {
            continue;
        }
        let tag = format!("{isa:?}").to_lowercase();
        let xs = values(2 * 1000, 1);
        let mut k = 0usize;
        c.bench_function(&format!("lstm_step/2-16-1/{tag}"), |b| {
            b.iter(|| {
                k = (k + 2) % 2000;
                black_box(m.step(black_box(&xs[k..k + 2])).unwrap()[0])
            })
        });
        let mut ys = vec![0.0; 1000];
        c.bench_function(&format!("lstm_forward_1000/2-16-1/{tag}"), |b| {
            b.iter(|| {
                m.reset();
                m.forward(black_box(&xs), &mut ys).unwrap();
                black_box(ys[999])
            })
        });
        let lens = seed000_lengths();
        let data: Vec<(Vec<f64>, Vec<f64>)> = lens
            .iter()
            .enumerate()
            .map(|(j, &t)| (values(2 * t, 10 + j as u64), values(t, 20 + j as u64)))
            .collect();
        let seqs: Vec<Sequence<'_>> = data
            .iter()
            .map(|(x, t)| Sequence {
                inputs: x,
                targets: t,
            })
            .collect();
        let mut bptt = Bptt::new();
        let mut grad = vec![0.0; m.shape().n_params()];
        for (parallel, name) in [(false, "1core"), (true, "rayon")] {
            c.bench_function(&format!("bptt_iteration/seed000_22530/{tag}/{name}"), |b| {
                b.iter(|| {
                    black_box(
                        bptt.loss_and_grad(&m, &seqs, Loss::Mse, &mut grad, parallel)
                            .unwrap(),
                    )
                })
            });
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = bench
}
criterion_main!(benches);
