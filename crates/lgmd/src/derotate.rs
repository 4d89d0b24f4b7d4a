//! The binocular LGMD with the camera's own rotation removed before differencing.
//!
//! Frame differencing (seed 000 eq. 1) cannot tell image motion caused by the
//! robot's rotation (its turns, the gait's roll, pitch and yaw) from motion caused
//! by its translation; only the second depends on depth, which is what a looming
//! detector is after. A pure rotation of the camera moves the image by a
//! homography H = K·R·K⁻¹ whatever the depth, so warping the previous frame (and
//! the previous P, which eq. 2's inhibition reads) into the current view by H
//! before eqs. (1)–(8) leaves only the translational part. R comes from a gyro,
//! an efference copy of the turn or, in simulation, the camera's pose.
//!
//! Not seed 000's method (it differences raw frames); an extension measured in
//! `docs/systems/hexapod.md`.

use crate::binocular::{check_halves, checked_half_width};
use crate::error::LgmdError;
use crate::frame::{FrameRef, Pixel, MAX_ABS_PIXEL};
use crate::params::{LgmdParams, OLDEST_SNAPSHOT_VERSION, SNAPSHOT_VERSION};
use crate::pipeline::{check_frame_size, Lgmd};

/// Points whose homogeneous coordinate in the previous view is below this are
/// behind (or at the horizon of) the previous camera: nothing there to sample.
const MIN_W: f64 = 1e-9;

/// Two LGMDs on the left and right parts of each frame, like
/// [`BinocularLgmd`](crate::BinocularLgmd), fed with P computed against the
/// previous frame warped into the current view.
///
/// Each step takes the 3×3 homography `h` (row-major) that maps a pixel (u, v, 1)
/// of the current frame to homogeneous coordinates of the previous frame, with
/// u the column and v the row (pixel centres at integers), and a positive third
/// coordinate for points in front of the previous camera. Then, per pixel,
///
/// * L̃_{f−1} and P̃_{f−1} = L_{f−1} and P_{f−1} sampled bilinearly at H·(u, v, 1);
/// * P_f = L_f − L̃_{f−1} where that point lies inside the previous frame
///   (0 ≤ u′ ≤ W − 1, 0 ≤ v′ ≤ H − 1), else P_f = 0 and P̃_{f−1} = 0: a pixel the
///   previous frame did not see has no change to report;
/// * eqs. (2)–(8) per half with I_f = P̃_{f−1} ⊛ w_I (zero padding at the half's
///   border, as in `BinocularLgmd`).
///
/// With the identity (or `None`) the result is bit-identical to `BinocularLgmd`.
/// Parameters with persistence are refused: only P_{f−1} is warped.
#[derive(Clone, Debug)]
pub struct DerotatedBinocularLgmd {
    left: Lgmd,
    right: Lgmd,
    height: usize,
    width: usize,
    half_width: usize,
    overlap: f64,
    prev_frame: Vec<f32>,
    prev_p: Vec<f32>,
    p: Vec<f32>,
    warped_p_prev: Vec<f32>,
    frames_seen: u64,
    valid_fraction: f64,
}

impl DerotatedBinocularLgmd {
    pub fn new(
        height: usize,
        width: usize,
        params: LgmdParams,
        overlap: f64,
    ) -> Result<Self, LgmdError> {
        if !params.persistence.is_empty() {
            return Err(LgmdError::invalid_argument(
                "params",
                "persistence is not supported with derotation (only P_{f-1} is warped)",
            ));
        }
        let cells = check_frame_size(height, width)?;
        let hw = checked_half_width(width, overlap)?;
        let left = Lgmd::new(height, hw, params.clone())?;
        Ok(Self {
            left,
            right: Lgmd::new(height, hw, params)?,
            height,
            width,
            half_width: hw,
            overlap,
            prev_frame: vec![0.0; cells],
            prev_p: vec![0.0; cells],
            p: vec![0.0; cells],
            warped_p_prev: vec![0.0; cells],
            frames_seen: 0,
            valid_fraction: 1.0,
        })
    }

    /// Step both halves on `frame`, the previous frame registered by `homography`
    /// (current pixel → previous pixel; `None` = identity). Returns (u_left, u_right).
    pub fn step<T: Pixel>(
        &mut self,
        frame: FrameRef<'_, T>,
        homography: Option<&[f64; 9]>,
    ) -> Result<(f64, f64), LgmdError> {
        let (h, w) = (self.height, self.width);
        if frame.height() != h || frame.width() != w {
            return Err(LgmdError::invalid_input(
                "frame",
                format!(
                    "expected shape ({h}, {w}) as given to the constructor, got ({}, {})",
                    frame.height(),
                    frame.width()
                ),
            ));
        }
        frame.check_finite("frame")?;
        let normalised = homography.map(normalised_homography).transpose()?;
        if self.frames_seen == 0 {
            for y in 0..h {
                for (d, s) in self.prev_frame[y * w..(y + 1) * w]
                    .iter_mut()
                    .zip(frame.row(y))
                {
                    *d = s.to_f32();
                }
            }
            self.prev_p.fill(0.0);
            self.frames_seen = 1;
            self.valid_fraction = 1.0;
            return Ok((
                self.left.first_given_frame(),
                self.right.first_given_frame(),
            ));
        }
        self.frames_seen += 1;
        let valid = match &normalised {
            None => self.difference_unwarped(frame),
            Some(m) => self.difference_warped(frame, m),
        };
        self.valid_fraction = valid as f64 / (h * w) as f64;
        let hw = self.half_width;
        let p = FrameRef::new(&self.p, h, w)?;
        let pp = FrameRef::new(&self.warped_p_prev, h, w)?;
        let u_left = self
            .left
            .step_given_p(p.crop_columns(0, hw), pp.crop_columns(0, hw));
        let u_right = self
            .right
            .step_given_p(p.crop_columns(w - hw, hw), pp.crop_columns(w - hw, hw));
        // The current frame and P become the previous ones (P is kept in this view).
        std::mem::swap(&mut self.prev_p, &mut self.p);
        Ok((u_left, u_right))
    }

    /// P_f = L_f − L_{f−1}, P̃_{f−1} = P_{f−1}; stores L_f. Returns the valid count.
    fn difference_unwarped<T: Pixel>(&mut self, frame: FrameRef<'_, T>) -> usize {
        let w = self.width;
        for y in 0..self.height {
            let row = y * w..(y + 1) * w;
            for (((p, prev), src), (wp, pp)) in self.p[row.clone()]
                .iter_mut()
                .zip(&mut self.prev_frame[row.clone()])
                .zip(frame.row(y))
                .zip(
                    self.warped_p_prev[row.clone()]
                        .iter_mut()
                        .zip(&self.prev_p[row]),
                )
            {
                let l = src.to_f32();
                *p = l - *prev;
                *prev = l;
                *wp = *pp;
            }
        }
        self.height * w
    }

    /// The warped difference (type docs); stores L_f. Returns the valid count.
    fn difference_warped<T: Pixel>(&mut self, frame: FrameRef<'_, T>, m: &[f64; 9]) -> usize {
        let (h, w) = (self.height, self.width);
        let (max_u, max_v) = ((w - 1) as f64, (h - 1) as f64);
        let (prev_frame, prev_p) = (&self.prev_frame[..h * w], &self.prev_p[..h * w]);
        let mut valid = 0usize;
        for y in 0..h {
            let v = y as f64;
            let src = frame.row(y);
            let p_row = &mut self.p[y * w..(y + 1) * w];
            let pp_row = &mut self.warped_p_prev[y * w..(y + 1) * w];
            for (x, ((p, pp), s)) in p_row.iter_mut().zip(pp_row.iter_mut()).zip(src).enumerate() {
                // Evaluated per pixel in this order (not stepped along the row): the
                // shipped nearness weights were trained on exactly these values.
                let u = x as f64;
                let z = m[6] * u + m[7] * v + m[8];
                let mut sampled = false;
                if z > MIN_W {
                    let up = (m[0] * u + m[1] * v + m[2]) / z;
                    let vp = (m[3] * u + m[4] * v + m[5]) / z;
                    if (0.0..=max_u).contains(&up) && (0.0..=max_v).contains(&vp) {
                        let (l_prev, p_prev) = bilinear_pair(prev_frame, prev_p, w, h, up, vp);
                        *p = s.to_f32() - l_prev;
                        *pp = p_prev;
                        sampled = true;
                    }
                }
                if sampled {
                    valid += 1;
                } else {
                    *p = 0.0;
                    *pp = 0.0;
                }
            }
        }
        // L_f is stored only after the whole warp has read L_{f−1}.
        for y in 0..h {
            for (d, s) in self.prev_frame[y * w..(y + 1) * w]
                .iter_mut()
                .zip(frame.row(y))
            {
                *d = s.to_f32();
            }
        }
        valid
    }

    /// Forget all frames: the next step is a first frame again.
    pub fn reset(&mut self) {
        self.left.reset();
        self.right.reset();
        self.prev_frame.fill(0.0);
        self.prev_p.fill(0.0);
        self.frames_seen = 0;
        self.valid_fraction = 1.0;
    }
    pub fn left(&self) -> &Lgmd {
        &self.left
    }
    pub fn right(&self) -> &Lgmd {
        &self.right
    }
    pub fn half_width(&self) -> usize {
        self.half_width
    }
    pub fn width(&self) -> usize {
        self.width
    }
    pub fn height(&self) -> usize {
        self.height
    }
    pub fn overlap(&self) -> f64 {
        self.overlap
    }
    /// Share of the last step's pixels whose ray the previous frame saw (1 without a warp).
    pub fn valid_fraction(&self) -> f64 {
        self.valid_fraction
    }
}

impl DerotatedBinocularLgmd {
    /// The full state as bytes: both detectors (see [`Lgmd::snapshot`]), the
    /// size, the previous frame and P (in the current view), the frame counter
    /// and the last valid fraction. [`Self::from_snapshot`] restores a detector
    /// that continues bit-identically.
    pub fn snapshot(&self) -> Vec<u8> {
        bioavoid_snapshot::write("DerotatedBinocularLgmd", SNAPSHOT_VERSION, |w| {
            self.left.write_to(w);
            self.right.write_to(w);
            w.usize(self.width);
            w.f64(self.overlap);
            w.f32s(&self.prev_frame);
            w.f32s(&self.prev_p);
            w.u64(self.frames_seen);
            w.f64(self.valid_fraction);
        })
    }

    /// A detector from [`Self::snapshot`]'s bytes; an error names `state`.
    pub fn from_snapshot(bytes: &[u8]) -> Result<Self, LgmdError> {
        bioavoid_snapshot::read_versions(
            bytes,
            "DerotatedBinocularLgmd",
            OLDEST_SNAPSHOT_VERSION..=SNAPSHOT_VERSION,
            |r| {
                let (left, right) = (Lgmd::read_from(r)?, Lgmd::read_from(r)?);
                let (width, overlap) = (r.usize("width")?, r.f64("overlap")?);
                let height = left.height();
                let hw = checked_half_width(width, overlap).map_err(|e| r.invalid(e))?;
                check_halves(r, &left, &right, height, hw)?;
                if !left.params().persistence.is_empty() {
                    return Err(r
                        .invalid("params: persistence is not supported with derotation")
                        .into());
                }
                let cells = check_frame_size(height, width).map_err(|e| r.invalid(e))?;
                r.require(2 * 4 * cells, "prev_frame and prev_p")?;
                let mut det = Self {
                    left,
                    right,
                    height,
                    width,
                    half_width: hw,
                    overlap,
                    prev_frame: vec![0.0; cells],
                    prev_p: vec![0.0; cells],
                    p: vec![0.0; cells],
                    warped_p_prev: vec![0.0; cells],
                    frames_seen: 0,
                    valid_fraction: 1.0,
                };
                r.f32s_into("prev_frame", &mut det.prev_frame)?;
                if let Some(v) = det.prev_frame.iter().find(|v| v.abs() > MAX_ABS_PIXEL) {
                    return Err(r
                        .invalid(format_args!(
                            "prev_frame: holds {v}, beyond ±{MAX_ABS_PIXEL:e} grey levels"
                        ))
                        .into());
                }
                r.f32s_into("prev_p", &mut det.prev_p)?;
                det.frames_seen = r.u64("frames_seen")?;
                det.valid_fraction = r.finite_f64("valid_fraction")?;
                Ok(det)
            },
        )
    }
}

/// `m` checked and scaled by a power of two (exact) to max |entry| in [1, 2), so
/// that MIN_W and the determinant test mean the same for any scaling of H.
fn normalised_homography(m: &[f64; 9]) -> Result<[f64; 9], LgmdError> {
    if let Some(k) = m.iter().position(|v| !v.is_finite()) {
        return Err(LgmdError::invalid_input(
            "homography",
            format!(
                "must be finite, got {} at row {}, column {}",
                m[k],
                k / 3,
                k % 3
            ),
        ));
    }
    let max = m.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    if max < f64::MIN_POSITIVE {
        return Err(LgmdError::invalid_input(
            "homography",
            format!("must be invertible, got entries of at most {max:e}"),
        ));
    }
    let scale = 2.0f64.powi(max.log2().floor() as i32);
    let n: [f64; 9] = std::array::from_fn(|k| m[k] / scale);
    // For λ·K·R·K⁻¹ the determinant is λ³: positive exactly when points in front
    // of the previous camera get a positive third coordinate, at any angle.
    let det = n[0] * (n[4] * n[8] - n[5] * n[7]) - n[1] * (n[3] * n[8] - n[5] * n[6])
        + n[2] * (n[3] * n[7] - n[4] * n[6]);
    if det.abs() <= 1e-12 {
        return Err(LgmdError::invalid_input(
            "homography",
            format!("must be invertible, got normalised determinant {det:e}"),
        ));
    }
    if det < 0.0 {
        return Err(LgmdError::invalid_input(
            "homography",
            format!(
                "has a negative determinant ({det:e}): it maps points in front of the \
                 previous camera behind it; negate it"
            ),
        ));
    }
    Ok(n)
}

/// Bilinear samples of two (rows × width) images at (u, v), 0 ≤ u ≤ width − 1,
/// 0 ≤ v ≤ rows − 1 (so truncation is the floor).
#[inline(always)]
fn bilinear_pair(a: &[f32], b: &[f32], width: usize, rows: usize, u: f64, v: f64) -> (f32, f32) {
    let (x0, y0) = (u as usize, v as usize);
    let (x1, y1) = ((x0 + 1).min(width - 1), (y0 + 1).min(rows - 1));
    let (fx, fy) = ((u - x0 as f64) as f32, (v - y0 as f64) as f32);
    let (i00, i01, i10, i11) = (
        y0 * width + x0,
        y0 * width + x1,
        y1 * width + x0,
        y1 * width + x1,
    );
    let sample = |img: &[f32]| {
        let top = img[i00] + fx * (img[i01] - img[i00]);
        let bottom = img[i10] + fx * (img[i11] - img[i10]);
        top + fy * (bottom - top)
    };
    (sample(a), sample(b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::BinocularLgmd;

    fn frames(h: usize, w: usize, n: usize, seed: u64) -> Vec<Vec<u8>> {
        let mut state = seed;
        (0..n)
            .map(|_| {
                (0..h * w)
                    .map(|_| {
                        state = state
                            .wrapping_mul(6364136223846793005)
                            .wrapping_add(1442695040888963407);
                        (state >> 56) as u8
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn identity_is_bit_identical_to_binocular() {
        let (h, w) = (24, 40);
        // The seed's preset, and one with FFI, grouping and spikes (persistence is refused).
        let mut extras = LgmdParams::cizek2017();
        extras.ffi_threshold = Some(60.0);
        extras.grouping = true;
        extras.spike_threshold = Some(0.5);
        extras.n_ts = 2;
        for params in [LgmdParams::cizek2017(), extras] {
            let mut plain = BinocularLgmd::new(h, w, params.clone(), 0.1).unwrap();
            let mut none = DerotatedBinocularLgmd::new(h, w, params, 0.1).unwrap();
            let mut eye = none.clone();
            let identity = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
            for f in frames(h, w, 6, 7) {
                let frame = FrameRef::new(&f, h, w).unwrap();
                let a = plain.step(frame).unwrap();
                assert_eq!(a, none.step(frame, None).unwrap());
                assert_eq!(a, eye.step(frame, Some(&identity)).unwrap());
                assert_eq!(eye.valid_fraction(), 1.0);
                for (p, d) in [(plain.left(), eye.left()), (plain.right(), eye.right())] {
                    assert_eq!(p.excitation(), d.excitation());
                    assert_eq!(p.ffi(), d.ffi());
                    assert_eq!((p.spike(), p.collision()), (d.spike(), d.collision()));
                    assert_eq!(p.layers(), d.layers());
                }
            }
        }
    }

    #[test]
    fn a_known_shift_is_undone() {
        // The scene moves 3 columns left between frames; the homography that maps a
        // current pixel to the previous one (u + 3) registers the frames exactly.
        let (h, w) = (20, 48);
        let scene: Vec<Vec<u8>> = frames(h, w + 3, 1, 3);
        let crop = |x0: usize| -> Vec<u8> {
            (0..h)
                .flat_map(|y| scene[0][y * (w + 3) + x0..y * (w + 3) + x0 + w].to_vec())
                .collect()
        };
        let (f0, f1) = (crop(0), crop(3));
        let mut lg = DerotatedBinocularLgmd::new(h, w, LgmdParams::cizek2017(), 0.1).unwrap();
        lg.step(FrameRef::new(&f0, h, w).unwrap(), None).unwrap();
        let shift = [1.0, 0.0, 3.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let (ul, ur) = lg
            .step(FrameRef::new(&f1, h, w).unwrap(), Some(&shift))
            .unwrap();
        assert_eq!((ul, ur), (0.5, 0.5));
        // The last 3 columns were outside the previous frame.
        assert!((lg.valid_fraction() - (w - 3) as f64 / w as f64).abs() < 1e-12);
        let mut plain = DerotatedBinocularLgmd::new(h, w, LgmdParams::cizek2017(), 0.1).unwrap();
        plain.step(FrameRef::new(&f0, h, w).unwrap(), None).unwrap();
        let (pl, pr) = plain.step(FrameRef::new(&f1, h, w).unwrap(), None).unwrap();
        assert!(
            pl > 0.6 && pr > 0.6,
            "unregistered shift excites: {pl}, {pr}"
        );
    }

    #[test]
    fn a_known_vertical_shift_is_undone() {
        // The scene moves 3 rows up between frames: (u, v) → (u, v + 3) registers them,
        // and the last 3 rows were outside the previous frame.
        let (h, w) = (20, 48);
        let scene: Vec<u8> = frames(h + 3, w, 1, 5).remove(0);
        let (f0, f1) = (scene[..h * w].to_vec(), scene[3 * w..(h + 3) * w].to_vec());
        let mut lg = DerotatedBinocularLgmd::new(h, w, LgmdParams::cizek2017(), 0.1).unwrap();
        lg.step(FrameRef::new(&f0, h, w).unwrap(), None).unwrap();
        let shift = [1.0, 0.0, 0.0, 0.0, 1.0, 3.0, 0.0, 0.0, 1.0];
        let (ul, ur) = lg
            .step(FrameRef::new(&f1, h, w).unwrap(), Some(&shift))
            .unwrap();
        assert_eq!((ul, ur), (0.5, 0.5));
        assert!((lg.valid_fraction() - (h - 3) as f64 / h as f64).abs() < 1e-12);
    }

    #[test]
    fn bad_homographies_and_params_are_refused() {
        let (h, w) = (8, 8);
        let f = vec![0u8; h * w];
        let mut lg = DerotatedBinocularLgmd::new(h, w, LgmdParams::cizek2017(), 0.1).unwrap();
        let mut nan = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        nan[4] = f64::NAN;
        let err = lg
            .step(FrameRef::new(&f, h, w).unwrap(), Some(&nan))
            .unwrap_err();
        assert!(err.to_string().contains("homography"), "{err}");
        let singular = [1.0, 2.0, 0.0, 2.0, 4.0, 0.0, 0.0, 0.0, 1.0];
        let err = lg
            .step(FrameRef::new(&f, h, w).unwrap(), Some(&singular))
            .unwrap_err();
        assert!(err.to_string().contains("invertible"), "{err}");
        // −I is the same projective map as I, but sends every point behind the camera.
        let minus = [-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0];
        let err = lg
            .step(FrameRef::new(&f, h, w).unwrap(), Some(&minus))
            .unwrap_err();
        assert!(err.to_string().contains("negative determinant"), "{err}");
        let tiny = [1e-310, 0.0, 0.0, 0.0, 1e-310, 0.0, 0.0, 0.0, 1e-310];
        assert!(lg
            .step(FrameRef::new(&f, h, w).unwrap(), Some(&tiny))
            .is_err());
        // Scale does not matter otherwise (after a first frame, so the warp runs;
        // powers of two, so that the border pixels land exactly on the border).
        lg.step(FrameRef::new(&f, h, w).unwrap(), None).unwrap();
        // The smallest normal scale, f64::MIN_POSITIVE = 2^-1022, is still accepted.
        for s in [f64::MIN_POSITIVE, 2f64.powi(-400), 2f64.powi(660)] {
            let scaled = [s, 0.0, 0.0, 0.0, s, 0.0, 0.0, 0.0, s];
            lg.step(FrameRef::new(&f, h, w).unwrap(), Some(&scaled))
                .unwrap();
            assert_eq!(lg.valid_fraction(), 1.0);
        }
        for (hh, ww) in [(1 << 20, 1 << 20), (8192, 9192), (1 << 26, 2)] {
            let huge = DerotatedBinocularLgmd::new(hh, ww, LgmdParams::cizek2017(), 0.1);
            let err = huge.unwrap_err().to_string();
            assert!(
                err.contains("pixels") && err.contains(&format!("{hh} × {ww}")),
                "{err}"
            );
        }
        let mut params = LgmdParams::cizek2017();
        params.persistence = vec![0.5];
        assert!(DerotatedBinocularLgmd::new(h, w, params, 0.1).is_err());
    }
}
