#!/usr/bin/env python3
"""CasADi peer of the generated inverse dynamics, measured on this machine.

Builds the complete and the simplified inverse dynamics of docs/model.md (sections 2-7) as
CasADi SX expressions, the way a CasADi user would write them: rotation matrices with sin and
cos of the joint angles (phi10 from atan2 and acos as in section 4, phi21 from atan2), the
3x3 velocity and acceleration systems of section 5, the required moments and the
virtual-work sum of section 6, and a 3x3 solve for tau. Generates C with CasADi's
CodeGenerator (CSE on), compiles it with `cc -O3` as its own translation unit beside a small C
timing harness, checks the torques against the reference on the benchmarks' states and times
it, interleaved with the generated Rust on the same states (the `casadi-peer` program), and
writes a TSV table that `cargo xtask report --casadi-peer FILE` renders.

Run through scripts/casadi-peer.sh, which makes the virtual environment, the states file and
the Rust program:

    casadi_peer.py --robot robots/agile-wrist.toml --states STATES.txt --rust PROGRAM
                   --work DIR --out TSV
"""

import argparse
import datetime
import math
import os
import platform
import re
import statistics
import subprocess
import sys
import tomllib

import casadi as ca

# Timing: ROUNDS rounds, each runs the C harness (both models) then the Rust program; each
# program runs RUNS timed loops of REPS passes over all states. The figure is the median of
# all ROUNDS * RUNS loops of an implementation and model.
ROUNDS = 5
RUNS = 11
REPS = 200
# Largest accepted relative torque error against the reference.
TOLERANCE = 1e-10
MODELS = ("complete", "simplified")

HARNESS = r"""
/* Timing harness of the CasADi peer (scripts/casadi_peer.py): reads the states file, times
 * each CasADi function over all states (work vectors allocated once, outside the loop), and
 * writes the torques. Usage: harness STATES RUNS REPS OUTPUTS */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "casadi_peer_model.h"

#define FIELDS 21

typedef int (*eval_t)(const casadi_real **, casadi_real **, casadi_int *, casadi_real *, int);
typedef int (*work_t)(casadi_int *, casadi_int *, casadi_int *, casadi_int *);

static double now_ns(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e9 + (double)t.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc != 5) {
        fprintf(stderr, "usage: harness STATES RUNS REPS OUTPUTS\n");
        return 2;
    }
    FILE *in = fopen(argv[1], "r");
    if (!in) { perror(argv[1]); return 1; }
    int runs = atoi(argv[2]), reps = atoi(argv[3]);
    size_t cap = 2048, n = 0;
    double *x = malloc(cap * FIELDS * sizeof(double));
    char line[4096];
    while (fgets(line, sizeof line, in)) {
        if (line[0] == '#' || line[0] == '\n') continue;
        if (n == cap) { cap *= 2; x = realloc(x, cap * FIELDS * sizeof(double)); }
        char *p = line, *end;
        for (int k = 0; k < FIELDS; k++) {
            x[n * FIELDS + k] = strtod(p, &end);
            if (end == p) { fprintf(stderr, "%s: bad line %zu\n", argv[1], n + 1); return 1; }
            p = end;
        }
        n++;
    }
    fclose(in);
    FILE *out = fopen(argv[4], "w");
    if (!out) { perror(argv[4]); return 1; }
    const char *names[2] = {"complete", "simplified"};
    eval_t evals[2] = {inverse_dynamics_complete, inverse_dynamics_simplified};
    work_t works[2] = {inverse_dynamics_complete_work, inverse_dynamics_simplified_work};
    double *tau = malloc(n * 3 * sizeof(double));
    for (int m = 0; m < 2; m++) {
        casadi_int sz_arg, sz_res, sz_iw, sz_w;
        works[m](&sz_arg, &sz_res, &sz_iw, &sz_w);
        const casadi_real **arg = malloc((sz_arg > 3 ? sz_arg : 3) * sizeof(*arg));
        casadi_real **res = malloc((sz_res > 1 ? sz_res : 1) * sizeof(*res));
        casadi_int *iw = malloc((sz_iw > 0 ? sz_iw : 1) * sizeof(*iw));
        casadi_real *w = malloc((sz_w > 0 ? sz_w : 1) * sizeof(*w));
        printf("casadi\t%s", names[m]);
        for (int run = 0; run < runs; run++) {
            double t0 = now_ns();
            for (int rep = 0; rep < reps; rep++) {
                for (size_t i = 0; i < n; i++) {
                    const double *s = x + i * FIELDS;
                    arg[0] = s;
                    arg[1] = s + 9;
                    arg[2] = s + 12;
                    res[0] = tau + 3 * i;
                    evals[m](arg, res, iw, w, 0);
                }
            }
            double t1 = now_ns();
            printf("\t%.3f", (t1 - t0) / ((double)reps * (double)n));
        }
        printf("\n");
        for (size_t i = 0; i < n; i++)
            fprintf(out, "%s %.17g %.17g %.17g\n", names[m], tau[3 * i], tau[3 * i + 1],
                    tau[3 * i + 2]);
        free(arg); free(res); free(iw); free(w);
    }
    fclose(out);
    free(x); free(tau);
    return 0;
}
"""


# ---------------------------------------------------------------- model (docs/model.md)

def snap(x):
    """The parameter trigonometry of section 12 for the common angles: sin and cos within
    1e-15 of 0, +-1/2 or +-1 are taken as exact, so CasADi gets the same exact zeros as the
    generator (cos(pi/2) = 0, not 6.1e-17) and can drop the terms they multiply."""
    for v in (0.0, 0.5, -0.5, 1.0, -1.0):
        if abs(x - v) < 1e-15:
            return v
    return x


def rz(c, s):
    """Passive rotation about z (section 2) from its cosine and sine."""
    return ca.vertcat(ca.horzcat(c, s, 0), ca.horzcat(-s, c, 0), ca.horzcat(0, 0, 1))


def ry(c, s):
    """Passive rotation about y (section 2) from its cosine and sine."""
    return ca.vertcat(ca.horzcat(c, 0, -s), ca.horzcat(0, 1, 0), ca.horzcat(s, 0, c))


def rz_const(t):
    return ca.SX(ca.DM(rz(snap(math.cos(t)), snap(math.sin(t)))))


def ry_const(t):
    return ca.SX(ca.DM(ry(snap(math.cos(t)), snap(math.sin(t)))))


def row(m, k):
    """Row k of m as a column vector."""
    return m[k, :].T


def moment(a_b0, first_moment, inertia, w_b, e_b, gravity):
    """Required moment about O of a body (section 6), T0 components: a_b0 its rotation,
    first_moment = m c and inertia J about O in the body frame."""
    j = a_b0.T @ inertia @ a_b0
    mc = a_b0.T @ first_moment
    return j @ e_b + ca.cross(w_b, j @ w_b) - ca.cross(mc, gravity)


def point_inertia(mass, p):
    """Inertia about O of a point mass at p: m (|p|^2 I - p p^T)."""
    return mass * (ca.dot(p, p) * ca.DM.eye(3) - p @ p.T)


def build(robot):
    """The symbols (r, w, e) and the torques of the complete and the simplified model."""
    r = ca.SX.sym("r", 9)
    w = ca.SX.sym("w", 3)
    e = ca.SX.sym("e", 3)
    R = ca.reshape(r, 3, 3).T  # r[3 i + j] = R[i][j]
    g = ca.DM(robot["gravity"])
    sb, cb = snap(math.sin(robot["beta"])), snap(math.cos(robot["beta"]))
    cg = snap(math.cos(robot["gamma"]))
    rad = robot["r"]

    def body(name):
        """First moment m c and inertia about O, body frame."""
        b = robot[name]
        return ca.DM(b["com"]) * b["mass"], ca.DM(b["inertia"])

    mc1, j1 = body("proximal")
    mc2, j2 = body("distal")
    mcp, jp = body("platform")
    m2 = robot["distal"]["mass"]
    # Simplified model (section 6): half the distal mass at A2 on the proximal link and half
    # at A3 on the platform, for every leg.
    half = m2 / 2
    a2 = ca.DM([rad * sb, 0, rad * cb])
    mc1s, j1s = mc1 + half * a2, j1 + point_inertia(half, a2)
    mcps, jps = ca.DM(mcp), ca.DM(jp)

    sum_complete = ca.SX.zeros(3)
    sum_simplified = ca.SX.zeros(3)
    k_rows = []
    for leg in range(3):
        alpha = robot["leg_azimuths"][leg]
        mode = robot["modes"][leg]
        a_3p = ry_const(robot["theta_p"]) @ rz_const(alpha + robot["delta_p"])
        # Section 4: z3 = row 3 of a_3P R, phi10 from atan2 and acos, phi21 from atan2.
        z3 = row(a_3p @ R, 2)
        c0 = ry_const(robot["theta_b"]) @ rz_const(alpha)
        p = c0 @ z3
        big_a, big_b = sb * p[0], sb * p[1]
        big_d = cg - cb * p[2]
        rho = ca.sqrt(big_a**2 + big_b**2)
        phi10 = ca.atan2(big_b, big_a) + mode * ca.acos(big_d / rho)
        a_10 = rz(ca.cos(phi10), ca.sin(phi10)) @ c0
        q = ry_const(robot["beta"]) @ a_10 @ z3
        phi21 = ca.atan2(q[1], q[0])
        a_20 = rz(ca.cos(phi21), ca.sin(phi21)) @ ry_const(robot["beta"]) @ a_10
        z1, z2 = row(a_10, 2), row(a_20, 2)
        # Section 5: the 3x3 systems for the rates and the accelerations.
        big_z = ca.horzcat(z1, z2, z3)
        om = ca.solve(big_z, w)
        w_1 = om[0] * z1
        w_2 = w_1 + om[1] * z2
        eps = ca.solve(big_z, e - om[1] * ca.cross(w_1, z2) - om[2] * ca.cross(w_2, z3))
        e_1 = eps[0] * z1
        e_2 = e_1 + eps[1] * z2 + om[1] * ca.cross(w_1, z2)
        # Section 6: virtual velocities and the virtual-work sum.
        det_z = ca.det(big_z)
        k_i = ca.cross(z2, z3).T / det_z
        g1 = z1 @ k_i
        g2 = g1 + z2 @ ca.cross(z3, z1).T / det_z
        k_rows.append(k_i)
        sum_complete += g1.T @ moment(a_10, mc1, j1, w_1, e_1, g)
        sum_complete += g2.T @ moment(a_20, mc2, j2, w_2, e_2, g)
        sum_simplified += g1.T @ moment(a_10, mc1s, j1s, w_1, e_1, g)
        a3 = rad * ca.DM(a_3p)[2, :].T
        mcps += half * a3
        jps += point_inertia(half, a3)
    big_k = ca.vertcat(*k_rows)
    sum_complete += moment(R, mcp, jp, w, e, g)
    sum_simplified += moment(R, mcps, jps, w, e, g)
    tau_complete = ca.solve(big_k.T, sum_complete)
    tau_simplified = ca.solve(big_k.T, sum_simplified)
    return (r, w, e), {"complete": tau_complete, "simplified": tau_simplified}


# ---------------------------------------------------------------- counting

ARITHMETIC = ("OP_ADD", "OP_SUB", "OP_MUL", "OP_DIV", "OP_NEG", "OP_SQ", "OP_TWICE", "OP_INV")
TRIG = ("OP_SIN", "OP_COS", "OP_TAN", "OP_ASIN", "OP_ACOS", "OP_ATAN", "OP_ATAN2")
BOOKKEEPING = ("OP_CONST", "OP_INPUT", "OP_OUTPUT", "OP_PARAMETER")


def op_counts(f):
    """Instructions of a CasADi SX Function by kind: arithmetic (add, sub, mul, div, neg,
    sq, twice, inv), trig, sqrt, bookkeeping (constants, inputs, outputs) and other."""
    names = {getattr(ca, n): n for n in dir(ca) if n.startswith("OP_")}
    counts = {"arithmetic": 0, "trig": 0, "sqrt": 0, "bookkeeping": 0, "other": {}}
    for k in range(f.n_instructions()):
        name = names.get(f.instruction_id(k), str(f.instruction_id(k)))
        if name in ARITHMETIC:
            counts["arithmetic"] += 1
        elif name in TRIG:
            counts["trig"] += 1
        elif name == "OP_SQRT":
            counts["sqrt"] += 1
        elif name in BOOKKEEPING:
            counts["bookkeeping"] += 1
        else:
            counts["other"][name] = counts["other"].get(name, 0) + 1
    return counts


def c_calls(source, function):
    """Calls of sin, cos, tan, asin, acos, atan, atan2 and sqrt in the body of `function` in
    the generated C."""
    start = source.index(f"static int casadi_f{function}(")
    end = source.index("\n}\n", start)
    body = source[start:end]
    calls = re.findall(r"\b(sin|cos|tan|asin|acos|atan|atan2|sqrt)\(", body)
    trig = sum(1 for c in calls if c != "sqrt")
    return trig, calls.count("sqrt")


# ---------------------------------------------------------------- main

def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw).stdout


def read_states(path):
    rows = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            rows.append([float(x) for x in line.split()])
    return rows


def max_rel_error(got, want):
    worst = 0.0
    for g, w in zip(got, want, strict=True):
        scale = max(abs(x) for x in w)
        worst = max(worst, max(abs(a - b) for a, b in zip(g, w)) / scale)
    return worst


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--robot", required=True)
    ap.add_argument("--states", required=True)
    ap.add_argument("--rust", required=True, help="the casadi-peer program")
    ap.add_argument("--work", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--cc", default=os.environ.get("CC", "cc"))
    args = ap.parse_args()

    with open(args.robot, "rb") as f:
        robot = tomllib.load(f)
    (r, w, e), taus = build(robot)
    os.makedirs(args.work, exist_ok=True)
    functions = {}
    for model in MODELS:
        opts = {"cse": True}
        functions[model] = ca.Function(
            f"inverse_dynamics_{model}", [r, w, e], [taus[model]], ["r", "w", "e"], ["tau"], opts
        )
    gen = ca.CodeGenerator("casadi_peer_model.c", {"with_header": True, "main": False})
    for model in MODELS:
        gen.add(functions[model])
    gen.generate(args.work + "/")
    with open(os.path.join(args.work, "casadi_peer_model.c")) as f:
        source = f.read()
    with open(os.path.join(args.work, "harness.c"), "w") as f:
        f.write(HARNESS)
    harness = os.path.join(args.work, "harness")
    cflags = ["-O3"]
    for unit in ("casadi_peer_model", "harness"):
        run([args.cc, *cflags, "-c", f"{unit}.c", "-o", f"{unit}.o"], cwd=args.work)
    run([args.cc, "-o", "harness", "harness.o", "casadi_peer_model.o", "-lm"], cwd=args.work)

    states = read_states(args.states)
    outputs = os.path.join(args.work, "outputs.txt")
    times = {(impl, m): [] for impl in ("casadi", "rust") for m in MODELS}
    rust_ops = {}
    for _ in range(ROUNDS):
        lines = run([harness, args.states, str(RUNS), str(REPS), outputs]).splitlines()
        lines += run([args.rust, "time", args.states, str(RUNS), str(REPS)]).splitlines()
        for line in lines:
            cells = line.split("\t")
            if cells[0] in ("casadi", "rust"):
                times[(cells[0], cells[1])] += [float(t) for t in cells[2:]]
            elif cells[0] == "ops":
                rust_ops[cells[1]] = cells[2:]

    got = {m: [] for m in MODELS}
    with open(outputs) as f:
        for line in f:
            cells = line.split()
            got[cells[0]].append([float(x) for x in cells[1:]])
    column = {"complete": 15, "simplified": 18}

    cc_version = run([args.cc, "--version"]).splitlines()[0]
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(l.split(":", 1)[1].strip() for l in f if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    rows = []
    failed = []
    for model in MODELS:
        f = functions[model]
        counts = op_counts(f)
        trig_c, sqrt_c = c_calls(source, f"{MODELS.index(model)}")
        if counts["other"]:
            print(f"casadi {model}: uncounted instructions {counts['other']}", file=sys.stderr)
        if (trig_c, sqrt_c) != (counts["trig"], counts["sqrt"]):
            print(
                f"casadi {model}: the C has {trig_c} trig and {sqrt_c} sqrt calls, the "
                f"Function {counts['trig']} and {counts['sqrt']}",
                file=sys.stderr,
            )
        want = [s[column[model]:column[model] + 3] for s in states]
        err = max_rel_error(got[model], want)
        rust_arith, rust_sqrt, rust_atan2, rust_err = rust_ops[model]
        for impl, arith, instr, trig, sqrt, error in (
            ("casadi", counts["arithmetic"], f.n_instructions(), trig_c, sqrt_c, err),
            ("rust", int(rust_arith), "-", int(rust_atan2), int(rust_sqrt), float(rust_err)),
        ):
            ns = statistics.median(times[(impl, model)])
            rows.append(f"{impl}\t{model}\t{ns:.2f}\t{arith}\t{instr}\t{trig}\t{sqrt}\t{error:.2e}")
            if not error <= TOLERANCE:
                failed.append(f"{impl} {model}: max relative error {error:.2e} > {TOLERANCE}")
    if failed:
        sys.exit("casadi_peer.py: " + "; ".join(failed))

    with open(args.out, "w") as f:
        f.write(f"# casadi: {ca.__version__}\n")
        f.write(f"# cc: {cc_version} {' '.join(cflags)}\n")
        f.write(f"# date: {date}\n")
        f.write(f"# cpu: {cpu}, {os.cpu_count()} logical CPUs (shared)\n")
        f.write(f"# states: {len(states)} (conformance/src/states.rs)\n")
        f.write(
            f"# timing: {ROUNDS} rounds (C harness then Rust program) x {RUNS} loops x {REPS} "
            f"passes over the states; median of the {ROUNDS * RUNS} loops\n"
        )
        f.write("implementation\tmodel\tns_per_call\tarithmetic\tinstructions\ttrig\tsqrt\tmax_rel_error\n")
        for line in rows:
            f.write(line + "\n")
    with open(args.out) as f:
        print(f.read(), end="")


if __name__ == "__main__":
    main()
