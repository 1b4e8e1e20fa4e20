// Side-by-side timing of the generated code (through its C ABI, loaded with dlopen) and
// Pinocchio's C++ on the same random states, in one process:
//   fd    MODEL LIB                    generated robot_forward_dynamics vs pinocchio::aba;
//   tree  MODEL LIB                    generated robot_tree_terms vs crba + nonLinearEffects
//                                      + computeJointJacobians + getFrameJacobian and the
//                                      classical acceleration of every frame.
// MODEL is Pinocchio's model as written by export_pinocchio_model.py (the PyPI package
// has no urdfdom headers), rebuilt here joint by joint with the same joint types.
// Prints the median time per call of each side (best of 7 rounds) and the ratio.
#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <fstream>
#include <sstream>

namespace pin = pinocchio;
using Clock = std::chrono::steady_clock;

template <class F> double median_ns(F &&call, int calls) {
  std::vector<double> rounds;
  for (int round = 0; round < 7; ++round) {
    auto start = Clock::now();
    for (int k = 0; k < calls; ++k) call(k);
    rounds.push_back(std::chrono::duration<double, std::nano>(Clock::now() - start).count() / calls);
  }
  std::sort(rounds.begin(), rounds.end());
  return rounds.front();
}

static void *symbol(void *lib, const char *name) {
  void *s = dlsym(lib, name);
  if (!s) { std::fprintf(stderr, "missing %s\n", name); std::exit(2); }
  return s;
}

// Rebuilds the model written by export_pinocchio_model.py; returns the frame names.
static std::vector<std::string> load_model(const char *path, pin::Model &model) {
  std::ifstream file(path);
  std::string line;
  std::vector<std::string> frames;
  auto matrix = [](std::istringstream &in, pin::SE3 &placement) {
    Eigen::Matrix3d r;
    Eigen::Vector3d p;
    for (int i = 0; i < 9; ++i) in >> r(i / 3, i % 3);
    for (int i = 0; i < 3; ++i) in >> p[i];
    placement = pin::SE3(r, p);
  };
  while (std::getline(file, line)) {
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag == "joint") {
      double parent;
      std::string kind;
      Eigen::Vector3d axis, lever;
      in >> parent >> kind >> axis[0] >> axis[1] >> axis[2];
      pin::SE3 placement;
      matrix(in, placement);
      double mass, ixx, ixy, iyy, ixz, iyz, izz;
      in >> mass >> lever[0] >> lever[1] >> lever[2] >> ixx >> ixy >> iyy >> ixz >> iyz >> izz;
      pin::JointIndex id;
      auto name = "j" + std::to_string(model.njoints);
      auto p = (pin::JointIndex)parent;
      if (kind == "JointModelRX") id = model.addJoint(p, pin::JointModelRX(), placement, name);
      else if (kind == "JointModelRY") id = model.addJoint(p, pin::JointModelRY(), placement, name);
      else if (kind == "JointModelRZ") id = model.addJoint(p, pin::JointModelRZ(), placement, name);
      else if (kind == "JointModelPX") id = model.addJoint(p, pin::JointModelPX(), placement, name);
      else if (kind == "JointModelPY") id = model.addJoint(p, pin::JointModelPY(), placement, name);
      else if (kind == "JointModelPZ") id = model.addJoint(p, pin::JointModelPZ(), placement, name);
      else if (kind == "JointModelRevoluteUnaligned")
        id = model.addJoint(p, pin::JointModelRevoluteUnaligned(axis), placement, name);
      else if (kind == "JointModelPrismaticUnaligned")
        id = model.addJoint(p, pin::JointModelPrismaticUnaligned(axis), placement, name);
      else { std::fprintf(stderr, "unsupported joint %s\n", kind.c_str()); std::exit(2); }
      Eigen::Matrix3d rotational;
      rotational << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
      model.appendBodyToJoint(id, pin::Inertia(mass, lever, rotational), pin::SE3::Identity());
    } else if (tag == "frame") {
      std::string name;
      double parent;
      in >> name >> parent;
      pin::SE3 placement;
      matrix(in, placement);
      model.addFrame(pin::Frame(name, (pin::JointIndex)parent, placement, pin::OP_FRAME));
      frames.push_back(name);
    }
  }
  return frames;
}

int main(int argc, char **argv) {
  if (argc != 4) { std::fprintf(stderr, "usage: fd|tree MODEL LIB\n"); return 2; }
  std::string mode = argv[1];
  pin::Model model;
  std::vector<std::string> frames = load_model(argv[2], model);
  void *lib = dlopen(argv[3], RTLD_NOW | RTLD_LOCAL);
  if (!lib) { std::fprintf(stderr, "%s\n", dlerror()); return 2; }
  auto dof = reinterpret_cast<size_t (*)()>(symbol(lib, "robot_dof"))();
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> uniform(-1.5, 1.5);
  const int states = 64, calls = 20000;

  pin::Data data(model);
  if ((size_t)model.nv != dof || model.nq != model.nv) {
    std::fprintf(stderr, "DOF mismatch or non-trivial joints: pinocchio nv=%d nq=%d, generated %zu\n",
                 model.nv, model.nq, dof);
    return 2;
  }
  // Generated joint order = Pinocchio's here only if the names agree; the timing does not
  // depend on it (random states), the values are not compared here.
  std::vector<Eigen::VectorXd> q(states), v(states), u(states);
  for (int s = 0; s < states; ++s) {
    q[s] = Eigen::VectorXd::NullaryExpr(model.nv, [&] { return uniform(rng); });
    v[s] = Eigen::VectorXd::NullaryExpr(model.nv, [&] { return uniform(rng); });
    u[s] = Eigen::VectorXd::NullaryExpr(model.nv, [&] { return 10.0 * uniform(rng); });
  }
  std::vector<double> out(1 << 16);
  double ours = 0, theirs = 0;
  if (mode == "fd") {
    auto fd = reinterpret_cast<int (*)(const double *, const double *, const double *, double *)>(
        symbol(lib, "robot_forward_dynamics"));
    ours = median_ns([&](int k) { int s = k % states; fd(q[s].data(), v[s].data(), u[s].data(), out.data()); }, calls);
    theirs = median_ns([&](int k) { int s = k % states; pin::aba(model, data, q[s], v[s], u[s]); }, calls);
    std::printf("forward dynamics (%zu DOF): generated %.1f ns, pinocchio::aba %.1f ns, ratio %.2fx\n", dof, ours,
                theirs, theirs / ours);
  } else {
    auto frames_count = reinterpret_cast<size_t (*)()>(symbol(lib, "robot_frames"))();
    if (frames_count != frames.size()) { std::fprintf(stderr, "frame count mismatch\n"); return 2; }
    std::vector<pin::FrameIndex> ids;
    for (auto &f : frames) ids.push_back(model.getFrameId(f));
    auto tree_terms = reinterpret_cast<int (*)(const double *, const double *, double *)>(
        symbol(lib, "robot_tree_terms"));
    Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, model.nv);
    Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv);
    double sink = 0;
    ours = median_ns([&](int k) { int s = k % states; tree_terms(q[s].data(), v[s].data(), out.data()); }, calls / 4);
    theirs = median_ns(
        [&](int k) {
          int s = k % states;
          pin::crba(model, data, q[s]);
          pin::nonLinearEffects(model, data, q[s], v[s]);
          pin::forwardKinematics(model, data, q[s], v[s], zero);
          pin::computeJointJacobians(model, data, q[s]);
          for (auto id : ids) {
            jacobian.setZero();
            pin::getFrameJacobian(model, data, id, pin::LOCAL_WORLD_ALIGNED, jacobian);
            sink += pin::getFrameClassicalAcceleration(model, data, id, pin::LOCAL_WORLD_ALIGNED).linear()[0];
            sink += jacobian(0, 0);
          }
        },
        calls / 4);
    std::printf("whole-tree terms (%zu DOF, %zu frames): generated %.1f ns, pinocchio %.1f ns, ratio %.2fx (%g)\n",
                dof, frames.size(), ours, theirs, theirs / ours, sink * 0.0);
  }
  return 0;
}
