#include "oscillator.h"

#include <math.h>

void hsi_oscillator_phi(double theta, double alpha[HS_PHI_ORDER], double beta[HS_PHI_ORDER])
{
    const double c = cos(theta);
    alpha[0] = c;
    if (theta < HS_PHI_SERIES) {
        const double t2 = theta * theta;
        for (int k = 0; k < HS_PHI_ORDER; k++) {
            double f = 1.0; /* 1 / (k + 1)! */
            for (int i = 2; i <= k + 1; i++) f /= i;
            double term = f, sum = f;
            /* term_j = term_{j-1} * (-theta^2) / ((2j + k) (2j + k + 1)); 12 terms reach 1e-17
             * relative at theta = 1 */
            for (int j = 1; j <= 12; j++) {
                term *= -t2 / ((double)(2 * j + k) * (double)(2 * j + k + 1));
                sum += term;
            }
            beta[k] = sum;
        }
    } else {
        const double s = sin(theta), t2 = theta * theta;
        beta[0] = s / theta;
        beta[1] = (1.0 - c) / t2;
        beta[2] = (theta - s) / (t2 * theta);
        beta[3] = (c - 1.0 + 0.5 * t2) / (t2 * t2);
    }
    for (int k = 1; k < HS_PHI_ORDER; k++) alpha[k] = beta[k - 1];
}
