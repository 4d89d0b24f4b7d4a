//! Latency of one LGMD step at camera resolutions (issue goal: 1080p ≥ 150 frames/s).
use bioavoid_lgmd::{BinocularLgmd, DerotatedBinocularLgmd, FrameRef, Lgmd, LgmdBatch, LgmdParams};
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
    // A 2° yaw of the hexapod's camera (67° vertical field, 176×144): the warp's
    // cost on top of the binocular step.
    let mut derot = DerotatedBinocularLgmd::new(h, w, LgmdParams::cizek2017(), 0.1).unwrap();
    let yaw = yaw_homography(h, w, 67.0, 2.0);
    c.bench_function("derotated_binocular_step/cizek2017/176x144", |b| {
        b.iter(|| {
            k ^= 1;
            let frame = FrameRef::new(&pair[k], h, w).unwrap();
            black_box(derot.step(frame, Some(&yaw)).unwrap())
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

/// K·R·K⁻¹ for a yaw of `deg` (OpenGL camera: x right, y up, looking along −z).
fn yaw_homography(h: usize, w: usize, fovy_deg: f64, deg: f64) -> [f64; 9] {
    let f = (h as f64 / 2.0) / (fovy_deg.to_radians() / 2.0).tan();
    let (cx, cy) = ((w as f64 - 1.0) / 2.0, (h as f64 - 1.0) / 2.0);
    let k = [[f, 0.0, -cx], [0.0, -f, -cy], [0.0, 0.0, -1.0]];
    let k_inv = [
        [1.0 / f, 0.0, -cx / f],
        [0.0, -1.0 / f, cy / f],
        [0.0, 0.0, -1.0],
    ];
    let (s, c) = deg.to_radians().sin_cos();
    let r = [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]];
    let mul = |a: [[f64; 3]; 3], b: [[f64; 3]; 3]| {
        let mut o = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                o[i][j] = (0..3).map(|l| a[i][l] * b[l][j]).sum();
            }
        }
        o
    };
    let m = mul(mul(k, r), k_inv);
    [
        m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
    ]
}

criterion_group!(benches, bench_step);
criterion_main!(benches);
