/* Two independent evaluations of the hydrodynamic loads, for bench_rhs:
 *
 * lit_*: the paper's recipe taken literally, as the timing baseline. The pressure's known part
 *   K(x) of eq (21) (eq 10 without the a'' terms) on a uniform grid of M intervals, its nested
 *   integral int_x^c U f_t / H^2 by cumulative Simpson from c down to every grid point; each
 *   K_m (eq 20) and each S_mn (eq 22, with S_00, S_0n, S_m0 as corrected in docs/model.md) by its
 *   own composite Simpson sum over the grid, O(N^2 M); then (I + gamma S) a'' = gamma K - D1 a +
 *   D2 b (eq 25) by Gaussian elimination with partial pivoting. The baseline is written to be
 *   reasonable, not slow on purpose: cos/sin(n x/R) by the angle-addition recurrence from one
 *   libm sincos per grid point, S accumulated as one rank-1 update per grid point (row-wise,
 *   vectorisable, no reductions) and only its upper triangle for m, n >= 1 (S_mn = S_nm).
 *
 * ref_*: a very fine reference for K and S: the order-swapped single integrals of docs/model.md
 *   ("Modal projection"), by composite Gauss-Legendre (P panels of 16 nodes, uniform), libm
 *   cos/sin for every term, long double sums. Independent of hydroshell's code (other rule,
 *   other trigonometry, no cosine moments) and, via the order swap, of the literal baseline.
 *
 * Both take the hydroshell state layout (hs_layout) and the same nondimensional parameters. */
#ifndef HS_BENCH_LITERAL_H
#define HS_BENCH_LITERAL_H

#include <stddef.h>

#include "hydroshell/hydroshell.h"

typedef struct lit_model lit_model;

/* M: grid intervals (a positive even number). */
lit_model *lit_alloc(const hs_nondim *nd, int M);
void lit_free(lit_model *l);
/* K (N+1), S ((N+1)^2 row-major, S[m*(N+1)+n] = S_mn: the coefficient of a_n'' in p_m) at (t, y);
 * either may be NULL. Returns 0, or -1 outside the model (c outside (0, R), H <= 0, H_c <= 1). */
int lit_hydro(lit_model *l, const double *y, double *K, double *S);
/* y' as hs_model_rhs. Returns 0 or -1 (also for a singular system). */
int lit_rhs(lit_model *l, const double *y, double *ydot);

/* Fine reference K and S; panels >= 1 (16 nodes each). Returns 0 or -1. */
int ref_hydro(const hs_nondim *nd, const double *y, int panels, double *K, double *S);

/* Floating-point operations (additions, multiplications, divisions, square roots; each libm
 * sin/cos counted as one call, returned separately) of one evaluation, counted from the loop
 * nests of src/model.c (hs_model_rhs, elastic, free motion) and of lit_rhs. See the comments
 * in literal.c for the derivation. */
double flops_hydroshell(int N, int Q, double *libm_calls);
double flops_literal(int N, int M, double *libm_calls);

#endif
