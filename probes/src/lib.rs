//! The measurement programs of the benchmark report (`BENCHMARKS.md`), which run the generated
//! code and the runtime and write what they measure to a table that `cargo xtask report` reads:
//!
//! - `fixed-cost` (`src/bin/fixed_cost.rs`): one entry point at one state per process, for
//!   callgrind (`scripts/fixed-cost.sh` writes `target/fixed-cost.tsv`);
//! - `casadi-peer` (`src/bin/casadi_peer.rs`): the Rust side of the CasADi comparison
//!   (`scripts/casadi-peer.sh` writes `target/casadi-peer.tsv`);
//! - `f32-accuracy` (`src/bin/f32_accuracy.rs`): the errors of the `f32` generated code
//!   against the `f64` reference ([`f32_accuracy`]; writes `target/f32-accuracy.tsv`).
//!
//! Apart from xtask so that the development tools (regeneration, freshness, the report) never
//! link the code they generate or describe.

pub mod f32_accuracy;
