// Two robots' generated models in one C++ program, through their C++ headers:
// namespace arm7 with Eigen overloads (Eigen is on the include path), namespace ur5
// through std::array. See docs/using-the-model.md.
//
// Reads states from stdin as examples/c/two_robots.c does and prints the same lines.
#include <array>
#include <cstdio>
#include <iostream>

#include "arm7.hpp"
#include "ur5.hpp"

#ifndef ARM7_MODEL_EIGEN
#error "this example uses the Eigen overloads: put Eigen on the include path"
#endif

static void print(const double *values, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
        std::printf(i + 1 < count ? "%.17g " : "%.17g\n", values[i]);
    }
}

int main() {
    arm7::Vector q, dq;  // Eigen::Matrix<double, 7, 1>
    std::array<double, ur5::dof> ur5_q{}, ur5_dq{};
    std::array<double, ur5::terms_layout::size> ur5_out{};
    arm7::Terms terms;  // one Eigen matrix per term
    for (;;) {
        for (double *x : {q.data(), dq.data()}) {
            for (std::size_t i = 0; i < arm7::dof; ++i) std::cin >> x[i];
        }
        for (auto *x : {&ur5_q, &ur5_dq}) {
            for (double &value : *x) std::cin >> value;
        }
        if (!std::cin) return 0;
        if (arm7::terms(q, dq, terms) != 0 || ur5::terms(ur5_q, ur5_dq, ur5_out) != 0) return 1;
        // The Eigen result, packed back into the C layout to print it.
        std::array<double, arm7::terms_layout::size> arm7_out{};
        Eigen::Map<Eigen::Matrix<double, 3, 1>>(arm7_out.data() + arm7::terms_layout::position) = terms.position;
        Eigen::Map<Eigen::Matrix<double, 3, 3>>(arm7_out.data() + arm7::terms_layout::rotation) = terms.rotation;
        Eigen::Map<Eigen::Matrix<double, 6, arm7::dof>>(arm7_out.data() + arm7::terms_layout::jacobian) = terms.jacobian;
        Eigen::Map<Eigen::Matrix<double, 6, 1>>(arm7_out.data() + arm7::terms_layout::jacobian_dot_qdot) =
            terms.jacobian_dot_qdot;
        Eigen::Map<Eigen::Matrix<double, arm7::dof, arm7::dof>>(arm7_out.data() + arm7::terms_layout::mass_matrix) =
            terms.mass_matrix;
        Eigen::Map<arm7::Vector>(arm7_out.data() + arm7::terms_layout::coriolis) = terms.coriolis;
        Eigen::Map<arm7::Vector>(arm7_out.data() + arm7::terms_layout::gravity) = terms.gravity;
        print(arm7_out.data(), arm7_out.size());
        print(ur5_out.data(), ur5_out.size());
    }
}
