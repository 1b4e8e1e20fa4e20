// Prints arm7's gravity torques g(q) for the joint angles given as arguments.
#include <array>
#include <cstdio>
#include <cstdlib>

#include "arm7.hpp"

int main(int argc, char **argv) {
    if (argc != 1 + static_cast<int>(arm7::dof)) {
        std::fprintf(stderr, "usage: %s q0 ... q%zu\n", argv[0], arm7::dof - 1);
        return 2;
    }
    std::array<double, arm7::dof> q{}, g{};
    for (std::size_t i = 0; i < arm7::dof; ++i) q[i] = std::strtod(argv[i + 1], nullptr);
    if (arm7::gravity(q, g) != 0) return 1;
    for (double torque : g) std::printf("%.17g\n", torque);
    return 0;
}
