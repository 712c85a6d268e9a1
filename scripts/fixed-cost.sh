#!/usr/bin/env bash
# Fixed cost of the generated code: counts with valgrind's callgrind the instructions of one
# call of every generated entry point at every state of probes/src/bin/fixed_cost.rs, each
# (state, entry point) in its own process, and writes the table read by `cargo xtask report`.
#
#   scripts/fixed-cost.sh [OUT.tsv]       (default target/fixed-cost.tsv)
#
# Run by hand, not in CI: it needs valgrind (callgrind_annotate comes with it) and builds
# `cargo build --release -p agile-wrist-probes --bin fixed-cost`. It prints the table and whether the generated
# code ran the same number of instructions in every state.
#
# How: collection is on only inside `measured::<entry point>` (an #[inline(never)] wrapper
# around the generated function), so the count is that call and everything it calls.
# "libm" = what callgrind_annotate attributes to libm's object; "code" = the rest (the
# generated straight-line code with its branch-free atan2; f64::sqrt is the sqrtsd
# instruction, not a call). `atan2` is the generated atan2 alone, `atan2_platform` libm's, at
# the state's plane point. LD_BIND_NOW=1 resolves libm's symbols at start-up, so the first
# atan2 call does not include the dynamic linker's lazy binding.
set -euo pipefail
cd "$(dirname "$0")/.."

for tool in valgrind callgrind_annotate cargo; do
    if ! command -v "$tool" >/dev/null; then
        echo "fixed-cost.sh: $tool not found (install valgrind: apt-get install valgrind)" >&2
        exit 1
    fi
done

out=${1:-target/fixed-cost.tsv}
target_dir=${CARGO_TARGET_DIR:-target}
bin=$target_dir/release/fixed-cost

cargo build --release -p agile-wrist-probes --bin fixed-cost >&2
# The generated manifest's entry points, then atan2 and atan2_platform.
mapfile -t entries < <("$bin" --entries)

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cpu=$(awk -F': *' '/^model name/ { print $2; exit }' /proc/cpuinfo 2>/dev/null || true)
{
    echo "# generated code: $("$bin" --fingerprint)"
    echo "# valgrind: $(valgrind --version)"
    echo "# rustc: $(${RUSTC:-rustc} --version)"
    echo "# cpu: ${cpu:-unknown}"
    echo "# date: $(date -u '+%Y-%m-%d %H:%M UTC')"
    printf 'entry\tstate\tcode_ir\tlibm_ir\ttotal_ir\tdescription\n'
    "$bin" --list | while IFS=$'\t' read -r state description; do
        for entry in "${entries[@]}"; do
            LD_BIND_NOW=1 valgrind --tool=callgrind \
                --callgrind-out-file="$work/callgrind.out" \
                "--toggle-collect=*measured::${entry}*" \
                "$bin" "$state" "$entry" </dev/null >"$work/stdout" 2>"$work/valgrind.log" || {
                cat "$work/valgrind.log" >&2
                exit 1
            }
            callgrind_annotate --inclusive=no --threshold=100 "$work/callgrind.out" \
                >"$work/annotate"
            # Lines "  1,234 (12.3%)  file:function [object]"; the first is PROGRAM TOTALS.
            read -r total libm < <(awk '
                /PROGRAM TOTALS/ { gsub(",", "", $1); total = $1; next }
                /^ *[0-9,]+ +\(/ && /libm[.-]/ { gsub(",", "", $1); libm += $1 }
                END { print total + 0, libm + 0 }' "$work/annotate")
            if [ "$total" -eq 0 ]; then
                echo "fixed-cost.sh: nothing collected for $entry at $state" >&2
                exit 1
            fi
            printf '%s\t%s\t%d\t%d\t%d\t%s\n' \
                "$entry" "$state" $((total - libm)) "$libm" "$total" "$description"
        done
    done
} >"$work/table.tsv"

mkdir -p "$(dirname "$out")"
cp "$work/table.tsv" "$out"

if command -v column >/dev/null; then
    grep -v '^#' "$out" | cut -f1-5 | column -t -s $'\t'
else
    grep -v '^#' "$out" | cut -f1-5
fi
echo
awk -F'\t' '!/^#/ && $1 != "entry" {
        if (!($1 in lo) || $3 < lo[$1]) lo[$1] = $3
        if (!($1 in hi) || $3 > hi[$1]) hi[$1] = $3
    }
    END {
        for (e in lo) {
            if (lo[e] == hi[e]) print e ": generated code " lo[e] " instructions in every state"
            else print e ": generated code VARIES from " lo[e] " to " hi[e] " instructions"
        }
    }' "$out" | sort
echo
echo "wrote $out (read by \`cargo xtask report --out BENCHMARKS.md\`)"
