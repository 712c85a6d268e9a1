//! Development tools of the agile-wrist workspace, run as `cargo xtask <command>` (an alias
//! in `.cargo/config.toml`). Never a dependency of a library.
//!
//! - [`checked_in`]: the derived files kept in the repository (generated code, robot files);
//! - [`report`]: the benchmark report `BENCHMARKS.md`, from criterion's estimates and the
//!   tables of the measuring scripts and probes (CasADi as a peer, fixed cost, cost facts, f32
//!   accuracy).
//!
//! xtask depends on the generator and the parameters, never on the runtime or the generated
//! code, so that `cargo xtask regenerate` works when the checked-in code is stale. The programs
//! that run that code (the fixed-cost probe run under callgrind by `scripts/fixed-cost.sh`, the
//! CasADi comparison's program run by `scripts/casadi-peer.sh`, the f32 accuracy) are in
//! `agile-wrist-probes` (`probes/`); the report reads the tables they write.

pub mod checked_in;
pub mod report;
