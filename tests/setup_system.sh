#!/usr/bin/env bash
# System packages the tests need beyond the Rust toolchain and python3:
# - libclang and clang's headers: the crates.io `fmi` importer used by
#   fmu/interop-tests generates its FMI bindings with bindgen at build time.
# - chromium: the campaign report (mil) is opened in headless Chromium by the tests.
# - clang, cmake, g++, pkg-config and Eigen's headers: the generated model's C, C++,
#   CMake, pkg-config and C99-source ways in are compiled by tests/test_c_toolchains.py
#   with both gcc and clang, and a CMake consumer project finds its package.
# Installs them with apt-get when missing (CI and fresh machines run as root);
# otherwise says which command to run. Idempotent and quiet when all is present.
set -euo pipefail

have_libclang() {
    ldconfig -p 2>/dev/null | grep -q 'libclang-[0-9.]*\.so\|libclang\.so' &&
        compgen -G '/usr/lib/llvm-*/lib/clang/*/include/stddef.h' >/dev/null
}

have_eigen() {
    [ -f /usr/include/eigen3/Eigen/Core ]
}

# Commands that must be on PATH, each with the Debian package that provides it.
commands=(chromium:chromium clang:clang cmake:cmake g++:g++ pkg-config:pkg-config)

missing() {
    local entry
    have_libclang || echo libclang-dev
    have_eigen || echo libeigen3-dev
    for entry in "${commands[@]}"; do
        command -v "${entry%%:*}" >/dev/null 2>&1 || echo "${entry#*:}"
    done
}

mapfile -t packages < <(missing)
if [ ${#packages[@]} -eq 0 ]; then
    exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
    echo "setup_system: missing system packages; run: sudo apt-get install ${packages[*]}" >&2
    exit 1
fi
echo "setup_system: installing ${packages[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${packages[@]}" >/dev/null
mapfile -t still_missing < <(missing)
if [ ${#still_missing[@]} -ne 0 ]; then
    echo "setup_system: still missing after install: ${still_missing[*]}" >&2
    exit 1
fi
