//! Development tools of the agile-wrist workspace, run as `cargo xtask <command>` (an alias
//! in `.cargo/config.toml`). Never a dependency of a library.
//!
//! - [`checked_in`]: the derived files kept in the repository (generated code, robot files);
//! - [`report`]: the benchmark report `BENCHMARKS.md`;
//! - [`casadi_peer`]: CasADi measured against the generated Rust (`scripts/casadi-peer.sh`).
//!
//! The fixed-cost probe (`src/bin/fixed_cost.rs`) is run under callgrind by
//! `scripts/fixed-cost.sh`; the CasADi comparison's program (`src/bin/casadi_peer.rs`) by
//! `scripts/casadi-peer.sh`.

pub mod casadi_peer;
pub mod checked_in;
pub mod cost_facts;
pub mod f32_accuracy;
pub mod report;
pub mod tsv;
