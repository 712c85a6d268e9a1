//! The private `#[inline(always)]` math shims of generated Rust: `fn sqrt(x: f64) -> f64` and
//! `fn atan2(y: f64, x: f64) -> f64` over the [`MathBackend`] (`f64::sqrt`, `::libm::sqrt`, or
//! both under `#[cfg(feature = "std")]`), `f32` ones over `f32::sqrt` or `libm::sqrtf`, and the
//! public branch-free `atan2` of [`super::atan2`] in place of the `atan2` shim when chosen.

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use crate::ir::{Atan2, Auxiliaries, MathBackend, Precision};

/// The shims of `auxiliaries` (exactly those the module calls) for `backend` in `precision`.
pub fn shims(backend: MathBackend, auxiliaries: &Auxiliaries, precision: Precision) -> TokenStream {
    let real = Ident::new(precision.rust_type(), Span::call_site());
    let (libm_sqrt, libm_atan2) = match precision {
        Precision::F64 => (quote!(::libm::sqrt(x)), quote!(::libm::atan2(y, x))),
        Precision::F32 => (quote!(::libm::sqrtf(x)), quote!(::libm::atan2f(y, x))),
    };
    let std_sqrt = quote!(#real::sqrt(x));
    let std_atan2 = quote!(#real::atan2(y, x));
    let sqrt_shim = |body: &TokenStream, cfg: TokenStream| {
        quote! {
            /// Square root through the selected math backend.
            #cfg
            #[inline(always)]
            fn sqrt(x: #real) -> #real {
                #body
            }
        }
    };
    let atan2_shim = |body: &TokenStream, cfg: TokenStream| {
        quote! {
            /// Four-quadrant arc tangent of `y / x`, in radians, through the selected math backend.
            #cfg
            #[inline(always)]
            fn atan2(y: #real, x: #real) -> #real {
                #body
            }
        }
    };
    let with_std = quote!(#[cfg(feature = "std")]);
    let without_std = quote!(#[cfg(not(feature = "std"))]);
    let mut tokens = TokenStream::new();
    if auxiliaries.sqrt {
        tokens.extend(match backend {
            MathBackend::Std => sqrt_shim(&std_sqrt, quote!()),
            MathBackend::Libm => sqrt_shim(&libm_sqrt, quote!()),
            MathBackend::StdFeature => {
                let mut t = sqrt_shim(&std_sqrt, with_std.clone());
                t.extend(sqrt_shim(&libm_sqrt, without_std.clone()));
                t
            }
        });
    }
    match auxiliaries.atan2 {
        None => {}
        Some(Atan2::BranchFree) => tokens.extend(super::atan2::rust_function(precision)),
        Some(Atan2::Platform) => tokens.extend(match backend {
            MathBackend::Std => atan2_shim(&std_atan2, quote!()),
            MathBackend::Libm => atan2_shim(&libm_atan2, quote!()),
            MathBackend::StdFeature => {
                let mut t = atan2_shim(&std_atan2, with_std);
                t.extend(atan2_shim(&libm_atan2, without_std));
                t
            }
        }),
    }
    tokens
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::emit::rust::format_file;

    fn both() -> Auxiliaries {
        Auxiliaries {
            sqrt: true,
            atan2: Some(Atan2::Platform),
        }
    }

    #[test]
    fn math_shims_per_backend() {
        let std = format_file(shims(MathBackend::Std, &both(), Precision::F64)).unwrap();
        assert!(
            std.contains("fn sqrt(x: f64) -> f64 {\n    f64::sqrt(x)\n}"),
            "{std}"
        );
        assert!(std.contains("fn atan2(y: f64, x: f64) -> f64 {\n    f64::atan2(y, x)\n}"));
        assert!(std.contains("#[inline(always)]"));
        let libm = format_file(shims(MathBackend::Libm, &both(), Precision::F64)).unwrap();
        assert!(libm.contains("::libm::sqrt(x)") && libm.contains("::libm::atan2(y, x)"));
        assert!(!libm.contains("f64::sqrt"));
        let libm32 = format_file(shims(MathBackend::Libm, &both(), Precision::F32)).unwrap();
        assert!(libm32.contains("::libm::sqrtf(x)") && libm32.contains("::libm::atan2f(y, x)"));
        let feature = format_file(shims(MathBackend::StdFeature, &both(), Precision::F64)).unwrap();
        assert_eq!(
            feature.matches("#[cfg(feature = \"std\")]").count(),
            2,
            "{feature}"
        );
        assert_eq!(feature.matches("#[cfg(not(feature = \"std\"))]").count(), 2);
        let only_sqrt = Auxiliaries {
            sqrt: true,
            atan2: None,
        };
        let text = format_file(shims(MathBackend::Std, &only_sqrt, Precision::F64)).unwrap();
        assert!(
            text.contains("fn sqrt") && !text.contains("fn atan2"),
            "{text}"
        );
        let none = Auxiliaries {
            sqrt: false,
            atan2: None,
        };
        assert!(shims(MathBackend::Std, &none, Precision::F64).is_empty());
        let branch_free = Auxiliaries {
            sqrt: false,
            atan2: Some(Atan2::BranchFree),
        };
        let text = format_file(shims(MathBackend::Std, &branch_free, Precision::F64)).unwrap();
        assert!(
            text.contains("pub fn atan2(y: f64, x: f64) -> f64"),
            "{text}"
        );
        assert!(!text.contains("f64::atan2"), "{text}");
    }
}
