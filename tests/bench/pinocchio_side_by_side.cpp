// Side-by-side timing of the generated code (through its C ABI, loaded with dlopen),
// Pinocchio's C++ and, optionally, the CasADi-generated C of Pinocchio's templates on
// casadi::SX, on the same 64 random states, in one process:
//   fd    MODEL LIB PREFIX             PREFIX_forward_dynamics vs pinocchio::aba;
//   terms MODEL LIB PREFIX [CASADI]    PREFIX_terms (FK, J, J̇q̇, M, c, g of frame 0) vs
//                                      crba + nonLinearEffects + forwardKinematics +
//                                      computeJointJacobians + getFrameJacobian +
//                                      getFrameClassicalAcceleration + updateFramePlacement;
//                                      CASADI: the same Pinocchio calls on casadi::SX,
//                                      generated to C by casadi_peer.cpp (CSE, gcc -O3);
//   tree  MODEL LIB PREFIX             PREFIX_tree_terms vs the same Pinocchio calls with
//                                      every frame of MODEL.
// MODEL is Pinocchio's model as written by export_pinocchio_model.py. Before timing, the
// generated M and FD are checked against Pinocchio's on the first states (joint order:
// depth-first in URDF order on both sides), so the sides compute the same thing.
// Prints per call: the minimum over 2000 rounds of the mean over the 64 states, and the ratio.
#include <dlfcn.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <pinocchio/multibody.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>

#include "pinocchio_text_model.hpp"

namespace pin = pinocchio;
using Clock = std::chrono::steady_clock;

// ns per call of each function: the minimum over 2000 rounds of one pass over the 64
// states (a round lasts 10–100 µs, shorter than a scheduler time slice, so on a loaded
// machine the minimum is a round that nobody interrupted). The functions' rounds alternate
// (ours, theirs, ours, …), so a slow spell of the shared machine slows every side alike
// instead of whichever was being timed then.
template <class... F> std::array<double, sizeof...(F)> best_ns(int calls, F &&...call) {
  std::array<double, sizeof...(F)> best;
  best.fill(1e300);
  for (int round = 0; round < 2000; ++round) {
    size_t index = 0;
    (
        [&] {
          auto start = Clock::now();
          for (int k = 0; k < calls; ++k) call(k);
          double ns = std::chrono::duration<double, std::nano>(Clock::now() - start).count() / calls;
          best[index] = std::min(best[index], ns);
          ++index;
        }(),
        ...);
  }
  return best;
}

static void *symbol(void *lib, const std::string &name) {
  void *s = dlsym(lib, name.c_str());
  if (!s) { std::fprintf(stderr, "missing symbol %s\n", name.c_str()); std::exit(2); }
  return s;
}

static void *open_library(const char *path) {
  void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
  if (!lib) { std::fprintf(stderr, "%s\n", dlerror()); std::exit(2); }
  return lib;
}

// Pinocchio's fused terms for the frames `ids`: M, c + g, every frame's pose, J and
// classical acceleration (LOCAL_WORLD_ALIGNED, as the generated code).
struct PinocchioTerms {
  const pin::Model &model;
  pin::Data data;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;
  Eigen::VectorXd zero;
  double sink = 0;
  PinocchioTerms(const pin::Model &m) : model(m), data(m), jacobian(6, m.nv), zero(Eigen::VectorXd::Zero(m.nv)) {}
  void operator()(const Eigen::VectorXd &q, const Eigen::VectorXd &v, const std::vector<pin::FrameIndex> &ids) {
    pin::crba(model, data, q);
    pin::nonLinearEffects(model, data, q, v);
    pin::forwardKinematics(model, data, q, v, zero);
    pin::computeJointJacobians(model, data, q);
    for (auto id : ids) {
      jacobian.setZero();
      pin::getFrameJacobian(model, data, id, pin::LOCAL_WORLD_ALIGNED, jacobian);
      sink += pin::getFrameClassicalAcceleration(model, data, id, pin::LOCAL_WORLD_ALIGNED).linear()[0];
      sink += pin::updateFramePlacement(model, data, id).translation()[0];
      sink += jacobian(0, 0);
    }
  }
};

typedef long long casadi_int;
typedef int (*CasadiFunction)(const double **, double **, casadi_int *, double *, int);
typedef int (*CasadiWork)(casadi_int *, casadi_int *, casadi_int *, casadi_int *);

int main(int argc, char **argv) {
  if (argc < 5) { std::fprintf(stderr, "usage: fd|terms|tree MODEL LIB PREFIX [CASADI_LIB]\n"); return 2; }
  std::string mode = argv[1], prefix = argv[4];
  pin::Model model;
  std::vector<int> order;
  std::vector<std::string> frames = load_text_model(argv[2], model, &order);
  void *lib = open_library(argv[3]);
  auto dof = reinterpret_cast<size_t (*)()>(symbol(lib, prefix + "_dof"))();
  if ((size_t)model.nv != dof || model.nq != model.nv) {
    std::fprintf(stderr, "DOF mismatch: pinocchio nv=%d nq=%d, generated %zu\n", model.nv, model.nq, dof);
    return 2;
  }
  const int states = 64, calls = states;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> uniform(-1.5, 1.5);
  if (order.empty())
    for (int i = 0; i < model.nv; ++i) order.push_back(i);
  if ((int)order.size() != model.nv) { std::fprintf(stderr, "order line has the wrong length\n"); return 2; }
  // The states in the generated joint order (q, v, u) and the same states in Pinocchio's
  // (pq, pv, pu): generated joint i is Pinocchio's velocity index order[i].
  std::vector<Eigen::VectorXd> q(states), v(states), u(states), pq(states), pv(states), pu(states);
  for (int s = 0; s < states; ++s) {
    q[s] = Eigen::VectorXd::NullaryExpr(model.nv, [&] { return uniform(rng); });
    v[s] = Eigen::VectorXd::NullaryExpr(model.nv, [&] { return uniform(rng); });
    u[s] = Eigen::VectorXd::NullaryExpr(model.nv, [&] { return 10.0 * uniform(rng); });
    pq[s] = pv[s] = pu[s] = Eigen::VectorXd::Zero(model.nv);
    for (int i = 0; i < model.nv; ++i) pq[s][order[i]] = q[s][i], pv[s][order[i]] = v[s][i], pu[s][order[i]] = u[s][i];
  }
  pin::Data data(model);
  std::vector<double> out(1 << 16);

  // Same model on both sides: M (and FD) agree on the first 8 states.
  auto mass_matrix = reinterpret_cast<int (*)(const double *, double *)>(symbol(lib, prefix + "_mass_matrix"));
  auto fd = reinterpret_cast<int (*)(const double *, const double *, const double *, double *)>(
      symbol(lib, prefix + "_forward_dynamics"));
  double worst_m = 0, worst_fd = 0;
  for (int s = 0; s < 8; ++s) {
    pin::crba(model, data, pq[s]);
    data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
    mass_matrix(q[s].data(), out.data());
    double scale = data.M.cwiseAbs().maxCoeff();
    for (int i = 0; i < model.nv; ++i)
      for (int j = 0; j < model.nv; ++j)
        worst_m = std::max(worst_m, std::abs(out[j * model.nv + i] - data.M(order[i], order[j])) / scale);
    pin::aba(model, data, pq[s], pv[s], pu[s]);
    fd(q[s].data(), v[s].data(), u[s].data(), out.data());
    double fd_scale = std::max(1.0, data.ddq.cwiseAbs().maxCoeff());
    for (int i = 0; i < model.nv; ++i)
      worst_fd = std::max(worst_fd, std::abs(out[i] - data.ddq[order[i]]) / fd_scale);
  }
  std::printf("check: generated vs pinocchio, M %.1e, FD %.1e (relative, 8 states)\n", worst_m, worst_fd);
  // 10× the agreement docs/benchmarks.md documents ("checks before timing": Panda M 6.9e-16,
  // FD 1.1e-15; iCub M 1.3e-15, FD 4.4e-15). Written as !(x < bound) so that NaN fails too.
  const bool icub = prefix.rfind("icub", 0) == 0;  // icub or icub_sse2
  const double m_bound = icub ? 1.3e-14 : 6.9e-15;
  const double fd_bound = icub ? 4.4e-14 : 1.1e-14;
  if (!(worst_m < m_bound) || !(worst_fd < fd_bound)) {
    std::fprintf(stderr, "the two sides disagree by more than 10x the documented M %.1e, FD %.1e\n", m_bound / 10,
                 fd_bound / 10);
    return 1;
  }

  if (mode == "fd") {
    auto [ours, theirs] = best_ns(
        calls, [&](int k) { int s = k % states; fd(q[s].data(), v[s].data(), u[s].data(), out.data()); },
        [&](int k) { int s = k % states; pin::aba(model, data, pq[s], pv[s], pu[s]); });
    std::printf("forward dynamics (%zu DOF): generated %.1f ns, pinocchio::aba %.1f ns, ratio %.2fx\n", dof, ours,
                theirs, theirs / ours);
    return 0;
  }
  const bool tree = mode == "tree";
  if (!tree && mode != "terms") { std::fprintf(stderr, "unknown mode %s\n", mode.c_str()); return 2; }
  std::vector<pin::FrameIndex> ids;
  for (auto &f : frames) ids.push_back(model.getFrameId(f));
  if (!tree) ids.resize(1);
  auto frame_count = reinterpret_cast<size_t (*)()>(symbol(lib, prefix + "_frames"))();
  if (tree && frame_count != frames.size()) { std::fprintf(stderr, "frame count mismatch\n"); return 2; }
  auto terms = reinterpret_cast<int (*)(const double *, const double *, double *)>(
      symbol(lib, prefix + (tree ? "_tree_terms" : "_terms")));
  PinocchioTerms pinocchio_terms(model);
  auto ours_call = [&](int k) { int s = k % states; terms(q[s].data(), v[s].data(), out.data()); };
  auto theirs_call = [&](int k) { int s = k % states; pinocchio_terms(pq[s], pv[s], ids); };
  auto print_pinocchio = [&](double ours, double theirs) {
    std::printf("%s (%zu DOF, %zu frame%s): generated %.1f ns, pinocchio %.1f ns, ratio %.2fx\n",
                tree ? "whole-tree terms" : "fused terms", dof, ids.size(), ids.size() == 1 ? "" : "s", ours,
                theirs, theirs / ours);
  };
  if (argc <= 5) {
    auto [ours, theirs] = best_ns(calls, ours_call, theirs_call);
    print_pinocchio(ours, theirs);
  } else {
    void *casadi = open_library(argv[5]);
    auto function = reinterpret_cast<CasadiFunction>(symbol(casadi, "casadi_terms"));
    auto work = reinterpret_cast<CasadiWork>(symbol(casadi, "casadi_terms_work"));
    casadi_int n_arg, n_res, n_iw, n_w;
    work(&n_arg, &n_res, &n_iw, &n_w);
    std::vector<casadi_int> iw(n_iw + 1);
    std::vector<double> w(n_w + 1);
    // Outputs: M, c + g, position, rotation, J, classical acceleration (casadi_peer.cpp).
    std::vector<std::vector<double>> results = {std::vector<double>(dof * dof), std::vector<double>(dof),
                                                std::vector<double>(3), std::vector<double>(9),
                                                std::vector<double>(6 * dof), std::vector<double>(6)};
    std::vector<double *> res;
    for (auto &r : results) res.push_back(r.data());
    res.resize(std::max<casadi_int>(n_res, res.size()), nullptr);
    std::vector<const double *> arg(std::max<casadi_int>(n_arg, 2), nullptr);
    // Same model: CasADi's M equals Pinocchio's on state 0.
    arg[0] = pq[0].data(), arg[1] = pv[0].data();
    function(arg.data(), res.data(), iw.data(), w.data(), 0);
    pin::crba(model, data, pq[0]);
    data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
    double worst = (Eigen::Map<Eigen::MatrixXd>(results[0].data(), dof, dof) - data.M).cwiseAbs().maxCoeff();
    std::printf("check: casadi vs pinocchio M %.1e\n", worst);
    // 10× the documented 1.4e-17 (docs/benchmarks.md, "checks before timing").
    if (!(worst < 1.4e-16)) { std::fprintf(stderr, "the CasADi code disagrees by more than 10x 1.4e-17\n"); return 1; }
    auto casadi_call = [&](int k) {
      int s = k % states;
      arg[0] = pq[s].data(), arg[1] = pv[s].data();
      function(arg.data(), res.data(), iw.data(), w.data(), 0);
    };
    auto [ours, theirs, generated] = best_ns(calls, ours_call, theirs_call, casadi_call);
    print_pinocchio(ours, theirs);
    std::printf("fused terms (%zu DOF): generated %.1f ns, casadi-generated C %.1f ns, ratio %.2fx\n", dof, ours,
                generated, generated / ours);
  }
  if (pinocchio_terms.sink == 12345.678) std::printf(" ");
  return 0;
}
