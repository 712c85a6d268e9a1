#!/usr/bin/env bash
# CasADi as a measured peer: the complete and simplified inverse dynamics of the example robot
# written as CasADi SX expressions, emitted as C (CSE on), compiled with cc -O3, checked
# against the reference and timed on the benchmarks' 1,024 states, interleaved with the
# generated Rust on the same states; written as the table that `cargo xtask report` renders
# (section "Compared with other code generators").
#
#   scripts/casadi-peer.sh [OUT.tsv]      (default target/casadi-peer.tsv)
#
# Run by hand, not in CI: it installs casadi from PyPI (version $CASADI_VERSION, default 3.8.2)
# into a virtual environment under the target directory, and needs python3 (3.11 or later, for
# tomllib, with the venv module), cc and cargo. Then:
#
#   cargo xtask report --casadi-peer OUT.tsv ...
#
# Steps: `cargo build --release -p agile-wrist-probes --bin casadi-peer`; `casadi-peer states` writes the
# states and the reference torques; scripts/casadi_peer.py builds, generates, compiles, checks
# (relative torque error at most 1e-10 for both implementations, or it fails) and times.
set -euo pipefail
cd "$(dirname "$0")/.."

for tool in python3 cc cargo; do
    command -v "$tool" >/dev/null || { echo "casadi-peer.sh: $tool not found" >&2; exit 1; }
done

out=${1:-target/casadi-peer.tsv}
target_dir=${CARGO_TARGET_DIR:-target}
venv=$target_dir/casadi-venv
work=$target_dir/casadi-peer
version=${CASADI_VERSION:-3.8.2}
mkdir -p "$work" "$(dirname "$out")"

if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
if [ "$("$venv/bin/python" -c 'import casadi; print(casadi.__version__)' 2>/dev/null)" != "$version" ]; then
    "$venv/bin/pip" install -q "casadi==$version"
fi

cargo build -q --release -p agile-wrist-probes --bin casadi-peer
program=$target_dir/release/casadi-peer
"$program" states "$work/bench-states.txt"
"$venv/bin/python" scripts/casadi_peer.py \
    --robot robots/agile-wrist.toml \
    --states "$work/bench-states.txt" \
    --rust "$program" \
    --work "$work" \
    --out "$out"
echo "wrote $out"
