#!/usr/bin/env bash
# UNFINISHED: the timing program compiles (with the compile definitions of Pinocchio's
# CMake target) but aborts in Model::addJoint with boost::bad_get against pin 4.1.0's
# libpinocchio_default; see docs/benchmarks.md.
#
# Side-by-side speed of the generated code and Pinocchio's C++ (PyPI `pin` headers and
# libraries from .venv), same states, same machine, one run each. Not part of CI.
#   bash tests/bench/pinocchio_side_by_side.sh
# Needs: .venv (bash tests/setup_venv.sh), a C++17 compiler, Eigen 3 headers
# (EIGEN_INCLUDE, default /usr/include/eigen3; or `pip install cmeel-eigen` into .venv).
set -euo pipefail
cd "$(dirname "$0")/../.."
python=.venv/bin/python
prefix="$($python -c 'import cmeel, sys; print(cmeel.__path__[0] + ".prefix")' 2>/dev/null || true)"
[ -d "$prefix/include/pinocchio" ] || prefix="$(ls -d .venv/lib/python3*/site-packages/cmeel.prefix | head -1)"
eigen="${EIGEN_INCLUDE:-/usr/include/eigen3}"
[ -d "$prefix/include/eigen3" ] && eigen="$prefix/include/eigen3"
[ -f "$eigen/Eigen/Core" ] || { echo "no Eigen headers at $eigen (set EIGEN_INCLUDE)"; exit 2; }
robots="$($python tests/repo_paths.py)"
out=target/side-by-side
mkdir -p "$out"
cargo build --quiet --release -p codegen
gen() { # name urdf args...
  local name=$1 urdf=$2; shift 2
  ./target/release/codegen generate "$urdf" "$@" --name "$name" --crate "$out/$name" -q
  (cd "$out/$name" && CARGO_TARGET_DIR="$PWD/../target" cargo build --quiet --release)
  echo "$out/target/release/lib${name}_model.so"
}
panda_lib=$(gen panda_fd "$robots/panda_description/urdf/panda.urdf" --base panda_link0 --tip panda_link8)
icub_frames=(l_hand_dh_frame r_hand_dh_frame l_sole r_sole imu_frame)
icub_args=(); for f in "${icub_frames[@]}"; do icub_args+=(--frame "$f"); done
icub_lib=$(gen icub_tree "$robots/icub_description/robots/icub_reduced.urdf" "${icub_args[@]}")
echo "compiling the timing program against Pinocchio $($python -c 'import pinocchio; print(pinocchio.__version__)')"
$python tests/bench/export_pinocchio_model.py "$robots/panda_description/urdf/panda.urdf" "$out/panda.txt" chain panda_link8
$python tests/bench/export_pinocchio_model.py "$robots/icub_description/robots/icub_reduced.urdf" "$out/icub.txt" tree "${icub_frames[@]}"
# The compile definitions of Pinocchio's CMake target (lib/cmake/pinocchio).
g++ -O3 -march=native -DNDEBUG -std=c++17 -I"$prefix/include" -I"$eigen" \
  -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS \
  -DBOOST_FUSION_INVOKE_MAX_ARITY=12 -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION \
  tests/bench/pinocchio_side_by_side.cpp -o "$out/side_by_side" \
  -L"$prefix/lib" -Wl,-rpath,"$prefix/lib" -lpinocchio_default -ldl
echo "load: $(uptime)"
"$out/side_by_side" fd "$out/panda.txt" "$PWD/$panda_lib"
"$out/side_by_side" tree "$out/icub.txt" "$PWD/$icub_lib"
