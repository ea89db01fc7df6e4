/* The right-hand side's mass solve against a reference mass (hs_model_set_mass_reference):
 * conjugate gradients preconditioned by the reference give the direct Cholesky solve's
 * accelerations to round-off, checked against that solve and against eq (25)'s residual with
 * K and S from hs_model_hydro; a reference too far away falls back to the direct solve (bit for
 * bit); bad references are refused; and a whole exponential run gives the same end as with the
 * direct solve (run option mass_direct). */
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "hydroshell/hydroshell.h"
#include "states.h"

/* eq (25)'s residual |(I + gamma S) a'' - (gamma K - D1 a + D2 b)| / (|lhs| + |rhs|) */
static double residual25(hs_model *m, double t, const double *y, const double *yd)
{
    const hs_nondim *nd = hs_model_nondim(m);
    const hs_layout l = hs_model_layout(m);
    const int nm = nd->modes + 1;
    double *K = calloc((size_t)nm, sizeof *K), *S = calloc((size_t)(nm * nm), sizeof *S);
    if (!K || !S || hs_model_hydro(m, t, y, K, S)) return HUGE_VAL;
    double res = 0.0, big = 0.0;
    for (int i = 0; i < nm; i++) {
        const hs_stiffness k = hs_shell_stiffness(nd, i);
        double lhs = yd[l.da + i];
        for (int j = 0; j < nm; j++) lhs += nd->gamma * S[i * nm + j] * yd[l.da + j];
        const double b = i ? y[l.b + i - 1] : 0.0;
        const double rhs = nd->gamma * K[i] - k.k_aa * y[l.a + i] - k.k_ab * b;
        res = fmax(res, fabs(lhs - rhs));
        big = fmax(big, fabs(rhs) + fabs(lhs));
    }
    free(K);
    free(S);
    return res / big;
}

/* The model's mass at (t, y) into M */
static int mass_at(hs_model *m, double t, const double *y, double *yd, double *M)
{
    return hs_model_rhs(m, t, y, yd) || hs_model_mass(m, M);
}

static void one_size(ht *t, int N, hs_motion motion)
{
    const hs_nondim nd = steel_nondim(N);
    hs_model_options o = hs_model_options_default();
    o.motion = motion;
    hs_model *m = NULL;
    if (hs_model_alloc(&nd, &o, &m, NULL, 0)) {
        ht_check(t, 0, "model allocates");
        return;
    }
    const hs_layout l = hs_model_layout(m);
    const size_t nm = (size_t)N + 1;
    double *y0 = calloc(l.size, sizeof *y0), *y1 = calloc(l.size, sizeof *y1), *yfar = calloc(l.size, sizeof *yfar);
    double *yd = calloc(l.size, sizeof *yd), *ydd = calloc(l.size, sizeof *ydd);
    double *M0 = calloc(nm * nm, sizeof *M0), *Mfar = calloc(nm * nm, sizeof *Mfar);
    if (!y0 || !y1 || !yfar || !yd || !ydd || !M0 || !Mfar) {
        ht_check(t, 0, "allocation");
        return;
    }
    const char *mo = motion == HS_MOTION_FREE ? "free" : "imposed speed";
    /* the reference at c = 2, the point nearby (c 1 % wider, the shape moved by a tenth of its
     * random part): the drift between two basis refreshes */
    ht_rng rng = {7};
    random_state(m, &rng, 2.0, y0);
    memcpy(y1, y0, l.size * sizeof *y1);
    ht_rng rng1 = {8};
    random_state(m, &rng1, 2.02, yfar);
    for (size_t i = 0; i < l.size; i++) y1[i] = 0.9 * y0[i] + 0.1 * yfar[i];
    const double t1 = 0.2;
    if (mass_at(m, 0.1, y0, yd, M0) || hs_model_rhs(m, t1, y1, ydd)) {
        ht_check(t, 0, "N = %d %s: states evaluable", N, mo);
        return;
    }
    double hold_direct = 0.0, hold = 0.0;
    hs_model_holding_force(m, &hold_direct);

    ht_check(t, hs_model_set_mass_reference(m, M0) == HS_SUCCESS, "N = %d %s: reference accepted", N, mo);
    const hs_mass_solve_stats s0 = hs_model_mass_solve_stats(m);
    ht_check(t, hs_model_rhs(m, t1, y1, yd) == HS_SUCCESS, "N = %d %s: rhs with the reference succeeds", N, mo);
    const hs_mass_solve_stats s1 = hs_model_mass_solve_stats(m);
    const long solves = motion == HS_MOTION_FREE ? 1 : 2;
    ht_check(t, s1.solves - s0.solves == solves && s1.fallbacks == s0.fallbacks && s1.iterations > s0.iterations,
             "N = %d %s: %ld conjugate-gradient solve(s), %ld iterations, no fallback", N, mo, s1.solves - s0.solves,
             s1.iterations - s0.iterations);
    const double d = ht_rel_max(yd + l.da, ydd + l.da, 2 * nm - 1);
    ht_check(t, d <= 1e-13, "N = %d %s: accelerations = the direct solve's to %.2g", N, mo, d);
    int same_rest = memcmp(yd, ydd, l.da * sizeof *yd) == 0 && yd[l.c] == ydd[l.c];
    ht_check(t, same_rest, "N = %d %s: the velocities and c' are the direct ones exactly", N, mo);
    if (motion == HS_MOTION_FREE) {
        const double r = residual25(m, t1, y1, yd);
        ht_check(t, r <= 1e-14, "N = %d: eq (25) residual %.2g with the reference", N, r);
    } else {
        hs_model_rhs(m, t1, y1, yd);
        hs_model_holding_force(m, &hold);
        ht_close(t, hold, hold_direct, 1e-12, 0.0, "imposed speed: holding force with the reference");
        ht_check(t, yd[l.da + 1] + yd[l.db] == 0.0, "imposed speed: (a_1 + b_1)'' = 0 exactly with the reference");
    }

    /* far away (diag(1, 2, ..., N + 1), whose spread spectrum against M's needs about N
     * iterations): no convergence in the iterations allowed, so the direct solve, bit for bit */
    memset(Mfar, 0, nm * nm * sizeof *Mfar);
    for (size_t i = 0; i < nm; i++) Mfar[i * nm + i] = 1.0 + (double)i;
    ht_check(t, hs_model_set_mass_reference(m, Mfar) == HS_SUCCESS, "N = %d %s: far reference accepted", N, mo);
    const hs_mass_solve_stats s2 = hs_model_mass_solve_stats(m);
    hs_model_rhs(m, t1, y1, yd);
    const hs_mass_solve_stats s3 = hs_model_mass_solve_stats(m);
    ht_check(t, s3.fallbacks - s2.fallbacks == 1, "N = %d %s: the far reference falls back (%ld fallback, %ld it)", N,
             mo, s3.fallbacks - s2.fallbacks, s3.iterations - s2.iterations);
    ht_check(t, memcmp(yd, ydd, l.size * sizeof *yd) == 0, "N = %d %s: the fallback is the direct solve exactly", N,
             mo);

    /* cleared: the direct solve again */
    hs_model_set_mass_reference(m, NULL);
    const hs_mass_solve_stats s4 = hs_model_mass_solve_stats(m);
    hs_model_rhs(m, t1, y1, yd);
    const hs_mass_solve_stats s5 = hs_model_mass_solve_stats(m);
    ht_check(t, s5.solves == s4.solves && memcmp(yd, ydd, l.size * sizeof *yd) == 0,
             "N = %d %s: a cleared reference solves directly", N, mo);
    /* not positive definite: refused, and the reference cleared */
    hs_model_set_mass_reference(m, M0);
    for (size_t i = 0; i < nm; i++) M0[i * nm + i] = -1.0;
    ht_check(t, hs_model_set_mass_reference(m, M0) == HS_ESINGULAR, "N = %d %s: an indefinite reference is refused", N,
             mo);
    const hs_mass_solve_stats s6 = hs_model_mass_solve_stats(m);
    hs_model_rhs(m, t1, y1, yd);
    const hs_mass_solve_stats s7 = hs_model_mass_solve_stats(m);
    ht_check(t, s7.solves == s6.solves && memcmp(yd, ydd, l.size * sizeof *yd) == 0,
             "N = %d %s: ... and leaves the direct solve", N, mo);
    free(y0);
    free(y1);
    free(yfar);
    free(yd);
    free(ydd);
    free(M0);
    free(Mfar);
    hs_model_free(m);
}

int main(void)
{
    ht t = {0, 0};
    const int Ns[] = {30, 70, 150};
    for (int k = 0; k < 3; k++) {
        one_size(&t, Ns[k], HS_MOTION_FREE);
        one_size(&t, Ns[k], HS_MOTION_CONSTANT_VELOCITY);
    }

    /* below 30 modes the reference is accepted but the solve stays direct, bit for bit */
    {
        const hs_nondim nd15 = steel_nondim(29);
        hs_model *m15 = NULL;
        if (hs_model_alloc(&nd15, NULL, &m15, NULL, 0)) return 2;
        const size_t n15 = hs_model_layout(m15).size, nm15 = 30;
        double *y15 = calloc(n15, sizeof *y15), *d1 = calloc(n15, sizeof *d1), *d2 = calloc(n15, sizeof *d2);
        double *M15 = calloc(nm15 * nm15, sizeof *M15);
        if (!y15 || !d1 || !d2 || !M15) return 2;
        ht_rng r15 = {5};
        random_state(m15, &r15, 2.0, y15);
        hs_model_rhs(m15, 0.1, y15, d1);
        hs_model_mass(m15, M15);
        y15[hs_model_layout(m15).c] *= 1.01;
        hs_model_rhs(m15, 0.1, y15, d1);
        ht_check(&t, hs_model_set_mass_reference(m15, M15) == HS_SUCCESS, "N = 29: reference accepted");
        hs_model_rhs(m15, 0.1, y15, d2);
        ht_check(&t, hs_model_mass_solve_stats(m15).solves == 0 && memcmp(d1, d2, n15 * sizeof *d1) == 0,
                 "N = 29: ... but the direct solve kept, bit for bit");
        free(y15);
        free(d1);
        free(d2);
        free(M15);
        hs_model_free(m15);
    }

    /* the rigid circle has no mass to solve */
    const hs_nondim nd = steel_nondim(15);
    hs_model_options orig = hs_model_options_default();
    orig.structure = HS_STRUCTURE_RIGID;
    hs_model *mr = NULL;
    if (hs_model_alloc(&nd, &orig, &mr, NULL, 0)) return 2;
    double one = 1.0;
    ht_check(&t, hs_model_set_mass_reference(mr, &one) == HS_EINVAL, "rigid circle: a reference is refused");
    hs_model_free(mr);

    /* whole runs: the steel case with 30 modes (to its bottom contact) with the solve against the basis's mass (the default)
     * and with the direct one; the model leaves the run without a reference */
    const hs_nondim nd30 = steel_nondim(30);
    hs_model *m = NULL;
    if (hs_model_alloc(&nd30, NULL, &m, NULL, 0)) return 2;
    const size_t n = hs_model_layout(m).size;
    double *ya = calloc(n, sizeof *ya), *yb = calloc(n, sizeof *yb), *yd = calloc(n, sizeof *yd);
    if (!ya || !yb || !yd) return 2;
    hs_run_options o = hs_run_options_default();
    o.t_end = 3.0;
    o.contact_gap = 0.5; /* a short run: the gap halved */
    hs_run_result ra, rb;
    o.mass_direct = 0;
    hs_run(m, &o, 0.0, NULL, NULL, ya, &ra);
    const hs_mass_solve_stats sa = hs_model_mass_solve_stats(m);
    hs_model_rhs(m, ra.end.t, ya, yd);
    const hs_mass_solve_stats sb = hs_model_mass_solve_stats(m);
    ht_check(&t, sb.solves == sa.solves, "the run leaves the model without its reference");
    o.mass_direct = 1;
    hs_run(m, &o, 0.0, NULL, NULL, yb, &rb);
    ht_check(&t, ra.end.kind == rb.end.kind && ra.end.kind != HS_EVENT_FAILURE, "the same end event (%s, %s)",
             hs_event_name(ra.end.kind), hs_event_name(rb.end.kind));
    /* round-off moves the step sequence, and the end time within the error control's reach
     * (10 rtol) */
    ht_close(&t, ra.end.t, rb.end.t, 10.0 * HS_EXPO_RTOL, 0.0, "the end time with both solves");
    ht_check(&t, ra.stats.mass_iterations > 0 && rb.stats.mass_iterations == 0 && rb.stats.mass_fallbacks == 0,
             "conjugate gradients in the default run only (%ld iterations over %ld rhs, %ld fallbacks)",
             ra.stats.mass_iterations, ra.stats.rhs_evals, ra.stats.mass_fallbacks);
    const hs_layout l = hs_model_layout(m);
    const double dq = ht_rel_max(ya + l.a, yb + l.a, 4 * (size_t)nd30.modes + 2);
    ht_check(&t, dq <= 1e-7, "the end state with both solves within the tolerance's reach (%.2g)", dq);
    free(ya);
    free(yb);
    free(yd);
    hs_model_free(m);
    return ht_finish(&t, "mass_solve");
}
