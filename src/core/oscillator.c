#include "oscillator.h"

#include <math.h>

/* 1/n!, n = 0..28, correctly rounded */
static const double inv_fact[29] = {
    0x1.0000000000000p+0,  0x1.0000000000000p+0,  0x1.0000000000000p-1,  0x1.5555555555555p-3,  0x1.5555555555555p-5,
    0x1.1111111111111p-7,  0x1.6c16c16c16c17p-10, 0x1.a01a01a01a01ap-13, 0x1.a01a01a01a01ap-16, 0x1.71de3a556c734p-19,
    0x1.27e4fb7789f5cp-22, 0x1.ae64567f544e4p-26, 0x1.1eed8eff8d898p-29, 0x1.6124613a86d09p-33, 0x1.93974a8c07c9dp-37,
    0x1.ae7f3e733b81fp-41, 0x1.ae7f3e733b81fp-45, 0x1.952c77030ad4ap-49, 0x1.6827863b97d97p-53, 0x1.2f49b46814157p-57,
    0x1.e542ba4020225p-62, 0x1.71b8ef6dcf572p-66, 0x1.0ce396db7f853p-70, 0x1.761b41316381ap-75, 0x1.f2cf01972f578p-80,
    0x1.3f3ccdd165fa9p-84, 0x1.88e85fc6a4e5ap-89, 0x1.d1ab1c2dccea3p-94, 0x1.0a18a2635085dp-98};

/* sum_{j=0}^{12} (-1)^j t2^j / (2j + first)! by Horner: for theta < 1 the terms alternate and
 * decrease, and the first left out, 1/(26 + first)!, is below 1e-26. */
static double series(double t2, int first)
{
    double s = inv_fact[first + 24];
    for (int j = 11; j >= 0; j--) s = inv_fact[first + 2 * j] - t2 * s;
    return s;
}

void hsi_oscillator_phi(double theta, double alpha[HS_PHI_ORDER], double beta[HS_PHI_ORDER])
{
    if (theta < HS_PHI_SERIES) {
        /* cos theta and beta_k = sum_j (-1)^j theta^(2j) / (2j + k + 1)! from one table, with
         * no division (the step's phi tables are rebuilt at every change of the step) */
        const double t2 = theta * theta;
        alpha[0] = series(t2, 0);
        for (int k = 0; k < HS_PHI_ORDER; k++) beta[k] = series(t2, k + 1);
    } else {
        const double c = cos(theta), s = sin(theta), t2 = theta * theta;
        alpha[0] = c;
        beta[0] = s / theta;
        beta[1] = (1.0 - c) / t2;
        beta[2] = (theta - s) / (t2 * theta);
        beta[3] = (c - 1.0 + 0.5 * t2) / (t2 * t2);
    }
    for (int k = 1; k < HS_PHI_ORDER; k++) alpha[k] = beta[k - 1];
}
