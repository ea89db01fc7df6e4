/* The coupled model: one right-hand side of eqs (25)-(28) with the turnover point c(t) as a
 * state, and the flow quantities derived from the same evaluation.
 *
 * Everything here is nondimensional (scales in hs_nondim). theta = x/R throughout (eq. 17).
 *
 * Elastic state (size 4N + 3, offsets in hs_layout):
 *     y = (a_0..a_N, b_1..b_N, a_0'..a_N', b_1'..b_N', c)
 * Rigid state (size 1): y = (c). The rigid circle descends at unit speed,
 *     f(x, t) = R - sqrt(R^2 - x^2) - t,
 * Korobkin's rigid problem; it has no modal dynamics.
 * Freely falling rigid circle (size 3): y = (z, z', c), f = R - sqrt(R^2 - x^2) + z, with the
 * shell's mass per unit length 2 pi R / gamma (units of rho h'^2), slowed by the water's force.
 *
 * The flow (hs_model_options.flow): Korobkin's thin layer of eqs (9)-(22) (the paper), or
 * Wagner's flat disc in deep water (docs/wagner.md), which gives the same modal system with its
 * own added mass and forcing and its own c' (Wagner's condition); events that need the layer
 * (bottom contact, the jet root's breakdown) do not exist there.
 *
 * After a successful hs_model_rhs() (or hs_model_hydro()) the model holds that point; the
 * hs_model_flow / shape / velocity / pressure functions describe it. They are computed by the
 * same code as the right-hand side, so output and dynamics never disagree.
 */
#ifndef HYDROSHELL_MODEL_H
#define HYDROSHELL_MODEL_H

#include <stddef.h>

#include "hydroshell/names.h"
#include "hydroshell/params.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The fixed rule of earlier versions' automatic setting: Q = max(HS_QUADRATURE_DEFAULT, N rounded
 * up to a multiple of 8) (quadrature_nodes = 0 now picks a rule per point instead:
 * hs_model_quadrature_nodes, docs/model.md "Quadrature"). The added mass needs int_0^c cos(k xi/R)/H for k up to 2N, an argument of up to
 * 2N c/R < 2N rad; Gauss-Legendre with Q nodes resolves it to about 1e-13 relative (K and G
 * against a fine composite rule on states of the thin-steel capture run) while Q is at least half
 * the argument, 2e-11 at 0.39 of it and 1e-7 at 0.34 (N = 200, Q = 64: errors to 1e-5). So Q = N
 * (half of 2N); Q = 64 up to N = 64, which already holds there. */
#define HS_QUADRATURE_DEFAULT 64
int hs_model_quadrature_auto(int modes);
/* The smallest rule hs_model_alloc accepts (the largest is HS_QUADRATURE_MAX, quadrature.h). */
#define HS_QUADRATURE_MIN 2

/* structure: HS_STRUCTURE_ELASTIC, the ring of eqs (23)-(24), or HS_STRUCTURE_RIGID, the rigid
 * circle at constant unit speed (state (c) only). motion, for the elastic ring:
 *   HS_MOTION_FREE: the water slows its rigid descent through mode 1, (a_1 + b_1)'' = gamma p_1
 *     (the paper's setting in its section 7: the shell "falls with initial impact velocity");
 *   HS_MOTION_CONSTANT_VELOCITY: the abstract's reading ("penetrates the liquid layer at a
 *     constant vertical velocity"): a uniform vertical body force on the shell, chosen at every
 *     instant so that its centre of mass descends at exactly V, (a_1 + b_1)'' = 0, while every
 *     elastic mode, the n = 1 deformation a_1 - b_1 included, responds to the pressure;
 *     hs_model_holding_force gives the force (docs/model.md, "Imposed speed").
 * The names are in names.h. */
typedef struct hs_model_options {
    hs_structure structure;
    hs_motion motion;     /* elastic structure only; the rigid circle always moves at unit speed */
    int quadrature_nodes; /* Q, a fixed Gauss-Legendre rule on [0, c]; 0 (the default): per point */
    hs_flow_model flow;   /* thin layer (the default) or Wagner's deep water */
} hs_model_options;

hs_model_options hs_model_options_default(void);
/* Checks o (enum values, the quadrature range); on failure HS_EINVAL, the member in *field
 * (error.h) and a message naming it. */
int hs_model_options_check(const hs_model_options *o, const char **field, char *msg, size_t msglen);
/* The thin layer's own bound on p: a depth smaller than the radius (Wagner's flow has no depth,
 * only a unit of length, and takes any); HS_EINVAL with "depth" in *field otherwise. */
int hs_flow_depth_check(const hs_params *p, const hs_model_options *o, const char **field, char *msg, size_t msglen);

/* Offsets of the state blocks. For the rigid structure only `c` and `size` are meaningful; for
 * the freely falling one `a` is z, `da` is z', then c. */
typedef struct hs_layout {
    size_t a;    /* a_0..a_N      (N + 1) */
    size_t b;    /* b_1..b_N      (N), b_n at b + n - 1 */
    size_t da;   /* a_0'..a_N'    (N + 1) */
    size_t db;   /* b_1'..b_N'    (N) */
    size_t c;    /* turnover point */
    size_t size; /* total */
} hs_layout;

/* The flow at the current point (all nondimensional). For Wagner's flow U_c is the weighted
 * flux -(2c/pi) int_0^c f_t / sqrt(c^2 - x^2) dx, which has the sign of c' (and is c for the
 * rigid descent at unit speed, like the thin layer's), p_c the jet root's pressure c'^2/2, and
 * u_c and h_j are NaN. */
typedef struct hs_flow {
    double t, c;
    double H_c;   /* gap 1 + f at x = c */
    double U_c;   /* flux -int_0^c f_t at x = c */
    double u_c;   /* liquid velocity U_c / H_c */
    double c_dot; /* wetting speed, eq (15) */
    double p_c;   /* pressure at the turnover point, eq (15) */
    double h_j;   /* spray-jet thickness, eq (14) */
} hs_flow;

typedef struct hs_model hs_model;

/* Allocates a model for nd and opt (NULL: defaults). All memory the right-hand side needs is
 * allocated here; hs_model_rhs allocates nothing. */
int hs_model_alloc(const hs_nondim *nd, const hs_model_options *opt, hs_model **out, char *msg, size_t msglen);
void hs_model_free(hs_model *m);

hs_layout hs_model_layout(const hs_model *m);
/* The nodes of the current point's Gauss-Legendre rule on [0, c]: the fixed quadrature_nodes, or
 * under the automatic rule (quadrature_nodes = 0) the entry of the ladder 16, 24, 32, 48, 64, 96,
 * 128, 192, ... 3072, 4096 (steps of 4/3 and 3/2) picked for this point: the smallest with
 * Q >= 1.1 N c/R (the oscillation of cos(2N xi/R)) and Q >= 0.55 N c/R + 16 / ln(rho) (the gap's dip:
 * rho is the Bernstein ellipse of [0, c] through 1/H's nearest pole x* + i d, estimated from H at
 * the nodes of the rule before; at most three refinements), else 4096. A deterministic function
 * of (c, y); docs/model.md, "Quadrature". */
int hs_model_quadrature_nodes(const hs_model *m);
const hs_nondim *hs_model_nondim(const hs_model *m);
const hs_model_options *hs_model_options_get(const hs_model *m);

/* The rigid-body asymptotic state at a small t0 > 0 (docs/model.md, "The start is singular"):
 * c = sqrt(6 R t0) and, for the elastic ring, the undeformed shell in rigid descent,
 * a_1 = b_1 = -t0, a_1' = b_1' = -1, everything else 0. */
int hs_model_rigid_start(const hs_model *m, double t0, double *y);

/* y' = F(t, y): eqs (25)-(28) and c' from eq (15). Returns HS_SUCCESS, or a recoverable
 * HS_EDOMAIN (c outside (0, R), H <= 0 at a node, H_c <= 1, non-finite state) or HS_ESINGULAR;
 * on failure ydot is unspecified and the model holds no point. */
int hs_model_rhs(hs_model *m, double t, const double *y, double *ydot);

/* A reference mass for the solve of eq (25) in hs_model_rhs (elastic ring only). By default
 * (M0 NULL) each right-hand side factorises the mass M of its point (Cholesky, O(N^3)). With a
 * reference M0 (row-major (N+1) x (N+1), symmetric positive definite, e.g. hs_model_mass at an
 * earlier point) the right-hand side solves M a'' = r instead by conjugate gradients
 * preconditioned with M0^-1 (O(N^2) per iteration; the residual falls by about the relative
 * change |M0^-1 M - I| per iteration), to a backward error of 1e-15, the direct solve's level,
 * falling back to the direct solve after 8 iterations: the same answer to round-off, for
 * integrators that hold a basis at M0 anyway (the exponential integrator sets it at each basis
 * refresh and clears it at the end of its run). Below 30 modes, where the factorisation is as
 * cheap, the reference is checked but not used (the direct solve, bit for bit). HS_ESINGULAR if
 * M0 is not positive definite (the reference is then cleared), HS_EINVAL for the rigid
 * structures. */
int hs_model_set_mass_reference(hs_model *m, const double *M0);
/* The counts since hs_model_alloc of the conjugate-gradient solves, their iterations and the
 * solves that fell back to the direct factorisation. */
typedef struct hs_mass_solve_stats {
    long solves, iterations, fallbacks;
} hs_mass_solve_stats;
hs_mass_solve_stats hs_model_mass_solve_stats(const hs_model *m);

/* Sets the current point to (t, y) with the flow, the shape and the gap minimum only (what the
 * event functions need): no K, no S, no accelerations, so no pressure. */
int hs_model_kinematics(hs_model *m, double t, const double *y);

/* The paper's K (length N + 1, eq 20 after the order swap) and S (row-major (N+1) x (N+1),
 * S[m*(N+1) + n] = S_mn, eq 22 as corrected in docs/model.md) at (t, y), such that the modal
 * pressure is p_m = K_m - sum_n S_mn a_n''. Also sets the current point (without a''; for
 * the rigid circle, whose a'' is zero, pressures are then available). */
int hs_model_hydro(hs_model *m, double t, const double *y, double *K, double *S);

/* Quantities at the current point. The functions taking x accept any |x| <= c (the flow is
 * symmetric); hs_model_shape accepts |x| < R. */
const hs_flow *hs_model_flow(const hs_model *m);
double hs_model_shape(const hs_model *m, double x);    /* f(x), eq (17) */
double hs_model_velocity(const hs_model *m, double x); /* u(x) = U/H, eq (18) */
/* The smallest gap H = 1 + f over 0 <= x <= c at the current point and where it lies: the best
 * quadrature node (or x = 0, or x = c), refined by Newton's method on H'(x) = 0 inside the
 * neighbouring node interval. */
void hs_model_gap_minimum(const hs_model *m, double *x, double *H);
/* Shell accelerations a_0''..a_N'' from the last hs_model_rhs (NULL for the rigid circle, whose
 * acceleration is zero, or when no right-hand side has been evaluated). */
const double *hs_model_acceleration(const hs_model *m);
/* The water-loaded mass of the radial modes at the current point, M = W^-1 + gamma G
 * (row-major (N+1) x (N+1), symmetric positive definite; W^-1 = diag(1/2, 1, ..., 1)): the
 * matrix of eq (25) in its symmetric form, M a'' = W^-1 (gamma K - D1 a + D2 b) for the free
 * ring. Needs a point with the added mass (hs_model_rhs or hs_model_hydro; elastic ring only),
 * else HS_EINVAL. */
int hs_model_mass(const hs_model *m, double *M);
/* Pressure p(x), eq (10), with the time derivative u_t taken from the last hs_model_rhs; 0
 * outside the contact region. HS_EINVAL if the current point has no accelerations. */
int hs_model_pressure(const hs_model *m, double x, double *p);
/* Modal pressure p_0..p_N, eq (19), into p (length N + 1), and the vertical hydrodynamic force
 * per unit length int_{-c}^{c} p dx = pi R p_0 (eq 16 with theta = x/R). */
int hs_model_modal_pressure(const hs_model *m, double *p);
int hs_model_force(const hs_model *m, double *force);
/* The body force per unit length that holds the shell's centre of mass at the impact speed
 * (HS_MOTION_CONSTANT_VELOCITY), positive downward, in units of rho V^2 h', from the last
 * hs_model_rhs: 2 pi R F / gamma for the force F per unit shell mass, which equals the
 * vertical resultant pi R p_1 of the pressure on the ring (eq 16). 0 for free motion and for
 * the rigid circle (whose speed is a kinematic constraint). HS_EINVAL without accelerations. */
int hs_model_holding_force(const hs_model *m, double *force);

#ifdef __cplusplus
}
#endif

#endif
