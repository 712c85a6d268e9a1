//! Constants as Rust tokens: shortest round-trip literals with a suffix (`0.5f64`, `1e-7f32`),
//! or the `core::f64::consts` / `core::f32::consts` path of a constant that is exactly one of
//! them (which also keeps `clippy::approx_constant` quiet); negative constants with an explicit
//! unary minus.

use std::str::FromStr;

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

use crate::ir::Real;

/// The tokens of a constant as written in generated code, without parentheses:
/// `0.5f64`, `-2.0f64`, `::core::f64::consts::FRAC_1_SQRT_2`, `0.1f32`.
///
/// # Panics
/// If `value` is not finite (a [`crate::ir::Schedule`] holds only finite constants).
pub fn constant_tokens(value: Real) -> TokenStream {
    let magnitude = match value.abs() {
        Real::F64(m) => {
            assert!(m.is_finite(), "constant_tokens: non-finite constant {m:?}");
            magnitude_f64(m)
        }
        Real::F32(m) => {
            assert!(m.is_finite(), "constant_tokens: non-finite constant {m:?}");
            magnitude_f32(m)
        }
    };
    if value.is_negative() {
        quote!(-#magnitude)
    } else {
        magnitude
    }
}

/// `core::f64::consts` that `clippy::approx_constant` recognises, by name.
const NAMED_F64: [(f64, &str); 19] = [
    (core::f64::consts::E, "E"),
    (core::f64::consts::FRAC_1_PI, "FRAC_1_PI"),
    (core::f64::consts::FRAC_1_SQRT_2, "FRAC_1_SQRT_2"),
    (core::f64::consts::FRAC_2_PI, "FRAC_2_PI"),
    (core::f64::consts::FRAC_2_SQRT_PI, "FRAC_2_SQRT_PI"),
    (core::f64::consts::FRAC_PI_2, "FRAC_PI_2"),
    (core::f64::consts::FRAC_PI_3, "FRAC_PI_3"),
    (core::f64::consts::FRAC_PI_4, "FRAC_PI_4"),
    (core::f64::consts::FRAC_PI_6, "FRAC_PI_6"),
    (core::f64::consts::FRAC_PI_8, "FRAC_PI_8"),
    (core::f64::consts::LN_10, "LN_10"),
    (core::f64::consts::LN_2, "LN_2"),
    (core::f64::consts::LOG10_2, "LOG10_2"),
    (core::f64::consts::LOG10_E, "LOG10_E"),
    (core::f64::consts::LOG2_10, "LOG2_10"),
    (core::f64::consts::LOG2_E, "LOG2_E"),
    (core::f64::consts::PI, "PI"),
    (core::f64::consts::SQRT_2, "SQRT_2"),
    (core::f64::consts::TAU, "TAU"),
];

/// `core::f32::consts` that `clippy::approx_constant` recognises, by name.
const NAMED_F32: [(f32, &str); 19] = [
    (core::f32::consts::E, "E"),
    (core::f32::consts::FRAC_1_PI, "FRAC_1_PI"),
    (core::f32::consts::FRAC_1_SQRT_2, "FRAC_1_SQRT_2"),
    (core::f32::consts::FRAC_2_PI, "FRAC_2_PI"),
    (core::f32::consts::FRAC_2_SQRT_PI, "FRAC_2_SQRT_PI"),
    (core::f32::consts::FRAC_PI_2, "FRAC_PI_2"),
    (core::f32::consts::FRAC_PI_3, "FRAC_PI_3"),
    (core::f32::consts::FRAC_PI_4, "FRAC_PI_4"),
    (core::f32::consts::FRAC_PI_6, "FRAC_PI_6"),
    (core::f32::consts::FRAC_PI_8, "FRAC_PI_8"),
    (core::f32::consts::LN_10, "LN_10"),
    (core::f32::consts::LN_2, "LN_2"),
    (core::f32::consts::LOG10_2, "LOG10_2"),
    (core::f32::consts::LOG10_E, "LOG10_E"),
    (core::f32::consts::LOG2_10, "LOG2_10"),
    (core::f32::consts::LOG2_E, "LOG2_E"),
    (core::f32::consts::PI, "PI"),
    (core::f32::consts::SQRT_2, "SQRT_2"),
    (core::f32::consts::TAU, "TAU"),
];

/// A non-negative finite `f64`: a `core::f64::consts` path or a suffixed literal in shortest
/// round-trip form (`{:?}` of `f64`).
fn magnitude_f64(magnitude: f64) -> TokenStream {
    if let Some((_, name)) = NAMED_F64
        .iter()
        .find(|(c, _)| c.to_bits() == magnitude.to_bits())
    {
        let name = Ident::new(name, Span::call_site());
        return quote!(::core::f64::consts::#name);
    }
    // `{:?}` is the shortest representation that round-trips, and always a valid float
    // literal (`1.0`, `0.1`, `1e-7`, `1e21`); the fallback is only a safety net.
    let literal = Literal::from_str(&format!("{magnitude:?}f64"))
        .unwrap_or_else(|_| Literal::f64_suffixed(magnitude));
    quote!(#literal)
}

/// [`magnitude_f64`] for `f32`.
fn magnitude_f32(magnitude: f32) -> TokenStream {
    if let Some((_, name)) = NAMED_F32
        .iter()
        .find(|(c, _)| c.to_bits() == magnitude.to_bits())
    {
        let name = Ident::new(name, Span::call_site());
        return quote!(::core::f32::consts::#name);
    }
    let literal = Literal::from_str(&format!("{magnitude:?}f32"))
        .unwrap_or_else(|_| Literal::f32_suffixed(magnitude));
    quote!(#literal)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_print_with_suffix_in_shortest_round_trip_form() {
        for v in [
            0.5,
            1.0,
            0.1,
            1e-7,
            1e21,
            123.456,
            5e-324,
            0.9659258262890683,
            f64::MAX,
        ] {
            let text = constant_tokens(Real::F64(v)).to_string();
            let digits = text.strip_suffix("f64").unwrap();
            assert_eq!(
                digits.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{text}"
            );
            assert_eq!(digits, format!("{v:?}"));
        }
        assert_eq!(
            constant_tokens(Real::F64(core::f64::consts::FRAC_1_SQRT_2)).to_string(),
            ":: core :: f64 :: consts :: FRAC_1_SQRT_2"
        );
        assert_eq!(constant_tokens(Real::F64(-2.0)).to_string(), "- 2.0f64");
        assert_eq!(constant_tokens(Real::F64(0.0)).to_string(), "0.0f64");
        assert_eq!(constant_tokens(Real::F32(0.1)).to_string(), "0.1f32");
        assert_eq!(
            constant_tokens(Real::F32(-core::f32::consts::PI)).to_string(),
            "- :: core :: f32 :: consts :: PI"
        );
    }
}
