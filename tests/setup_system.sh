#!/usr/bin/env bash
# System packages the tests need beyond the Rust toolchain and python3:
# - libclang and clang's headers: the crates.io `fmi` importer used by
#   fmu/interop-tests generates its FMI bindings with bindgen at build time.
# - chromium: the campaign report (mil) is opened in headless Chromium by the tests.
# Installs them with apt-get when missing (CI and fresh machines run as root);
# otherwise says which command to run. Idempotent and quiet when all is present.
set -euo pipefail

have_libclang() {
    ldconfig -p 2>/dev/null | grep -q 'libclang-[0-9.]*\.so\|libclang\.so' &&
        compgen -G '/usr/lib/llvm-*/lib/clang/*/include/stddef.h' >/dev/null
}

packages=()
have_libclang || packages+=(libclang-dev)
command -v chromium >/dev/null 2>&1 || packages+=(chromium)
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
have_libclang || { echo "setup_system: libclang still not found after install" >&2; exit 1; }
command -v chromium >/dev/null 2>&1 || { echo "setup_system: chromium still not found after install" >&2; exit 1; }
