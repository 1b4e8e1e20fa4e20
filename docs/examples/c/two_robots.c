/* Two robots' generated models in one C program: arm7 (symbols arm7_*) and ur5
 * (symbols ur5_*). Link each one's library (static or shared) or compile its C99
 * source; see docs/using-the-model.md.
 *
 * Reads states from stdin, one per line: arm7's q, dq (7 + 7 numbers), then ur5's
 * q, dq (6 + 6); prints for each state two lines, arm7's and ur5's fused terms
 * (position, rotation, J, J'q', M, c, g in the layout of <robot>_terms). */
#include <stdio.h>

#include "arm7.h"
#include "ur5.h"

static int read_doubles(double *values, int count) {
    int i;
    for (i = 0; i < count; ++i) {
        if (scanf("%lf", &values[i]) != 1) {
            return 0;
        }
    }
    return 1;
}

static void print_doubles(const double *values, int count) {
    int i;
    for (i = 0; i < count; ++i) {
        printf(i + 1 < count ? "%.17g " : "%.17g\n", values[i]);
    }
}

int main(void) {
    double arm7_q[ARM7_DOF], arm7_dq[ARM7_DOF], arm7_out[ARM7_TERMS_SIZE];
    double ur5_q[UR5_DOF], ur5_dq[UR5_DOF], ur5_out[UR5_TERMS_SIZE];
    while (read_doubles(arm7_q, ARM7_DOF) && read_doubles(arm7_dq, ARM7_DOF) &&
           read_doubles(ur5_q, UR5_DOF) && read_doubles(ur5_dq, UR5_DOF)) {
        if (arm7_terms(arm7_q, arm7_dq, arm7_out) != 0 || ur5_terms(ur5_q, ur5_dq, ur5_out) != 0) {
            return 1;
        }
        print_doubles(arm7_out, ARM7_TERMS_SIZE);
        print_doubles(ur5_out, UR5_TERMS_SIZE);
    }
    return 0;
}
