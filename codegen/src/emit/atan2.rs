//! The branch-free `atan2` of generated code (docs/model.md section 13): the auxiliary that
//! [`crate::ir::Atan2::BranchFree`] selects, one description spelled by the Rust and C printers.
//!
//! The angle entry points call `atan2` nine times (once per joint angle). The platform's
//! `atan2` takes a different path per argument (glibc 2.36 on x86-64: 57 to 142 instructions
//! per call, 1,263 to 1,286 for the nine of one inverse kinematics, more than the whole
//! complete dynamics), so by default the generator emits its own: the same 99 instructions
//! for every input, at most 2 ulp from the correctly rounded result.
//!
//! The algorithm, with every decision a bit-mask select (no branch, no comparison of floats):
//! 1. `|x|`, `|y|` by clearing the sign bits. Their bit patterns order like their magnitudes
//!    (a NaN above infinity), so one integer comparison decides the octant swap:
//!    `t = min / max` of the magnitudes, in [0, 1].
//! 2. 0/0 (both zero) divides 0 by 1 instead, ∞/∞ divides 1 by 1: atan2 of the axes, zeros
//!    and infinities is then that of IEEE 754 (and C99 Annex F); a NaN propagates.
//! 3. `atan(t) ≈ t + t s P(s)`, `s = t²`, with the minimax `P` of [`COEFFICIENTS_F64`]
//!    ([`COEFFICIENTS_F32`]) in Horner form.
//! 4. `pi/2 - a` if swapped, then `pi - a` if the sign bit of `x` is set (so `x = -0` counts
//!    as negative, as in IEEE 754), each with pi split in two parts so that the subtraction
//!    keeps the low bits; last, the sign bit of `y`. The -pi/pi seam is the platform's:
//!    `atan2(-0, -1) = -pi`.
//!
//! The Rust ([`rust_function`]) and C ([`c_function`]) spellings execute the same IEEE
//! operations in the same order, so they agree bit for bit (`conformance/tests/c_backend.rs`); the
//! error is measured against the platform's `atan2` over the whole plane by
//! `conformance/tests/atan2.rs` and stated in [`MAX_ULP_F64`] and [`MAX_ULP_F32`].

use proc_macro2::TokenStream;
use quote::quote;

use super::c::c_constant;
use super::rust_constants::constant_tokens;
use crate::ir::{Precision, Real};

/// `P(s)` of `atan(t) ≈ t + t s P(s)` on `t` in \[0, 1\], `f64`, lowest degree first: the
/// Remez minimax of the error relative to `atan(t)` (0.13 eps; 0.31 eps after rounding the
/// coefficients), from `scripts/atan_minimax.py 19 f64`.
pub const COEFFICIENTS_F64: [f64; 19] = [
    -0.3333333333333186,
    0.19999999999755017,
    -0.14285714271334715,
    0.11111110678746688,
    -0.0909090123535805,
    0.07692212930161942,
    -0.0666586036040998,
    0.058773077574447684,
    -0.05239232950492257,
    0.04673949464358622,
    -0.04092637904494918,
    0.03406780544224133,
    -0.02582678957209261,
    0.01697802875462528,
    -0.009184554046120928,
    0.0038559722045492582,
    -0.0011640707910558462,
    0.00022302218576995646,
    -2.025853092076122e-05,
];

/// [`COEFFICIENTS_F64`] for `f32` (0.14 eps; 0.16 eps rounded), from
/// `scripts/atan_minimax.py 8 f32`.
pub const COEFFICIENTS_F32: [f32; 8] = [
    -0.333_331_53,
    0.199_937_73,
    -0.142_110_56,
    0.106_660_04,
    -0.075_522_13,
    0.043_211_85,
    -0.016_367_923,
    0.002_920_691_2,
];

/// Largest distance, in units in the last place, of the `f64` function from the platform's
/// `atan2` over the plane (measured by `conformance/tests/atan2.rs`, which fails above it).
pub const MAX_ULP_F64: u64 = 2;

/// [`MAX_ULP_F64`] for the `f32` function, against the `f64` platform `atan2` rounded to `f32`.
pub const MAX_ULP_F32: u64 = 2;

/// pi as the sum of two numbers of `precision`, `hi` the nearest to pi.
fn split_pi(precision: Precision) -> (f64, f64) {
    // pi - f64::consts::PI, to f64 precision.
    const PI_LO_F64: f64 = 1.224_646_799_147_353_2e-16;
    match precision {
        Precision::F64 => (core::f64::consts::PI, PI_LO_F64),
        Precision::F32 => {
            let hi = f64::from(core::f64::consts::PI as f32);
            // PI - hi is exact (Sterbenz); the lost PI_LO_F64 is below f32's reach here.
            let lo = f64::from((core::f64::consts::PI - hi + PI_LO_F64) as f32);
            (hi, lo)
        }
    }
}

/// The bit patterns the function works on, in the unsigned type of `precision`'s width: one
/// description that both spellings format.
struct Bits {
    /// Hexadecimal digits of the type: 16 (`u64`) or 8 (`u32`).
    digits: usize,
    /// The sign mask.
    sign: u64,
    /// The bits of 1.
    one: u64,
    /// The bits of infinity.
    infinity: u64,
    /// The shift that brings the sign bit down to bit 0.
    top: u32,
    /// pi/2 as (hi, lo).
    pi_2: (u64, u64),
    /// pi as (hi, lo).
    pi: (u64, u64),
}

impl Bits {
    fn of(precision: Precision) -> Self {
        let (pi_hi, pi_lo) = split_pi(precision);
        let to_bits = |v: f64| match precision {
            Precision::F64 => v.to_bits(),
            Precision::F32 => u64::from((v as f32).to_bits()),
        };
        let (digits, sign, one, infinity, top) = match precision {
            Precision::F64 => (
                16,
                1 << 63,
                0x3ff0_0000_0000_0000,
                0x7ff0_0000_0000_0000,
                63,
            ),
            Precision::F32 => (8, 1 << 31, 0x3f80_0000, 0x7f80_0000, 31),
        };
        Self {
            digits,
            sign,
            one,
            infinity,
            top,
            pi_2: (to_bits(pi_hi / 2.0), to_bits(pi_lo / 2.0)),
            pi: (to_bits(pi_hi), to_bits(pi_lo)),
        }
    }

    /// `v` as a Rust hexadecimal literal of the type's width, its digits grouped by four
    /// when `grouped`.
    fn rust(&self, v: u64, grouped: bool) -> TokenStream {
        let hex = format!("{v:0width$x}", width = self.digits);
        let text = if grouped {
            let groups: Vec<&str> = (0..hex.len()).step_by(4).map(|i| &hex[i..i + 4]).collect();
            groups.join("_")
        } else {
            hex
        };
        format!("0x{text}").parse().expect("a hexadecimal literal")
    }

    /// `v` as a C constant of `<stdint.h>`: `UINT64_C(0x...)` or `UINT32_C(0x...)`.
    fn c(&self, v: u64) -> String {
        format!(
            "UINT{}_C(0x{v:0width$x})",
            self.digits * 4,
            width = self.digits
        )
    }
}

/// [`MAX_ULP_F64`] or [`MAX_ULP_F32`].
pub fn max_ulp(precision: Precision) -> u64 {
    match precision {
        Precision::F64 => MAX_ULP_F64,
        Precision::F32 => MAX_ULP_F32,
    }
}

/// `v` rounded once to `precision` (the coefficients and parts of pi are finite in both).
fn rounded(v: f64, precision: Precision) -> Real {
    match precision {
        Precision::F64 => Real::F64(v),
        Precision::F32 => Real::F32(v as f32),
    }
}

fn coefficients(precision: Precision) -> Vec<f64> {
    match precision {
        Precision::F64 => COEFFICIENTS_F64.to_vec(),
        Precision::F32 => COEFFICIENTS_F32.iter().map(|&c| f64::from(c)).collect(),
    }
}

/// The Rust function `pub fn atan2(y: f64, x: f64) -> f64` (or `f32`), `#[inline(always)]`,
/// safe, `core` only.
pub fn rust_function(precision: Precision) -> TokenStream {
    let real = match precision {
        Precision::F64 => quote!(f64),
        Precision::F32 => quote!(f32),
    };
    let bits = Bits::of(precision);
    let uint = match precision {
        Precision::F64 => quote!(u64),
        Precision::F32 => quote!(u32),
    };
    let (sign, one, inf) = (
        bits.rust(bits.sign, true),
        bits.rust(bits.one, true),
        bits.rust(bits.infinity, true),
    );
    let top = proc_macro2::Literal::u32_unsuffixed(bits.top);
    let c = |v: f64| constant_tokens(rounded(v, precision));
    let coef = coefficients(precision);
    let highest = c(coef[coef.len() - 1]);
    // `p * s - k` for a negative coefficient: the same IEEE result as `p * s + (-k)`.
    let horner = coef.iter().rev().skip(1).map(|&k| {
        let magnitude = c(k.abs());
        if k < 0.0 {
            quote!(let p = p * s - #magnitude;)
        } else {
            quote!(let p = p * s + #magnitude;)
        }
    });
    let (pi_2_hi, pi_2_lo) = (bits.rust(bits.pi_2.0, false), bits.rust(bits.pi_2.1, false));
    let (pi_hi, pi_lo) = (bits.rust(bits.pi.0, false), bits.rust(bits.pi.1, false));
    let max_ulp = max_ulp(precision);
    let doc = format!(
        " Four-quadrant arc tangent of `y / x` in \\[-pi, pi\\], branch-free: the same \
         instructions for every input (docs/model.md section 13). At most {max_ulp} ulp from \
         the platform's `atan2` over the plane; zeros, axes, infinities and the -pi/pi seam \
         as in IEEE 754; NaN in, NaN out."
    );
    quote! {
        #[doc = #doc]
        #[inline(always)]
        pub fn atan2(y: #real, x: #real) -> #real {
            const SIGN: #uint = #sign;
            const ONE: #uint = #one;
            const INFINITY: #uint = #inf;
            // A mask from a flag: all ones for 1, zero for 0.
            let mask = |flag: bool| (flag as #uint).wrapping_neg();
            let select = |m: #uint, a: #uint, b: #uint| (a & m) | (b & !m);
            let (xb, yb) = (x.to_bits(), y.to_bits());
            let (ax, ay) = (xb & !SIGN, yb & !SIGN);
            // Octant: t = min(|x|, |y|) / max(|x|, |y|), with 0/0 -> 0/1 and inf/inf -> 1/1
            // (a NaN orders above infinity, so it stays).
            let swap = mask(ay > ax);
            let num = select(swap, ax, ay);
            let den = select(swap, ay, ax);
            let both_infinite = mask(num == INFINITY) & mask(den == INFINITY);
            let num = select(both_infinite, ONE, num);
            let den = select(both_infinite | mask(den == 0), ONE, den);
            let t = #real::from_bits(num) / #real::from_bits(den);
            let s = t * t;
            let p = #highest;
            #(#horner)*
            let a = t + t * (s * p);
            // atan2 = offset +- a: pi/2 - a (swapped), pi - a (x < 0), pi/2 + a (both), with the
            // offset in two parts and its low part added first.
            let x_negative = (xb >> #top).wrapping_neg();
            let hi = select(swap, #pi_2_hi, x_negative & #pi_hi);
            let lo = select(swap, #pi_2_lo, x_negative & #pi_lo);
            let minus = (swap ^ x_negative) & SIGN;
            let a = (#real::from_bits(lo) + #real::from_bits(a.to_bits() ^ minus)) + #real::from_bits(hi);
            #real::from_bits(a.to_bits() | (yb & SIGN))
        }
    }
}

/// The C99 function `<prefix>atan2` over `real` (`double` or `float`, matching `precision`):
/// the definition, to follow `<math.h>` and `<stdint.h>`. Type punning through a union is
/// defined in C99 (TC3, 6.5.2.3).
pub fn c_function(precision: Precision, prefix: &str, real: &str) -> String {
    let bits = Bits::of(precision);
    let uint = format!("uint{}_t", bits.digits * 4);
    let (sign, one, inf, top) = (
        bits.c(bits.sign),
        bits.c(bits.one),
        bits.c(bits.infinity),
        bits.top,
    );
    let k = |v: f64| {
        let text = c_constant(rounded(v, precision));
        if text.starts_with('-') {
            format!("({text})")
        } else {
            text
        }
    };
    let coef = coefficients(precision);
    let mut horner = format!("    p = {};\n", k(coef[coef.len() - 1]));
    for &v in coef.iter().rev().skip(1) {
        let sign = if v < 0.0 { '-' } else { '+' };
        horner.push_str(&format!("    p = p * s {sign} {};\n", k(v.abs())));
    }
    let (pi_2_hi, pi_2_lo) = (bits.c(bits.pi_2.0), bits.c(bits.pi_2.1));
    let (pi_hi, pi_lo) = (bits.c(bits.pi.0), bits.c(bits.pi.1));
    format!(
        "{real} {prefix}atan2({real} y, {real} x)\n{{\n\
         \x20   union {{ {real} f; {uint} u; }} xb, yb, v, w, hi, lo;\n\
         \x20   {uint} ax, ay, swap, num, den, both_infinite, unit, x_negative;\n\
         \x20   {real} t, s, p, a;\n\
         \x20   xb.f = x;\n\
         \x20   yb.f = y;\n\
         \x20   ax = xb.u & ~{sign};\n\
         \x20   ay = yb.u & ~{sign};\n\
         \x20   swap = ({uint})0 - ({uint})(ay > ax);\n\
         \x20   num = (ax & swap) | (ay & ~swap);\n\
         \x20   den = (ay & swap) | (ax & ~swap);\n\
         \x20   both_infinite = ({uint})0 - (({uint})(num == {inf}) & ({uint})(den == {inf}));\n\
         \x20   num = ({one} & both_infinite) | (num & ~both_infinite);\n\
         \x20   unit = both_infinite | (({uint})0 - ({uint})(den == 0));\n\
         \x20   den = ({one} & unit) | (den & ~unit);\n\
         \x20   v.u = num;\n\
         \x20   t = v.f;\n\
         \x20   v.u = den;\n\
         \x20   t = t / v.f;\n\
         \x20   s = t * t;\n\
         {horner}\
         \x20   a = t + t * (s * p);\n\
         \x20   x_negative = ({uint})0 - (xb.u >> {top});\n\
         \x20   hi.u = ({pi_2_hi} & swap) | (x_negative & {pi_hi} & ~swap);\n\
         \x20   lo.u = ({pi_2_lo} & swap) | (x_negative & {pi_lo} & ~swap);\n\
         \x20   w.f = a;\n\
         \x20   w.u ^= (swap ^ x_negative) & {sign};\n\
         \x20   w.f = (lo.f + w.f) + hi.f;\n\
         \x20   w.u |= yb.u & {sign};\n\
         \x20   return w.f;\n\
         }}\n"
    )
}
