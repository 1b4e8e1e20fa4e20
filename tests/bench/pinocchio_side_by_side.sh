#!/usr/bin/env bash
# Side-by-side speed of the generated code, Pinocchio's C++ (PyPI `pin` headers and
# libraries from .venv) and the CasADi-generated C of Pinocchio's templates on casadi::SX
# (PyPI `casadi`), on the same 64 random states, same machine, one run. Not part of CI.
#   bash tests/bench/pinocchio_side_by_side.sh
# Takes ~6 CPU-minutes, almost all of it the two C++ compiles (8 min wall each at load 12);
# the timing itself 7 s. Results and their reading: docs/benchmarks.md.
# Needs: .venv (bash tests/setup_venv.sh; tests/bench/requirements.txt is installed into
# it here), g++ and gcc, Eigen 3 headers (EIGEN_INCLUDE, default /usr/include/eigen3).
#
# Compile flags: Pinocchio's CMake target (lib/cmake/pinocchio/pinocchioTargets.cmake)
# lists BOOST_MPL_* / BOOST_FUSION_INVOKE_MAX_ARITY, PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION
# and C++17. No -march: libpinocchio_default is built for baseline x86-64, and -march=native
# (AVX) raises Eigen's static alignment from 16 to 32 bytes, which changes the layout of
# the joint variants the library and the program exchange (boost::bad_get in
# Model::addJoint). The generated crates are built portable as well (their default).
set -euo pipefail
cd "$(dirname "$0")/../.."
start=$SECONDS
python=.venv/bin/python
$python -m pip install --quiet -r tests/bench/requirements.txt
site="$($python -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
prefix="$site/cmeel.prefix"
casadi="$($python -c 'import casadi, os; print(os.path.dirname(casadi.__file__))')"
eigen="${EIGEN_INCLUDE:-/usr/include/eigen3}"
[ -f "$eigen/Eigen/Core" ] || { echo "no Eigen headers at $eigen (set EIGEN_INCLUDE)"; exit 2; }
[ -f "$prefix/include/pinocchio/multibody.hpp" ] || { echo "no Pinocchio headers in $prefix"; exit 2; }
robots="$($python tests/repo_paths.py)"
out=target/side-by-side
mkdir -p "$out"
cargo build --quiet --release -p codegen
gen() { # name urdf args...: generate and build a crate, print its cdylib
  # A name ending in _sse2 builds the same crate with the run-time AVX2 check replaced by
  # false, so every function runs its SSE2 baseline encoding (docs/codegen.md §4).
  local name=$1 urdf=$2; shift 2
  ./target/release/codegen generate "$urdf" "$@" --name "$name" --crate "$out/$name" -q
  if [[ $name == *_sse2 ]]; then
    sed -i 's/if std::arch::is_x86_feature_detected!("avx2")/if false \&\& std::arch::is_x86_feature_detected!("avx2")/' \
      "$out/$name/src/model.rs"
  fi
  (cd "$out/$name" && CARGO_TARGET_DIR="$PWD/../target" cargo build --quiet --release)
  echo "$PWD/$out/target/release/lib${name}_model.so"  # (stdout: the library's path)
}
panda_urdf="$robots/panda_description/urdf/panda.urdf"
icub_urdf="$robots/icub_description/robots/icub_reduced.urdf"
icub_frames=(l_hand_dh_frame r_hand_dh_frame l_sole r_sole imu_frame)
icub_args=(); for f in "${icub_frames[@]}"; do icub_args+=(--frame "$f"); done
panda_lib=$(gen panda "$panda_urdf" --base panda_link0 --tip panda_link8)
icub_lib=$(gen icub "$icub_urdf" "${icub_args[@]}")
panda_sse2_lib=$(gen panda_sse2 "$panda_urdf" --base panda_link0 --tip panda_link8)
icub_sse2_lib=$(gen icub_sse2 "$icub_urdf" "${icub_args[@]}")
$python tests/bench/export_pinocchio_model.py "$panda_urdf" "$out/panda.txt" chain panda_link8 --crate "$out/panda"
$python tests/bench/export_pinocchio_model.py "$icub_urdf" "$out/icub.txt" tree "${icub_frames[@]}" --crate "$out/icub"

pinocchio_flags=(-std=c++17 -O3 -DNDEBUG -I"$prefix/include" -I"$prefix/include/pinocchio/deprecated" -I"$eigen"
  -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS
  -DBOOST_FUSION_INVOKE_MAX_ARITY=12)
echo "compiling against Pinocchio $($python -c 'import pinocchio; print(pinocchio.__version__)') and CasADi $($python -c 'import casadi; print(casadi.__version__)')"
g++ "${pinocchio_flags[@]}" -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION tests/bench/pinocchio_side_by_side.cpp \
  -o "$out/side_by_side" -L"$prefix/lib" -Wl,-rpath,"$prefix/lib" -lpinocchio_default -ldl &
timing_compile=$!
# CasADi's wheel uses the pre-C++11 libstdc++ string ABI; Pinocchio on SX is header-only.
g++ "${pinocchio_flags[@]}" -D_GLIBCXX_USE_CXX11_ABI=0 -I"$casadi/include" tests/bench/casadi_peer.cpp \
  -o "$out/casadi_peer" -L"$casadi" -Wl,-rpath,"$casadi" -lcasadi
wait $timing_compile
"$out/casadi_peer" "$out/panda.txt" "$out"
gcc -O3 -fPIC -shared "$out/casadi_terms.c" -o "$out/libcasadi_terms.so" -lm
echo "load before timing: $(cut -d' ' -f1-3 /proc/loadavg) (1/5/15 min)"
"$out/side_by_side" fd "$out/panda.txt" "$panda_lib" panda
"$out/side_by_side" terms "$out/panda.txt" "$panda_lib" panda "$PWD/$out/libcasadi_terms.so"
"$out/side_by_side" tree "$out/icub.txt" "$icub_lib" icub
echo "the same, every function in its SSE2 baseline encoding:"
"$out/side_by_side" fd "$out/panda.txt" "$panda_sse2_lib" panda_sse2
"$out/side_by_side" terms "$out/panda.txt" "$panda_sse2_lib" panda_sse2 "$PWD/$out/libcasadi_terms.so"
"$out/side_by_side" tree "$out/icub.txt" "$icub_sse2_lib" icub_sse2
echo "load after timing: $(cut -d' ' -f1-3 /proc/loadavg); script took $((SECONDS - start)) s"
