//! Batch evaluation of the generated code over slices of states, several states per
//! instruction (SIMD lanes), with results bit-identical to the scalar generated functions
//! except for the sign and payload of a NaN.
//!
//! Every entry point of `agile-wrist-generated` has batch forms, `name_batch`, in three
//! modules of that crate: `batch_avx` (x86-64 AVX, 256-bit vectors: 4 `f64` or 8 `f32` states
//! per instruction), `batch_sse2` (x86-64 SSE2, 128-bit vectors: 2 or 4) and `batch` (portable
//! arrays, 4 or 8). This module checks the lengths of the slices ([`BatchError`], never a panic,
//! nothing written on error) and picks the widest code the machine runs, at run time
//! ([`lane_kind`]): no `RUSTFLAGS` needed.
//!
//! Bit-identity: each lane executes the scalar function's operations in the same order
//! (IEEE 754 `+ - * /` and `sqrt` are correctly rounded per lane; Rust never contracts them into
//! fused multiply-adds and FMA is not enabled), and `atan2` is the scalar `atan2` called on
//! every lane. The last chunk of a batch is padded by repeating its last state, so the tail runs
//! through the same code. This holds for every number that is not NaN; a NaN result is NaN in
//! both, but IEEE 754, Rust and the hardware leave its sign and payload open (an invalid
//! operation gives x86-64's negative default NaN, and of two NaN operands either may come out),
//! so those bits are not part of the promise (docs/model.md section 12, "NaN results"). The
//! safe wrappers of [`crate::generated`] never return a NaN inside `Ok`.
//!
//! The outputs are the raw generated structs with their validity figures; decide on each with
//! [`crate::validity::check`], as the scalar wrappers of [`crate::generated`] do.
//!
//! With the `rayon` feature, `par_name` splits a long batch across threads in chunks of
//! `PAR_CHUNK` states (the same results, bit for bit).

/// Why a batch was refused: the slices do not hold the same number of states.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum BatchError {
    /// Input `input` has `len` states where the output has room for `expected`.
    #[error("input {input} has {len} states, but the output has room for {expected}")]
    LengthMismatch {
        /// The argument name (`"r"`, `"w"`, `"e"`, `"phi10"`, `"r_guess"`).
        input: &'static str,
        /// Its number of states.
        len: usize,
        /// The length of the output slice.
        expected: usize,
    },
}

/// `Ok` when input `input` has `len == expected` states.
fn check(input: &'static str, len: usize, expected: usize) -> Result<(), BatchError> {
    if len == expected {
        Ok(())
    } else {
        Err(BatchError::LengthMismatch {
            input,
            len,
            expected,
        })
    }
}

/// States per task of the `par_` functions: large enough that a task costs far more than its
/// scheduling, small enough to balance two to a few dozen cores; a multiple of both lane
/// counts, so only the last task pads.
#[cfg(feature = "rayon")]
pub const PAR_CHUNK: usize = 512;

/// The lane type of the batch functions: which vector instructions run the lanes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LaneKind {
    /// x86-64 with AVX (detected at run time): 256-bit vectors.
    Avx,
    /// Other x86-64 CPUs: SSE2, 128-bit vectors.
    Sse2,
    /// Arrays of lanes, for other architectures.
    Portable,
}

impl LaneKind {
    /// The lowercase name: `"avx"`, `"sse2"` or `"portable"` (what [`Display`](std::fmt::Display)
    /// writes).
    ///
    /// ```
    /// use agile_wrist::batch::LaneKind;
    /// assert_eq!(LaneKind::Sse2.name(), "sse2");
    /// assert_eq!(LaneKind::Avx.to_string(), "avx");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Self::Avx => "avx",
            Self::Sse2 => "sse2",
            Self::Portable => "portable",
        }
    }
}

impl std::fmt::Display for LaneKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The lane type the batch functions use on this machine: [`LaneKind::Avx`] (x86-64 with AVX,
/// detected at run time), [`LaneKind::Sse2`] (other x86-64 CPUs) or [`LaneKind::Portable`]
/// (other architectures).
///
/// ```
/// use agile_wrist::batch::{lane_kind, LaneKind};
/// let kind = lane_kind();
/// #[cfg(target_arch = "x86_64")]
/// let avx = std::is_x86_feature_detected!("avx");
/// #[cfg(target_arch = "x86_64")]
/// assert_eq!(kind, if avx { LaneKind::Avx } else { LaneKind::Sse2 });
/// #[cfg(not(target_arch = "x86_64"))]
/// assert_eq!(kind, LaneKind::Portable);
/// ```
pub fn lane_kind() -> LaneKind {
    #[cfg(target_arch = "x86_64")]
    {
        if std::is_x86_feature_detected!("avx") {
            LaneKind::Avx
        } else {
            LaneKind::Sse2
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        LaneKind::Portable
    }
}

/// The safe batch wrapper `$name` (and `par_$name` with rayon) of the generated `$batch` of
/// module `$gen`, arguments `$arg` of `$len` numbers of type `$real`, output `$out`; the doc
/// example refuses a batch whose first argument `$first` is one state short.
macro_rules! batch_entry {
    (
        $gen:literal, $module:literal, $real:ident, $name:ident, $batch:ident, $out:ident,
        $first:ident, ($($arg:ident: $len:literal),+)
    ) => {
        #[doc = concat!(
            "[`", $gen, "::", stringify!($name),
            "`] of every state: `out[k]` from state `k` of every input, several states per \
             instruction (256-bit AVX vectors when the machine has them, see [`lane_kind`](crate::batch::lane_kind)), the same bits as the scalar function.\n\n",
            "# Errors\n",
            "[`BatchError::LengthMismatch`] (and nothing written) when an input's length \
             differs from `out.len()`.\n\n",
            "```\n",
            "use agile_wrist::batch::", $module, " as batch;\n",
            "use ", $gen, " as gen;\n",
            "let n = 11;\n",
            $("let ", stringify!($arg), ": Vec<[", stringify!($real), "; ", stringify!($len),
              "]> = (0..n).map(|k| ::core::array::from_fn(|j| (0.3 * (k + j) as ",
              stringify!($real), ").sin())).collect();\n",)+
            "let mut out = vec![gen::", stringify!($out), "::default(); n];\n",
            "batch::", stringify!($name), "(", $("&", stringify!($arg), ", ",)+ "&mut out)?;\n",
            "for k in 0..n {\n",
            "    let scalar = gen::", stringify!($name), "(", $("&", stringify!($arg), "[k], ",)+ ");\n",
            "    assert_eq!(format!(\"{:?}\", out[k]), format!(\"{scalar:?}\"));\n",
            "}\n",
            "let ", stringify!($first), " = &", stringify!($first), "[1..];\n",
            "let bad = batch::", stringify!($name), "(", $("&", stringify!($arg), ", ",)+ "&mut out);\n",
            "let expected = agile_wrist::batch::BatchError::LengthMismatch { input: \"",
            stringify!($first), "\", len: 10, expected: 11 };\n",
            "assert_eq!(bad, Err(expected));\n",
            "# Ok::<(), agile_wrist::batch::BatchError>(())\n",
            "```"
        )]
        pub fn $name($($arg: &[[$real; $len]],)+ out: &mut [gen::$out]) -> Result<(), BatchError> {
            $(check(stringify!($arg), $arg.len(), out.len())?;)+
            #[cfg(target_arch = "x86_64")]
            {
                if std::is_x86_feature_detected!("avx") {
                    // SAFETY: the function is safe code compiled with the `avx` target feature;
                    // calling it is sound when the CPU has AVX, which was just detected.
                    unsafe { gen::batch_avx::$batch($($arg,)+ out) };
                } else {
                    // SAFETY: as above with `sse2`, which every x86-64 CPU has (it is part of
                    // the x86-64 baseline, `cfg(target_feature = "sse2")`).
                    unsafe { gen::batch_sse2::$batch($($arg,)+ out) };
                }
            }
            #[cfg(not(target_arch = "x86_64"))]
            gen::batch::$batch($($arg,)+ out);
            Ok(())
        }

        #[cfg(feature = "rayon")]
        paste::paste! {
            #[doc = concat!(
                "[`", stringify!($name), "`] split across threads (rayon) in chunks of \
                 [`PAR_CHUNK`](crate::batch::PAR_CHUNK) states; the same results, bit for bit.\n\n",
                "# Errors\n",
                "As [`", stringify!($name), "`].\n\n",
                "```\n",
                "use agile_wrist::batch::", $module, " as batch;\n",
                "let n = 2000;\n",
                $("let ", stringify!($arg), ": Vec<[", stringify!($real), "; ", stringify!($len),
                  "]> = (0..n).map(|k| ::core::array::from_fn(|j| (0.01 * (k + j) as ",
                  stringify!($real), ").cos())).collect();\n",)+
                "let mut par = vec![Default::default(); n];\n",
                "let mut one = vec![Default::default(); n];\n",
                "batch::par_", stringify!($name), "(", $("&", stringify!($arg), ", ",)+ "&mut par)?;\n",
                "batch::", stringify!($name), "(", $("&", stringify!($arg), ", ",)+ "&mut one)?;\n",
                "assert_eq!(format!(\"{par:?}\"), format!(\"{one:?}\"));\n",
                "# Ok::<(), agile_wrist::batch::BatchError>(())\n",
                "```"
            )]
            pub fn [<par_ $name>]($($arg: &[[$real; $len]],)+ out: &mut [gen::$out]) -> Result<(), BatchError> {
                use rayon::prelude::*;
                $(check(stringify!($arg), $arg.len(), out.len())?;)+
                out.par_chunks_mut($crate::batch::PAR_CHUNK)
                    .enumerate()
                    .try_for_each(|(k, chunk)| {
                        let start = k * $crate::batch::PAR_CHUNK;
                        let end = start + chunk.len();
                        $name($(&$arg[start..end],)+ chunk)
                    })
            }
        }
    };
}

/// The callback of the generated manifest (`for_each_entry_point!`): the output types and a
/// [`batch_entry!`] per entry point.
macro_rules! batch_module {
    (
        { $gen:literal, $module:literal } $real:ident; [$($type:ident),+];
        $(($name:ident, $batch:ident, $out:ident, [$first:ident: $first_len:literal $(, $arg:ident: $len:literal)*]))+
    ) => {
        pub use gen::{$($type),+};

        $(batch_entry!($gen, $module, $real, $name, $batch, $out, $first,
            ($first: $first_len $(, $arg: $len)*));)+
    };
}

/// Every entry point of module `$gen` (`f64` or `f32`), from its manifest.
macro_rules! batch_entries {
    ($gen:literal, $module:literal, $($path:tt)+) => {
        use $($path)+ as gen;

        use super::{check, BatchError};

        $($path)+::for_each_entry_point!(batch_module { $gen, $module });
    };
}

/// The `f64` batch forms (`agile_wrist_generated`), four lanes.
pub mod f64 {
    batch_entries!("agile_wrist_generated", "f64", agile_wrist_generated);
}

/// The `f32` batch forms (`agile_wrist_generated::f32`), eight lanes (feature `f32`).
#[cfg(feature = "f32")]
pub mod f32 {
    batch_entries!(
        "agile_wrist_generated::f32",
        "f32",
        agile_wrist_generated::f32
    );
}
