#!/usr/bin/env bash
# Cost facts of every generated entry point: machine-code size [bytes] and stack frame [bytes]
# per target, written as the table that `cargo xtask report` renders (section "Cost facts").
#
#   scripts/cost-facts.sh [OUT.tsv]       (default target/cost-facts.tsv)
#
# Run by hand, not in CI: it installs Debian's gcc-arm-none-eabi when arm-none-eabi-gcc is
# missing (apt-get, as root) and needs gcc, nm and objdump (binutils).
#
# Targets:
# - rust-x86-64: the Rust code (agile-wrist-capi's extern "C" functions, each the generated
#   function inlined, plus its null checks), `cargo build --profile capi` (release, opt-level 3)
#   of the no_std static library; size from `nm -S`, stack from the disassembly (`objdump`):
#   8 bytes per `push`, plus the `sub $N, %rsp`, plus the deepest red-zone use below %rsp
#   (the return address is not counted, as gcc's -fstack-usage does not count it either).
# - c-x86-64-f64: the C backend in double, gcc -O2; size `nm -S`, stack gcc -fstack-usage.
# - c-cortex-m4f-f32: the C backend in float, arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb
#   -mfpu=fpv4-sp-d16 -mfloat-abi=hard -O2.
# - c-cortex-m7-f64: the C backend in double, arm-none-eabi-gcc -mcpu=cortex-m7 -mthumb
#   -mfpu=fpv5-d16 -mfloat-abi=hard -O2.
# Sizes are those of the function itself: what it calls (aw_atan2 in C when gcc does not
# inline it, which has its own row; on Cortex-M sqrt's errno path in libm) is not included.
# The Rust functions have the branch-free atan2 inlined.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v arm-none-eabi-gcc >/dev/null; then
    apt-get update -qq
    apt-get install -y -qq gcc-arm-none-eabi
fi
for tool in gcc nm objdump cargo arm-none-eabi-gcc arm-none-eabi-nm; do
    command -v "$tool" >/dev/null || { echo "cost-facts.sh: $tool not found" >&2; exit 1; }
done

out=${1:-target/cost-facts.tsv}
target_dir=${CARGO_TARGET_DIR:-target}
work=$target_dir/cost-facts
rm -rf "$work"
mkdir -p "$work" "$(dirname "$out")"

cargo build -q -p agile-wrist-cli
cli=$target_dir/debug/agile-wrist
"$cli" codegen --lang c --precision f64 --prefix aw_ --out "$work/f64" >/dev/null
"$cli" codegen --lang c --precision f32 --prefix aw_ --out "$work/f32" >/dev/null
entries=$(grep -o '^void aw_[a-z_0-9]*' "$work/f64/aw_model.c" | sed 's/^void //')
# The branch-free atan2 (its own row; in C the entry points call it unless gcc inlines it,
# in Rust it is inlined and aw_atan2 is the C ABI's export of it).
c_entries="$entries $(grep -o '^aw_real aw_atan2' "$work/f64/aw_model.c" | sed 's/^aw_real //')"

rows=$work/rows.tsv
: >"$rows"

# c_target NAME PRECISION GCC NM FLAGS...
c_target() {
    local name=$1 precision=$2 cc=$3 nm=$4
    shift 4
    local dir=$work/$name
    mkdir -p "$dir"
    cp "$work/$precision/aw_model.c" "$work/$precision/aw_model.h" "$dir/"
    (cd "$dir" && "$cc" -std=c99 -O2 -fstack-usage "$@" -c aw_model.c -o aw_model.o)
    for e in $c_entries; do
        local size stack
        size=$((16#$("$nm" -S "$dir/aw_model.o" | awk -v s="$e" '$4 == s { print $2 }')))
        stack=$(awk -F'\t' -v s="$e" '{ n = split($1, p, ":"); if (p[n] == s) print $2 }' "$dir/aw_model.su")
        printf '%s\t%s\t%s\t%s\n' "$e" "$name" "$size" "$stack" >>"$rows"
    done
}

c_target c-x86-64-f64 f64 gcc nm
c_target c-cortex-m4f-f32 f32 arm-none-eabi-gcc arm-none-eabi-nm \
    -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
c_target c-cortex-m7-f64 f64 arm-none-eabi-gcc arm-none-eabi-nm \
    -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard

# The Rust code: the no_std static library built as firmware builds it.
cargo build -q --profile capi -p agile-wrist-capi --no-default-features --features panic-handler
lib=$target_dir/capi/libagile_wrist_capi.a
for e in $c_entries; do
    hex=$(nm -S "$lib" 2>/dev/null | awk -v s="$e" '$4 == s && $3 == "T" { print $2 }' | head -1)
    if [ -z "$hex" ]; then
        echo "cost-facts.sh: $e is not exported by agile-wrist-capi; no Rust row" >&2
        continue
    fi
    size=$((16#$hex))
    # "pushes frame_hex red_zone_hex": pushes and the first `sub $N, %rsp` of the function
    # (after its null-pointer early return), and the deepest use of the red zone below %rsp
    # (`-0xNN(%rsp)`, up to 128 bytes that leaf functions use without moving %rsp).
    read -r pushes frame red < <(objdump -d --no-show-raw-insn --disassemble="$e" "$lib" 2>/dev/null | awk '
        /^ *[0-9a-f]+:/ {
            if ($2 == "push" && frame == "") { pushes += 1 }
            if ($2 == "sub" && $3 ~ /,%rsp$/ && frame == "") { split($3, a, ","); sub(/^\$0x/, "", a[1]); frame = a[1] }
            if (match($0, /-0x[0-9a-f]+\(%rsp\)/)) {
                d = substr($0, RSTART + 3, RLENGTH - 9)
                if (length(d) > length(red) || (length(d) == length(red) && d > red)) { red = d }
            }
        }
        END { if (frame == "") frame = "0"; if (red == "") red = "0"; print pushes + 0, frame, red }')
    stack=$((pushes * 8 + 16#$frame + 16#$red))
    printf '%s\t%s\t%s\t%s\n' "$e" rust-x86-64 "$size" "$stack" >>"$rows"
done

{
    echo "# gcc: $(gcc --version | head -1)"
    echo "# arm-none-eabi-gcc: $(arm-none-eabi-gcc --version | head -1)"
    echo "# rustc: $(rustc --version)"
    echo "# date: $(date -u '+%Y-%m-%d %H:%M UTC')"
    printf 'entry\ttarget\tcode_bytes\tstack_bytes\n'
    sed 's/^aw_//' "$rows"
} >"$out"
cat "$out"
