//! One LGMD detector: photoreceptor → excitation/inhibition → summation →
//! optional grouping → LGMD cell → optional FFI and spikes.

use bioavoid_snapshot::{Reader, Writer};

use crate::error::LgmdError;
use crate::frame::{FrameRef, Pixel, MAX_ABS_PIXEL};
use crate::inhibition::{
    block_width, fused_row, inhibition_block, lane_abs_sum, lane_sum, summation_block, to_array,
    InhibitionPlan, RowTaps, BLOCK,
};
use crate::params::{LgmdParams, MAX_KERNEL_SIZE, OLDEST_SNAPSHOT_VERSION, SNAPSHOT_VERSION};
#[cfg(not(target_arch = "x86_64"))]
use crate::simd::Scalar as Portable;
#[cfg(target_arch = "x86_64")]
use crate::simd::{Avx2, Sse2 as Portable};
use crate::simd::{Isa, Lanes};

/// Largest frame a detector accepts (height × width): 2^26 ≈ 67 M pixels (8K
/// video is 33 M), so every buffer size is far from overflowing `usize`.
pub const MAX_PIXELS: usize = 1 << 26;

/// height × width if a detector can hold such frames: at most [`MAX_PIXELS`],
/// also once each row is padded to whole blocks plus the kernel margins (a very
/// narrow frame would otherwise grow many times in its buffers).
pub(crate) fn check_frame_size(height: usize, width: usize) -> Result<usize, LgmdError> {
    let margin = 2 * (MAX_KERNEL_SIZE / 2);
    let padded = height
        .checked_add(margin)
        .zip(width.div_ceil(BLOCK).checked_mul(BLOCK))
        .and_then(|(h, w)| h.checked_mul(w.checked_add(margin)?));
    match (height.checked_mul(width), padded) {
        (Some(cells), Some(p)) if cells <= MAX_PIXELS && p <= 2 * MAX_PIXELS => Ok(cells),
        _ => Err(LgmdError::invalid_argument(
            "height",
            format!(
                "height × width must be ≤ {MAX_PIXELS} pixels (and not extremely narrow), \
                 got {height} × {width}"
            ),
        )),
    }
}

/// The layers of the last step, full frames, row-major (height × width).
#[derive(Clone, Debug, PartialEq)]
pub struct Layers {
    /// P_f, the photoreceptor layer (seed 000 eq. 1, plus persistence).
    pub p: Vec<f32>,
    /// I_f, the inhibition layer (eq. 2).
    pub i: Vec<f32>,
    /// S_f before the threshold, in the parameters' [`Summation`](crate::Summation)
    /// form (`Rectified`: |P_f| − |I_f|·W_I, seed 000 eq. 5).
    pub s: Vec<f32>,
    /// G̃_f, the grouping layer after its threshold (Yue & Rind 2006), when enabled.
    pub g: Option<Vec<f32>>,
}

/// A single LGMD looming detector over (height, width) frames.
///
/// Seed 000 eqs. (1)–(8): P_f = L_f − L_{f−1}; I_f = P_{f−1} ⊛ w_I (zero padding,
/// centre 0); E = |P_f|; S_f = E − |I_f|·W_I; S'_f = S_f·[S_f ≥ T_r];
/// U_f = Σ|S'_f|; u_f = 1/(1 + exp(−U_f/n_cell)). On the first frame P = 0, so u = 0.5.
/// The S layer may instead be signed (S_f = P_f − I_f·W_I) or seed 001's printed
/// eq. (3) (S_f = (P_f − I_f)·W_I), and the threshold may pass negative S by its
/// size ([`Summation`](crate::Summation), [`NegativeS`](crate::NegativeS)).
#[derive(Clone, Debug)]
pub struct Lgmd {
    params: LgmdParams,
    plan: InhibitionPlan,
    height: usize,
    width: usize,
    /// Kernel radius n; the P buffers are padded by n on every side.
    n: usize,
    /// Padded row pitch: width rounded up to whole blocks, + 2n.
    pw: usize,
    prev_frame: Vec<f32>,
    /// history[0] = P_f, history[1] = P_{f−1}, ... (padded, zero borders).
    history: Vec<Vec<f32>>,
    /// S'_f, stored only when grouping is on.
    s_buf: Vec<f32>,
    /// Ce_f, stored only when grouping is on.
    ce_buf: Vec<f32>,
    /// Vertical pair sums of P_{f−1} rows for the current output row (n rows).
    vsum: Vec<f32>,
    frames_seen: u64,
    /// Σ|P_f| of the last step, so that the next step's FFI needs no extra pass.
    last_abs_p_sum: f64,
    excitation: f64,
    output: f64,
    ffi: f64,
    spike: bool,
    consecutive_spikes: u32,
    collision: bool,
    isa: Isa,
}

impl Lgmd {
    /// Bytes this detector holds: the struct and its buffers (what a clone copies).
    pub fn memory_bytes(&self) -> usize {
        let floats = self.prev_frame.capacity()
            + self.history.iter().map(Vec::capacity).sum::<usize>()
            + self.s_buf.capacity()
            + self.ce_buf.capacity()
            + self.vsum.capacity();
        std::mem::size_of::<Self>() + floats * std::mem::size_of::<f32>()
    }

    /// A detector for frames of `height` × `width` pixels.
    pub fn new(height: usize, width: usize, params: LgmdParams) -> Result<Self, LgmdError> {
        params.validate()?;
        if height == 0 {
            return Err(LgmdError::invalid_argument("height", "must be ≥ 1"));
        }
        if width == 0 {
            return Err(LgmdError::invalid_argument("width", "must be ≥ 1"));
        }
        check_frame_size(height, width)?;
        let n = params.radius();
        let pw = block_width(width) + 2 * n;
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
            vsum: vec![0.0; n * pw],
            frames_seen: 0,
            last_abs_p_sum: 0.0,
            excitation: 0.0,
            output: 0.5,
            ffi: 0.0,
            spike: false,
            consecutive_spikes: 0,
            collision: false,
            isa: Isa::detect(),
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
    /// F_f = Σ|P_{f−1}|/n_cell of the last step (the FFI cell's value); 0 when the
    /// parameters have no FFI threshold (the sum is then not computed).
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

    /// The kernel variant in use.
    pub fn isa(&self) -> Isa {
        self.isa
    }
    /// Force a kernel variant (falls back to generic if the CPU lacks it); for tests
    /// and benches. Every variant gives the same bits.
    pub fn set_isa(&mut self, isa: Isa) {
        self.isa = isa.or_supported();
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
            return Err(LgmdError::invalid_input(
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
        match self.isa {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: Isa::Avx2 is only ever set after run-time detection of AVX2.
            Isa::Avx2 => unsafe { self.step_avx2(frame) },
            // SAFETY: the portable lanes are SSE2 (baseline on x86-64) or plain arrays.
            _ => unsafe { self.step_impl::<T, Portable>(frame) },
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn step_avx2<T: Pixel>(&mut self, frame: FrameRef<'_, T>) -> f64 {
        self.step_impl::<T, Avx2>(frame)
    }

    /// # Safety
    /// `L` must be supported by the running CPU.
    #[inline(always)]
    unsafe fn step_impl<T: Pixel, L: Lanes>(&mut self, frame: FrameRef<'_, T>) -> f64 {
        #[cfg(test)]
        crate::simd::LAST_STEP.with(|c| c.set(Some(L::ISA)));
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
        let uses_ffi = self.params.ffi_threshold.is_some();
        let (current, older) = self
            .history
            .split_first_mut()
            .expect("history has ≥ 2 buffers");
        let persistence = &self.params.persistence;
        let mut abs_p_sum = 0.0f64;
        for y in 0..h {
            // Photoreceptor row: P_f = L_f − L_{f−1} + Σ p_i·P_{f−i} (eq. 1).
            let row_start = (y + n) * pw + n;
            let p_row = &mut current[row_start..row_start + w];
            let prev = &mut self.prev_frame[y * w..(y + 1) * w];
            let src = frame.row(y);
            let (p_row, prev, src) = (&mut p_row[..w], &mut prev[..w], &src[..w]);
            for x in 0..w {
                let l = src[x].to_f32();
                p_row[x] = l - prev[x];
                prev[x] = l;
            }
            for (coef, past) in persistence.iter().zip(older.iter()) {
                for (p, q) in p_row.iter_mut().zip(&past[row_start..row_start + w]) {
                    *p += coef * q;
                }
            }
            if uses_ffi {
                abs_p_sum += lane_abs_sum(p_row) as f64;
            }
        }
        self.summation::<L>(abs_p_sum)
    }

    /// The first frame of a detector fed by [`Self::step_given_p`]: nothing to
    /// difference yet, so u = 0.5, with the spike state updated as `step` does.
    pub(crate) fn first_given_frame(&mut self) -> f64 {
        self.frames_seen = 1;
        self.last_abs_p_sum = 0.0;
        self.finish(0.0, 0.0)
    }

    /// Step on a photoreceptor layer computed outside: P_f = `p` and, as the
    /// inhibition's source, P_{f−1} = `p_prev` (both this detector's shape). For
    /// a caller that registers frames before differencing (the derotated
    /// binocular LGMD); parameters with persistence are refused by that caller.
    pub(crate) fn step_given_p(&mut self, p: FrameRef<'_, f32>, p_prev: FrameRef<'_, f32>) -> f64 {
        match self.isa {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: Isa::Avx2 is only ever set after run-time detection of AVX2.
            Isa::Avx2 => unsafe { self.step_given_p_avx2(p, p_prev) },
            // SAFETY: as in step_checked.
            _ => unsafe { self.step_given_p_impl::<Portable>(p, p_prev) },
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn step_given_p_avx2(&mut self, p: FrameRef<'_, f32>, p_prev: FrameRef<'_, f32>) -> f64 {
        self.step_given_p_impl::<Avx2>(p, p_prev)
    }

    /// # Safety
    /// `L` must be supported by the running CPU.
    #[inline(always)]
    unsafe fn step_given_p_impl<L: Lanes>(
        &mut self,
        p: FrameRef<'_, f32>,
        p_prev: FrameRef<'_, f32>,
    ) -> f64 {
        #[cfg(test)]
        crate::simd::LAST_STEP.with(|c| c.set(Some(L::ISA)));
        let (h, w, n, pw) = (self.height, self.width, self.n, self.pw);
        // A given P is the difference of two frames (first_given_frame saw one).
        self.frames_seen = self.frames_seen.max(1) + 1;
        self.history.rotate_right(1);
        let uses_ffi = self.params.ffi_threshold.is_some();
        let mut abs_p_sum = 0.0f64;
        for y in 0..h {
            let row_start = (y + n) * pw + n;
            self.history[0][row_start..row_start + w].copy_from_slice(p.row(y));
            self.history[1][row_start..row_start + w].copy_from_slice(p_prev.row(y));
            if uses_ffi {
                abs_p_sum += lane_abs_sum(p.row(y)) as f64;
            }
        }
        self.summation::<L>(abs_p_sum)
    }

    /// Eqs. (2)–(8) from history[0] = P_f and history[1] = P_{f−1}, with FFI and
    /// grouping when the parameters ask; `abs_p_sum` = Σ|P_f| (0 without FFI).
    ///
    /// # Safety
    /// `L` must be supported by the running CPU.
    #[inline(always)]
    unsafe fn summation<L: Lanes>(&mut self, abs_p_sum: f64) -> f64 {
        let (h, w, n, pw) = (self.height, self.width, self.n, self.pw);
        let n_cell = (h * w) as f64;
        let ffi = self.last_abs_p_sum / n_cell;
        self.last_abs_p_sum = abs_p_sum;
        let suppressed = self.params.ffi_threshold.is_some_and(|t| ffi >= t as f64);
        if suppressed {
            return self.finish(0.0, ffi);
        }
        let grouping = self.params.grouping;
        let (w_i, t_r) = (self.params.w_i, self.params.threshold);
        let (form, negative_s) = (self.params.summation, self.params.negative_s);
        let (current, older) = self.history.split_first().expect("history has ≥ 2 buffers");
        let p_prev: &[f32] = &older[0];
        let mut s_sum = 0.0f64;
        let mut taps = RowTaps::new();
        for y in 0..h {
            let row_start = (y + n) * pw + n;
            let mut sources: [&[f32]; MAX_KERNEL_SIZE] = [&[]; MAX_KERNEL_SIZE];
            self.plan
                .prepare_sources(p_prev, pw, n, y, &mut self.vsum, &mut sources);
            let s_out = grouping.then(|| &mut self.s_buf[y * w..(y + 1) * w]);
            let p_row = &current[row_start..(y + n + 1) * pw];
            taps.bind(&self.plan, &sources[..self.plan.sources(n)]);
            s_sum += fused_row::<L>(
                &self.plan, &taps, p_row, w, w_i, t_r, form, negative_s, s_out,
            ) as f64;
        }
        let excitation = if grouping { self.group() } else { s_sum };
        self.finish(excitation, ffi)
    }

    /// Grouping layer (Yue & Rind 2006): Ce = 3×3 mean of S' (zero padding),
    /// ω = Δc + max|Ce|/C_w, G = S'·Ce/ω, G̃ = G where G·C_de ≥ T_de; returns Σ|G̃|.
    /// A negative S' (with [`NegativeS::Pass`](crate::NegativeS::Pass)) enters Ce
    /// with its sign: beside negative neighbours it gives G > 0 and can pass T_de.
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
        let mut vsum = vec![0.0f32; n * pw];
        if self.frames_seen >= 2 {
            let (current, prev) = (&self.history[0], &self.history[1]);
            let (w_i, t_r) = (self.params.w_i, self.params.threshold);
            let (form, negative_s) = (self.params.summation, self.params.negative_s);
            for y in 0..h {
                let row_start = (y + n) * pw + n;
                let p_row = &current[row_start..(y + n + 1) * pw];
                let mut sources: [&[f32]; MAX_KERNEL_SIZE] = [&[]; MAX_KERNEL_SIZE];
                self.plan
                    .prepare_sources(prev, pw, n, y, &mut vsum, &mut sources);
                let mut taps = RowTaps::new();
                taps.bind(&self.plan, &sources[..self.plan.sources(n)]);
                for x in (0..w).step_by(BLOCK) {
                    let m = BLOCK.min(w - x);
                    // SAFETY: padded rows (see fused_row); Portable lanes run anywhere.
                    let (inh, pb, thr) = unsafe {
                        let inh = inhibition_block::<Portable>(&self.plan, &taps, x);
                        let pv = Portable::load(p_row.as_ptr().add(x));
                        let thr = summation_block(
                            form,
                            negative_s,
                            pv,
                            inh,
                            Portable::splat(w_i),
                            Portable::splat(t_r),
                        );
                        (to_array(inh), to_array(pv), to_array(thr))
                    };
                    let o = y * w + x;
                    p[o..o + m].copy_from_slice(&pb[..m]);
                    i[o..o + m].copy_from_slice(&inh[..m]);
                    s_thr[o..o + m].copy_from_slice(&thr[..m]);
                    for l in 0..m {
                        s[o + l] = form.apply(pb[l], inh[l], w_i);
                    }
                }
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

impl Lgmd {
    /// The full state as bytes (see [`bioavoid_snapshot`]): parameters, size, the
    /// previous frame, the P history, counters, the last outputs and the spike
    /// state. [`Self::from_snapshot`] restores a detector that continues
    /// bit-identically. Scratch buffers are not included.
    pub fn snapshot(&self) -> Vec<u8> {
        bioavoid_snapshot::write("Lgmd", SNAPSHOT_VERSION, |w| self.write_to(w))
    }

    /// A detector from [`Self::snapshot`]'s bytes; a corrupt or foreign snapshot
    /// is an error naming `state`.
    pub fn from_snapshot(bytes: &[u8]) -> Result<Self, LgmdError> {
        bioavoid_snapshot::read_versions(
            bytes,
            "Lgmd",
            OLDEST_SNAPSHOT_VERSION..=SNAPSHOT_VERSION,
            Self::read_from,
        )
    }

    pub(crate) fn write_to(&self, w: &mut Writer) {
        self.params.write_to(w);
        w.usize(self.height);
        w.usize(self.width);
        w.u8(match self.isa {
            Isa::Generic => 0,
            Isa::Avx2 => 1,
        });
        w.f32s(&self.prev_frame);
        // Only the frame part of each padded P buffer: the margins are always 0.
        w.usize(self.history.len());
        let mut interior = Vec::with_capacity(self.height * self.width);
        for buf in &self.history {
            interior.clear();
            for y in 0..self.height {
                let start = (y + self.n) * self.pw + self.n;
                interior.extend_from_slice(&buf[start..start + self.width]);
            }
            w.f32s(&interior);
        }
        w.u64(self.frames_seen);
        w.f64(self.last_abs_p_sum);
        w.f64(self.excitation);
        w.f64(self.output);
        w.f64(self.ffi);
        w.bool(self.spike);
        w.u32(self.consecutive_spikes);
        w.bool(self.collision);
    }

    pub(crate) fn read_from(r: &mut Reader<'_>) -> Result<Self, LgmdError> {
        let params = LgmdParams::read_from(r)?;
        let (height, width) = (r.usize("height")?, r.usize("width")?);
        // The buffers must be in the snapshot before they are allocated here.
        let buffers = 2 + params.persistence.len().max(1);
        let bytes = height
            .checked_mul(width)
            .and_then(|c| c.checked_mul(4 * buffers));
        r.require(bytes.unwrap_or(usize::MAX), "the frame buffers")?;
        let mut det = Self::new(height, width, params).map_err(|e| r.invalid(e))?;
        det.isa = match r.u8("isa")? {
            0 => Isa::Generic,
            1 => Isa::Avx2.or_supported(),
            other => {
                return Err(r
                    .invalid(format_args!("isa: unknown kernel variant {other}"))
                    .into())
            }
        };
        r.f32s_into("prev_frame", &mut det.prev_frame)?;
        if let Some(v) = det.prev_frame.iter().find(|v| v.abs() > MAX_ABS_PIXEL) {
            return Err(r
                .invalid(format_args!(
                    "prev_frame: holds {v}, beyond ±{MAX_ABS_PIXEL:e} grey levels"
                ))
                .into());
        }
        let count = r.usize("history")?;
        if count != det.history.len() {
            return Err(r
                .invalid(format_args!(
                    "history: has {count} P buffers, the parameters need {}",
                    det.history.len()
                ))
                .into());
        }
        let (n, pw) = (det.n, det.pw);
        let mut interior = vec![0.0f32; height * width];
        for buf in &mut det.history {
            r.f32s_into("history", &mut interior)?;
            for (y, row) in interior.chunks_exact(width).enumerate() {
                let start = (y + n) * pw + n;
                buf[start..start + width].copy_from_slice(row);
            }
        }
        det.frames_seen = r.u64("frames_seen")?;
        det.last_abs_p_sum = r.finite_f64("last_abs_p_sum")?;
        det.excitation = r.finite_f64("excitation")?;
        det.output = r.finite_f64("output")?;
        det.ffi = r.finite_f64("ffi")?;
        det.spike = r.bool("spike")?;
        det.consecutive_spikes = r.u32("consecutive_spikes")?;
        det.collision = r.bool("collision")?;
        Ok(det)
    }
}

/// out = 3×3 mean of `src` with zero padding (Ce of the grouping layer, w_e = 1/9).
/// Separable: vertical 3-sums into `out`, then horizontal 3-sums in place.
fn box_mean_3x3(src: &[f32], h: usize, w: usize, out: &mut [f32]) {
    for y in 0..h {
        let row = &mut out[y * w..(y + 1) * w];
        row.copy_from_slice(&src[y * w..(y + 1) * w]);
        if y > 0 {
            let above = &src[(y - 1) * w..y * w];
            for x in 0..w {
                row[x] += above[x];
            }
        }
        if y + 1 < h {
            let below = &src[(y + 1) * w..(y + 2) * w];
            for x in 0..w {
                row[x] += below[x];
            }
        }
        // Horizontal pass: left neighbour of x is the previous column's value
        // before it was overwritten, kept in `left`.
        let ninth = 1.0f32 / 9.0;
        let mut left = 0.0f32;
        for x in 0..w {
            let centre = row[x];
            let right = if x + 1 < w { row[x + 1] } else { 0.0 };
            row[x] = (left + centre + right) * ninth;
            left = centre;
        }
    }
}
