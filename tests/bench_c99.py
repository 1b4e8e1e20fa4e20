"""Benchmark (not a test): the C99 source (gcc -O3) against the generated Rust code, side by side.

    .venv/bin/python tests/bench_c99.py [--robots arm7 ur5 ...] [--rounds 30]

For each robot: the generated crate's static library (cargo --release: opt-level 3,
codegen-units 1) and the C99 source of the same model (generated under the prefix
`<robot>_c99`, compiled with gcc -std=c99 -O3) are linked into one C driver. Both are
called through the same C ABI on the same 64 random states, alternating in rounds;
per function the minimum over rounds of the mean time per call is printed, and the
ratio C99 / Rust. Prints a Markdown table (recorded in docs/benchmarks.md with the load).
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

from generated_model import build_crate, generate_c_source, generate_crate
from repo_paths import GENERATED_CRATES_DIR
from robot_catalog import CHAINS

FUNCTIONS = [("terms", True, "TERMS_SIZE"), ("mass_matrix", False, "DOF * {P}_DOF"),
             ("coriolis", True, "DOF"), ("jacobian", False, "DOF * 6"), ("gravity", False, "DOF")]
NATIVE_STATIC_LIBS = ["-lgcc_s", "-lutil", "-lrt", "-lpthread", "-lm", "-ldl", "-lc"]

DRIVER = r"""
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "{rust}.h"
#include "{c99}.h"
#define STATES 64
static double now(void) {{ struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }}
static double q[STATES][{P}_DOF], dq[STATES][{P}_DOF];
static double out[{P}_TERMS_SIZE];
static volatile double sink;
int main(int argc, char **argv) {{
    int rounds = argc > 1 ? atoi(argv[1]) : 30, r, s, k;
    long calls = argc > 2 ? atol(argv[2]) : 20000, c;
    srand(7);
    for (s = 0; s < STATES; ++s) for (k = 0; k < {P}_DOF; ++k) {{
        q[s][k] = 6.0 * rand() / RAND_MAX - 3.0; dq[s][k] = 4.0 * rand() / RAND_MAX - 2.0; }}
{bodies}
    return 0;
}}
"""

BODY = r"""
    {{
        double best_rust = 1e9, best_c99 = 1e9, t;
        for (r = 0; r < rounds; ++r) {{
            t = now();
            for (c = 0; c < calls; ++c) {{ {rust}_{f}({args_rust}); sink = out[0]; }}
            t = (now() - t) / calls; if (t < best_rust) best_rust = t;
            t = now();
            for (c = 0; c < calls; ++c) {{ {c99}_{f}({args_c99}); sink = out[0]; }}
            t = (now() - t) / calls; if (t < best_c99) best_c99 = t;
        }}
        printf("{f} %.1f %.1f\n", best_rust * 1e9, best_c99 * 1e9);
    }}
"""


def run(command: list, **kwargs) -> str:
    result = subprocess.run([str(c) for c in command], capture_output=True, text=True, **kwargs)
    if result.returncode != 0:
        sys.exit(f"{' '.join(map(str, command))} failed:\n{result.stdout}\n{result.stderr}")
    return result.stdout


def bench(name: str, rounds: int, calls: int) -> list[tuple[str, float, float]]:
    case = next(c for c in CHAINS if c.name == name)
    crate = generate_crate(case.urdf(), name, case.base, case.tip)
    static = build_crate(crate).with_suffix(".a")
    c99_name = f"{name}_c99"
    c_dir = generate_c_source(case.urdf(), c99_name, case.base, case.tip)
    work = GENERATED_CRATES_DIR / "bench"
    work.mkdir(parents=True, exist_ok=True)
    bodies = []
    for function, takes_dq, _ in FUNCTIONS:
        args = "q[c % STATES], dq[c % STATES], out" if takes_dq else "q[c % STATES], out"
        bodies.append(BODY.format(rust=name, c99=c99_name, f=function, args_rust=args, args_c99=args))
    driver = work / f"{name}_driver.c"
    driver.write_text(DRIVER.format(rust=name, c99=c99_name, P=name.upper(), bodies="".join(bodies)))
    c99_object = work / f"{c99_name}.o"
    run(["gcc", "-std=c99", "-O3", "-c", c_dir / f"{c99_name}.c", "-o", c99_object])
    executable = work / f"{name}_bench"
    run(["gcc", "-O2", driver, f"-I{crate / 'include'}", f"-I{c_dir}", c99_object, static,
         *NATIVE_STATIC_LIBS, "-o", executable])
    rows = []
    for line in run([executable, rounds, calls]).splitlines():
        function, rust_ns, c99_ns = line.split()
        rows.append((function, float(rust_ns), float(c99_ns)))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--robots", nargs="+", default=["arm7", "panda_link8", "ur5", "chain12"])
    parser.add_argument("--rounds", type=int, default=30)
    parser.add_argument("--calls", type=int, default=20000)
    options = parser.parse_args()
    print(f"load: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f} (1/5/15 min)")
    print("| robot | function | Rust (ns/call) | C99 gcc -O3 (ns/call) | C99 / Rust |")
    print("|---|---|---:|---:|---:|")
    for name in options.robots:
        for function, rust_ns, c99_ns in bench(name, options.rounds, options.calls):
            print(f"| {name} | {function} | {rust_ns:.1f} | {c99_ns:.1f} | {c99_ns / rust_ns:.2f} |")
    print(f"load after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
