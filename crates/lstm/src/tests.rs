//! Unit tests: a plain scalar LSTM written from the equations, finite-difference
//! gradients, step/forward/batch agreement and the error paths.

use crate::*;

fn sig(x: f64) -> f64 {
    1.0 / (1.0 + (-x).exp())
}

/// Straight from the equations, with libm: returns the outputs (T·O).
fn reference(m: &Lstm, xs: &[f64], h0: &[f64], c0: &[f64]) -> Vec<f64> {
    let Shape {
        input: ni,
        hidden: n,
        output: no,
    } = m.shape();
    let (wih, whh, bih, bhh, hw, hb) = (
        m.tensor(0),
        m.tensor(1),
        m.tensor(2),
        m.tensor(3),
        m.tensor(4),
        m.tensor(5),
    );
    let (mut h, mut c) = (h0.to_vec(), c0.to_vec());
    let mut out = Vec::new();
    for x in xs.chunks(ni) {
        let a: Vec<f64> = (0..4 * n)
            .map(|r| {
                bih[r]
                    + bhh[r]
                    + (0..ni).map(|k| wih[r * ni + k] * x[k]).sum::<f64>()
                    + (0..n).map(|j| whh[r * n + j] * h[j]).sum::<f64>()
            })
            .collect();
        for j in 0..n {
            let (i, f, g, o) = (
                sig(a[j]),
                sig(a[n + j]),
                a[2 * n + j].tanh(),
                sig(a[3 * n + j]),
            );
            c[j] = f * c[j] + i * g;
            h[j] = o * c[j].tanh();
        }
        let z: Vec<f64> = (0..no)
            .map(|k| hb[k] + (0..n).map(|j| hw[k * n + j] * h[j]).sum::<f64>())
            .collect();
        match m.activation() {
            HeadActivation::Sigmoid => out.extend(z.iter().map(|&v| sig(v))),
            HeadActivation::Identity => out.extend(z),
            HeadActivation::Softmax => {
                let mx = z.iter().copied().fold(f64::MIN, f64::max);
                let e: Vec<f64> = z.iter().map(|v| (v - mx).exp()).collect();
                let s: f64 = e.iter().sum();
                out.extend(e.iter().map(|v| v / s));
            }
        }
    }
    out
}

/// Deterministic pseudo-random values in [lo, hi).
fn values(n: usize, seed: u64, lo: f64, hi: f64) -> Vec<f64> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    (0..n)
        .map(|_| {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            lo + (hi - lo) * ((s >> 11) as f64 / (1u64 << 53) as f64)
        })
        .collect()
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The best variant of this CPU, asked of the CPU itself rather than of
/// [`Isa::detect`], so that a wrong detection cannot pass unnoticed.
fn cpu_best_isa() -> Isa {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
        return Isa::Avx2Fma;
    }
    Isa::Generic
}

fn isas() -> Vec<Isa> {
    let mut v = vec![Isa::Generic];
    if cpu_best_isa() == Isa::Avx2Fma {
        v.push(Isa::Avx2Fma);
    }
    v
}

/// The kernel variant that `f` ran (the last one it called on this thread).
fn kernel_run_by(f: impl FnOnce()) -> Isa {
    crate::kernels::LAST_KERNEL.with(|k| k.set(None));
    f();
    crate::kernels::LAST_KERNEL
        .with(|k| k.get())
        .expect("a kernel ran")
}

#[test]
fn each_variant_runs_its_own_kernels() {
    // Tests that compare variants (and the reference checks per variant) rely on
    // the forced variant being the one that runs, in every entry point.
    let m0 = Lstm::new(2, 5, 3, HeadActivation::Softmax, 3).unwrap();
    assert_eq!(Isa::detect(), cpu_best_isa());
    assert_eq!(m0.isa(), cpu_best_isa());
    let xs = values(2 * 4, 1, -1.0, 1.0);
    let ts = [1.0 / 3.0; 12];
    let seqs = [Sequence {
        inputs: &xs,
        targets: &ts,
    }];
    for isa in isas() {
        let mut m = m0.clone();
        m.set_isa(Isa::Generic);
        m.set_isa(isa);
        assert_eq!(m.isa(), isa);
        assert_eq!(
            kernel_run_by(|| {
                m.step(&[0.1, 0.2]).unwrap();
            }),
            isa
        );
        let mut ys = vec![0.0; 12];
        assert_eq!(kernel_run_by(|| m.forward(&xs, &mut ys).unwrap()), isa);
        assert_eq!(
            kernel_run_by(|| m.forward_batch(&xs, 2, None, None, &mut ys).unwrap()),
            isa
        );
        let mut b = Bptt::new();
        let mut g = vec![0.0; m.shape().n_params()];
        assert_eq!(
            kernel_run_by(|| {
                b.loss(&m, &seqs, Loss::Mse, false).unwrap();
            }),
            isa
        );
        assert_eq!(
            kernel_run_by(|| {
                b.loss_and_grad(&m, &seqs, Loss::CrossEntropy, &mut g, false)
                    .unwrap();
            }),
            isa
        );
    }
}

#[test]
fn step_matches_reference_for_every_size_activation_and_isa() {
    // 4·h gate rows: 64 (whole blocks of 32), 20 and 4 (tail only), 40 (one block and
    // a tail shorter than a block), 132 (blocks and a tail).
    for &(ni, n, no) in &[(2, 16, 1), (3, 5, 2), (1, 1, 1), (2, 10, 2), (4, 33, 3)] {
        for act in [
            HeadActivation::Sigmoid,
            HeadActivation::Identity,
            HeadActivation::Softmax,
        ] {
            for isa in isas() {
                let mut m = Lstm::new(ni, n, no, act, 7).unwrap();
                m.set_isa(isa);
                let xs = values(50 * ni, 3, -2.0, 2.0);
                let want = reference(&m, &xs, &vec![0.0; n], &vec![0.0; n]);
                let mut got = Vec::new();
                for x in xs.chunks(ni) {
                    got.extend_from_slice(m.step(x).unwrap());
                }
                let d = max_abs_diff(&got, &want);
                assert!(d < 1e-13, "{ni}-{n}-{no} {act:?} {isa:?}: {d}");
            }
        }
    }
}

#[test]
fn forward_equals_repeated_step_and_continues_the_state() {
    let mut a = Lstm::new(2, 16, 1, HeadActivation::Sigmoid, 1).unwrap();
    let mut b = a.clone();
    let xs = values(2 * 300, 5, 0.5, 1.0);
    let mut ys = vec![0.0; 300];
    a.forward(&xs[..200], &mut ys[..100]).unwrap();
    a.forward(&xs[200..], &mut ys[100..]).unwrap();
    let mut stepped = Vec::new();
    for x in xs.chunks(2) {
        stepped.push(b.step(x).unwrap()[0]);
    }
    assert_eq!(ys, stepped);
    assert_eq!(a.state(), b.state());
    a.reset();
    assert!(a.state().0.iter().chain(a.state().1).all(|&v| v == 0.0));
}

#[test]
fn batch_equals_singles_from_given_states() {
    let m = Lstm::new(3, 8, 2, HeadActivation::Identity, 2).unwrap();
    let (bsz, t, n) = (5, 40, 8);
    let xs = values(bsz * t * 3, 9, -1.0, 1.0);
    let h0 = values(bsz * n, 10, -0.5, 0.5);
    let c0 = values(bsz * n, 11, -0.5, 0.5);
    let mut ys = vec![0.0; bsz * t * 2];
    m.forward_batch(&xs, bsz, Some(&h0), Some(&c0), &mut ys)
        .unwrap();
    for b in 0..bsz {
        let mut single = m.clone();
        single
            .set_state(&h0[b * n..(b + 1) * n], &c0[b * n..(b + 1) * n])
            .unwrap();
        let mut y = vec![0.0; t * 2];
        single
            .forward(&xs[b * t * 3..(b + 1) * t * 3], &mut y)
            .unwrap();
        assert_eq!(&ys[b * t * 2..(b + 1) * t * 2], y.as_slice());
    }
    // Empty sequences give empty outputs (no panic on zero-sized chunks).
    m.forward_batch(&[], 4, None, None, &mut []).unwrap();
    // Long batch runs in parallel; still identical to the singles.
    let (bsz, t) = (3, 700);
    let xs = values(bsz * t * 3, 12, -1.0, 1.0);
    let mut ys = vec![0.0; bsz * t * 2];
    m.forward_batch(&xs, bsz, None, None, &mut ys).unwrap();
    let mut single = m.clone();
    let mut y = vec![0.0; t * 2];
    single.forward(&xs[2 * t * 3..], &mut y).unwrap();
    assert_eq!(&ys[2 * t * 2..], y.as_slice());
}

fn seqs_for(m: &Lstm, lens: &[usize], seed: u64) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
    let s = m.shape();
    let mut xs = Vec::new();
    let mut ts = Vec::new();
    for (k, &t) in lens.iter().enumerate() {
        xs.push(values(t * s.input, seed + k as u64, -1.0, 1.0));
        let mut tg = values(t * s.output, seed + 100 + k as u64, 0.05, 0.95);
        if m.activation() == HeadActivation::Softmax {
            for row in tg.chunks_mut(s.output) {
                let sum: f64 = row.iter().sum();
                row.iter_mut().for_each(|v| *v /= sum);
            }
        }
        ts.push(tg);
    }
    (xs, ts)
}

fn as_seqs<'a>(xs: &'a [Vec<f64>], ts: &'a [Vec<f64>]) -> Vec<Sequence<'a>> {
    xs.iter()
        .zip(ts)
        .map(|(x, t)| Sequence {
            inputs: x,
            targets: t,
        })
        .collect()
}

/// The worst error of `loss_and_grad`'s gradient against central differences of
/// `loss` (relative, or absolute × 1e6 where both are tiny), at `m`'s parameters.
fn worst_gradient_error(m: &mut Lstm, seqs: &[Sequence<'_>], loss: Loss) -> f64 {
    let theta = m.parameters().to_vec();
    let mut bptt = Bptt::new();
    let mut grad = vec![0.0; m.shape().n_params()];
    let l0 = bptt.loss_and_grad(m, seqs, loss, &mut grad, false).unwrap();
    assert!((l0 - bptt.loss(m, seqs, loss, false).unwrap()).abs() < 1e-14);
    let eps = 1e-6;
    let mut worst = 0.0f64;
    for p in 0..theta.len() {
        let mut th = theta.clone();
        th[p] = theta[p] + eps;
        m.set_parameters(&th).unwrap();
        let lp = bptt.loss(m, seqs, loss, false).unwrap();
        th[p] = theta[p] - eps;
        m.set_parameters(&th).unwrap();
        let lm = bptt.loss(m, seqs, loss, false).unwrap();
        let fd = (lp - lm) / (2.0 * eps);
        let err = (fd - grad[p]).abs() / (1e-6 + fd.abs().max(grad[p].abs()));
        worst = worst.max(err.min((fd - grad[p]).abs() * 1e6));
    }
    m.set_parameters(&theta).unwrap();
    worst
}

#[test]
fn gradient_matches_central_differences() {
    // Hidden sizes below, at and above the backward pass's 4-lane blocks.
    let cases = [
        (HeadActivation::Sigmoid, Loss::Mse, 2, 6, 1),
        (HeadActivation::Identity, Loss::Mse, 3, 4, 2),
        (HeadActivation::Softmax, Loss::Mse, 2, 5, 3),
        (HeadActivation::Softmax, Loss::CrossEntropy, 2, 5, 3),
        (HeadActivation::Identity, Loss::Mse, 2, 3, 2),
        (HeadActivation::Sigmoid, Loss::Mse, 3, 1, 1),
    ];
    for (act, loss, ni, n, no) in cases {
        for isa in isas() {
            let mut m = Lstm::new(ni, n, no, act, 4).unwrap();
            m.set_isa(isa);
            // Larger weights than the default init so every gate is exercised.
            let theta: Vec<f64> = m.parameters().iter().map(|v| 3.0 * v).collect();
            m.set_parameters(&theta).unwrap();
            let (xs, ts) = seqs_for(&m, &[17, 9, 30], 21);
            let worst = worst_gradient_error(&mut m, &as_seqs(&xs, &ts), loss);
            assert!(
                worst < 1e-4,
                "{act:?} {loss:?} n={n} {isa:?}: worst relative error {worst}"
            );
        }
    }
}

#[test]
fn cross_entropy_gradient_holds_for_weighted_targets() {
    // Policy-gradient rows: a return G times a one-hot target on a window's last
    // step and zero rows before it, so a row sums to G (negative, zero or > 1),
    // not to 1.
    for isa in isas() {
        let mut m = Lstm::new(3, 5, 2, HeadActivation::Softmax, 9).unwrap();
        m.set_isa(isa);
        let theta: Vec<f64> = m.parameters().iter().map(|v| 3.0 * v).collect();
        m.set_parameters(&theta).unwrap();
        let xs: Vec<Vec<f64>> = (0..3).map(|k| values(4 * 3, 40 + k, -1.0, 1.0)).collect();
        let ts: Vec<Vec<f64>> = [(2.5, 0), (-1.5, 1), (0.7, 1)]
            .iter()
            .map(|&(g, c)| {
                let mut t = vec![0.0; 4 * 2];
                t[3 * 2 + c] = g;
                t
            })
            .collect();
        let worst = worst_gradient_error(&mut m, &as_seqs(&xs, &ts), Loss::CrossEntropy);
        assert!(worst < 1e-4, "{isa:?}: worst relative error {worst}");
    }
}

#[test]
fn parallel_gradient_is_bit_identical_and_workspace_is_reused() {
    let m = Lstm::new(2, 16, 1, HeadActivation::Sigmoid, 0).unwrap();
    let (xs, ts) = seqs_for(&m, &[300, 120, 450, 10], 3);
    let seqs = as_seqs(&xs, &ts);
    let mut bptt = Bptt::new();
    let mut g1 = vec![0.0; m.shape().n_params()];
    let mut g2 = g1.clone();
    let mut g3 = g1.clone();
    let l1 = bptt
        .loss_and_grad(&m, &seqs, Loss::Mse, &mut g1, false)
        .unwrap();
    let l2 = bptt
        .loss_and_grad(&m, &seqs, Loss::Mse, &mut g2, true)
        .unwrap();
    let l3 = Bptt::new()
        .loss_and_grad(&m, &seqs, Loss::Mse, &mut g3, true)
        .unwrap();
    assert_eq!(l1, l2);
    assert_eq!(l1, l3);
    assert_eq!(g1, g2);
    assert_eq!(g1, g3);
    // The loss is the mean squared error of what forward() produces.
    let mut total = 0.0;
    for (x, t) in xs.iter().zip(&ts) {
        let mut mm = m.clone();
        let mut y = vec![0.0; t.len()];
        mm.forward(x, &mut y).unwrap();
        total += y.iter().zip(t).map(|(a, b)| (a - b) * (a - b)).sum::<f64>();
    }
    let n: usize = ts.iter().map(Vec::len).sum();
    assert!((l1 - total / n as f64).abs() < 1e-14);
}

#[test]
fn bias_gradients_are_equal_as_the_biases_are_summed() {
    let m = Lstm::new(2, 4, 1, HeadActivation::Sigmoid, 0).unwrap();
    let (xs, ts) = seqs_for(&m, &[20], 1);
    let mut g = vec![0.0; m.shape().n_params()];
    Bptt::new()
        .loss_and_grad(&m, &as_seqs(&xs, &ts), Loss::Mse, &mut g, false)
        .unwrap();
    let s = m.shape();
    let (b1, b2) = (s.tensor_offset(2), s.tensor_offset(3));
    assert_eq!(g[b1..b1 + 16], g[b2..b2 + 16]);
    assert!(g[b1..b1 + 16].iter().any(|&v| v != 0.0));
}

#[test]
fn random_init_is_pytorch_like_and_seeded() {
    let a = Lstm::new(2, 16, 1, HeadActivation::Sigmoid, 5).unwrap();
    let b = Lstm::new(2, 16, 1, HeadActivation::Sigmoid, 5).unwrap();
    let c = Lstm::new(2, 16, 1, HeadActivation::Sigmoid, 6).unwrap();
    assert_eq!(a.parameters(), b.parameters());
    assert_ne!(a.parameters(), c.parameters());
    assert_eq!(a.parameters().len(), 4 * 16 * (2 + 16) + 8 * 16 + 16 + 1);
    let bound = 0.25;
    assert!(a.parameters().iter().all(|v| v.abs() < bound));
    let spread = a.parameters().iter().fold(0.0f64, |m, v| m.max(v.abs()));
    assert!(spread > 0.9 * bound);
}

#[test]
fn bad_input_is_refused_and_leaves_the_state_alone() {
    let mut m = Lstm::new(2, 4, 1, HeadActivation::Sigmoid, 0).unwrap();
    m.step(&[0.6, 0.7]).unwrap();
    let before = (m.state().0.to_vec(), m.state().1.to_vec());
    let e = m.step(&[0.6]).unwrap_err();
    assert!(e.to_string().starts_with("x: expected 2 values"), "{e}");
    let e = m.step(&[f64::NAN, 0.5]).unwrap_err();
    assert!(e.to_string().starts_with("x: contains a non-finite"), "{e}");
    assert_eq!((e.argument(), e.index()), ("x", None));
    assert!(e.reason().starts_with("contains a non-finite"), "{e}");
    let mut ys = vec![0.0; 2];
    assert!(m.forward(&[0.5, 0.5, f64::INFINITY, 0.1], &mut ys).is_err());
    assert!(m.forward(&[0.5, 0.5, 0.3], &mut ys).is_err());
    assert_eq!((m.state().0.to_vec(), m.state().1.to_vec()), before);
    assert!(m.set_state(&[0.0; 3], &[0.0; 4]).is_err());
    assert!(m.set_parameters(&[0.0; 3]).is_err());
    let mut th = m.parameters().to_vec();
    th[5] = f64::NAN;
    assert!(m
        .set_parameters(&th)
        .unwrap_err()
        .to_string()
        .starts_with("parameters:"));
    assert!(Lstm::new(0, 4, 1, HeadActivation::Sigmoid, 0).is_err());
    let e = Lstm::new(2, 4000, 1, HeadActivation::Sigmoid, 0).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("hidden_size: a 2-4000-1 LSTM has"),
        "{e}"
    );
    assert!(Lstm::new(2, 1 << 15, 1, HeadActivation::Sigmoid, 0).is_err());
    assert!(HeadActivation::from_name("relu").is_err());
}

#[test]
fn training_inputs_are_validated() {
    let m = Lstm::new(2, 4, 1, HeadActivation::Sigmoid, 0).unwrap();
    let mut g = vec![0.0; m.shape().n_params()];
    let mut b = Bptt::new();
    let x = [0.5; 6];
    let bad_t = [0.5; 2];
    let e = b
        .loss_and_grad(
            &m,
            &[Sequence {
                inputs: &x,
                targets: &bad_t,
            }],
            Loss::Mse,
            &mut g,
            false,
        )
        .unwrap_err();
    assert!(e.to_string().starts_with("targets[0]: "), "{e}");
    assert_eq!((e.argument(), e.index()), ("targets", Some(0)));
    assert!(matches!(e, LstmError::InvalidInput { .. }));
    let nan_t = [0.5, f64::NAN, 0.5];
    assert!(b
        .loss(
            &m,
            &[Sequence {
                inputs: &x,
                targets: &nan_t
            }],
            Loss::Mse,
            false
        )
        .is_err());
    let t = [0.5; 3];
    let e = b
        .loss(
            &m,
            &[Sequence {
                inputs: &x,
                targets: &t,
            }],
            Loss::CrossEntropy,
            false,
        )
        .unwrap_err();
    assert!(e.to_string().starts_with("loss:"), "{e}");
    assert!(b.loss(&m, &[], Loss::Mse, false).is_err());
}

#[test]
fn from_tensors_round_trips_and_names_bad_tensors() {
    let m = Lstm::new(3, 5, 2, HeadActivation::Softmax, 8).unwrap();
    let s = m.shape();
    let shapes: Vec<Vec<usize>> = (0..6).map(|k| s.tensor_shape(k)).collect();
    let t = |k: usize| TensorRef {
        shape: &shapes[k],
        data: m.tensor(k),
    };
    let back = Lstm::from_tensors(&[t(0), t(1), t(2), t(3), t(4), t(5)], m.activation()).unwrap();
    assert_eq!(back.parameters(), m.parameters());
    assert_eq!(back.shape(), s);
    let wrong = [4usize, 5];
    let mut ts = [t(0), t(1), t(2), t(3), t(4), t(5)];
    ts[1] = TensorRef {
        shape: &wrong,
        data: &m.tensor(1)[..20],
    };
    let e = Lstm::from_tensors(&ts, m.activation()).unwrap_err();
    assert!(e.to_string().starts_with("weight_hh_l0:"), "{e}");
    let short = [19usize];
    let mut ts = [t(0), t(1), t(2), t(3), t(4), t(5)];
    ts[2] = TensorRef {
        shape: &short,
        data: &m.tensor(2)[..19],
    };
    let e = Lstm::from_tensors(&ts, m.activation()).unwrap_err();
    assert!(e.to_string().starts_with("bias_ih_l0:"), "{e}");
    let mut bad = m.tensor(4).to_vec();
    bad[3] = f64::INFINITY;
    let mut ts = [t(0), t(1), t(2), t(3), t(4), t(5)];
    ts[4] = TensorRef {
        shape: &shapes[4],
        data: &bad,
    };
    let e = Lstm::from_tensors(&ts, m.activation()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "head.weight: contains a non-finite value (inf) at flat index 3"
    );
    assert!(matches!(
        e,
        LstmError::InvalidArgument {
            argument: "head.weight",
            ..
        }
    ));
}

// ───────────────────────────── snapshots ─────────────────────────────

#[test]
fn restored_models_continue_bit_identically() {
    let xs: Vec<f64> = (0..40 * 3)
        .map(|k| ((k * 37) % 17) as f64 / 8.0 - 1.0)
        .collect();
    for (act, isa) in [
        (HeadActivation::Sigmoid, Isa::detect()),
        (HeadActivation::Softmax, Isa::Generic),
        (HeadActivation::Identity, Isa::detect()),
    ] {
        let mut m = Lstm::new(3, 7, 2, act, 9).unwrap();
        m.set_isa(isa);
        for x in xs[..30].chunks(3) {
            m.step(x).unwrap();
        }
        let mut copy = Lstm::from_snapshot(&m.snapshot()).unwrap();
        assert_eq!(copy.isa(), m.isa());
        assert_eq!(copy.state(), m.state());
        assert_eq!(copy.parameters(), m.parameters());
        assert_eq!(
            (copy.shape(), copy.activation()),
            (m.shape(), m.activation())
        );
        for x in xs[30..60].chunks(3) {
            let a = m.step(x).unwrap().to_vec();
            assert_eq!(a, copy.step(x).unwrap());
        }
        let (mut ya, mut yb) = (vec![0.0; 20 * 2], vec![0.0; 20 * 2]);
        m.forward(&xs[60..], &mut ya).unwrap();
        copy.forward(&xs[60..], &mut yb).unwrap();
        assert_eq!(ya, yb);
        assert_eq!(copy.state(), m.state());
    }
}

#[test]
fn corrupt_model_snapshots_are_errors_naming_state() {
    let mut m = Lstm::new(2, 3, 1, HeadActivation::Sigmoid, 1).unwrap();
    m.step(&[0.5, -0.5]).unwrap();
    let bytes = m.snapshot();
    for cut in 0..bytes.len() {
        let err = Lstm::from_snapshot(&bytes[..cut]).unwrap_err();
        assert_eq!(err.argument(), "state", "{err}");
    }
    for k in 0..bytes.len() {
        for v in [0x00, 0x7f, 0xff] {
            let mut bad = bytes.clone();
            bad[k] = v;
            match Lstm::from_snapshot(&bad) {
                Ok(mut d) => {
                    let x = vec![0.1; d.shape().input];
                    d.step(&x).unwrap();
                }
                Err(e) => assert_eq!(e.argument(), "state", "{e}"),
            }
        }
    }
    let mut nan = bytes.clone();
    let at = nan.len() - 8;
    nan[at..].copy_from_slice(&f64::NAN.to_bits().to_le_bytes());
    let err = Lstm::from_snapshot(&nan).unwrap_err();
    assert!(err.reason().contains("c holds NaN"), "{err}");
}

/// A model whose only non-zero parameters are the head bias `b`: every gate
/// pre-activation is 0, so c = 0.5·tanh(0) = 0 and h = 0 at every step, and the
/// logits are `b` whatever the input. Its outputs and losses have closed forms.
fn bias_only(input: usize, hidden: usize, b: &[f64], act: HeadActivation) -> Lstm {
    let mut m = Lstm::new(input, hidden, b.len(), act, 0).unwrap();
    let s = m.shape();
    let mut theta = vec![0.0; s.n_params()];
    let off = s.tensor_offset(5);
    theta[off..off + b.len()].copy_from_slice(b);
    m.set_parameters(&theta).unwrap();
    m
}

#[test]
fn losses_and_head_bias_gradient_match_closed_forms() {
    let b = [1.0, 0.0, -1.0];
    let lse = b.iter().map(|v: &f64| v.exp()).sum::<f64>().ln();
    let y: Vec<f64> = b.iter().map(|v| (v - lse).exp()).collect();
    // Two sequences of 3 and 2 steps (5 samples), one-hot and mixed targets.
    let ts = [
        vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        vec![0.5, 0.5, 0.0, 0.0, 0.0, 1.0],
    ];
    let xs = [values(3 * 2, 1, -1.0, 1.0), values(2 * 2, 2, -1.0, 1.0)];
    let seqs = as_seqs(&xs, &ts);
    let rows: Vec<&[f64]> = ts.iter().flat_map(|t| t.chunks(3)).collect();
    let samples = rows.len() as f64;
    // Cross-entropy: mean over samples of Σ_o t_o·(lse − b_o); ∂/∂b = mean of (y·Σt − t).
    let ce = rows
        .iter()
        .map(|t| (0..3).map(|o| t[o] * (lse - b[o])).sum::<f64>())
        .sum::<f64>()
        / samples;
    let ce_grad: Vec<f64> = (0..3)
        .map(|o| {
            rows.iter()
                .map(|t| y[o] * t.iter().sum::<f64>() - t[o])
                .sum::<f64>()
                / samples
        })
        .collect();
    // MSE: mean over samples and outputs of (y − t)².
    let mse = rows
        .iter()
        .map(|t| (0..3).map(|o| (y[o] - t[o]).powi(2)).sum::<f64>())
        .sum::<f64>()
        / (3.0 * samples);
    for isa in isas() {
        let mut m = bias_only(2, 4, &b, HeadActivation::Softmax);
        m.set_isa(isa);
        let off = m.shape().tensor_offset(5);
        let mut bptt = Bptt::new();
        let mut g = vec![0.0; m.shape().n_params()];
        for parallel in [false, true] {
            let l = bptt.loss(&m, &seqs, Loss::CrossEntropy, parallel).unwrap();
            assert!((l - ce).abs() < 1e-12, "{isa:?}: {l} vs {ce}");
            let l = bptt
                .loss_and_grad(&m, &seqs, Loss::CrossEntropy, &mut g, parallel)
                .unwrap();
            assert!((l - ce).abs() < 1e-12, "{isa:?}: {l} vs {ce}");
            let d = max_abs_diff(&g[off..off + 3], &ce_grad);
            assert!(d < 1e-12, "{isa:?}: {:?} vs {ce_grad:?}", &g[off..off + 3]);
            let l = bptt.loss(&m, &seqs, Loss::Mse, parallel).unwrap();
            assert!((l - mse).abs() < 1e-12, "{isa:?}: {l} vs {mse}");
            let l = bptt
                .loss_and_grad(&m, &seqs, Loss::Mse, &mut g, parallel)
                .unwrap();
            assert!((l - mse).abs() < 1e-12, "{isa:?}: {l} vs {mse}");
        }
    }
}

#[test]
fn softmax_of_large_logits_is_finite_and_exact() {
    // Logits (1000, 999, −1000): exp overflows unless the maximum is subtracted.
    let b = [1000.0, 999.0, -1000.0];
    let e = (-1.0f64).exp();
    let want = [1.0 / (1.0 + e), e / (1.0 + e), 0.0];
    for isa in isas() {
        let mut m = bias_only(2, 3, &b, HeadActivation::Softmax);
        m.set_isa(isa);
        let y = m.step(&[0.3, -0.2]).unwrap().to_vec();
        assert!(max_abs_diff(&y, &want) < 1e-14, "{isa:?}: {y:?}");
        let mut ys = vec![0.0; 6];
        m.forward(&[0.1, 0.2, 0.3, 0.4], &mut ys).unwrap();
        assert!(max_abs_diff(&ys[..3], &want) < 1e-14, "{isa:?}: {ys:?}");
        assert!(max_abs_diff(&ys[3..], &want) < 1e-14, "{isa:?}: {ys:?}");
        // Cross-entropy of target (0, 1, 0): lse − 999 = 1 + ln(1 + e⁻¹) = ln(e + 1).
        let t = [0.0, 1.0, 0.0];
        let x = [0.0, 0.0];
        let seq = [Sequence {
            inputs: &x,
            targets: &t,
        }];
        let l = Bptt::new()
            .loss(&m, &seq, Loss::CrossEntropy, false)
            .unwrap();
        assert!(
            (l - (1.0 + 1.0f64.exp()).ln()).abs() < 1e-12,
            "{isa:?}: {l}"
        );
    }
}

#[test]
fn input_lengths_that_are_not_whole_steps_are_refused() {
    let mut m = Lstm::new(2, 4, 1, HeadActivation::Sigmoid, 0).unwrap();
    // 3 values are not a whole number of 2-value steps, even though 3 / 2 = 1
    // step would match an output of length 1.
    let e = m.forward(&[0.5, 0.5, 0.3], &mut [0.0]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "inputs: expected a multiple of 2 values (T·input_size), got 3"
    );
    let e = m
        .forward_batch(&[0.5; 7], 1, None, None, &mut [0.0; 3])
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "inputs: expected a multiple of 2 values (B·T·input_size), got 7"
    );
    let e = m
        .forward_batch(&[0.5; 6], 2, None, None, &mut [0.0; 1])
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "inputs: expected a multiple of 4 values (B·T·input_size), got 6"
    );
    let mut b = Bptt::new();
    let mut g = vec![0.0; m.shape().n_params()];
    for (x, t, got) in [(&[0.5; 3][..], &[0.5][..], 3), (&[][..], &[][..], 0)] {
        let seqs = [
            Sequence {
                inputs: &[0.1, 0.2],
                targets: &[0.3],
            },
            Sequence {
                inputs: x,
                targets: t,
            },
        ];
        let want = format!("inputs[1]: expected T·2 values with T ≥ 1, got {got}");
        let e = b.loss(&m, &seqs, Loss::Mse, false).unwrap_err();
        assert_eq!(e.to_string(), want);
        assert_eq!((e.argument(), e.index()), ("inputs", Some(1)));
        let e = b
            .loss_and_grad(&m, &seqs, Loss::Mse, &mut g, false)
            .unwrap_err();
        assert_eq!(e.to_string(), want);
    }
}

#[test]
fn tensor_layout_is_pytorchs() {
    // A 3-5-2 LSTM: W_ih (20, 3), W_hh (20, 5), b_ih (20), b_hh (20), head (2, 5), (2).
    let s = Shape::new(3, 5, 2).unwrap();
    let shapes: Vec<Vec<usize>> = (0..6).map(|k| s.tensor_shape(k)).collect();
    assert_eq!(
        shapes,
        vec![
            vec![20, 3],
            vec![20, 5],
            vec![20],
            vec![20],
            vec![2, 5],
            vec![2]
        ]
    );
    let lens: Vec<usize> = (0..6).map(|k| s.tensor_len(k)).collect();
    assert_eq!(lens, vec![60, 100, 20, 20, 10, 2]);
    let offsets: Vec<usize> = (0..6).map(|k| s.tensor_offset(k)).collect();
    assert_eq!(offsets, vec![0, 60, 160, 180, 200, 210]);
    assert_eq!(s.n_params(), 212);
    for (name, (i, h, o)) in [
        ("input_size", (0, 4, 1)),
        ("hidden_size", (2, 0, 1)),
        ("output_size", (2, 4, 0)),
        ("input_size", (MAX_SIZE + 1, 4, 1)),
        ("output_size", (2, 4, MAX_SIZE + 1)),
    ] {
        let e = Shape::new(i, h, o).unwrap_err();
        let v = [i, h, o]
            .into_iter()
            .find(|&v| v == 0 || v > MAX_SIZE)
            .unwrap();
        assert_eq!(
            e.to_string(),
            format!("{name}: must be in 1..=16384, got {v}")
        );
    }
    Shape::new(MAX_SIZE, 1, 1).unwrap();
    // 4·203·(16357 + 203) + 8·203 + 16318·204 = 2^24 parameters exactly: the limit.
    assert_eq!(
        Shape::new(16357, 203, 16318).unwrap().n_params(),
        MAX_PARAMS
    );
    assert_eq!(
        Shape::new(16357, 203, 16319).unwrap_err().to_string(),
        "hidden_size: a 16357-203-16319 LSTM has 16777420 parameters, more than the 16777216 supported"
    );
    let m = Lstm::new(3, 5, 2, HeadActivation::Identity, 1).unwrap();
    for k in 0..6 {
        assert_eq!(
            m.tensor(k),
            &m.parameters()[offsets[k]..offsets[k] + lens[k]]
        );
    }
    assert_eq!(
        HeadActivation::from_name("linear").unwrap(),
        HeadActivation::Identity
    );
    for a in [
        HeadActivation::Sigmoid,
        HeadActivation::Identity,
        HeadActivation::Softmax,
    ] {
        assert_eq!(HeadActivation::from_name(a.name()).unwrap(), a);
    }
    assert_eq!(
        HeadActivation::from_name("relu").unwrap_err().to_string(),
        "head_activation: expected one of [\"sigmoid\", \"identity\", \"softmax\"], got \"relu\""
    );
}

#[test]
fn bad_tensor_shapes_are_named_with_what_was_expected() {
    let m = Lstm::new(3, 5, 2, HeadActivation::Sigmoid, 8).unwrap();
    let s = m.shape();
    let good: Vec<Vec<usize>> = (0..6).map(|k| s.tensor_shape(k)).collect();
    let try_with = |k: usize, shape: &[usize], data: &[f64]| {
        let shapes: Vec<&[usize]> = (0..6)
            .map(|j| if j == k { shape } else { &good[j][..] })
            .collect();
        let t = |j: usize| TensorRef {
            shape: shapes[j],
            data: if j == k { data } else { m.tensor(j) },
        };
        Lstm::from_tensors(&[t(0), t(1), t(2), t(3), t(4), t(5)], m.activation())
            .map(|_| ())
            .unwrap_err()
            .to_string()
    };
    let zeros = vec![0.0; 200];
    assert_eq!(
        try_with(1, &[20], &zeros[..20]),
        "weight_hh_l0: expected a 2-D array, got shape [20]"
    );
    assert_eq!(
        try_with(1, &[19, 5], &zeros[..95]),
        "weight_hh_l0: expected shape (4H, H) with H ≥ 1, got [19, 5]"
    );
    assert_eq!(
        try_with(1, &[0, 0], &[]),
        "weight_hh_l0: expected shape (4H, H) with H ≥ 1, got [0, 0]"
    );
    assert_eq!(
        try_with(2, &[21], &zeros[..21]),
        "bias_ih_l0: expected shape [20] for a 3-5-2 LSTM, got [21]"
    );
    assert_eq!(
        try_with(5, &[2], &zeros[..1]),
        "head.bias: expected 2 values, got 1"
    );
    assert_eq!(
        try_with(0, &[20, 0], &[]),
        "weights: sizes from the shapes are invalid: input_size: must be in 1..=16384, got 0"
    );
    let mut m = m;
    assert_eq!(
        m.set_state(&[0.0; 4], &[0.0; 5]).unwrap_err().to_string(),
        "h: expected 5 values (hidden_size), got 4"
    );
    assert_eq!(
        m.set_state(&[0.0; 5], &[0.0; 6]).unwrap_err().to_string(),
        "c: expected 5 values (hidden_size), got 6"
    );
    assert!(m.set_state(&[0.0; 5], &[f64::NAN; 5]).is_err());
    m.set_state(&[0.25; 5], &[-0.5; 5]).unwrap();
    assert_eq!(m.state(), (&[0.25; 5][..], &[-0.5; 5][..]));
}
