//! Latency of one LGMD step at camera resolutions (issue goal: 1080p ≥ 150 frames/s).
use bioavoid_lgmd::{BinocularLgmd, FrameRef, Lgmd, LgmdBatch, LgmdParams};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

fn frames(h: usize, w: usize) -> [Vec<u8>; 2] {
    let mut state = 0x2545f4914f6cdd1du64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 56) as u8
    };
    let a: Vec<u8> = (0..h * w).map(|_| next()).collect();
    let b: Vec<u8> = (0..h * w).map(|_| next()).collect();
    [a, b]
}

fn bench_step(c: &mut Criterion) {
    for &(h, w) in &[(144usize, 176usize), (480, 640), (1080, 1920)] {
        for preset in LgmdParams::PRESETS {
            let params = LgmdParams::preset(preset).unwrap();
            let mut lgmd = Lgmd::new(h, w, params).unwrap();
            let pair = frames(h, w);
            let mut k = 0usize;
            c.bench_function(&format!("lgmd_step/{preset}/{w}x{h}"), |b| {
                b.iter(|| {
                    k ^= 1;
                    let f = FrameRef::new(&pair[k], h, w).unwrap();
                    black_box(lgmd.step(f).unwrap())
                })
            });
        }
    }
    let (h, w) = (144, 176);
    let pair = frames(h, w);
    let mut bino = BinocularLgmd::new(h, w, LgmdParams::cizek2017(), 0.1).unwrap();
    let mut k = 0usize;
    c.bench_function("binocular_step/cizek2017/176x144", |b| {
        b.iter(|| {
            k ^= 1;
            black_box(bino.step(FrameRef::new(&pair[k], h, w).unwrap()).unwrap())
        })
    });
    let n = 8;
    let stacks: Vec<Vec<u8>> = (0..2).map(|i| pair[i].repeat(n)).collect();
    let mut batch = LgmdBatch::new(n, h, w, LgmdParams::cizek2017()).unwrap();
    let mut out = vec![0.0; n];
    c.bench_function("batch8_step/cizek2017/176x144", |b| {
        b.iter(|| {
            k ^= 1;
            batch.step(&stacks[k], &mut out).unwrap();
            black_box(out[0])
        })
    });
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
