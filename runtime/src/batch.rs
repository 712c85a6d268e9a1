//! Batch evaluation of the generated code over slices of states, several states per
//! instruction (SIMD lanes), with results bit-identical to the scalar generated functions.
//!
//! Every entry point of `agile-wrist-generated` has a batch form generic over a lane type
//! (`name_lanes`, `name_batch` and a unit struct implementing `Batch`, see that crate). This
//! module supplies the lane types, [`F64x4`] and [`F32x8`] over the `wide` crate, checks the
//! lengths of the slices ([`BatchError`], never a panic) and picks the code for the machine at
//! run time: on x86-64 with AVX2 the batch body is compiled with AVX2 enabled
//! (`#[target_feature]`), otherwise for the baseline target.
//!
//! Bit-identity: each lane executes the scalar function's operations in the same order
//! (IEEE 754 `+ - * /` and `sqrt` are correctly rounded per lane, no fused multiply-add is
//! enabled or emitted), and `atan2` is the scalar `atan2` called on every lane. The last chunk
//! of a batch is padded by repeating its last state, so the tail runs through the same code.
//!
//! The outputs are the raw generated structs with their validity figures; decide on each with
//! [`crate::validity::check`], as the scalar wrappers of [`crate::generated`] do.
//!
//! For an entry point without a named wrapper here (new entry points of the generator get
//! their batch form automatically), use [`evaluate`] or [`f32::evaluate`] with its unit
//! struct, e.g. `evaluate::<agile_wrist_generated::InverseKinematicsBatch>((&r,), &mut out)`.

use core::ops::{Add, Div, Mul, Neg, Sub};

use agile_wrist_generated as gen;

pub use gen::{Dynamics, InverseKinematics, Kinematics};

/// Why a batch was refused: the slices do not hold the same number of states.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum BatchError {
    /// Input `input` has `len` states where the output has room for `expected`.
    #[error("input {input} has {len} states, but the output has room for {expected}")]
    LengthMismatch {
        /// The argument name (`"r"`, `"w"`, `"e"`).
        input: &'static str,
        /// Its number of states.
        len: usize,
        /// The length of the output slice.
        expected: usize,
    },
}

macro_rules! lane_type {
    ($name:ident, $wide:ty, $real:ty, $lanes:expr, $trait:path, $doc:literal) => {
        #[doc = $doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct $name(pub $wide);

        impl Add for $name {
            type Output = Self;
            #[inline(always)]
            fn add(self, o: Self) -> Self {
                Self(self.0 + o.0)
            }
        }
        impl Sub for $name {
            type Output = Self;
            #[inline(always)]
            fn sub(self, o: Self) -> Self {
                Self(self.0 - o.0)
            }
        }
        impl Mul for $name {
            type Output = Self;
            #[inline(always)]
            fn mul(self, o: Self) -> Self {
                Self(self.0 * o.0)
            }
        }
        impl Div for $name {
            type Output = Self;
            #[inline(always)]
            fn div(self, o: Self) -> Self {
                Self(self.0 / o.0)
            }
        }
        impl Neg for $name {
            type Output = Self;
            /// Flips the sign bit of every lane (as scalar negation: `-0.0` from `0.0`).
            #[inline(always)]
            fn neg(self) -> Self {
                Self(-self.0)
            }
        }
        impl $trait for $name {
            const LANES: usize = $lanes;
            #[inline(always)]
            fn splat(x: $real) -> Self {
                Self(<$wide>::splat(x))
            }
            #[inline(always)]
            fn from_fn(f: impl FnMut(usize) -> $real) -> Self {
                Self(<$wide>::new(core::array::from_fn(f)))
            }
            #[inline(always)]
            fn lane(self, i: usize) -> $real {
                self.0.as_array()[i % $lanes]
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                Self(self.0.sqrt())
            }
        }
    };
}

lane_type!(
    F64x4,
    wide::f64x4,
    f64,
    4,
    gen::Lanes,
    "Four `f64` lanes (`wide::f64x4`, one AVX register): the lane type of the `f64` batch forms."
);
lane_type!(
    F32x8,
    wide::f32x8,
    f32,
    8,
    gen::f32::Lanes,
    "Eight `f32` lanes (`wide::f32x8`, one AVX register): the lane type of the `f32` batch forms."
);

/// States per task of the `par_` functions: large enough that a task costs far more than
/// its scheduling, small enough to balance two to a few dozen cores.
#[cfg(feature = "rayon")]
pub const PAR_CHUNK: usize = 1024;

/// The dispatch and the generic entry points of one precision (`$batch`: the `Batch` trait,
/// `$lane`: the lane type).
macro_rules! dispatch {
    ($batch:path, $lane:ty) => {
        /// `Ok` when every input slice has `len` states.
        fn check<E: $batch>(
            states: &E::States<'_>,
            len: usize,
        ) -> Result<(), $crate::batch::BatchError> {
            for (arg, &input) in E::ARGS.iter().enumerate() {
                let n = E::len(states, arg);
                if n != len {
                    return Err($crate::batch::BatchError::LengthMismatch {
                        input,
                        len: n,
                        expected: len,
                    });
                }
            }
            Ok(())
        }

        /// Runs the batch form with the widest code the machine has.
        fn run<E: $batch>(states: E::States<'_>, out: &mut [E::Output]) {
            #[cfg(target_arch = "x86_64")]
            {
                if std::is_x86_feature_detected!("avx2") {
                    // SAFETY: `run_avx2` is only unsafe because it is compiled with AVX2
                    // enabled; calling it is sound exactly when the CPU executing it supports
                    // AVX2, which `is_x86_feature_detected!` has just confirmed at run time.
                    // Its body is safe code (no pointers, no unchecked indexing).
                    unsafe { run_avx2::<E>(states, out) };
                    return;
                }
            }
            E::evaluate::<$lane>(states, out);
        }

        /// The batch form compiled with AVX2 (the generic body is `#[inline(always)]`, so it
        /// is instantiated here with these target features).
        ///
        /// # Safety
        /// The CPU must support AVX2.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2")]
        unsafe fn run_avx2<E: $batch>(states: E::States<'_>, out: &mut [E::Output]) {
            E::evaluate::<$lane>(states, out);
        }

        #[cfg(feature = "rayon")]
        fn par_run<E: $batch>(states: E::States<'_>, out: &mut [E::Output]) {
            use rayon::prelude::*;
            out.par_chunks_mut($crate::batch::PAR_CHUNK)
                .enumerate()
                .for_each(|(k, chunk)| {
                    let start = k * $crate::batch::PAR_CHUNK;
                    run::<E>(E::slice(&states, start, start + chunk.len()), chunk);
                });
        }
    };
}

dispatch!(gen::Batch, F64x4);

/// Entry point `E` (a unit struct of `agile-wrist-generated`, e.g.
/// `InverseDynamicsCompleteBatch`) on every state: `out[k]` from state `k` of every input.
///
/// # Errors
/// [`BatchError::LengthMismatch`] (and nothing written) when an input slice does not have
/// `out.len()` states.
///
/// ```
/// use agile_wrist::batch::{evaluate, InverseKinematics};
/// use agile_wrist_generated::{inverse_kinematics, InverseKinematicsBatch};
/// let r = [[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 5];
/// let mut out = [InverseKinematics::default(); 5];
/// evaluate::<InverseKinematicsBatch>((&r,), &mut out)?;
/// assert_eq!(out[4], inverse_kinematics(&r[4]));
/// # Ok::<(), agile_wrist::batch::BatchError>(())
/// ```
pub fn evaluate<E: gen::Batch>(
    states: E::States<'_>,
    out: &mut [E::Output],
) -> Result<(), BatchError> {
    check::<E>(&states, out.len())?;
    run::<E>(states, out);
    Ok(())
}

/// [`evaluate`] split across threads (rayon) in chunks of [`PAR_CHUNK`] states; the same
/// results, bit for bit.
///
/// # Errors
/// As [`evaluate`].
///
/// ```
/// use agile_wrist::batch::{par_evaluate, Dynamics};
/// use agile_wrist_generated::{inverse_dynamics_complete, InverseDynamicsCompleteBatch};
/// let r = vec![[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 3000];
/// let (w, e) = (vec![[0.1, 0.2, 0.3]; 3000], vec![[1.0, 0.0, -1.0]; 3000]);
/// let mut out = vec![Dynamics::default(); 3000];
/// par_evaluate::<InverseDynamicsCompleteBatch>((&r, &w, &e), &mut out)?;
/// assert_eq!(out[2999], inverse_dynamics_complete(&r[0], &w[0], &e[0]));
/// # Ok::<(), agile_wrist::batch::BatchError>(())
/// ```
#[cfg(feature = "rayon")]
pub fn par_evaluate<E: gen::Batch>(
    states: E::States<'_>,
    out: &mut [E::Output],
) -> Result<(), BatchError> {
    check::<E>(&states, out.len())?;
    par_run::<E>(states, out);
    Ok(())
}

/// [`agile_wrist_generated::inverse_kinematics`] of every orientation `r[k]` (row-major
/// R = a_P0) into `out[k]`.
///
/// # Errors
/// [`BatchError::LengthMismatch`] when `r.len() != out.len()`.
///
/// ```
/// use agile_wrist::batch::{self, BatchError, InverseKinematics};
/// let r = [[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 3];
/// let mut out = [InverseKinematics::default(); 2];
/// assert_eq!(
///     batch::inverse_kinematics(&r, &mut out),
///     Err(BatchError::LengthMismatch { input: "r", len: 3, expected: 2 })
/// );
/// ```
pub fn inverse_kinematics(r: &[[f64; 9]], out: &mut [InverseKinematics]) -> Result<(), BatchError> {
    evaluate::<gen::InverseKinematicsBatch>((r,), out)
}

/// [`agile_wrist_generated::kinematics`] of every state (`r[k]`, `w[k]` \[rad/s\], `e[k]`
/// \[rad/s^2\], T0 components) into `out[k]`.
///
/// # Errors
/// [`BatchError::LengthMismatch`] when a slice's length differs from `out.len()`.
///
/// ```
/// use agile_wrist::batch::{self, Kinematics};
/// let r = [[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 6];
/// let (w, e) = ([[0.1, 0.0, 0.2]; 6], [[0.0; 3]; 6]);
/// let mut out = [Kinematics::default(); 6];
/// batch::kinematics(&r, &w, &e, &mut out)?;
/// assert_eq!(out[5], agile_wrist_generated::kinematics(&r[5], &w[5], &e[5]));
/// # Ok::<(), agile_wrist::batch::BatchError>(())
/// ```
pub fn kinematics(
    r: &[[f64; 9]],
    w: &[[f64; 3]],
    e: &[[f64; 3]],
    out: &mut [Kinematics],
) -> Result<(), BatchError> {
    evaluate::<gen::KinematicsBatch>((r, w, e), out)
}

/// [`agile_wrist_generated::inverse_dynamics_complete`] of every state into `out[k]`
/// (torques \[N m\], powers \[W\], rates \[rad/s\], validity figures).
///
/// # Errors
/// [`BatchError::LengthMismatch`] when a slice's length differs from `out.len()`.
///
/// ```
/// use agile_wrist::batch::{self, BatchError, Dynamics};
/// let r = [[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 7];
/// let (w, e) = ([[0.1, 0.0, 0.2]; 7], [[1.0, 2.0, 3.0]; 7]);
/// let mut out = [Dynamics::default(); 7];
/// batch::inverse_dynamics_complete(&r, &w, &e, &mut out)?;
/// assert_eq!(out[6], agile_wrist_generated::inverse_dynamics_complete(&r[6], &w[6], &e[6]));
/// let short = batch::inverse_dynamics_complete(&r, &w[..6], &e, &mut out);
/// assert_eq!(short, Err(BatchError::LengthMismatch { input: "w", len: 6, expected: 7 }));
/// # Ok::<(), BatchError>(())
/// ```
pub fn inverse_dynamics_complete(
    r: &[[f64; 9]],
    w: &[[f64; 3]],
    e: &[[f64; 3]],
    out: &mut [Dynamics],
) -> Result<(), BatchError> {
    evaluate::<gen::InverseDynamicsCompleteBatch>((r, w, e), out)
}

/// [`agile_wrist_generated::inverse_dynamics_simplified`] of every state into `out[k]`.
///
/// # Errors
/// [`BatchError::LengthMismatch`] when a slice's length differs from `out.len()`.
///
/// ```
/// use agile_wrist::batch::{self, Dynamics};
/// let r = [[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 2];
/// let (w, e) = ([[0.1, 0.0, 0.2]; 2], [[1.0, 2.0, 3.0]; 2]);
/// let mut out = [Dynamics::default(); 2];
/// batch::inverse_dynamics_simplified(&r, &w, &e, &mut out)?;
/// assert_eq!(out[1], agile_wrist_generated::inverse_dynamics_simplified(&r[1], &w[1], &e[1]));
/// # Ok::<(), agile_wrist::batch::BatchError>(())
/// ```
pub fn inverse_dynamics_simplified(
    r: &[[f64; 9]],
    w: &[[f64; 3]],
    e: &[[f64; 3]],
    out: &mut [Dynamics],
) -> Result<(), BatchError> {
    evaluate::<gen::InverseDynamicsSimplifiedBatch>((r, w, e), out)
}

/// [`inverse_dynamics_complete`] split across threads (rayon); the same results.
///
/// # Errors
/// As [`inverse_dynamics_complete`].
///
/// ```
/// use agile_wrist::batch::{self, Dynamics};
/// let r = vec![[1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 2500];
/// let (w, e) = (vec![[0.1, 0.0, 0.2]; 2500], vec![[1.0, 2.0, 3.0]; 2500]);
/// let (mut par, mut seq) = (vec![Dynamics::default(); 2500], vec![Dynamics::default(); 2500]);
/// batch::par_inverse_dynamics_complete(&r, &w, &e, &mut par)?;
/// batch::inverse_dynamics_complete(&r, &w, &e, &mut seq)?;
/// assert_eq!(par, seq);
/// # Ok::<(), batch::BatchError>(())
/// ```
#[cfg(feature = "rayon")]
pub fn par_inverse_dynamics_complete(
    r: &[[f64; 9]],
    w: &[[f64; 3]],
    e: &[[f64; 3]],
    out: &mut [Dynamics],
) -> Result<(), BatchError> {
    par_evaluate::<gen::InverseDynamicsCompleteBatch>((r, w, e), out)
}

/// The `f32` batch forms (`agile_wrist_generated::f32`), eight lanes ([`F32x8`]).
pub mod f32 {
    use agile_wrist_generated::f32 as gen;

    use super::{BatchError, F32x8};

    pub use gen::{Dynamics, InverseKinematics, Kinematics};

    dispatch!(gen::Batch, F32x8);

    /// [`super::evaluate`] for the `f32` entry points (`agile_wrist_generated::f32::*Batch`).
    ///
    /// # Errors
    /// [`BatchError::LengthMismatch`] when an input slice does not have `out.len()` states.
    ///
    /// ```
    /// use agile_wrist::batch::f32::{evaluate, InverseKinematics};
    /// use agile_wrist_generated::f32::{inverse_kinematics, InverseKinematicsBatch};
    /// let r = [[1.0f32, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 9];
    /// let mut out = [InverseKinematics::default(); 9];
    /// evaluate::<InverseKinematicsBatch>((&r,), &mut out)?;
    /// assert_eq!(out[8], inverse_kinematics(&r[8]));
    /// # Ok::<(), agile_wrist::batch::BatchError>(())
    /// ```
    pub fn evaluate<E: gen::Batch>(
        states: E::States<'_>,
        out: &mut [E::Output],
    ) -> Result<(), BatchError> {
        check::<E>(&states, out.len())?;
        run::<E>(states, out);
        Ok(())
    }

    /// [`evaluate`] split across threads (rayon); the same results.
    ///
    /// # Errors
    /// As [`evaluate`].
    ///
    /// ```
    /// use agile_wrist::batch::f32::{par_evaluate, Dynamics};
    /// use agile_wrist_generated::f32::{inverse_dynamics_complete, InverseDynamicsCompleteBatch};
    /// let r = vec![[1.0f32, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 2100];
    /// let (w, e) = (vec![[0.1f32, 0.2, 0.3]; 2100], vec![[1.0f32, 0.0, -1.0]; 2100]);
    /// let mut out = vec![Dynamics::default(); 2100];
    /// par_evaluate::<InverseDynamicsCompleteBatch>((&r, &w, &e), &mut out)?;
    /// assert_eq!(out[2099], inverse_dynamics_complete(&r[0], &w[0], &e[0]));
    /// # Ok::<(), agile_wrist::batch::BatchError>(())
    /// ```
    #[cfg(feature = "rayon")]
    pub fn par_evaluate<E: gen::Batch>(
        states: E::States<'_>,
        out: &mut [E::Output],
    ) -> Result<(), BatchError> {
        check::<E>(&states, out.len())?;
        par_run::<E>(states, out);
        Ok(())
    }

    /// [`agile_wrist_generated::f32::inverse_dynamics_complete`] of every state into `out[k]`.
    ///
    /// # Errors
    /// [`BatchError::LengthMismatch`] when a slice's length differs from `out.len()`.
    ///
    /// ```
    /// use agile_wrist::batch::f32::{inverse_dynamics_complete, Dynamics};
    /// let r = [[1.0f32, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 11];
    /// let (w, e) = ([[0.1f32, 0.0, 0.2]; 11], [[1.0f32, 2.0, 3.0]; 11]);
    /// let mut out = [Dynamics::default(); 11];
    /// inverse_dynamics_complete(&r, &w, &e, &mut out)?;
    /// let scalar = agile_wrist_generated::f32::inverse_dynamics_complete(&r[10], &w[10], &e[10]);
    /// assert_eq!(out[10], scalar);
    /// # Ok::<(), agile_wrist::batch::BatchError>(())
    /// ```
    pub fn inverse_dynamics_complete(
        r: &[[f32; 9]],
        w: &[[f32; 3]],
        e: &[[f32; 3]],
        out: &mut [Dynamics],
    ) -> Result<(), BatchError> {
        evaluate::<gen::InverseDynamicsCompleteBatch>((r, w, e), out)
    }

    /// [`agile_wrist_generated::f32::inverse_dynamics_simplified`] of every state into `out[k]`.
    ///
    /// # Errors
    /// [`BatchError::LengthMismatch`] when a slice's length differs from `out.len()`.
    ///
    /// ```
    /// use agile_wrist::batch::f32::{inverse_dynamics_simplified, Dynamics};
    /// let r = [[1.0f32, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 3];
    /// let (w, e) = ([[0.1f32, 0.0, 0.2]; 3], [[1.0f32, 2.0, 3.0]; 3]);
    /// let mut out = [Dynamics::default(); 3];
    /// inverse_dynamics_simplified(&r, &w, &e, &mut out)?;
    /// let scalar = agile_wrist_generated::f32::inverse_dynamics_simplified(&r[2], &w[2], &e[2]);
    /// assert_eq!(out[2], scalar);
    /// # Ok::<(), agile_wrist::batch::BatchError>(())
    /// ```
    pub fn inverse_dynamics_simplified(
        r: &[[f32; 9]],
        w: &[[f32; 3]],
        e: &[[f32; 3]],
        out: &mut [Dynamics],
    ) -> Result<(), BatchError> {
        evaluate::<gen::InverseDynamicsSimplifiedBatch>((r, w, e), out)
    }

    /// [`agile_wrist_generated::f32::kinematics`] of every state into `out[k]`.
    ///
    /// # Errors
    /// [`BatchError::LengthMismatch`] when a slice's length differs from `out.len()`.
    ///
    /// ```
    /// use agile_wrist::batch::f32::{kinematics, Kinematics};
    /// let r = [[1.0f32, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 4];
    /// let (w, e) = ([[0.1f32, 0.0, 0.2]; 4], [[1.0f32, 2.0, 3.0]; 4]);
    /// let mut out = [Kinematics::default(); 4];
    /// kinematics(&r, &w, &e, &mut out)?;
    /// assert_eq!(out[3], agile_wrist_generated::f32::kinematics(&r[3], &w[3], &e[3]));
    /// # Ok::<(), agile_wrist::batch::BatchError>(())
    /// ```
    pub fn kinematics(
        r: &[[f32; 9]],
        w: &[[f32; 3]],
        e: &[[f32; 3]],
        out: &mut [Kinematics],
    ) -> Result<(), BatchError> {
        evaluate::<gen::KinematicsBatch>((r, w, e), out)
    }

    /// [`agile_wrist_generated::f32::inverse_kinematics`] of every orientation into `out[k]`.
    ///
    /// # Errors
    /// [`BatchError::LengthMismatch`] when `r.len() != out.len()`.
    ///
    /// ```
    /// use agile_wrist::batch::f32::{inverse_kinematics, InverseKinematics};
    /// let r = [[1.0f32, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]; 10];
    /// let mut out = [InverseKinematics::default(); 10];
    /// inverse_kinematics(&r, &mut out)?;
    /// assert_eq!(out[9], agile_wrist_generated::f32::inverse_kinematics(&r[9]));
    /// # Ok::<(), agile_wrist::batch::BatchError>(())
    /// ```
    pub fn inverse_kinematics(
        r: &[[f32; 9]],
        out: &mut [InverseKinematics],
    ) -> Result<(), BatchError> {
        evaluate::<gen::InverseKinematicsBatch>((r,), out)
    }
}
