//! Unit tests against a direct, unfused f64 transcription of the equations.

use crate::*;

/// Small deterministic generator (xorshift) so the crate needs no rand dependency.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn frame(&mut self, len: usize) -> Vec<u8> {
        (0..len).map(|_| (self.next() >> 56) as u8).collect()
    }
}

/// Reference model: keeps full images, loops over every tap, f64 throughout.
struct Reference {
    p: LgmdParams,
    h: usize,
    w: usize,
    prev: Option<Vec<f64>>,
    p_hist: Vec<Vec<f64>>, // [P_{f-1}, P_{f-2}, ...]
    last_u: f64,
    last_excitation: f64,
    /// Σ|S| (or Σ|G|) of cells within 1e-3 of a threshold: f32 and f64 may decide
    /// those differently, so they bound the allowed disagreement.
    ambiguous: f64,
}

impl Reference {
    fn new(h: usize, w: usize, p: LgmdParams) -> Self {
        let hist = vec![vec![0.0; h * w]; p.persistence.len().max(1)];
        Self {
            p,
            h,
            w,
            prev: None,
            p_hist: hist,
            last_u: 0.5,
            last_excitation: 0.0,
            ambiguous: 0.0,
        }
    }

    fn step(&mut self, frame: &[u8]) -> f64 {
        let (h, w) = (self.h, self.w);
        let l: Vec<f64> = frame.iter().map(|v| *v as f64).collect();
        let Some(prev) = self.prev.replace(l.clone()) else {
            self.last_excitation = 0.0;
            self.last_u = 0.5;
            return 0.5;
        };
        let mut pf: Vec<f64> = l.iter().zip(&prev).map(|(a, b)| a - b).collect();
        for (coef, past) in self.p.persistence.iter().zip(&self.p_hist) {
            for (x, q) in pf.iter_mut().zip(past) {
                *x += *coef as f64 * q;
            }
        }
        let p_prev = self.p_hist[0].clone();
        let ffi = p_prev.iter().map(|v| v.abs()).sum::<f64>() / (h * w) as f64;
        self.p_hist.rotate_right(1);
        self.p_hist[0] = pf.clone();
        let k = self.p.kernel_size as isize;
        let n = k / 2;
        let mut s = vec![0.0; h * w];
        let tie = |v: f64, t: f64| (v - t).abs() < 1e-3;
        let mut ambiguous = 0.0;
        for y in 0..h as isize {
            for x in 0..w as isize {
                let mut inh = 0.0;
                for i in -n..=n {
                    for j in -n..=n {
                        let (yy, xx) = (y + i, x + j);
                        if yy < 0 || xx < 0 || yy >= h as isize || xx >= w as isize {
                            continue;
                        }
                        let wt = self.p.kernel[((i + n) * k + (j + n)) as usize] as f64;
                        inh += p_prev[(yy * w as isize + xx) as usize] * wt;
                    }
                }
                let idx = (y * w as isize + x) as usize;
                let (pv, w_i) = (pf[idx], self.p.w_i as f64);
                let sv = match self.p.summation {
                    Summation::Rectified => pv.abs() - inh.abs() * w_i,
                    Summation::Canonical => pv - inh * w_i,
                    Summation::Literal => (pv - inh) * w_i,
                };
                let t_r = self.p.threshold as f64;
                let (passes, level) = match self.p.negative_s {
                    NegativeS::Drop => (sv >= t_r, sv),
                    NegativeS::Pass => (sv.abs() >= t_r, sv.abs()),
                };
                s[idx] = if passes { sv } else { 0.0 };
                if tie(level, t_r) {
                    ambiguous += sv.abs();
                }
            }
        }
        let mut excitation: f64 = s.iter().map(|v| v.abs()).sum();
        if self.p.grouping {
            let mut ce = vec![0.0; h * w];
            for y in 0..h as isize {
                for x in 0..w as isize {
                    let mut acc = 0.0;
                    for i in -1..=1 {
                        for j in -1..=1 {
                            let (yy, xx) = (y + i, x + j);
                            if yy >= 0 && xx >= 0 && yy < h as isize && xx < w as isize {
                                acc += s[(yy * w as isize + xx) as usize];
                            }
                        }
                    }
                    ce[(y * w as isize + x) as usize] = acc / 9.0;
                }
            }
            let max_ce = ce.iter().fold(0.0f64, |m, c| m.max(c.abs()));
            let omega = self.p.delta_c as f64 + max_ce / self.p.c_w as f64;
            ambiguous = 0.0;
            excitation = s
                .iter()
                .zip(&ce)
                .map(|(sv, c)| {
                    let g = sv * c / omega;
                    if tie(g * self.p.c_de as f64, self.p.t_de as f64) {
                        ambiguous += g.abs();
                    }
                    if g * self.p.c_de as f64 >= self.p.t_de as f64 {
                        g.abs()
                    } else {
                        0.0
                    }
                })
                .sum();
        }
        if self.p.ffi_threshold.is_some_and(|t| ffi >= t as f64) {
            excitation = 0.0;
        }
        self.last_excitation = excitation;
        self.ambiguous = ambiguous;
        self.last_u = 1.0 / (1.0 + (-excitation / (h * w) as f64).exp());
        self.last_u
    }
}

/// A dark square growing on a textured background: the looming case.
fn looming_frames(h: usize, w: usize, count: usize) -> Vec<Vec<u8>> {
    (0..count)
        .map(|t| {
            let half = 1.0 + t as f64 * 1.5;
            let (cy, cx) = (h as f64 / 2.0, w as f64 / 2.0);
            (0..h * w)
                .map(|i| {
                    let (y, x) = ((i / w) as f64, (i % w) as f64);
                    if (y - cy).abs() < half && (x - cx).abs() < half {
                        20
                    } else {
                        (150 + ((x as usize * 7 + y as usize * 3) % 40)) as u8
                    }
                })
                .collect()
        })
        .collect()
}

fn check_against_reference(params: LgmdParams, h: usize, w: usize, frames: &[Vec<u8>]) {
    let mut fast = Lgmd::new(h, w, params.clone()).unwrap();
    let mut slow = Reference::new(h, w, params);
    for (f, frame) in frames.iter().enumerate() {
        let u = fast.step(FrameRef::new(frame, h, w).unwrap()).unwrap();
        let u_ref = slow.step(frame);
        let (e, e_ref) = (fast.excitation(), slow.last_excitation);
        // f32 against f64: relative 1e-4, with an absolute floor for U near zero.
        assert!(
            (e - e_ref).abs() <= 1e-4 * e_ref.abs() + 1e-2 + slow.ambiguous,
            "frame {f} ({h}x{w}): U = {e}, reference {e_ref}"
        );
        assert!(
            (u - u_ref).abs() < 1e-6,
            "frame {f}: u = {u}, reference {u_ref}"
        );
    }
}

#[test]
fn first_frame_gives_one_half() {
    let mut lgmd = Lgmd::new(4, 6, LgmdParams::cizek2017()).unwrap();
    let frame = vec![200u8; 24];
    assert_eq!(
        lgmd.step(FrameRef::new(&frame, 4, 6).unwrap()).unwrap(),
        0.5
    );
    assert_eq!(lgmd.excitation(), 0.0);
}

#[test]
fn matches_reference_on_random_and_looming_frames() {
    let mut rng = Rng(0x9e3779b97f4a7c15);
    for name in LgmdParams::PRESETS {
        // The stimulus offsets are chosen so that thresholds see real signal.
        for &(h, w) in &[(17, 23), (3, 2), (1, 1), (36, 44)] {
            let random: Vec<Vec<u8>> = (0..5).map(|_| rng.frame(h * w)).collect();
            check_against_reference(LgmdParams::preset(name).unwrap(), h, w, &random);
        }
        check_against_reference(
            LgmdParams::preset(name).unwrap(),
            40,
            48,
            &looming_frames(40, 48, 12),
        );
    }
}

/// Every summation form and negative-S choice on a preset's other parameters.
fn variants(base: &LgmdParams) -> Vec<LgmdParams> {
    let mut out = Vec::new();
    for summation in [
        Summation::Rectified,
        Summation::Canonical,
        Summation::Literal,
    ] {
        for negative_s in [NegativeS::Drop, NegativeS::Pass] {
            out.push(LgmdParams {
                summation,
                negative_s,
                ..base.clone()
            });
        }
    }
    out
}

/// A dark bar of 5 columns moving right by 3 pixels a frame.
fn translating_frames(h: usize, w: usize, count: usize) -> Vec<Vec<u8>> {
    (0..count)
        .map(|t| {
            (0..h * w)
                .map(|i| {
                    let (y, x) = (i / w, i % w);
                    let x0 = 1 + 3 * t;
                    if y >= h / 4 && y < 3 * h / 4 && x >= x0 && x < x0 + 5 {
                        30
                    } else {
                        200
                    }
                })
                .collect()
        })
        .collect()
}

#[test]
fn every_summation_matches_reference() {
    let mut rng = Rng(0x51ed_270b_27e4_b5d3);
    for name in LgmdParams::PRESETS {
        for params in variants(&LgmdParams::preset(name).unwrap()) {
            // Widths that are not whole blocks check the last block's spare lanes.
            for &(h, w) in &[(17, 23), (3, 2), (1, 1), (9, 8), (36, 44)] {
                let random: Vec<Vec<u8>> = (0..5).map(|_| rng.frame(h * w)).collect();
                check_against_reference(params.clone(), h, w, &random);
            }
            check_against_reference(params.clone(), 40, 45, &looming_frames(40, 45, 12));
            check_against_reference(params.clone(), 30, 37, &translating_frames(30, 37, 10));
        }
    }
}

#[test]
fn signed_forms_and_negative_s_change_what_passes() {
    let (h, w) = (40, 48);
    let frames = looming_frames(h, w, 8);
    let run = |params: LgmdParams| -> (f64, Layers) {
        let mut det = Lgmd::new(h, w, params).unwrap();
        let mut peak = 0.0f64;
        for f in &frames {
            det.step(FrameRef::new(f, h, w).unwrap()).unwrap();
            peak = peak.max(det.excitation());
        }
        (peak, det.layers())
    };
    let base = LgmdParams::yue_rind_binocular();
    let (rect, rect_layers) = run(base.clone());
    let (canon, canon_layers) = run(LgmdParams {
        summation: Summation::Canonical,
        ..base.clone()
    });
    let (lit, lit_layers) = run(LgmdParams {
        summation: Summation::Literal,
        ..base.clone()
    });
    // The rectified S is never above the signed one's magnitude, and the signed
    // forms have negative S on a darkening object, which T_r = 15 drops.
    assert!(rect > 0.0 && canon > 0.0 && lit > 0.0);
    assert!(canon < rect && lit < rect, "{rect} {canon} {lit}");
    assert!(canon_layers.s.iter().any(|s| *s < -15.0));
    assert!(lit_layers.s.iter().any(|s| *s < -15.0));
    // The S layer is the form applied to the same P and I, cell by cell.
    assert_eq!(
        (&rect_layers.p, &rect_layers.i),
        (&canon_layers.p, &canon_layers.i)
    );
    assert_eq!(
        (&rect_layers.p, &rect_layers.i),
        (&lit_layers.p, &lit_layers.i)
    );
    for (k, (p, i)) in rect_layers.p.iter().zip(&rect_layers.i).enumerate() {
        assert_eq!(rect_layers.s[k], p.abs() - i.abs() * 0.3);
        assert_eq!(canon_layers.s[k], p - i * 0.3);
        assert_eq!(lit_layers.s[k], (p - i) * 0.3);
    }
    // Letting negative S pass can only add to U without grouping.
    let (canon_pass, _) = run(LgmdParams {
        summation: Summation::Canonical,
        negative_s: NegativeS::Pass,
        ..base.clone()
    });
    assert!(canon_pass > canon);
    // With grouping and T_r = 0, "pass" hands the negative S to the grouping layer.
    let g = LgmdParams::yue_rind2006();
    for summation in [Summation::Rectified, Summation::Canonical] {
        let (drop, _) = run(LgmdParams {
            summation,
            ..g.clone()
        });
        let (pass, layers) = run(LgmdParams {
            summation,
            negative_s: NegativeS::Pass,
            ..g.clone()
        });
        assert!(layers.g.is_some());
        assert_ne!(drop.to_bits(), pass.to_bits(), "{summation:?}");
    }
}

#[test]
fn general_kernel_path_matches_reference() {
    let mut rng = Rng(42);
    let mut params = LgmdParams::cizek2017();
    params.kernel = (0..49).map(|i| ((i * 13) % 7) as f32 * 0.05).collect();
    params.kernel[24] = 0.0;
    params.kernel_size = 7;
    assert!(!params.kernel_is_mirror_symmetric());
    let frames: Vec<Vec<u8>> = (0..4).map(|_| rng.frame(19 * 13)).collect();
    check_against_reference(params, 19, 13, &frames);
}

/// The best variant of this CPU, asked of the CPU itself rather than of
/// [`Isa::detect`], so that a wrong detection cannot pass unnoticed.
fn cpu_best_isa() -> Isa {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx2") {
        return Isa::Avx2;
    }
    Isa::Generic
}

/// Step `lgmd` and return u_f with the variant that actually ran.
fn step_reporting_isa(lgmd: &mut Lgmd, frame: FrameRef<'_, u8>) -> (f64, Isa) {
    crate::simd::LAST_STEP.with(|c| c.set(None));
    let u = lgmd.step(frame).unwrap();
    let ran = crate::simd::LAST_STEP.with(|c| c.get());
    (u, ran.expect("a step records its kernel variant"))
}

#[test]
fn portable_and_avx2_builds_agree_bitwise() {
    let mut rng = Rng(7);
    let (h, w) = (29, 37);
    let looming = looming_frames(h, w, 8);
    let best = cpu_best_isa();
    assert_eq!(Isa::detect(), best);
    for name in LgmdParams::PRESETS {
        for params in variants(&LgmdParams::preset(name).unwrap()) {
            let mut a = Lgmd::new(h, w, params.clone()).unwrap();
            assert_eq!(a.isa(), best);
            let mut b = Lgmd::new(h, w, params).unwrap();
            b.set_isa(Isa::Generic);
            assert_eq!(b.isa(), Isa::Generic);
            let random: Vec<Vec<u8>> = (0..6).map(|_| rng.frame(h * w)).collect();
            for f in random.iter().chain(&looming) {
                let fr = FrameRef::new(f, h, w).unwrap();
                let (ua, ran_a) = step_reporting_isa(&mut a, fr);
                let (ub, ran_b) = step_reporting_isa(&mut b, fr);
                // Two different builds ran (on an AVX2 CPU), not one build twice.
                assert_eq!((ran_a, ran_b), (best, Isa::Generic));
                assert_eq!(ua.to_bits(), ub.to_bits());
                assert_eq!(a.excitation().to_bits(), b.excitation().to_bits());
            }
            assert_eq!(a.layers(), b.layers());
        }
    }
}

#[test]
fn forcing_a_variant_selects_its_build() {
    let (h, w) = (9, 11);
    let frames = looming_frames(h, w, 3);
    let mut lgmd = Lgmd::new(h, w, LgmdParams::cizek2017()).unwrap();
    lgmd.set_isa(Isa::Generic);
    lgmd.set_isa(Isa::Avx2);
    // Forcing AVX2 gives AVX2 exactly when the CPU has it.
    assert_eq!(lgmd.isa(), cpu_best_isa());
    let mut ran = Vec::new();
    for f in &frames {
        ran.push(step_reporting_isa(&mut lgmd, FrameRef::new(f, h, w).unwrap()).1);
    }
    assert_eq!(ran, vec![cpu_best_isa(); 3]);
    lgmd.set_isa(Isa::Generic);
    let f = FrameRef::new(&frames[0], h, w).unwrap();
    assert_eq!(step_reporting_isa(&mut lgmd, f).1, Isa::Generic);
    // The pair and batch forms run the detected variant too.
    let mut bino = BinocularLgmd::new(h, w, LgmdParams::cizek2017(), 0.1).unwrap();
    assert_eq!(bino.left().isa(), cpu_best_isa());
    crate::simd::LAST_STEP.with(|c| c.set(None));
    bino.step(f).unwrap();
    assert_eq!(
        crate::simd::LAST_STEP.with(|c| c.get()),
        Some(cpu_best_isa())
    );
    // So does the derotated pair, whose halves step on a P computed outside.
    let mut derotated =
        crate::DerotatedBinocularLgmd::new(h, w, LgmdParams::cizek2017(), 0.1).unwrap();
    for frame in &frames[..2] {
        crate::simd::LAST_STEP.with(|c| c.set(None));
        derotated
            .step(FrameRef::new(frame, h, w).unwrap(), None)
            .unwrap();
    }
    assert_eq!(
        crate::simd::LAST_STEP.with(|c| c.get()),
        Some(cpu_best_isa())
    );
}

#[test]
fn batch_equals_singles() {
    let (h, w, count) = (12, 15, 5);
    let mut rng = Rng(3);
    let params = LgmdParams::yue_rind_binocular();
    let mut batch = LgmdBatch::new(count, h, w, params.clone()).unwrap();
    // A batch holds at least one detector (n = 0 is refused below).
    assert_eq!((batch.len(), batch.is_empty()), (count, false));
    let mut singles: Vec<Lgmd> = (0..count)
        .map(|_| Lgmd::new(h, w, params.clone()).unwrap())
        .collect();
    let mut out = vec![0.0; count];
    for _ in 0..4 {
        let stack = rng.frame(count * h * w);
        batch.step(&stack, &mut out).unwrap();
        for (k, det) in singles.iter_mut().enumerate() {
            let f = FrameRef::new(&stack[k * h * w..(k + 1) * h * w], h, w).unwrap();
            assert_eq!(det.step(f).unwrap(), out[k]);
        }
    }
}

#[test]
fn binocular_halves_equal_cropped_singles() {
    let (h, w) = (10, 40);
    let params = LgmdParams::cizek2017();
    let mut bino = BinocularLgmd::new(h, w, params.clone(), 0.1).unwrap();
    let hw = bino.half_width();
    assert_eq!(hw, 22);
    let mut left = Lgmd::new(h, hw, params.clone()).unwrap();
    let mut right = Lgmd::new(h, hw, params).unwrap();
    let mut rng = Rng(11);
    for _ in 0..4 {
        let f = rng.frame(h * w);
        let full = FrameRef::new(&f, h, w).unwrap();
        let (ul, ur) = bino.step(full).unwrap();
        let crop = |x0: usize| -> Vec<u8> {
            (0..h)
                .flat_map(|y| f[y * w + x0..y * w + x0 + hw].to_vec())
                .collect()
        };
        let (lf, rf) = (crop(0), crop(w - hw));
        assert_eq!(ul, left.step(FrameRef::new(&lf, h, hw).unwrap()).unwrap());
        assert_eq!(ur, right.step(FrameRef::new(&rf, h, hw).unwrap()).unwrap());
    }
}

#[test]
fn ffi_suppresses_whole_field_change() {
    // Frames alternating between two unrelated random images: mean |P| ≈ 85 ≫ T_FFI.
    let (h, w) = (20, 20);
    let mut rng = Rng(5);
    let mut lgmd = Lgmd::new(h, w, LgmdParams::yue_rind2006()).unwrap();
    for _ in 0..5 {
        let f = rng.frame(h * w);
        lgmd.step(FrameRef::new(&f, h, w).unwrap()).unwrap();
    }
    assert!(lgmd.ffi() > 10.0);
    assert_eq!(lgmd.excitation(), 0.0);
    assert_eq!(lgmd.output(), 0.5);
}

#[test]
fn layers_are_consistent_with_the_excitation() {
    let (h, w) = (40, 48);
    let params = LgmdParams::cizek2017();
    let mut lgmd = Lgmd::new(h, w, params.clone()).unwrap();
    for f in looming_frames(h, w, 6) {
        lgmd.step(FrameRef::new(&f, h, w).unwrap()).unwrap();
    }
    let layers = lgmd.layers();
    let u_from_s: f64 = layers
        .s
        .iter()
        .filter(|s| **s >= params.threshold)
        .map(|s| *s as f64)
        .sum();
    assert!(lgmd.excitation() > 0.0);
    assert!((u_from_s - lgmd.excitation()).abs() <= 1e-4 * lgmd.excitation());
    assert!(layers.g.is_none());
}

#[test]
fn bad_frames_are_rejected_without_changing_state() {
    let mut lgmd = Lgmd::new(4, 4, LgmdParams::cizek2017()).unwrap();
    let ok = vec![1.0f32; 16];
    lgmd.step(FrameRef::new(&ok, 4, 4).unwrap()).unwrap();
    let mut bad = vec![1.0f32; 16];
    bad[5] = f32::NAN;
    let err = lgmd.step(FrameRef::new(&bad, 4, 4).unwrap()).unwrap_err();
    assert!(err.to_string().contains("row 1, column 1"), "{err}");
    assert!(matches!(
        err,
        LgmdError::InvalidInput {
            argument: "frame",
            ..
        }
    ));
    assert_eq!(err.to_string(), format!("frame: {}", err.reason()));
    assert_eq!(lgmd.frames_seen(), 1);
    let err = Lgmd::new(
        4,
        4,
        LgmdParams {
            w_i: -1.0,
            ..LgmdParams::cizek2017()
        },
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            LgmdError::InvalidArgument {
                argument: "w_i",
                ..
            }
        ),
        "{err:?}"
    );
    let wrong = vec![0u8; 20];
    assert!(lgmd.step(FrameRef::new(&wrong, 4, 5).unwrap()).is_err());
    assert!(FrameRef::new(&wrong, 0, 5).is_err());
    assert!(Lgmd::new(0, 5, LgmdParams::cizek2017()).is_err());
    assert!(BinocularLgmd::new(4, 4, LgmdParams::cizek2017(), 1.0).is_err());
    assert!(LgmdBatch::new(0, 4, 4, LgmdParams::cizek2017()).is_err());
}

#[test]
fn reset_restarts_from_a_first_frame() {
    let (h, w) = (40, 48);
    let frames = looming_frames(h, w, 5);
    let mut lgmd = Lgmd::new(h, w, LgmdParams::yue_rind2006()).unwrap();
    let run = |lgmd: &mut Lgmd| -> Vec<f64> {
        frames
            .iter()
            .map(|f| lgmd.step(FrameRef::new(f, h, w).unwrap()).unwrap())
            .collect()
    };
    let first = run(&mut lgmd);
    lgmd.reset();
    assert_eq!(first, run(&mut lgmd));
}

// ───────────────────────────── snapshots ─────────────────────────────

/// Every preset, plus one with all extensions on a 5×5 kernel.
fn snapshot_params() -> Vec<LgmdParams> {
    let mut all = LgmdParams::cizek2017();
    all.persistence = vec![0.3, 0.2];
    all.grouping = true;
    all.ffi_threshold = Some(40.0);
    all.spike_threshold = Some(0.6);
    all.n_ts = 2;
    all.summation = Summation::Literal;
    all.negative_s = NegativeS::Pass;
    let mut v: Vec<LgmdParams> = LgmdParams::PRESETS
        .iter()
        .map(|n| LgmdParams::preset(n).unwrap())
        .collect();
    v.push(all);
    v.push(LgmdParams {
        summation: Summation::Canonical,
        negative_s: NegativeS::Pass,
        ..LgmdParams::yue_rind2006()
    });
    v
}

/// Bytes of a version-1 snapshot: the `kind` header with version 1, and the
/// parameters without the two bytes version 2 added after `n_ts`.
fn as_version_1(v2: &[u8], kind: &str, params: &LgmdParams) -> Vec<u8> {
    let header = |k: &str| 8 + 8 + k.len() + 4;
    let params_len = params.snapshot().len() - header("LgmdParams");
    let (h, at) = (header(kind), header(kind) + params_len - 2);
    let mut v1 = v2[..h].to_vec();
    v1[h - 4..h].copy_from_slice(&1u32.to_le_bytes());
    v1.extend_from_slice(&v2[h..at]);
    v1.extend_from_slice(&v2[at + 2..]);
    v1
}

#[test]
fn version_1_snapshots_read_as_rectified_and_drop() {
    let (h, w) = (9, 13);
    let mut rng = Rng(17);
    let frames: Vec<Vec<u8>> = (0..6).map(|_| rng.frame(h * w)).collect();
    for params in [LgmdParams::cizek2017(), LgmdParams::yue_rind2006()] {
        let v1 = as_version_1(&params.snapshot(), "LgmdParams", &params);
        assert_eq!(LgmdParams::from_snapshot(&v1).unwrap(), params);
        let mut det = Lgmd::new(h, w, params.clone()).unwrap();
        for f in &frames[..3] {
            det.step(FrameRef::new(f, h, w).unwrap()).unwrap();
        }
        let v1 = as_version_1(&det.snapshot(), "Lgmd", &params);
        let mut copy = Lgmd::from_snapshot(&v1).unwrap();
        same_detector(&det, &copy);
        for f in &frames[3..] {
            let fr = FrameRef::new(f, h, w).unwrap();
            assert_eq!(
                det.step(fr).unwrap().to_bits(),
                copy.step(fr).unwrap().to_bits()
            );
        }
    }
    // A version-2 snapshot with a form code out of range is refused.
    let mut bad = LgmdParams::cizek2017().snapshot();
    let n = bad.len();
    bad[n - 2] = 3;
    let err = LgmdParams::from_snapshot(&bad).unwrap_err();
    assert!(err.reason().contains("summation"), "{err}");
    bad[n - 2] = 0;
    bad[n - 1] = 2;
    let err = LgmdParams::from_snapshot(&bad).unwrap_err();
    assert!(err.reason().contains("negative_s"), "{err}");
}

#[test]
fn summation_names_round_trip_and_bad_names_are_refused() {
    for name in Summation::NAMES {
        assert_eq!(Summation::from_name(name).unwrap().name(), name);
    }
    for name in NegativeS::NAMES {
        assert_eq!(NegativeS::from_name(name).unwrap().name(), name);
    }
    let err = Summation::from_name("signed").unwrap_err();
    assert_eq!(err.argument(), "summation");
    assert!(err.reason().contains("canonical"), "{err}");
    assert_eq!(
        NegativeS::from_name("keep").unwrap_err().argument(),
        "negative_s"
    );
    for p in LgmdParams::PRESETS.map(|n| LgmdParams::preset(n).unwrap()) {
        assert_eq!(
            (p.summation, p.negative_s),
            (Summation::Rectified, NegativeS::Drop)
        );
    }
}

fn same_detector(a: &Lgmd, b: &Lgmd) {
    assert_eq!(a.output().to_bits(), b.output().to_bits());
    assert_eq!(a.excitation().to_bits(), b.excitation().to_bits());
    assert_eq!(a.ffi().to_bits(), b.ffi().to_bits());
    assert_eq!((a.spike(), a.collision()), (b.spike(), b.collision()));
    assert_eq!(a.frames_seen(), b.frames_seen());
    assert_eq!(a.params(), b.params());
    assert_eq!(a.layers(), b.layers());
}

#[test]
fn restored_detectors_continue_bit_identically() {
    let (h, w) = (13, 21);
    let mut rng = Rng(11);
    let looming = looming_frames(h, w, 12);
    for params in snapshot_params() {
        for before in [0, 1, 2, 5] {
            let mut det = Lgmd::new(h, w, params.clone()).unwrap();
            for k in 0..before {
                let f = if k % 2 == 0 {
                    rng.frame(h * w)
                } else {
                    looming[k].clone()
                };
                det.step(FrameRef::new(&f, h, w).unwrap()).unwrap();
            }
            let mut copy = Lgmd::from_snapshot(&det.snapshot()).unwrap();
            same_detector(&det, &copy);
            for f in looming[before..before + 6].iter() {
                let frame = FrameRef::new(f, h, w).unwrap();
                assert_eq!(
                    det.step(frame).unwrap().to_bits(),
                    copy.step(frame).unwrap().to_bits(),
                    "{} after {before} frames",
                    params.preset
                );
                same_detector(&det, &copy);
            }
        }
    }
    for p in snapshot_params() {
        assert_eq!(LgmdParams::from_snapshot(&p.snapshot()).unwrap(), p);
    }
}

#[test]
fn restored_pairs_and_batches_continue_bit_identically() {
    let (h, w) = (12, 30);
    let mut rng = Rng(5);
    let frames: Vec<Vec<u8>> = (0..10).map(|_| rng.frame(h * w)).collect();
    let mut extras = LgmdParams::cizek2017();
    extras.grouping = true;
    extras.ffi_threshold = Some(60.0);
    extras.spike_threshold = Some(0.5);
    let shift = [1.0, 0.02, 0.7, -0.01, 1.0, 0.3, 0.0, 0.0, 1.0];
    for params in [LgmdParams::cizek2017(), extras] {
        let mut bi = BinocularLgmd::new(h, w, params.clone(), 0.2).unwrap();
        let mut de = DerotatedBinocularLgmd::new(h, w, params.clone(), 0.2).unwrap();
        let mut batch = LgmdBatch::new(3, h, w, params).unwrap();
        let stack =
            |k: usize| -> Vec<u8> { (0..3).flat_map(|j| frames[(k + j) % 10].clone()).collect() };
        let mut out = [0.0; 3];
        for (k, f) in frames[..4].iter().enumerate() {
            let frame = FrameRef::new(f, h, w).unwrap();
            bi.step(frame).unwrap();
            de.step(frame, (k % 2 == 1).then_some(&shift)).unwrap();
            batch.step(&stack(k), &mut out).unwrap();
        }
        let mut bi2 = BinocularLgmd::from_snapshot(&bi.snapshot()).unwrap();
        let mut de2 = DerotatedBinocularLgmd::from_snapshot(&de.snapshot()).unwrap();
        let mut batch2 = LgmdBatch::from_snapshot(&batch.snapshot()).unwrap();
        assert_eq!(
            (bi2.half_width(), bi2.overlap()),
            (bi.half_width(), bi.overlap())
        );
        assert_eq!(de2.valid_fraction(), de.valid_fraction());
        let mut out2 = [0.0; 3];
        for (k, f) in frames[4..].iter().enumerate() {
            let frame = FrameRef::new(f, h, w).unwrap();
            assert_eq!(bi.step(frame).unwrap(), bi2.step(frame).unwrap());
            let hom = (k % 2 == 0).then_some(&shift);
            assert_eq!(de.step(frame, hom).unwrap(), de2.step(frame, hom).unwrap());
            assert_eq!(de.valid_fraction(), de2.valid_fraction());
            batch.step(&stack(k + 4), &mut out).unwrap();
            batch2.step(&stack(k + 4), &mut out2).unwrap();
            assert_eq!(out.map(f64::to_bits), out2.map(f64::to_bits));
            for (a, b) in [(bi.left(), bi2.left()), (bi.right(), bi2.right())] {
                same_detector(a, b);
            }
            for (a, b) in [(de.left(), de2.left()), (de.right(), de2.right())] {
                same_detector(a, b);
            }
            for (a, b) in batch.detectors().iter().zip(batch2.detectors()) {
                same_detector(a, b);
            }
        }
    }
}

#[test]
fn corrupt_snapshots_are_errors_naming_state() {
    let (h, w) = (4, 6);
    let mut rng = Rng(3);
    let mut det = Lgmd::new(h, w, LgmdParams::yue_rind2006()).unwrap();
    for _ in 0..3 {
        det.step(FrameRef::new(&rng.frame(h * w), h, w).unwrap())
            .unwrap();
    }
    let bytes = det.snapshot();
    for cut in 0..bytes.len() {
        let err = Lgmd::from_snapshot(&bytes[..cut]).unwrap_err();
        assert_eq!(err.argument(), "state", "{err}");
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(Lgmd::from_snapshot(&longer).is_err());
    // Any single corrupted byte is refused or gives a detector that steps safely.
    let frame = rng.frame(h * w);
    for k in 0..bytes.len() {
        for v in [0x00, 0x7f, 0xff] {
            let mut bad = bytes.clone();
            bad[k] = v;
            match Lgmd::from_snapshot(&bad) {
                Ok(mut d) => {
                    if d.height() == h && d.width() == w {
                        d.step(FrameRef::new(&frame, h, w).unwrap()).unwrap();
                    }
                }
                Err(e) => assert_eq!(e.argument(), "state", "{e}"),
            }
        }
    }
    let pair = BinocularLgmd::new(h, w, LgmdParams::cizek2017(), 0.1).unwrap();
    let err = Lgmd::from_snapshot(&pair.snapshot()).unwrap_err();
    assert!(err.reason().contains("snapshot of BinocularLgmd"), "{err}");
    let err = LgmdBatch::from_snapshot(b"BIOAVOID").unwrap_err();
    assert_eq!(err.argument(), "state");
    let err = DerotatedBinocularLgmd::from_snapshot(&[]).unwrap_err();
    assert!(err.reason().contains("not a bioavoid snapshot"), "{err}");
}

#[test]
fn negative_or_non_finite_kernel_weights_are_refused() {
    // An off-centre weight (the corner) that is negative, NaN or infinite.
    for (bad, shown) in [
        (-0.25f32, "-0.25"),
        (f32::NAN, "NaN"),
        (f32::INFINITY, "inf"),
    ] {
        let mut p = LgmdParams::cizek2017();
        p.kernel[0] = bad;
        let want = format!("kernel: weights must be finite and ≥ 0, got {shown}");
        assert_eq!(p.validate().unwrap_err().to_string(), want);
        let err = Lgmd::new(4, 4, p).unwrap_err();
        assert_eq!(err.to_string(), want);
        assert_eq!(err.argument(), "kernel");
    }
    // Zero and positive off-centre weights stay valid.
    let mut p = LgmdParams::cizek2017();
    p.kernel[0] = 0.0;
    p.kernel[1] = 3.0;
    p.validate().unwrap();
}

#[test]
fn pairs_refuse_frames_of_the_wrong_height_or_width() {
    let (h, w) = (6, 10);
    let params = LgmdParams::cizek2017();
    let mut bino = BinocularLgmd::new(h, w, params.clone(), 0.1).unwrap();
    let mut derot = DerotatedBinocularLgmd::new(h, w, params, 0.1).unwrap();
    let ok = vec![7u8; h * w];
    bino.step(FrameRef::new(&ok, h, w).unwrap()).unwrap();
    derot.step(FrameRef::new(&ok, h, w).unwrap(), None).unwrap();
    // Each wrong shape differs in one dimension only.
    for (fh, fw) in [(h + 1, w), (h - 1, w), (h, w + 1), (h, w - 1)] {
        let f = vec![9u8; fh * fw];
        let frame = FrameRef::new(&f, fh, fw).unwrap();
        let want = format!(
            "frame: expected shape ({h}, {w}) as given to the constructor, got ({fh}, {fw})"
        );
        let err = bino.step(frame).unwrap_err();
        assert_eq!(err.to_string(), want);
        assert!(matches!(err, LgmdError::InvalidInput { .. }), "{err:?}");
        let err = derot.step(frame, None).unwrap_err();
        assert_eq!(err.to_string(), want);
        assert!(matches!(err, LgmdError::InvalidInput { .. }), "{err:?}");
    }
    // Nothing was stepped by the refused frames.
    assert_eq!(bino.left().frames_seen(), 1);
    assert_eq!(bino.right().frames_seen(), 1);
    assert_eq!(derot.left().frames_seen(), 1);
}

#[test]
fn spikes_count_to_a_latched_collision_and_ffi_is_the_mean_change() {
    let (h, w) = (12, 16);
    let mut params = LgmdParams::cizek2017();
    params.ffi_threshold = Some(1e9); // computed, never suppressing
    params.spike_threshold = Some(0.75);
    params.n_ts = 3;
    let mut lgmd = Lgmd::new(h, w, params).unwrap();
    let mut rng = Rng(21);
    let f: Vec<Vec<u8>> = (0..6).map(|_| rng.frame(h * w)).collect();
    // A repeated frame has P = 0: u = 1/2, no spike; a new random one saturates u.
    let seq = [&f[0], &f[1], &f[2], &f[2], &f[3], &f[4], &f[5], &f[5]];
    let spikes = [false, true, true, false, true, true, true, false];
    let collided = [false, false, false, false, false, false, true, true];
    for (k, frame) in seq.iter().enumerate() {
        let u = lgmd.step(FrameRef::new(frame, h, w).unwrap()).unwrap();
        assert_eq!(u >= 0.75, spikes[k], "{k}: {u}");
        assert_eq!(lgmd.spike(), spikes[k], "{k}");
        assert_eq!(lgmd.collision(), collided[k], "{k}");
        // F_f = Σ|P_{f−1}|/n_cell with P_{f−1} = L_{f−1} − L_{f−2} (zero before).
        let want = if k >= 2 {
            seq[k - 1]
                .iter()
                .zip(seq[k - 2].iter())
                .map(|(a, b)| (f64::from(*a) - f64::from(*b)).abs())
                .sum::<f64>()
                / (h * w) as f64
        } else {
            0.0
        };
        assert!(
            (lgmd.ffi() - want).abs() < 1e-9,
            "{k}: {} vs {want}",
            lgmd.ffi()
        );
    }
    lgmd.reset();
    assert!(!lgmd.collision() && !lgmd.spike());
    assert_eq!(
        (lgmd.output(), lgmd.excitation(), lgmd.ffi()),
        (0.5, 0.0, 0.0)
    );
    // Without a spike threshold nothing spikes.
    let mut quiet = Lgmd::new(h, w, LgmdParams::cizek2017()).unwrap();
    for frame in &f {
        quiet.step(FrameRef::new(frame, h, w).unwrap()).unwrap();
        assert!(!quiet.spike() && !quiet.collision());
        assert_eq!(quiet.ffi(), 0.0);
    }
    assert!(quiet.output() > 0.75);
}

#[test]
fn memory_bytes_counts_every_buffer() {
    // Rows padded to whole 8-pixel blocks plus the kernel margins n on each side.
    for (name, h, w) in [("cizek2017", 10usize, 13usize), ("yue_rind2006", 7, 20)] {
        let p = LgmdParams::preset(name).unwrap();
        let n = p.kernel_size / 2;
        let pw = w.div_ceil(8) * 8 + 2 * n;
        let history = 1 + p.persistence.len().max(1);
        let grid = if p.grouping { h * w } else { 0 };
        let floats = h * w + history * (h + 2 * n) * pw + 2 * grid + n * pw;
        let lgmd = Lgmd::new(h, w, p).unwrap();
        assert_eq!(
            lgmd.memory_bytes(),
            std::mem::size_of::<Lgmd>() + 4 * floats,
            "{name}"
        );
    }
}

#[test]
fn the_grouping_layer_sums_to_the_excitation() {
    // With grouping, U_f is Σ|G̃| (Yue & Rind 2006): layers() recomputes G̃ on its own.
    let (h, w) = (40, 48);
    // The preset's grouping threshold, and a low one that most cells pass.
    for (c_de, t_de) in [(0.5, 15.0), (0.25, 2.0)] {
        let mut params = LgmdParams::yue_rind2006();
        (params.ffi_threshold, params.c_de, params.t_de) = (None, c_de, t_de);
        let mut lgmd = Lgmd::new(h, w, params).unwrap();
        let mut checked = 0;
        for f in looming_frames(h, w, 8) {
            lgmd.step(FrameRef::new(&f, h, w).unwrap()).unwrap();
            let g = lgmd.layers().g.expect("grouping on");
            let total: f64 = g.iter().map(|v| f64::from(*v)).sum();
            let u = lgmd.excitation();
            assert!(
                (total - u).abs() <= 1e-4 * u.max(1.0),
                "{t_de}: {total} vs {u}"
            );
            checked += usize::from(u > 0.0);
        }
        assert!(checked >= 3, "{checked}");
    }
}
