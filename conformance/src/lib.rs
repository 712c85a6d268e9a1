//! The conformance suite of the workspace and the test helpers its crates share.
//!
//! The tests (`conformance/tests`) check the crates against each other: the generator's
//! expression graph and emitted sources (Rust and C) against the reference of the runtime, the
//! parameter limits against both engines, the generated `atan2` against the platform's, the
//! doctests of the runtime. They live here because no one of those crates may depend on the
//! others that way (the runtime never depends on the generator).
//!
//! The library holds what several crates' tests and benches share, as ordinary modules instead
//! of files included by path:
//!
//! - [`random`]: the one seeded random generator of the tests and benches;
//! - [`ties`]: the band where the two engines may legitimately give different errors;
//! - [`states`]: the benchmarks' batch of input states (also the CasADi comparison's).

pub mod random;
pub mod states;
pub mod ties;
