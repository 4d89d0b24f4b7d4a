//! Row kernels of the pipeline: photoreceptor, lateral inhibition, summation.
//!
//! All of them work on one image row at a time so that the layers are fused:
//! a frame is read once, P_f is written once, and I_f / S_f never exist as whole
//! images in the hot path. Every loop is written over plain slices in a shape
//! LLVM vectorises; the caller compiles them twice (SSE2 baseline and AVX2,
//! chosen at run time). No fused multiply-add is used, so both builds give the
//! same bits.

use crate::params::LgmdParams;

/// Lanes of the explicit reductions. Fixed (not the SIMD width) so that sums
/// are bit-identical whichever instruction set runs them.
const LANES: usize = 16;

/// How the inhibition convolution (seed 000 eq. 2) is evaluated.
#[derive(Clone, Debug)]
pub(crate) enum InhibitionPlan {
    /// Kernel with w(i, j) = w(i, −j) = w(−i, j): rows ±di are added first, then
    /// columns ±k, so each distinct (di, k) weight costs one multiply.
    /// `rows[d] = (di, [(k, w), ...])` with non-zero weights only.
    Mirror { rows: Vec<(usize, Vec<(usize, f32)>)> },
    /// Any other kernel: one multiply-add per non-zero tap (di, dj, w).
    General { taps: Vec<(isize, isize, f32)> },
}

impl InhibitionPlan {
    pub(crate) fn new(params: &LgmdParams) -> Self {
        let k = params.kernel_size;
        let n = params.radius();
        let w = |di: isize, dj: isize| {
            params.kernel[(n as isize + di) as usize * k + (n as isize + dj) as usize]
        };
        if params.kernel_is_mirror_symmetric() {
            let rows = (0..=n)
                .map(|di| {
                    let terms = (0..=n)
                        .map(|kk| (kk, w(di as isize, kk as isize)))
                        .filter(|(_, weight)| *weight != 0.0)
                        .collect::<Vec<_>>();
                    (di, terms)
                })
                .filter(|(_, terms)| !terms.is_empty())
                .collect();
            Self::Mirror { rows }
        } else {
            let n = n as isize;
            let mut taps = Vec::new();
            for di in -n..=n {
                for dj in -n..=n {
                    let weight = w(di, dj);
                    if weight != 0.0 {
                        taps.push((di, dj, weight));
                    }
                }
            }
            Self::General { taps }
        }
    }
}

/// I_f for output row `y` (seed 000 eq. 2): `out[x] = Σ w(di, dj)·P_{f−1}(y+di, x+dj)`
/// with zero padding. `p_prev` is zero-padded by `n` on every side, row pitch `pw`.
/// `scratch` holds `pw` values.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn inhibition_row(
    plan: &InhibitionPlan,
    p_prev: &[f32],
    pw: usize,
    n: usize,
    y: usize,
    width: usize,
    out: &mut [f32],
    scratch: &mut [f32],
) {
    let out = &mut out[..width];
    out.fill(0.0);
    let padded_row = |r: usize| &p_prev[r * pw..(r + 1) * pw];
    match plan {
        InhibitionPlan::Mirror { rows } => {
            for (di, terms) in rows {
                let v: &[f32] = if *di == 0 {
                    padded_row(y + n)
                } else {
                    let (above, below) = (padded_row(y + n - di), padded_row(y + n + di));
                    for ((s, a), b) in scratch.iter_mut().zip(above).zip(below) {
                        *s = a + b;
                    }
                    &scratch[..pw]
                };
                for &(k, w) in terms {
                    if k == 0 {
                        for (o, c) in out.iter_mut().zip(&v[n..n + width]) {
                            *o += w * c;
                        }
                    } else {
                        let left = &v[n - k..n - k + width];
                        let right = &v[n + k..n + k + width];
                        for ((o, l), r) in out.iter_mut().zip(left).zip(right) {
                            *o += w * (l + r);
                        }
                    }
                }
            }
        }
        InhibitionPlan::General { taps } => {
            for &(di, dj, w) in taps {
                let r = (y + n).wrapping_add_signed(di);
                let c0 = n.wrapping_add_signed(dj);
                let src = &padded_row(r)[c0..c0 + width];
                for (o, s) in out.iter_mut().zip(src) {
                    *o += w * s;
                }
            }
        }
    }
}

/// S_f = |P_f| − |I_f|·W_I (seed 000 eqs. 4–5) and S'_f = S_f if S_f ≥ T_r else 0
/// (eq. 6); returns Σ S'_f over the row (eq. 7; S' ≥ 0 since T_r ≥ 0). When
/// `s_out` is given, S'_f is stored there (the grouping layer needs it).
#[inline(always)]
pub(crate) fn summation_row(
    p_row: &[f32],
    inh_row: &[f32],
    w_i: f32,
    t_r: f32,
    s_out: Option<&mut [f32]>,
) -> f32 {
    let width = p_row.len();
    let inh_row = &inh_row[..width];
    let pass = |p: f32, i: f32| {
        let s = p.abs() - i.abs() * w_i;
        if s >= t_r {
            s
        } else {
            0.0
        }
    };
    match s_out {
        None => {
            let mut acc = [0.0f32; LANES];
            let pc = p_row.chunks_exact(LANES);
            let ic = inh_row.chunks_exact(LANES);
            let (p_tail, i_tail) = (pc.remainder(), ic.remainder());
            for (p, i) in pc.zip(ic) {
                for l in 0..LANES {
                    acc[l] += pass(p[l], i[l]);
                }
            }
            let mut tail = 0.0f32;
            for (p, i) in p_tail.iter().zip(i_tail) {
                tail += pass(*p, *i);
            }
            acc.iter().sum::<f32>() + tail
        }
        Some(s_out) => {
            let s_out = &mut s_out[..width];
            for ((s, p), i) in s_out.iter_mut().zip(p_row).zip(inh_row) {
                *s = pass(*p, *i);
            }
            lane_sum(s_out)
        }
    }
}

/// Raw S_f = |P_f| − |I_f|·W_I, unthresholded (for `layers()`).
pub(crate) fn raw_summation_row(p_row: &[f32], inh_row: &[f32], w_i: f32, s_out: &mut [f32]) {
    for ((s, p), i) in s_out.iter_mut().zip(p_row).zip(inh_row) {
        *s = p.abs() - i.abs() * w_i;
    }
}

/// Σ|x| in a fixed lane order.
#[inline(always)]
pub(crate) fn lane_abs_sum(x: &[f32]) -> f32 {
    let mut acc = [0.0f32; LANES];
    let chunks = x.chunks_exact(LANES);
    let tail: f32 = chunks.remainder().iter().map(|v| v.abs()).sum();
    for c in chunks {
        for l in 0..LANES {
            acc[l] += c[l].abs();
        }
    }
    acc.iter().sum::<f32>() + tail
}

/// Σx in a fixed lane order.
#[inline(always)]
pub(crate) fn lane_sum(x: &[f32]) -> f32 {
    let mut acc = [0.0f32; LANES];
    let chunks = x.chunks_exact(LANES);
    let tail: f32 = chunks.remainder().iter().sum();
    for c in chunks {
        for l in 0..LANES {
            acc[l] += c[l];
        }
    }
    acc.iter().sum::<f32>() + tail
}
