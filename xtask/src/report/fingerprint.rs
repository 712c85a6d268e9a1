//! Whether the measurements describe the code the generator makes now: the checked-in generated
//! code against the generator's output, and the fingerprint the fixed-cost table records.

use crate::checked_in;

/// Whether the checked-in generated code (read from the workspace) is what the generator
/// makes for the example robot now.
pub fn generated_up_to_date() -> bool {
    let path = checked_in::workspace_root().join(checked_in::GENERATED_SOURCE);
    std::fs::read_to_string(path).is_ok_and(|text| text == checked_in::generated_source())
}
/// FNV-1a (64 bits) of `text`, as 16 hex digits: a fingerprint, not a cryptographic hash.
pub fn fingerprint(text: &str) -> String {
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    format!("{hash:016x}")
}
/// Fingerprint of the generated code of the example robot as the generator makes it now (the
/// checked-in copy when `freshness` passes); the fixed-cost probe prints it
/// (`fixed-cost --fingerprint`) so the report can tell whether the instruction counts were
/// measured on the same code.
pub fn generated_fingerprint() -> String {
    fingerprint(&checked_in::generated_source())
}
/// Key of the fixed-cost metadata line that holds [`generated_fingerprint`].
pub const FINGERPRINT_KEY: &str = "generated code";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fingerprint_is_fnv1a_64() {
        assert_eq!(fingerprint(""), "cbf29ce484222325");
        assert_eq!(fingerprint("a"), "af63dc4c8601ec8c");
    }
    /// What makes stale fixed-cost counts detectable: FNV-1a maps any one-byte edit of the
    /// generated code to another fingerprint (each step is a bijection of the state).
    #[test]
    fn fingerprint_changes_with_any_one_byte_edit_of_the_generated_code() {
        let source = checked_in::generated_source();
        let original = fingerprint(&source);
        let bytes = source.as_bytes();
        let step = (bytes.len() / 97).max(1);
        for position in (0..bytes.len()).step_by(step).chain([bytes.len() - 1]) {
            let mut edited = bytes.to_vec();
            // Flipping the lowest bit keeps an ASCII byte ASCII, so the text stays UTF-8.
            if !edited[position].is_ascii() {
                continue;
            }
            edited[position] ^= 1;
            let edited = String::from_utf8(edited).expect("still UTF-8");
            assert_ne!(
                fingerprint(&edited),
                original,
                "byte {position} of the generated code changed without changing the fingerprint"
            );
        }
    }
}
