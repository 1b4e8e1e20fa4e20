// The strongest symbolic peer of the generated terms: Pinocchio's own algorithms run on
// casadi::SX (pinocchio/autodiff/casadi.hpp), i.e. the same calls as the Pinocchio side
// of pinocchio_side_by_side.cpp (crba, nonLinearEffects, forwardKinematics,
// computeJointJacobians, getFrameJacobian, getFrameClassicalAcceleration,
// updateFramePlacement for frame 0 of MODEL), traced into one CasADi expression graph
// and written as C by CasADi's code generator with common-subexpression elimination
// ("cse": true). The C file is compiled with gcc -O3 by pinocchio_side_by_side.sh.
//   casadi_peer MODEL OUT_DIR          writes OUT_DIR/casadi_terms.c
// Function `casadi_terms(q, v) -> (M, c + g, position, rotation, J, acceleration)`.
#include <pinocchio/autodiff/casadi.hpp>

#include <cstdio>

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include "pinocchio_text_model.hpp"

namespace pin = pinocchio;
using SX = casadi::SX;

int main(int argc, char **argv) {
  if (argc != 3) { std::fprintf(stderr, "usage: casadi_peer MODEL OUT_DIR\n"); return 2; }
  pin::Model numeric;
  std::vector<std::string> frames = load_text_model(argv[1], numeric);
  if (frames.empty()) { std::fprintf(stderr, "MODEL has no frame\n"); return 2; }
  typedef pin::ModelTpl<SX> Model;
  Model model = numeric.cast<SX>();
  Model::Data data(model);
  const int nv = model.nv;
  SX q_sym = SX::sym("q", nv), v_sym = SX::sym("v", nv);
  Model::ConfigVectorType q(nv), v(nv), zero(nv);
  for (int i = 0; i < nv; ++i) q[i] = q_sym(i), v[i] = v_sym(i), zero[i] = 0;
  const pin::FrameIndex id = model.getFrameId(frames[0]);

  pin::crba(model, data, q);
  pin::nonLinearEffects(model, data, q, v);
  pin::forwardKinematics(model, data, q, v, zero);
  pin::computeJointJacobians(model, data, q);
  Model::Data::Matrix6x jacobian(6, nv);
  jacobian.setZero();
  pin::getFrameJacobian(model, data, id, pin::LOCAL_WORLD_ALIGNED, jacobian);
  pin::MotionTpl<SX> acceleration = pin::getFrameClassicalAcceleration(model, data, id, pin::LOCAL_WORLD_ALIGNED);
  pin::SE3Tpl<SX> pose = pin::updateFramePlacement(model, data, id);

  SX mass(nv, nv), bias(nv, 1), position(3, 1), rotation(3, 3), jac(6, nv), acc(6, 1);
  for (int i = 0; i < nv; ++i) {
    for (int j = 0; j < nv; ++j) mass(i, j) = i <= j ? data.M(i, j) : data.M(j, i);
    bias(i) = data.nle[i];
    for (int r = 0; r < 6; ++r) jac(r, i) = jacobian(r, i);
  }
  for (int r = 0; r < 3; ++r) {
    position(r) = pose.translation()[r];
    acc(r) = acceleration.linear()[r];
    acc(r + 3) = acceleration.angular()[r];
    for (int c = 0; c < 3; ++c) rotation(r, c) = pose.rotation()(r, c);
  }
  casadi::Function terms("casadi_terms", {q_sym, v_sym}, {mass, bias, position, rotation, jac, acc},
                         casadi::Dict{{"cse", true}});
  std::printf("casadi_terms: %lld SX instructions after CSE\n", (long long)terms.n_instructions());
  casadi::CodeGenerator generator("casadi_terms.c", casadi::Dict{{"with_header", false}});
  generator.add(terms);
  generator.generate(std::string(argv[2]) + "/");
  return 0;
}
