//! Zero-phase low-pass filtering and differentiation of uniformly sampled signals: the rates
//! and accelerations of the actuators from their encoder angles, and the torques smoothed
//! alike (docs/model.md section 6, "Identification from logs").
//!
//! **Method.** A Butterworth low-pass of order [`ORDER`] (two second-order sections, bilinear
//! transform with the cut-off prewarped) run forward and then backward over the signal
//! (`filtfilt`): no phase lag, magnitude `1 / (1 + (f / f_c)^8)`. Its pass band is maximally
//! flat: a component at a tenth of the cut-off loses 1e-8 of its amplitude, at a twentieth
//! 4e-11, so on a smooth excitation (a few hertz) the filter is exact to well below any
//! encoder's resolution, while the quantisation and torque noise above f_c are removed. The
//! smoothed signal is then differentiated by central differences of order 8 (nine points;
//! their error on a component at f is about `(2 pi f h)^8`, 1e-17 for 5 Hz at 1 kHz), first
//! and second derivative alike.
//!
//! **Edges.** Before filtering, the signal is extended at each end by its odd reflection
//! about the end value (`2 x_0 - x_j`: the value and the slope continue) over [`Filter::edge`]
//! samples, and each filter pass starts in the steady state of its first input, as SciPy's
//! `filtfilt` does. What is left of the start-up transient decays with the slowest pole,
//! `exp(-2 pi f_c sin(pi/8) t)`; the [`Filter::edge`] samples at each end of the log
//! ([`EDGE_PERIODS`] periods of the cut-off) are not used for the fit.
//!
//! **Default cut-off**: [`DEFAULT_CUTOFF_FRACTION`] of the sampling rate (25 Hz at 1 kHz):
//! ten times above the band of a typical excitation (up to about 2.5 Hz, where the filter's
//! error stays below 1e-8) and twenty times below the Nyquist rate, which removes about 95 % of
//! the variance of white torque noise and the quantisation steps of the encoders.
//!
//! Angles are unwrapped first ([`unwrap`]): an encoder that wraps at +-pi is a continuous
//! signal for the filter.

use std::f64::consts::PI;

/// Order of the Butterworth prototype (per pass; forward and backward double it).
pub const ORDER: usize = 4;

/// The default cut-off as a fraction of the sampling rate.
pub const DEFAULT_CUTOFF_FRACTION: f64 = 1.0 / 40.0;

/// Samples at each end that the fit leaves out, in periods of the cut-off frequency: the
/// slowest pole's transient is down to `exp(-2 pi sin(pi/8) 8) = 4e-9` of its start (itself a
/// fraction of the signal's curvature jump at the reflected end). With 5 periods (6e-6) the
/// second derivative of a 2 Hz sinusoid was still wrong by 7e-7 at the edges; with 8 the
/// error is the pass band's, 2e-8 (the unit test).
pub const EDGE_PERIODS: f64 = 8.0;

/// Fewest samples the fit uses (after leaving out the edges and decimating).
pub const MIN_KEPT: usize = 100;

/// Why a filter cannot be built.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum FilterError {
    /// The cut-off is not between 0 and the Nyquist rate (half the sampling rate).
    #[error("the cut-off frequency {cutoff} Hz must be above 0 and below half the sampling rate ({} Hz)", rate / 2.0)]
    Cutoff {
        /// The cut-off \[Hz\].
        cutoff: f64,
        /// The sampling rate \[Hz\].
        rate: f64,
    },
}

/// One second-order section, `(b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)`, unit gain
/// at DC.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Section {
    b: [f64; 3],
    a: [f64; 2],
}

impl Section {
    /// The low-pass section with damping `zeta` and prewarped `k = tan(pi f_c / f_s)`.
    fn low_pass(k: f64, zeta: f64) -> Self {
        let norm = 1.0 / (1.0 + 2.0 * zeta * k + k * k);
        let b0 = k * k * norm;
        Self {
            b: [b0, 2.0 * b0, b0],
            a: [
                2.0 * (k * k - 1.0) * norm,
                (1.0 - 2.0 * zeta * k + k * k) * norm,
            ],
        }
    }

    /// Filters `x` in place (transposed direct form II), starting in the steady state of
    /// `x[0]`.
    fn run(&self, x: &mut [f64]) {
        let [b0, b1, b2] = self.b;
        let [a1, a2] = self.a;
        let x0 = x.first().copied().unwrap_or(0.0);
        let mut s2 = (b2 - a2) * x0;
        let mut s1 = (b1 - a1) * x0 + s2;
        for v in x.iter_mut() {
            let input = *v;
            let y = b0 * input + s1;
            s1 = b1 * input - a1 * y + s2;
            s2 = b2 * input - a2 * y;
            *v = y;
        }
    }
}

/// A zero-phase Butterworth low-pass at a sampling rate (module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct Filter {
    /// Sampling rate \[Hz\].
    pub rate: f64,
    /// Cut-off frequency \[Hz\] (-3 dB of each pass; -6 dB forward and backward).
    pub cutoff: f64,
    sections: Vec<Section>,
}

impl Filter {
    /// The filter for sampling rate `rate` \[Hz\] with the cut-off `cutoff` \[Hz\], or
    /// [`DEFAULT_CUTOFF_FRACTION`] of the rate.
    ///
    /// # Errors
    /// [`FilterError::Cutoff`] unless `0 < cutoff < rate / 2`.
    pub fn new(rate: f64, cutoff: Option<f64>) -> Result<Self, FilterError> {
        let cutoff = cutoff.unwrap_or(DEFAULT_CUTOFF_FRACTION * rate);
        if !(cutoff > 0.0 && cutoff < rate / 2.0) {
            return Err(FilterError::Cutoff { cutoff, rate });
        }
        let k = (PI * cutoff / rate).tan();
        let sections = (0..ORDER / 2)
            .map(|j| {
                let zeta = (PI * (2 * j + 1) as f64 / (2 * ORDER) as f64).sin();
                Section::low_pass(k, zeta)
            })
            .collect();
        Ok(Self {
            rate,
            cutoff,
            sections,
        })
    }

    /// Samples at each end of a log that the fit leaves out ([`EDGE_PERIODS`] periods of the
    /// cut-off, at least the 4 of the difference stencils).
    pub fn edge(&self) -> usize {
        ((EDGE_PERIODS * self.rate / self.cutoff).ceil() as usize).max(4)
    }

    /// Fewest samples of a log: the two edges and [`MIN_KEPT`] decimated ones.
    pub fn min_samples(&self) -> usize {
        2 * self.edge() + MIN_KEPT * self.decimation()
    }

    /// The indices of the samples the fit uses, of a log of `n` samples: every
    /// [`Filter::decimation`]-th one away from the edges.
    pub fn kept(&self, n: usize) -> std::iter::StepBy<std::ops::Range<usize>> {
        (self.edge().min(n)..n.saturating_sub(self.edge())).step_by(self.decimation())
    }

    /// The fit keeps every `decimation`-th sample, `floor(rate / (2 cutoff))` (20 at the
    /// default cut-off): the filtered noise is correlated over about `1 / (2 cutoff)`, and the
    /// standard deviations of least squares assume uncorrelated residuals. Keeping every
    /// sample would not improve the estimate but would shrink its standard deviations by
    /// about the square root of this factor (measured: 12 of 39 base parameters beyond 3 of
    /// those, the worst at 7). Gautier's decimation after parallel filtering.
    pub fn decimation(&self) -> usize {
        ((self.rate / (2.0 * self.cutoff)).floor() as usize).max(1)
    }

    fn pass(&self, x: &mut [f64]) {
        for s in &self.sections {
            s.run(x);
        }
    }

    /// `x` low-passed forward and backward (same length; module documentation).
    pub fn smooth(&self, x: &[f64]) -> Vec<f64> {
        let n = x.len();
        if n < 2 {
            return x.to_vec();
        }
        let pad = self.edge().min(n - 1);
        let (first, last) = (x[0], x[n - 1]);
        let mut ext: Vec<f64> = Vec::with_capacity(n + 2 * pad);
        ext.extend((1..=pad).rev().map(|j| 2.0 * first - x[j]));
        ext.extend_from_slice(x);
        ext.extend((1..=pad).map(|j| 2.0 * last - x[n - 1 - j]));
        self.pass(&mut ext);
        ext.reverse();
        self.pass(&mut ext);
        ext.reverse();
        ext[pad..pad + n].to_vec()
    }
}

/// Central difference weights of order 8 for the first derivative (times 1/h), offsets 1..4
/// (antisymmetric).
const D1: [f64; 4] = [4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0];
/// The same for the second derivative (times 1/h^2), offsets 0..4 (symmetric).
const D2: [f64; 5] = [
    -205.0 / 72.0,
    8.0 / 5.0,
    -1.0 / 5.0,
    8.0 / 315.0,
    -1.0 / 560.0,
];

/// The first and second derivative of the sampled `x` at index `k` (step `h` \[s\]) by the
/// central differences of order 8.
///
/// # Panics
/// Unless `4 <= k < x.len() - 4` (the kept samples of [`Filter::kept`] always are).
pub fn derivatives(x: &[f64], k: usize, h: f64) -> (f64, f64) {
    let mut d1 = 0.0;
    let mut d2 = D2[0] * x[k];
    for j in 1..=4 {
        d1 += D1[j - 1] * (x[k + j] - x[k - j]);
        d2 += D2[j] * (x[k + j] + x[k - j]);
    }
    (d1 / h, d2 / (h * h))
}

/// `x` with every jump of more than pi between neighbours undone by a multiple of 2 pi (an
/// encoder that wraps at +-pi).
pub fn unwrap(x: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(x.len());
    let mut offset = 0.0;
    for (k, &v) in x.iter().enumerate() {
        if k > 0 {
            let jump = v - x[k - 1];
            offset -= 2.0 * PI * (jump / (2.0 * PI)).round();
        }
        out.push(v + offset);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Largest errors of the smoothed `input` and its two derivatives against `x` (relative
    /// to w_ref^0, w_ref^1, w_ref^2 for a unit amplitude).
    fn worst(
        f: &Filter,
        input: impl Fn(f64) -> f64,
        x: impl Fn(f64) -> [f64; 3],
        w_ref: f64,
    ) -> [f64; 3] {
        let n = 3000;
        let h = 1.0 / f.rate;
        let samples: Vec<f64> = (0..n).map(|k| input(k as f64 * h)).collect();
        let s = f.smooth(&samples);
        let mut worst = [0.0_f64; 3];
        for k in f.kept(n) {
            let exact = x(k as f64 * h);
            let (d1, d2) = derivatives(&s, k, h);
            worst[0] = worst[0].max((s[k] - exact[0]).abs());
            worst[1] = worst[1].max((d1 - exact[1]).abs() / w_ref);
            worst[2] = worst[2].max((d2 - exact[2]).abs() / (w_ref * w_ref));
        }
        worst
    }

    #[test]
    fn smooth_is_exact_on_slow_sinusoids_and_removes_fast_ones() {
        let f = Filter::new(1000.0, None).expect("valid");
        assert_eq!(f.cutoff, 25.0);
        let w = 2.0 * PI * 2.0;
        let slow = |t: f64| {
            let a = w * t + 0.3;
            [a.sin(), w * a.cos(), -w * w * a.sin()]
        };
        // A 2 Hz component passes with (2/25)^8 = 1.7e-9 loss, and its derivatives too.
        let e = worst(&f, |t| slow(t)[0], slow, w);
        assert!(e.iter().all(|x| *x < 1e-8), "{e:?}");
        // A 200 Hz one is attenuated to (25/200)^8 = 6e-8 or less.
        let fast = |t: f64| (2.0 * PI * 200.0 * t).sin();
        let e = worst(&f, fast, |_| [0.0; 3], 2.0 * PI * 200.0);
        assert!(e.iter().all(|x| *x < 6e-8), "{e:?}");
    }

    #[test]
    fn unwrap_undoes_wrapping() {
        let x: Vec<f64> = (0..100).map(|k| k as f64 * 0.1).collect();
        let wrapped: Vec<f64> = x
            .iter()
            .map(|v| (v + PI).rem_euclid(2.0 * PI) - PI)
            .collect();
        let back = unwrap(&wrapped);
        for (a, b) in x.iter().zip(&back) {
            assert!((a - b).abs() < 1e-12);
        }
    }

    #[test]
    fn bad_cutoffs_are_refused() {
        assert!(Filter::new(1000.0, Some(500.0)).is_err());
        assert!(Filter::new(1000.0, Some(0.0)).is_err());
        assert!(Filter::new(1000.0, Some(f64::NAN)).is_err());
    }
}
