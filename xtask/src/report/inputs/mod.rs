//! What the report reads: criterion's estimates ([`estimates`]), the tables of the measuring
//! scripts and probes ([`fixed_cost`], [`cost_facts`], [`casadi_peer`], [`f32_accuracy`], all
//! through [`tsv`]) and the machine ([`machine`]). Parsing is pure; the `load_*` functions
//! read a file and tell a missing table (`Ok(Err(path))`, which the section reports as not
//! measured) from an invalid one (an error).

use std::io;
use std::path::{Path, PathBuf};

use crate::report::ReportError;

pub mod casadi_peer;
pub mod cost_facts;
pub mod estimates;
pub mod f32_accuracy;
pub mod fixed_cost;
pub mod machine;
pub mod tsv;

use casadi_peer::{parse_casadi_peer, CasadiPeer};
use cost_facts::{parse_cost_facts, CostFacts};
use f32_accuracy::{parse_f32_accuracy, F32Accuracy};
use fixed_cost::{parse_fixed_cost, FixedCost};

/// Reads the cost-facts table; `Err(path)` inside `Ok` when the file does not exist.
pub fn load_cost_facts(path: &Path) -> Result<Result<CostFacts, PathBuf>, ReportError> {
    match tsv::read_table(path) {
        Ok(text) => parse_cost_facts(&text)
            .map(Ok)
            .map_err(|e| ReportError::CostFacts(e.to_string())),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Err(path.to_path_buf())),
        Err(e) => Err(ReportError::CostFacts(format!(
            "cannot read {}: {e}",
            path.display()
        ))),
    }
}
/// Reads the CasADi peer table; `Err(path)` inside `Ok` when the file does not exist.
pub fn load_casadi_peer(path: &Path) -> Result<Result<CasadiPeer, PathBuf>, ReportError> {
    match tsv::read_table(path) {
        Ok(text) => parse_casadi_peer(&text)
            .map(Ok)
            .map_err(|e| ReportError::CasadiPeer(format!("{}: {e}", path.display()))),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Err(path.to_path_buf())),
        Err(e) => Err(ReportError::CasadiPeer(format!(
            "cannot read {}: {e}",
            path.display()
        ))),
    }
}
/// Reads the f32 accuracy table; `Err(path)` inside `Ok` when the file does not exist.
pub fn load_f32_accuracy(path: &Path) -> Result<Result<F32Accuracy, PathBuf>, ReportError> {
    match tsv::read_table(path) {
        Ok(text) => parse_f32_accuracy(&text)
            .map(Ok)
            .map_err(|e| ReportError::F32Accuracy(format!("{}: {e}", path.display()))),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Err(path.to_path_buf())),
        Err(e) => Err(ReportError::F32Accuracy(format!(
            "cannot read {}: {e}",
            path.display()
        ))),
    }
}
/// Reads the fixed-cost table; `Err(path)` inside `Ok` when the file does not exist.
pub fn load_fixed_cost(path: &Path) -> Result<Result<FixedCost, PathBuf>, ReportError> {
    match tsv::read_table(path) {
        Ok(text) => parse_fixed_cost(&text)
            .map(Ok)
            .map_err(|source| ReportError::FixedCost {
                path: path.to_path_buf(),
                source,
            }),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Err(path.to_path_buf())),
        Err(source) => Err(ReportError::Read {
            path: path.to_path_buf(),
            source,
        }),
    }
}
