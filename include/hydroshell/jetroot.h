/* The jet root (region II): conservation laws (11)-(13) solved for the wetting speed, the
 * pressure at the turnover point and the thickness of the spray jet, eqs (14)-(15). */
#ifndef HYDROSHELL_JETROOT_H
#define HYDROSHELL_JETROOT_H

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hs_jetroot {
    double c_dot; /* dc/dt, wetting speed */
    double p_c;   /* pressure at the turnover point */
    double h_j;   /* thickness of the spray jet */
    double u_0;   /* c_dot - U_c/H_c, inflow speed relative to the turnover point */
} hs_jetroot;

/* Eqs (14)-(15) from the gap H_c = 1 + f(c) and the flux U_c = -int_0^c f_t (all
 * nondimensional). Returns HS_EDOMAIN unless H_c > 1 (finite values): the jet-root solution
 * exists only while the gap at c exceeds the undisturbed depth. U_c <= 0 is allowed (the
 * wetting speed then is <= 0, which is what the reversal event detects). */
int hs_jetroot_solve(double H_c, double U_c, hs_jetroot *out);

#ifdef __cplusplus
}
#endif

#endif
