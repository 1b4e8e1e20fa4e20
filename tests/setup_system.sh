#!/usr/bin/env bash
# System packages the tests need beyond the Rust toolchain and python3:
# - libclang and clang's headers: the crates.io `fmi` importer used by
#   fmu/interop-tests generates its FMI bindings with bindgen at build time.
# - clang, cmake, g++ and Eigen's headers: the generated model's C, C++, CMake and
#   C99-source ways in are compiled by tests/test_c_toolchains.py with both gcc and
#   clang, and a CMake consumer project finds its package (Debian's cmake).
# Installs them with apt-get when missing (CI and fresh machines run as root);
# otherwise says which command to run. Idempotent and quiet when all is present.
set -euo pipefail

have_libclang() {
    ldconfig -p 2>/dev/null | grep -q 'libclang-[0-9.]*\.so\|libclang\.so' &&
        compgen -G '/usr/lib/llvm-*/lib/clang/*/include/stddef.h' >/dev/null
}

have_all() {
    have_libclang &&
        command -v clang >/dev/null && command -v cmake >/dev/null &&
        command -v g++ >/dev/null && command -v pkg-config >/dev/null &&
        [ -f /usr/include/eigen3/Eigen/Core ]
}

if have_all; then
    exit 0
fi
packages=(libclang-dev clang cmake g++ pkg-config libeigen3-dev)
if [ "$(id -u)" -ne 0 ]; then
    echo "setup_system: a package is missing; run: sudo apt-get install ${packages[*]}" >&2
    exit 1
fi
echo "setup_system: installing ${packages[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
have_all || { echo "setup_system: a package is still missing after install" >&2; exit 1; }
