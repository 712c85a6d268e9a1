//! The section "How the numbers are made".

pub fn render_method(md: &mut String) {
    md.push_str(
        "## How the numbers are made\n\n\
         - Inputs (`agile_wrist_conformance::states`): 1,024 distinct states from `rand`'s `StdRng` \
         with a fixed seed (the generator of the tests, `agile_wrist_conformance::random`): Euler angles within +-0.5 rad, rates within +-2 rad/s, accelerations within \
         +-20 rad/s^2, through `PlatformMotion::from_euler`; a candidate is kept only when both \
         engines evaluate every entry point without error. Row-major arrays for the generated \
         code are made before timing.\n\
         - Per call: each criterion iteration is a pass over the whole batch; the benches \
         return the pass time divided by the number of calls (`iter_custom`), so criterion's \
         printed times and the saved `mean`/`median` are ns per call, and its throughput \
         (`Throughput::Elements(1)`) is calls per second. Inputs and outputs go through \
         `std::hint::black_box`.\n\
         - Criterion 0.8 (`benches/common/mod.rs`): 50 samples, 1 s warm-up, 4 s measurement \
         per benchmark; the report \
         reads `<criterion dir>/<group>/<id>/new/estimates.json` and uses the mean for every \
         figure and target.\n\
         - The machine (/proc/cpuinfo) and `rustc --version` (`$RUSTC` if set) are read when \
         the report is written, so write it on the machine and with the toolchain that ran the \
         benches; the date of the benchmarks is that of the newest estimates file.\n\
         - Operation counts come from the generator at report time \
         (`agile_wrist::codegen::entry_points`), which the tests keep identical to the \
         checked-in generated code.\n\
         - CasADi (`scripts/casadi-peer.sh`, optional, needs PyPI): the same inverse dynamics \
         as CasADi SX expressions (`scripts/casadi_peer.py`, from docs/model.md and \
         robots/agile-wrist.toml), C from CasADi's `CodeGenerator` with CSE, cc -O3, a C \
         harness timing loops over the benchmarks' 1,024 states (written by the `casadi-peer` \
         probe from `agile_wrist_conformance::states`, with the reference torques); the \
         generated Rust is timed by that program with the same loop, interleaved in the same \
         run; both must match the reference to 1e-10 relative. Read from \
         `--casadi-peer` (default target/casadi-peer.tsv). SymPy is not measured.\n",
    );
}
