//! One LGMD detector: photoreceptor → excitation/inhibition → summation →
//! optional grouping → LGMD cell → optional FFI and spikes.

use crate::error::LgmdError;
use crate::frame::{FrameRef, Pixel};
use crate::inhibition::{
    inhibition_row, lane_abs_sum, lane_sum, raw_summation_row, summation_row, InhibitionPlan,
};
use crate::params::LgmdParams;

/// The layers of the last step, full frames, row-major (height × width).
#[derive(Clone, Debug, PartialEq)]
pub struct Layers {
    /// P_f, the photoreceptor layer (seed 000 eq. 1, plus persistence).
    pub p: Vec<f32>,
    /// I_f, the inhibition layer (eq. 2).
    pub i: Vec<f32>,
    /// S_f = |P_f| − |I_f|·W_I before the threshold (eq. 5).
    pub s: Vec<f32>,
    /// G̃_f, the grouping layer after its threshold (Yue & Rind 2006), when enabled.
    pub g: Option<Vec<f32>>,
}

/// A single LGMD looming detector over (height, width) frames.
///
/// Seed 000 eqs. (1)–(8): P_f = L_f − L_{f−1}; I_f = P_{f−1} ⊛ w_I (zero padding,
/// centre 0); E = |P_f|; S_f = E − |I_f|·W_I; S'_f = S_f·[S_f ≥ T_r];
/// U_f = Σ|S'_f|; u_f = 1/(1 + exp(−U_f/n_cell)). On the first frame P = 0, so u = 0.5.
#[derive(Clone, Debug)]
pub struct Lgmd {
    params: LgmdParams,
    plan: InhibitionPlan,
    height: usize,
    width: usize,
    /// Kernel radius n; the P buffers are padded by n on every side.
    n: usize,
    /// Padded row pitch, width + 2n.
    pw: usize,
    prev_frame: Vec<f32>,
    /// history[0] = P_f, history[1] = P_{f−1}, ... (padded, zero borders).
    history: Vec<Vec<f32>>,
    /// S'_f, stored only when grouping is on.
    s_buf: Vec<f32>,
    /// Ce_f, stored only when grouping is on.
    ce_buf: Vec<f32>,
    inh_row: Vec<f32>,
    scratch: Vec<f32>,
    frames_seen: u64,
    /// Σ|P_f| of the last step, so that the next step's FFI needs no extra pass.
    last_abs_p_sum: f64,
    excitation: f64,
    output: f64,
    ffi: f64,
    spike: bool,
    consecutive_spikes: u32,
    collision: bool,
    use_avx2: bool,
}

impl Lgmd {
    /// A detector for frames of `height` × `width` pixels.
    pub fn new(height: usize, width: usize, params: LgmdParams) -> Result<Self, LgmdError> {
        params.validate()?;
        if height == 0 {
            return Err(LgmdError::param("height", "must be ≥ 1".into()));
        }
        if width == 0 {
            return Err(LgmdError::param("width", "must be ≥ 1".into()));
        }
        let n = params.radius();
        let pw = width + 2 * n;
        let padded = (height + 2 * n) * pw;
        let history_len = 1 + params.persistence.len().max(1);
        let grid = if params.grouping { height * width } else { 0 };
        Ok(Self {
            plan: InhibitionPlan::new(&params),
            height,
            width,
            n,
            pw,
            prev_frame: vec![0.0; height * width],
            history: vec![vec![0.0; padded]; history_len],
            s_buf: vec![0.0; grid],
            ce_buf: vec![0.0; grid],
            inh_row: vec![0.0; width],
            scratch: vec![0.0; pw],
            frames_seen: 0,
            last_abs_p_sum: 0.0,
            excitation: 0.0,
            output: 0.5,
            ffi: 0.0,
            spike: false,
            consecutive_spikes: 0,
            collision: false,
            use_avx2: detect_avx2(),
            params,
        })
    }

    pub fn params(&self) -> &LgmdParams {
        &self.params
    }
    pub fn height(&self) -> usize {
        self.height
    }
    pub fn width(&self) -> usize {
        self.width
    }
    /// Number of cells n_cell (pixels).
    pub fn n_cell(&self) -> usize {
        self.height * self.width
    }
    /// U_f of the last step (seed 000 eq. 7), or of the grouping layer when enabled.
    pub fn excitation(&self) -> f64 {
        self.excitation
    }
    /// u_f of the last step (seed 000 eq. 8).
    pub fn output(&self) -> f64 {
        self.output
    }
    /// F_f = Σ|P_{f−1}|/n_cell of the last step (the FFI cell's value).
    pub fn ffi(&self) -> f64 {
        self.ffi
    }
    /// Whether the last step spiked (u_f ≥ T_sp); false without a spike threshold.
    pub fn spike(&self) -> bool {
        self.spike
    }
    /// Whether `n_ts` consecutive spikes have been seen (latched until `reset`).
    pub fn collision(&self) -> bool {
        self.collision
    }
    /// Frames stepped since construction or the last reset.
    pub fn frames_seen(&self) -> u64 {
        self.frames_seen
    }

    /// Use only the portable (SSE2) build of the kernels. Results are bit-identical
    /// to the AVX2 build; this exists so tests can show it.
    #[doc(hidden)]
    pub fn force_portable(&mut self) {
        self.use_avx2 = false;
    }

    /// Forget all frames: the next step is a first frame again.
    pub fn reset(&mut self) {
        self.prev_frame.fill(0.0);
        for h in &mut self.history {
            h.fill(0.0);
        }
        self.s_buf.fill(0.0);
        self.ce_buf.fill(0.0);
        self.frames_seen = 0;
        self.last_abs_p_sum = 0.0;
        self.excitation = 0.0;
        self.output = 0.5;
        self.ffi = 0.0;
        self.spike = false;
        self.consecutive_spikes = 0;
        self.collision = false;
    }

    /// Feed one frame; returns u_f.
    pub fn step<T: Pixel>(&mut self, frame: FrameRef<'_, T>) -> Result<f64, LgmdError> {
        self.check_frame(&frame)?;
        Ok(self.step_checked(frame))
    }

    /// Shape and finiteness checks, done before any state changes.
    pub(crate) fn check_frame<T: Pixel>(&self, frame: &FrameRef<'_, T>) -> Result<(), LgmdError> {
        if frame.height() != self.height || frame.width() != self.width {
            return Err(LgmdError::input(
                "frame",
                format!(
                    "expected shape ({}, {}) as given to the constructor, got ({}, {})",
                    self.height,
                    self.width,
                    frame.height(),
                    frame.width()
                ),
            ));
        }
        frame.check_finite("frame")
    }

    pub(crate) fn step_checked<T: Pixel>(&mut self, frame: FrameRef<'_, T>) -> f64 {
        #[cfg(target_arch = "x86_64")]
        if self.use_avx2 {
            // SAFETY: use_avx2 is only true when the CPU reported AVX2 at run time.
            return unsafe { self.step_avx2(frame) };
        }
        self.step_impl(frame)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn step_avx2<T: Pixel>(&mut self, frame: FrameRef<'_, T>) -> f64 {
        self.step_impl(frame)
    }

    #[inline(always)]
    fn step_impl<T: Pixel>(&mut self, frame: FrameRef<'_, T>) -> f64 {
        let (h, w, n, pw) = (self.height, self.width, self.n, self.pw);
        if self.frames_seen == 0 {
            for y in 0..h {
                for (d, s) in self.prev_frame[y * w..(y + 1) * w]
                    .iter_mut()
                    .zip(frame.row(y))
                {
                    *d = s.to_f32();
                }
            }
            self.frames_seen = 1;
            self.last_abs_p_sum = 0.0;
            return self.finish(0.0, 0.0);
        }
        self.frames_seen += 1;
        // The oldest P buffer becomes P_f; history[1] is now P_{f−1}.
        self.history.rotate_right(1);
        let n_cell = (h * w) as f64;
        let ffi = self.last_abs_p_sum / n_cell;
        let suppressed = self.params.ffi_threshold.is_some_and(|t| ffi >= t as f64);
        let grouping = self.params.grouping;
        let (w_i, t_r) = (self.params.w_i, self.params.threshold);
        let (current, older) = self.history.split_first_mut().expect("history has ≥ 2 buffers");
        let p_prev: &[f32] = &older[0];
        let persistence = &self.params.persistence;
        let mut abs_p_sum = 0.0f64;
        let mut s_sum = 0.0f64;
        for y in 0..h {
            // Photoreceptor row: P_f = L_f − L_{f−1} + Σ p_i·P_{f−i} (eq. 1).
            let row_start = (y + n) * pw + n;
            let p_row = &mut current[row_start..row_start + w];
            let prev = &mut self.prev_frame[y * w..(y + 1) * w];
            for ((p, l_prev), l) in p_row.iter_mut().zip(prev.iter_mut()).zip(frame.row(y)) {
                let l = l.to_f32();
                *p = l - *l_prev;
                *l_prev = l;
            }
            for (coef, past) in persistence.iter().zip(older.iter()) {
                for (p, q) in p_row.iter_mut().zip(&past[row_start..row_start + w]) {
                    *p += coef * q;
                }
            }
            abs_p_sum += lane_abs_sum(p_row) as f64;
            if suppressed {
                continue;
            }
            inhibition_row(
                &self.plan,
                p_prev,
                pw,
                n,
                y,
                w,
                &mut self.inh_row,
                &mut self.scratch,
            );
            let s_out = grouping.then(|| &mut self.s_buf[y * w..(y + 1) * w]);
            s_sum += summation_row(p_row, &self.inh_row, w_i, t_r, s_out) as f64;
        }
        self.last_abs_p_sum = abs_p_sum;
        let excitation = if suppressed {
            0.0
        } else if grouping {
            self.group()
        } else {
            s_sum
        };
        self.finish(excitation, ffi)
    }

    /// Grouping layer (Yue & Rind 2006): Ce = 3×3 mean of S' (zero padding),
    /// ω = Δc + max|Ce|/C_w, G = S'·Ce/ω, G̃ = G where G·C_de ≥ T_de; returns Σ|G̃|.
    #[inline(always)]
    fn group(&mut self) -> f64 {
        box_mean_3x3(&self.s_buf, self.height, self.width, &mut self.ce_buf);
        let max_ce = self.ce_buf.iter().fold(0.0f32, |m, c| m.max(c.abs()));
        let omega = self.params.delta_c + max_ce / self.params.c_w;
        let (c_de, t_de) = (self.params.c_de, self.params.t_de);
        let mut total = 0.0f64;
        for (s_row, ce_row) in self
            .s_buf
            .chunks_exact(self.width)
            .zip(self.ce_buf.chunks_exact_mut(self.width))
        {
            // ce_row is reused as the G̃ row.
            for (ce, s) in ce_row.iter_mut().zip(s_row) {
                let g = s * *ce / omega;
                *ce = if g * c_de >= t_de { g.abs() } else { 0.0 };
            }
            total += lane_sum(ce_row) as f64;
        }
        total
    }

    fn finish(&mut self, excitation: f64, ffi: f64) -> f64 {
        self.excitation = excitation;
        self.ffi = ffi;
        self.output = 1.0 / (1.0 + (-excitation / self.n_cell() as f64).exp());
        if let Some(t_sp) = self.params.spike_threshold {
            self.spike = self.output >= t_sp as f64;
            self.consecutive_spikes = if self.spike {
                self.consecutive_spikes.saturating_add(1)
            } else {
                0
            };
            self.collision |= self.consecutive_spikes >= self.params.n_ts;
        }
        self.output
    }

    /// The layers of the last step, recomputed from the stored P_f and P_{f−1}
    /// (the hot path keeps no full I or S images).
    pub fn layers(&self) -> Layers {
        let (h, w, n, pw) = (self.height, self.width, self.n, self.pw);
        let mut p = vec![0.0f32; h * w];
        let mut i = vec![0.0f32; h * w];
        let mut s = vec![0.0f32; h * w];
        let mut s_thr = vec![0.0f32; h * w];
        let mut scratch = vec![0.0f32; pw];
        if self.frames_seen >= 2 {
            let (current, prev) = (&self.history[0], &self.history[1]);
            for y in 0..h {
                let row_start = (y + n) * pw + n;
                let p_row = &current[row_start..row_start + w];
                p[y * w..(y + 1) * w].copy_from_slice(p_row);
                let i_row = &mut i[y * w..(y + 1) * w];
                inhibition_row(&self.plan, prev, pw, n, y, w, i_row, &mut scratch);
                raw_summation_row(p_row, i_row, self.params.w_i, &mut s[y * w..(y + 1) * w]);
                summation_row(
                    p_row,
                    i_row,
                    self.params.w_i,
                    self.params.threshold,
                    Some(&mut s_thr[y * w..(y + 1) * w]),
                );
            }
        }
        let g = self.params.grouping.then(|| {
            let mut ce = vec![0.0f32; h * w];
            box_mean_3x3(&s_thr, h, w, &mut ce);
            let max_ce = ce.iter().fold(0.0f32, |m, c| m.max(c.abs()));
            let omega = self.params.delta_c + max_ce / self.params.c_w;
            s_thr
                .iter()
                .zip(&ce)
                .map(|(s, c)| {
                    let g = s * c / omega;
                    if g * self.params.c_de >= self.params.t_de {
                        g.abs()
                    } else {
                        0.0
                    }
                })
                .collect()
        });
        Layers { p, i, s, g }
    }
}

/// out = 3×3 mean of `src` with zero padding (Ce of the grouping layer, w_e = 1/9).
fn box_mean_3x3(src: &[f32], h: usize, w: usize, out: &mut [f32]) {
    let ninth = 1.0f32 / 9.0;
    for y in 0..h {
        let out_row = &mut out[y * w..(y + 1) * w];
        out_row.fill(0.0);
        for r in y.saturating_sub(1)..(y + 2).min(h) {
            let src_row = &src[r * w..(r + 1) * w];
            for x in 0..w {
                let lo = x.saturating_sub(1);
                let hi = (x + 2).min(w);
                let mut acc = 0.0f32;
                for v in &src_row[lo..hi] {
                    acc += v;
                }
                out_row[x] += acc;
            }
        }
        for v in out_row.iter_mut() {
            *v *= ninth;
        }
    }
}

fn detect_avx2() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}
