#include "hydroshell/model.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hydroshell/error.h"
#include "hydroshell/jetroot.h"
#include "hydroshell/quadrature.h"
#include "hydroshell/shell.h"
#include "lapack.h"
#include "linalg.h"
#include "trig.h"
#include "wagner.h"

/* The conjugate-gradient mass solve (mass_cg): its stopping level and its iteration cap. */
#define HS_MASS_CG_TOL 1e-15
#define HS_MASS_CG_MAXIT 8
/* Below this many modes the direct factorisation is as cheap as the iterations (bench_modes:
 * whole runs 1.03x and 1.00x the direct solve's time at N = 15 and 25, 0.98x at 35, 0.93x at 50),
 * so a reference is accepted there but not used. */
#define HS_MASS_CG_MIN_MODES 30

/* The automatic quadrature (quadrature_nodes = 0): a ladder of Gauss-Legendre rules on [0, c],
 * one picked per point (evaluate_flow). Every entry is a multiple of 8, so the tables of the point
 * need no padding. The tables are allocated for the largest (HS_QUADRATURE_MAX) at hs_model_alloc;
 * each rule is computed at its first use (the same nodes whenever that is: results do not depend
 * on it), since the largest take tens of milliseconds and most runs never need them. */
static const int hsi_ladder[] = {16, 24, 32, 48, 64, 96, 128, 192, 256, 384, 512, 768, 1024, 1536, 2048, 3072, 4096};
#define HSI_LADDER_LEN ((int)(sizeof hsi_ladder / sizeof hsi_ladder[0]))
/* The rule's two demands (docs/model.md, "Quadrature"): the oscillation, Q >= N c/R (half the
 * largest argument 2N c/R of the moments, where K and G reach 1e-13), and the gap's dip, Q >=
 * N c/(2R) + HSI_GAP_DIGITS / ln(rho): the Gauss-Legendre error of an integrand with a pole at
 * distance d from the dip's minimum x* falls like rho^-2Q, rho the Bernstein ellipse through
 * x* + i d, and the oscillation spends N c/(2R) of the nodes (gap_demand). HSI_GAP_DIGITS from
 * bench_quad's error table: K and G to 2e-13 or better at every state of the capture and steel
 * runs (1e-11 with the larger of the two demands alone). */
#define HSI_GAP_DIGITS 16.0
/* Q = N c/R gives 1e-13 but 4e-13 where the high modes carry more (test quadrature_rule's random
 * state at N = 50, Q = 32 = 1.07 N c/R); 10 % more reaches round-off. */
#define HSI_OSC_MARGIN 1.1
#define HSI_RULE_PASSES 3
/* The first estimate of the dip reads H at this many nodes (gap_scan): enough to place the dip
 * where H is smooth; the check on the nodes of the rule taken corrects it where not. */
#define HSI_SCAN_NODES 24

/* What the current point holds. */
enum { POINT_NONE = 0, POINT_FLOW = 1, POINT_PROJECTED = 2, POINT_ACCELERATION = 3 };

struct hs_model {
    hs_nondim nd;
    hs_model_options opt;
    hs_layout lay;
    int N, Q;                   /* Q: the nodes of the current point's rule */
    size_t nq;                  /* Q rounded up to a multiple of 8: the row stride of the current point's tables */
    size_t nqmax;               /* nq of the largest rule: the tables' size (rows packed at the current stride,
                     as a fixed stride of 4096 doubles would map every row to the same cache sets) */
    int adaptive, nrules, rule; /* the automatic ladder; the current point's entry */
    unsigned char built[HSI_LADDER_LEN]; /* the ladder's rules computed so far */
    double *rz_tab[HSI_LADDER_LEN];      /* the ladder's rules on [-1, 1] (or the fixed rule) */
    double *rw_tab[HSI_LADDER_LEN];
    double gap_x, gap_d; /* the last choice's dip: minimum and pole distance */
    size_t nm;           /* N + 1 */

    double *block;              /* the single allocation everything below lives in */
    double *z, *w;              /* the current Gauss-Legendre rule on [-1, 1] (in rz_tab, rw_tab) */
    double *xi, *om;            /* nodes and weights on [0, c] */
    double *ctab, *stab;        /* cos(k xi/R), sin(k xi/R) for k = 0..N, row k at k*nq */
    double *rprev, *rcur;       /* rolling rows of the cosine recurrence for k = N+1..2N */
    double *H, *invH, *ft, *U;  /* gap, 1/H, f_t, U(xi; a') at the nodes */
    double *wA, *wB, *wx, *wxx; /* node weights of the K and S moments (wxx = wx xi) */
    double *moment;             /* C_k = int_0^c cos(k xi/R)/H, k = 0..2N */
    double *kaa, *kab, *kbb;    /* stiffness blocks, eqs (23)-(24) */
    double *K;                  /* eq (20) */
    double *G;                  /* diag(1/2, 1, ...) S: symmetric, positive semi-definite */
    double *L;                  /* Cholesky factor of diag(1/2, 1, ...) + gamma G */
    double *acc;                /* a'' */
    double *a, *da;             /* a and a' of the current point */
    double *bcur;               /* b of the current point, b_n at n (b_0 = 0) */
    double *rinv;               /* 1/n, n = 1..N (rinv[0] = 0) */
    double *zunit;              /* a'' answering a unit downward body force alone (imposed speed) */

    /* the solve against a reference mass (hs_model_set_mass_reference) */
    double *M0inv;                            /* the reference's inverse */
    double M0norm;                            /* its infinity norm, the scale of mass_cg's test */
    double *cg_b, *cg_r, *cg_z, *cg_p, *cg_q; /* the conjugate-gradient vectors */
    int has_ref;                              /* M0inv is set */
    hs_mass_solve_stats solve;

    /* Wagner's flow: the plate's tables, dG/dc, the potentials of one point */
    hsi_wagner *wagner;
    double *dG, *wphi, *wdphi;

    /* the rigid structures: height z of the lowest point above first contact, its speed and
     * acceleration; the freely falling circle's mass per unit length (units of rho h'^2) */
    double rz, rzd, rzdd, mass;

    hs_flow flow;
    double body_force; /* F of the last hs_model_rhs: downward body force per unit shell mass */
    int point;
};

hs_model_options hs_model_options_default(void)
{
    return (hs_model_options){.structure = HS_STRUCTURE_ELASTIC, .motion = HS_MOTION_FREE, .quadrature_nodes = 0};
}

int hs_model_quadrature_auto(int modes)
{
    const int q = (modes + 7) / 8 * 8;
    return q > HS_QUADRATURE_DEFAULT ? (q < HS_QUADRATURE_MAX ? q : HS_QUADRATURE_MAX) : HS_QUADRATURE_DEFAULT;
}

int hs_model_options_check(const hs_model_options *o, const char **field, char *msg, size_t msglen)
{
    if ((unsigned)o->structure >= HS_STRUCTURE_COUNT)
        return hs_check_fail("structure", field, msg, msglen, "unknown structure %d", (int)o->structure);
    if ((unsigned)o->motion >= HS_MOTION_COUNT)
        return hs_check_fail("motion", field, msg, msglen, "unknown motion %d", (int)o->motion);
    if ((unsigned)o->flow >= HS_FLOW_COUNT)
        return hs_check_fail("flow", field, msg, msglen, "unknown flow %d", (int)o->flow);
    if (o->quadrature_nodes != 0 &&
        (o->quadrature_nodes < HS_QUADRATURE_MIN || o->quadrature_nodes > HS_QUADRATURE_MAX))
        return hs_check_fail("quadrature_nodes", field, msg, msglen,
                             "quadrature_nodes = %d is out of range: it must lie in [%d, %d] (or 0: automatic)",
                             o->quadrature_nodes, HS_QUADRATURE_MIN, HS_QUADRATURE_MAX);
    return HS_SUCCESS;
}

static size_t round8(size_t n) { return (n + 7u) & ~(size_t)7u; }

/* sum_q a[q] b[q] over n, a multiple of 8 (the padded row length nq; every table is zero in its
 * padding). Eight partial sums: the compiler keeps them in vector registers, where a single
 * running sum would serialise every addition (floating-point addition is not reassociated). */
static inline double dot8(const double *restrict a, const double *restrict b, size_t n)
{
    double s[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    for (size_t q = 0; q < n; q += 8)
        for (size_t j = 0; j < 8; j++) s[j] += a[q + j] * b[q + j];
    return ((s[0] + s[4]) + (s[1] + s[5])) + ((s[2] + s[6]) + (s[3] + s[7]));
}

static int check_nondim(const hs_nondim *nd, const hs_model_options *o, char *msg, size_t msglen)
{
    if (nd->modes < 1 || nd->modes > HS_MODES_MAX)
        return hs_error(msg, msglen, HS_EINVAL, "modes = %d is out of range: it must lie in [1, %d]", nd->modes,
                        HS_MODES_MAX);
    if (!(nd->R > 0.0) || !(nd->alpha > 0.0) || !(nd->beta > 0.0) || !(nd->gamma > 0.0))
        return hs_error(msg, msglen, HS_EINVAL, "nondimensional parameters R, alpha, beta, gamma must be positive");
    /* the thin-layer model (R = radius / depth large): a layer as deep as the shell is wide
     * leaves nothing of it, and the start state falls outside the geometry; Wagner's deep
     * water has no depth, h' is only its unit of length */
    if (o->flow == HS_FLOW_THIN_LAYER && !(nd->R > 1.0))
        return hs_error(msg, msglen, HS_EINVAL,
                        "R = radius / depth = %g: the thin-layer model needs a layer thinner than the radius (R > 1); "
                        "flow = \"wagner\" takes any depth",
                        nd->R);
    return HS_SUCCESS;
}

int hs_flow_depth_check(const hs_params *p, const hs_model_options *o, const char **field, char *msg, size_t msglen)
{
    if (o->flow != HS_FLOW_THIN_LAYER || p->depth < p->radius) return HS_SUCCESS;
    return hs_check_fail("depth", field, msg, msglen,
                         "depth (%g m) must be smaller than the radius (%g m): the thin-layer model is one of a layer "
                         "thin against the shell (flow = \"wagner\" takes any depth: there it is only the unit of "
                         "length)",
                         p->depth, p->radius);
}

/* Offsets of the state blocks (model.h). */
static hs_layout layout_for(hs_structure structure, size_t N)
{
    if (structure == HS_STRUCTURE_RIGID) return (hs_layout){.c = 0, .size = 1};
    if (structure == HS_STRUCTURE_RIGID_FREE) return (hs_layout){.a = 0, .da = 1, .c = 2, .size = 3};
    const size_t nm = N + 1;
    return (hs_layout){
        .a = 0, .b = nm, .da = nm + N, .db = 2 * nm + N, .c = 2 * nm + 2 * N, .size = 2 * nm + 2 * N + 1};
}

/* Every array of the model in one block, each padded to 8 doubles (64 bytes) so rows stay
 * aligned alike; returns the number of doubles (with base NULL it only counts). */
static size_t carve(hs_model *m, double *base)
{
    const size_t N = (size_t)m->N, nq = m->nqmax, nm = m->nm, r8nm = round8(nm);
    size_t off = 0;
#define CARVE(ptr, n) (ptr = base ? base + off : NULL, off += (n))
    for (int r = 0; r < m->nrules; r++) {
        const size_t qr = round8((size_t)(m->adaptive ? hsi_ladder[r] : m->Q));
        CARVE(m->rz_tab[r], qr);
        CARVE(m->rw_tab[r], qr);
    }
    CARVE(m->xi, nq);
    CARVE(m->om, nq);
    CARVE(m->ctab, nm * nq);
    CARVE(m->stab, nm * nq);
    CARVE(m->rprev, nq);
    CARVE(m->rcur, nq);
    CARVE(m->H, nq);
    CARVE(m->invH, nq);
    CARVE(m->ft, nq);
    CARVE(m->U, nq);
    CARVE(m->wA, nq);
    CARVE(m->wB, nq);
    CARVE(m->wx, nq);
    CARVE(m->wxx, nq);
    CARVE(m->moment, round8(2 * N + 1));
    CARVE(m->kaa, r8nm);
    CARVE(m->kab, r8nm);
    CARVE(m->kbb, r8nm);
    CARVE(m->K, r8nm);
    CARVE(m->G, nm * nm);
    CARVE(m->L, nm * nm + 8);
    CARVE(m->acc, r8nm);
    CARVE(m->a, r8nm);
    CARVE(m->da, r8nm);
    CARVE(m->bcur, r8nm);
    CARVE(m->rinv, r8nm);
    CARVE(m->zunit, r8nm);
    CARVE(m->M0inv, nm * nm);
    CARVE(m->cg_b, r8nm);
    CARVE(m->cg_r, r8nm);
    CARVE(m->cg_z, r8nm);
    CARVE(m->cg_p, r8nm);
    CARVE(m->cg_q, r8nm);
#undef CARVE
    return round8(off);
}

/* Makes ladder entry r (0 for the fixed rule) the current rule. */
static void set_rule(hs_model *m, int r)
{
    /* q is in [1, HS_QUADRATURE_MAX], so the rule cannot fail */
    if (!m->built[r]) m->built[r] = !hs_gauss_legendre(hsi_ladder[r], m->rz_tab[r], m->rw_tab[r]);
    m->rule = r;
    m->Q = m->adaptive ? hsi_ladder[r] : m->opt.quadrature_nodes;
    m->nq = round8((size_t)m->Q);
    m->z = m->rz_tab[r];
    m->w = m->rw_tab[r];
}

/* The tables that depend on the parameters only: the Gauss-Legendre rule, 1/n and the
 * stiffness blocks. */
static int fill_constants(hs_model *m, char *msg, size_t msglen)
{
    const int q0 = m->adaptive ? hsi_ladder[0] : m->Q;
    const int s = hs_gauss_legendre(q0, m->rz_tab[0], m->rw_tab[0]);
    if (s) return hs_error(msg, msglen, s, "cannot build the %d-point Gauss-Legendre rule", q0);
    m->built[0] = 1;
    set_rule(m, 0);
    for (size_t n = 1; n < m->nm; n++) m->rinv[n] = 1.0 / (double)n;
    for (size_t n = 0; n < m->nm; n++) {
        const hs_stiffness k = hs_shell_stiffness(&m->nd, (int)n);
        m->kaa[n] = k.k_aa;
        m->kab[n] = k.k_ab;
        m->kbb[n] = k.k_bb;
    }
    return HS_SUCCESS;
}

/* What Wagner's flow needs beyond the block: the plate's tables, dG/dc and two rows. */
static int alloc_wagner(hs_model *m, char *msg, size_t msglen)
{
    m->wagner = hsi_wagner_alloc(m->N, m->nd.R);
    m->dG = calloc(m->nm * m->nm, sizeof *m->dG);
    m->wphi = calloc(m->nm, sizeof *m->wphi);
    m->wdphi = calloc(m->nm, sizeof *m->wdphi);
    if (!m->wagner || !m->dG || !m->wphi || !m->wdphi)
        return hs_error(msg, msglen, HS_ENOMEM, "out of memory allocating Wagner's flow");
    return HS_SUCCESS;
}

int hs_model_alloc(const hs_nondim *nd, const hs_model_options *opt, hs_model **out, char *msg, size_t msglen)
{
    if (out == NULL || nd == NULL) return hs_error(msg, msglen, HS_EINVAL, "no parameters given");
    *out = NULL;
    hs_model_options o = opt ? *opt : hs_model_options_default();
    int s = hs_model_options_check(&o, NULL, msg, msglen);
    if (!s) s = check_nondim(nd, &o, msg, msglen);
    if (s) return s;

    hs_model *m = calloc(1, sizeof *m);
    if (m == NULL) return hs_error(msg, msglen, HS_ENOMEM, "out of memory allocating the model");
    m->nd = *nd;
    m->opt = o;
    m->N = nd->modes;
    m->adaptive = o.quadrature_nodes == 0;
    m->nrules = 1;
    if (m->adaptive) m->nrules = HSI_LADDER_LEN;
    m->Q = m->adaptive ? hsi_ladder[m->nrules - 1] : o.quadrature_nodes;
    m->nqmax = round8((size_t)m->Q);
    m->nm = (size_t)m->N + 1;
    m->lay = layout_for(o.structure, (size_t)m->N);
    const size_t total = carve(m, NULL);
    m->block = aligned_alloc(64, total * sizeof(double));
    if (m->block == NULL) {
        free(m);
        return hs_error(msg, msglen, HS_ENOMEM, "out of memory allocating the model (%zu doubles)", total);
    }
    memset(m->block, 0, total * sizeof(double));
    carve(m, m->block);
    s = fill_constants(m, msg, msglen);
    if (!s && o.flow == HS_FLOW_WAGNER) s = alloc_wagner(m, msg, msglen);
    if (s) {
        hs_model_free(m);
        return s;
    }
    m->mass = 2.0 * HS_PI * nd->R / nd->gamma; /* 2 pi R' rho0 h0 / (rho h'^2) */
    *out = m;
    return HS_SUCCESS;
}

void hs_model_free(hs_model *m)
{
    if (m == NULL) return;
    hsi_wagner_free(m->wagner);
    free(m->dG);
    free(m->wphi);
    free(m->wdphi);
    free(m->block);
    free(m);
}

hs_layout hs_model_layout(const hs_model *m) { return m->lay; }
int hs_model_quadrature_nodes(const hs_model *m) { return m->Q; }
const hs_nondim *hs_model_nondim(const hs_model *m) { return &m->nd; }
const hs_model_options *hs_model_options_get(const hs_model *m) { return &m->opt; }

int hs_model_rigid_start(const hs_model *m, double t0, double *y)
{
    if (!(t0 > 0.0) || !isfinite(t0) || y == NULL) return HS_EINVAL;
    const hs_layout *l = &m->lay;
    memset(y, 0, l->size * sizeof *y);
    /* c = sqrt(6 R t) under the thin layer, Wagner's 2 sqrt(R t) in deep water (docs/wagner.md) */
    y[l->c] = m->opt.flow == HS_FLOW_WAGNER ? 2.0 * sqrt(m->nd.R * t0) : sqrt(6.0 * m->nd.R * t0);
    if (m->opt.structure == HS_STRUCTURE_RIGID_FREE) {
        y[l->a] = -t0;
        y[l->da] = -1.0;
    }
    if (m->opt.structure == HS_STRUCTURE_ELASTIC) {
        y[l->a + 1] = -t0;
        y[l->b] = -t0; /* b_1 */
        y[l->da + 1] = -1.0;
        y[l->db] = -1.0;
    }
    return HS_SUCCESS;
}

/* ---- Geometry and kinematics -------------------------------------------------------------- */

/* Circle part of eq (17): R - sqrt(R^2 - x^2), written as x^2 / (R + sqrt(R^2 - x^2)) to keep
 * its relative accuracy at small x, where the start happens. */
static double circle_sag(double R, double x) { return x * x / (R + sqrt((R - x) * (R + x))); }

/* H, f_t, U(x; a') and U(x; a'') at one point, for either structure: eqs (17)-(18) with
 * libm's trigonometric functions (used off the quadrature nodes, for output). */
typedef struct point_kin {
    double H, ft, U, Uacc;
} point_kin;

static point_kin kinematics_at(const hs_model *m, double x, int with_acc)
{
    const double R = m->nd.R;
    point_kin k;
    if (m->opt.structure != HS_STRUCTURE_ELASTIC) {
        k.H = 1.0 + circle_sag(R, x) + m->rz;
        k.ft = m->rzd;
        k.U = -m->rzd * x;
        k.Uacc = with_acc ? -m->rzdd * x : 0.0;
        return k;
    }
    const double th = x / R, c1 = cos(th), s1 = sin(th);
    double cn = 1.0, sn = 0.0;
    double H = 1.0 + circle_sag(R, x) + 0.5 * m->a[0];
    double ft = 0.5 * m->da[0];
    double U = -0.5 * m->da[0] * x;
    double Uacc = with_acc ? -0.5 * m->acc[0] * x : 0.0;
    for (int n = 1; n <= m->N; n++) {
        const double cnew = cn * c1 - sn * s1;
        sn = sn * c1 + cn * s1;
        cn = cnew;
        H += m->a[n] * cn;
        ft += m->da[n] * cn;
        U -= R * m->da[n] / n * sn;
        if (with_acc) Uacc -= R * m->acc[n] / n * sn;
    }
    k.H = H;
    k.ft = ft;
    k.U = U;
    k.Uacc = Uacc;
    return k;
}

/* Nodes and weights of the Q-point rule on [0, c]; then the tables cos(k xi/R), sin(k xi/R),
 * k = 0..N, by the rotation recurrence (errors grow like k * eps, no drift in amplitude). */
static void build_nodes(hs_model *m, double c)
{
    const size_t Q = (size_t)m->Q, nq = m->nq;
    const double half = 0.5 * c, invR = 1.0 / m->nd.R;
    double *c1 = m->ctab + nq, *s1 = m->stab + nq;
    double *th = m->rprev; /* scratch until build_added_mass */
    for (size_t q = 0; q < Q; q++) {
        m->xi[q] = half * (1.0 + m->z[q]);
        m->om[q] = half * m->w[q];
        m->ctab[q] = 1.0;
        m->stab[q] = 0.0;
        th[q] = m->xi[q] * invR;
    }
    hsi_sincos_unit(Q, th, c1, s1);
    for (size_t k = 2; k <= (size_t)m->N; k++) {
        const double *cp = m->ctab + (k - 1) * nq, *sp = m->stab + (k - 1) * nq;
        double *ck = m->ctab + k * nq, *sk = m->stab + k * nq;
        for (size_t q = 0; q < Q; q++) {
            ck[q] = cp[q] * c1[q] - sp[q] * s1[q];
            sk[q] = sp[q] * c1[q] + cp[q] * s1[q];
        }
    }
}

/* Eqs (17)-(18) at the nodes: H = 1 + f, f_t and U(xi; a') for the elastic ring. */
static void elastic_node_kinematics(hs_model *m)
{
    const size_t Q = (size_t)m->Q, nq = m->nq;
    const double R = m->nd.R;
    double *H = m->H, *ft = m->ft, *U = m->U;
    for (size_t q = 0; q < Q; q++) {
        H[q] = 1.0 + circle_sag(R, m->xi[q]) + 0.5 * m->a[0];
        ft[q] = 0.5 * m->da[0];
        U[q] = -0.5 * m->da[0] * m->xi[q];
    }
    for (int n = 1; n <= m->N; n++) {
        const double an = m->a[n], dan = m->da[n], un = -R * m->da[n] / n;
        const double *cn = m->ctab + (size_t)n * nq, *sn = m->stab + (size_t)n * nq;
        for (size_t q = 0; q < Q; q++) {
            H[q] += an * cn[q];
            ft[q] += dan * cn[q];
            U[q] += un * sn[q];
        }
    }
}

static void rigid_node_kinematics(hs_model *m)
{
    const double R = m->nd.R;
    for (size_t q = 0; q < (size_t)m->Q; q++) {
        m->H[q] = 1.0 + circle_sag(R, m->xi[q]) + m->rz;
        m->ft[q] = m->rzd;
        m->U[q] = -m->rzd * m->xi[q];
    }
}

/* Loads the state: the modal coefficients of the ring, or the rigid circle's height z and
 * speed (the latter also as mode 0, a_0 = 2z, for Wagner's plate, which takes modal velocities). */
static void load_state(hs_model *m, double t, const double *y)
{
    const size_t nm = m->nm;
    switch (m->opt.structure) {
    case HS_STRUCTURE_ELASTIC:
        memcpy(m->a, y + m->lay.a, nm * sizeof *m->a);
        memcpy(m->da, y + m->lay.da, nm * sizeof *m->da);
        m->bcur[0] = 0.0;
        memcpy(m->bcur + 1, y + m->lay.b, (nm - 1) * sizeof *m->bcur);
        return;
    case HS_STRUCTURE_RIGID_FREE:
        m->rz = y[m->lay.a];
        m->rzd = y[m->lay.da];
        break;
    default: /* Korobkin's rigid circle at unit speed */
        m->rz = -t;
        m->rzd = -1.0;
        m->rzdd = 0.0;
        break;
    }
    m->a[0] = 2.0 * m->rz;
    m->da[0] = 2.0 * m->rzd;
}

/* The thin layer at x = c: the jet root, eqs (14)-(15). */
static int thin_layer_edge(hs_model *m)
{
    for (size_t q = 0; q < (size_t)m->Q; q++) {
        if (!(m->H[q] > 0.0)) return HS_EDOMAIN; /* also rejects NaN */
        m->invH[q] = 1.0 / m->H[q];
    }
    const point_kin kc = kinematics_at(m, m->flow.c, 0);
    hs_jetroot jr;
    if (hs_jetroot_solve(kc.H, kc.U, &jr)) return HS_EDOMAIN;
    m->flow.H_c = kc.H;
    m->flow.U_c = kc.U;
    m->flow.u_c = kc.U / kc.H;
    m->flow.c_dot = jr.c_dot;
    m->flow.p_c = jr.p_c;
    m->flow.h_j = jr.h_j;
    return HS_SUCCESS;
}

/* Wagner's condition (docs/wagner.md, W9-W11): c' = -Gw_t / Gw_c; the weighted flux that has
 * c''s sign stands in for U_c, and the jet root's pressure c'^2/2 for p_c. */
static int wagner_edge(hs_model *m)
{
    const double c = m->flow.c;
    hsi_wagner_set_contact(m->wagner, c);
    double Gt, Gc;
    hsi_wagner_condition(m->wagner, m->a, m->da, &Gt, &Gc);
    if (!(Gc > 0.0) || !isfinite(Gt)) return HS_EDOMAIN; /* the body no longer wets outward */
    const double cdot = -Gt / Gc;
    m->flow.H_c = kinematics_at(m, c, 0).H;
    m->flow.U_c = -2.0 * c / HS_PI * Gt;
    m->flow.u_c = (double)NAN;
    m->flow.c_dot = cdot;
    m->flow.p_c = 0.5 * cdot * cdot;
    m->flow.h_j = (double)NAN;
    return HS_SUCCESS;
}

/* The smallest ladder entry with at least `need` nodes (the largest if none). */
static int rule_for(const hs_model *m, double need)
{
    int r = 0;
    while (r + 1 < m->nrules && (double)hsi_ladder[r] < need) r++;
    return r;
}

static void node_kinematics(hs_model *m, double c)
{
    build_nodes(m, c);
    if (m->opt.structure == HS_STRUCTURE_ELASTIC)
        elastic_node_kinematics(m);
    else
        rigid_node_kinematics(m);
}

/* H alone at the nodes of the current rule, into xi and H (the tables are built afterwards):
 * sum_n a_n cos(n xi/R) by Clenshaw's recurrence over all nodes at once, O(N Q) additions
 * without the trigonometric tables' rows. wA, wB and the first rows of the tables are scratch. */
static void gap_scan(hs_model *m, double c)
{
    const size_t Q = (size_t)m->Q, nq = m->nq;
    const double half = 0.5 * c, R = m->nd.R, invR = 1.0 / R;
    double *th = m->rprev, *c1 = m->ctab + nq, *s1 = m->stab + nq, *b1 = m->wA, *b2 = m->wB;
    for (size_t q = 0; q < Q; q++) {
        m->xi[q] = half * (1.0 + m->z[q]);
        th[q] = m->xi[q] * invR;
        b1[q] = b2[q] = 0.0;
    }
    if (m->opt.structure != HS_STRUCTURE_ELASTIC) {
        for (size_t q = 0; q < Q; q++) m->H[q] = 1.0 + circle_sag(R, m->xi[q]) + m->rz;
        return;
    }
    hsi_sincos_unit(Q, th, c1, s1);
    for (int n = m->N; n >= 1; n--) {
        const double an = m->a[n];
        for (size_t q = 0; q < Q; q++) {
            const double b0 = an + 2.0 * c1[q] * b1[q] - b2[q];
            b2[q] = b1[q];
            b1[q] = b0;
        }
    }
    for (size_t q = 0; q < Q; q++) m->H[q] = 1.0 + circle_sag(R, m->xi[q]) + 0.5 * m->a[0] + (b1[q] * c1[q] - b2[q]);
}

/* The nodes the gap's dip needs (HSI_GAP_DIGITS / ln rho), from H at the current nodes: its
 * minimum H* at x* from the parabola through the discrete minimum and its neighbours (H is even:
 * the mirror of the first node stands left of it), and the distance d of 1/H's nearest pole from
 * x*, as if H were H* (1 + (x - x*)^2/d^2) near the dip: d = min over the nodes of
 * |x - x*| sqrt(H* / (H - H*)), so that a dip flatter than a parabola (a flattened bottom) counts
 * by its narrowest reading. 0 where H <= 0 somewhere (the point is rejected anyway). */
static double gap_demand(hs_model *m, double c)
{
    const int Q = m->Q;
    const double *x = m->xi, *H = m->H;
    int qm = 0;
    for (int q = 1; q < Q; q++)
        if (H[q] < H[qm]) qm = q;
    if (!(H[qm] > 0.0)) return 0.0;
    const int q1 = qm == Q - 1 ? qm - 1 : qm;
    const double x0 = q1 > 0 ? x[q1 - 1] : -x[0], h0 = q1 > 0 ? H[q1 - 1] : H[0];
    const double x1 = x[q1], h1 = H[q1], x2 = x[q1 + 1], h2 = H[q1 + 1];
    const double f01 = (h1 - h0) / (x1 - x0), f12 = (h2 - h1) / (x2 - x1), f2 = (f12 - f01) / (x2 - x0);
    double xs = x[qm], hs = H[qm];
    if (f2 > 0.0) {
        const double xv = 0.5 * (x0 + x1) - 0.5 * f01 / f2;
        const double hv = h0 + f01 * (xv - x0) + f2 * (xv - x0) * (xv - x1);
        if (xv >= x0 && xv <= x2 && hv > 0.0 && hv <= hs) xs = xv < 0.0 ? 0.0 : xv, hs = hv;
    }
    double d2 = HUGE_VAL;
    for (int q = 0; q < Q; q++) {
        const double dh = H[q] - hs, dx = x[q] - xs;
        if (dh > 0.0) {
            const double v = dx * dx * hs / dh;
            d2 = v < d2 ? v : d2;
        }
    }
    if (!(d2 < HUGE_VAL)) return 0.0;
    m->gap_x = xs;
    m->gap_d = sqrt(d2);
    /* the Bernstein ellipse through the pole, on [0, c] mapped to [-1, 1] */
    const double u = 2.0 * xs / c - 1.0, v = 2.0 * m->gap_d / c;
    const double semi = 0.5 * (hypot(u - 1.0, v) + hypot(u + 1.0, v)); /* foci at -1, 1 */
    const double rho = semi + sqrt((semi - 1.0) * (semi + 1.0));
    if (!(rho > 1.0)) return HUGE_VAL;
    /* cos(2N xi/R) grows off the axis: on the ellipse of ln rho' = e << 1 it is at most
     * exp(N c e/R), so the error of the product falls like exp(-e (2Q - N c/R)) */
    const double osc = HSI_OSC_MARGIN * m->N * c / m->nd.R;
    return fmax(osc, 0.5 * osc + HSI_GAP_DIGITS / log(rho));
}

/* Loads the state, builds the nodes and evaluates the kinematics and the flow at the contact
 * point (the jet root, or Wagner's condition): everything the event functions need. */
static int evaluate_flow(hs_model *m, double t, const double *y)
{
    m->point = POINT_NONE;
    const double c = y[m->lay.c];
    if (!(c > 0.0) || !(c < m->nd.R) || !isfinite(t)) return HS_EDOMAIN;
    load_state(m, t, y);
    m->flow.t = t;
    m->flow.c = c;
    if (m->adaptive) {
        /* the dip's demand from H alone at HSI_SCAN_NODES nodes, then the tables once */
        set_rule(m, rule_for(m, HSI_SCAN_NODES));
        gap_scan(m, c);
        set_rule(m, rule_for(m, fmax(HSI_OSC_MARGIN * m->N * c / m->nd.R, gap_demand(m, c))));
    }
    node_kinematics(m, c);
    /* the demand again from the nodes of the rule taken, which see the dip better (it only
     * ever asks for more) */
    for (int pass = 0; m->adaptive && pass < HSI_RULE_PASSES; pass++) {
        const int r = rule_for(m, gap_demand(m, c));
        if (r <= m->rule) break;
        set_rule(m, r);
        node_kinematics(m, c);
    }
    const int s = m->opt.flow == HS_FLOW_WAGNER ? wagner_edge(m) : thin_layer_edge(m);
    if (s) return s;
    m->point = POINT_FLOW;
    return HS_SUCCESS;
}

/* K, eq (20) with the order of integration swapped (docs/model.md, "Modal projection"), at the point
 * evaluate_flow set:
 * K_m = (2/(pi R)) [ (p_c + u_c^2/2) Phi_m(c) - (1/2) int u^2 cos(m x/R)
     *                   - int U f_t Phi_m / H^2 ],   Phi_0 = xi, Phi_m = (R/m) sin(m xi/R). */
static void build_projection(hs_model *m)
{
    const double R = m->nd.R, c = m->flow.c;
    const size_t nm = m->nm, Q = (size_t)m->Q, nq = m->nq;
    double sumA = 0.0, sumBx = 0.0;
    for (size_t q = 0; q < Q; q++) {
        const double u = m->U[q] * m->invH[q];
        m->wA[q] = -0.5 * m->om[q] * u * u;
        m->wB[q] = -m->om[q] * m->U[q] * m->ft[q] * m->invH[q] * m->invH[q];
        sumA += m->wA[q];
        sumBx += m->wB[q] * m->xi[q];
    }
    const double scale = 2.0 / (HS_PI * R);
    const double edge = m->flow.p_c + 0.5 * m->flow.u_c * m->flow.u_c;
    m->K[0] = scale * (edge * c + sumA + sumBx);
    const double thc = c / R, c1 = cos(thc), s1 = sin(thc);
    double cn = 1.0, sn = 0.0;
    for (size_t n = 1; n < nm; n++) {
        const double cnew = cn * c1 - sn * s1;
        sn = sn * c1 + cn * s1;
        cn = cnew;
        const double sa = dot8(m->wA, m->ctab + n * nq, m->nq);
        const double sb = dot8(m->wB, m->stab + n * nq, m->nq);
        const double Rn = R * m->rinv[n];
        m->K[n] = scale * (edge * Rn * sn + sa + Rn * sb);
    }
    m->point = POINT_PROJECTED;
}

/* G = diag(1/2, 1, ...) S (eq 22 as corrected in docs/model.md), from the cosine moments C_k = int_0^c cos(k xi/R)/H,
 * k = 0..2N, via sin a sin b = (cos(a - b) - cos(a + b))/2, and the row with xi:
 *     G_mn = (R/(pi m n)) (C_|m-n| - C_{m+n})          m, n >= 1
 *     G_m0 = G_0m = (1/(pi m)) int_0^c xi sin(m xi/R)/H
 *     G_00 = (1/(2 pi R)) int_0^c xi^2/H. */
static void build_added_mass(hs_model *m)
{
    const size_t nm = m->nm, Q = (size_t)m->Q, nq = m->nq, N = (size_t)m->N;
    const double R = m->nd.R;
    for (size_t q = 0; q < Q; q++) {
        m->wx[q] = m->om[q] * m->invH[q];
        m->wxx[q] = m->wx[q] * m->xi[q];
    }
    const double g00 = dot8(m->wxx, m->xi, nq);
    for (size_t k = 0; k <= N; k++) m->moment[k] = dot8(m->wx, m->ctab + k * nq, nq);
    /* k = N+1..2N without storing rows: cos((k+1)t) = 2 cos t cos(kt) - cos((k-1)t). */
    if (N >= 1) {
        const double *c1 = m->ctab + nq;
        double *restrict rp = m->rprev, *restrict rc = m->rcur;
        memcpy(rp, m->ctab + (N - 1) * nq, nq * sizeof(double));
        memcpy(rc, m->ctab + N * nq, nq * sizeof(double));
        for (size_t k = N + 1; k <= 2 * N; k++) {
            for (size_t q = 0; q < nq; q++) {
                const double next = 2.0 * c1[q] * rc[q] - rp[q];
                rp[q] = rc[q];
                rc[q] = next;
            }
            m->moment[k] = dot8(m->wx, rc, nq);
        }
    }
    double *G = m->G;
    G[0] = g00 / (2.0 * HS_PI * R);
    const double *rinv = m->rinv;
    for (size_t n = 1; n < nm; n++) G[n] = G[n * nm] = dot8(m->wxx, m->stab + n * nq, nq) * rinv[n] * (1.0 / HS_PI);
    const double Rpi = R / HS_PI;
    for (size_t i = 1; i < nm; i++) {
        const double ri = Rpi * rinv[i];
        double *Gi = G + i * nm;
        for (size_t j = i; j < nm; j++) Gi[j] = ri * rinv[j] * (m->moment[j - i] - m->moment[i + j]);
        for (size_t j = i + 1; j < nm; j++) G[j * nm + i] = Gi[j];
    }
}

int hs_model_kinematics(hs_model *m, double t, const double *y) { return evaluate_flow(m, t, y); }

/* H'(x) and H''(x) of eq (17) for the elastic ring. */
static void gap_slope(const hs_model *m, double x, double *d1, double *d2)
{
    const double R = m->nd.R, r2 = (R - x) * (R + x), sq = sqrt(r2);
    double g1 = x / sq, g2 = R * R / (r2 * sq);
    const double th = x / R, c1 = cos(th), s1 = sin(th);
    double cn = 1.0, sn = 0.0;
    for (int n = 1; n <= m->N; n++) {
        const double cnew = cn * c1 - sn * s1;
        sn = sn * c1 + cn * s1;
        cn = cnew;
        const double k = n / R;
        g1 -= m->a[n] * k * sn;
        g2 -= m->a[n] * k * k * cn;
    }
    *d1 = g1;
    *d2 = g2;
}

void hs_model_gap_minimum(const hs_model *m, double *xmin, double *Hmin)
{
    const double c = m->flow.c;
    if (m->opt.structure != HS_STRUCTURE_ELASTIC) {
        *xmin = 0.0;
        *Hmin = 1.0 + m->rz;
        return;
    }
    /* x = 0 is always stationary (symmetry); H(0) is evaluated exactly. */
    const double H0 = kinematics_at(m, 0.0, 0).H;
    double best_x = 0.0, best_H = H0;
    if (m->flow.H_c < best_H) best_x = c, best_H = m->flow.H_c;
    const int Q = m->Q;
    for (int q = 0; q < Q; q++) {
        const double lo = q > 0 ? m->xi[q - 1] : 0.0, hi = q + 1 < Q ? m->xi[q + 1] : c;
        if (m->H[q] > (q > 0 ? m->H[q - 1] : H0) || (q + 1 < Q && m->H[q] > m->H[q + 1]))
            continue; /* not a discrete local minimum */
        double x = m->xi[q];
        for (int it = 0; it < 20; it++) {
            double d1, d2;
            gap_slope(m, x, &d1, &d2);
            if (!(d2 > 0.0)) break;
            double xn = x - d1 / d2;
            if (xn < lo) xn = 0.5 * (x + lo);
            if (xn > hi) xn = 0.5 * (x + hi);
            const int done = fabs(xn - x) <= 1e-14 * (1.0 + fabs(x));
            x = xn;
            if (done) break;
        }
        const double H = kinematics_at(m, x, 0).H;
        if (H < best_H) best_x = x, best_H = H;
    }
    *xmin = best_x;
    *Hmin = best_H;
}

/* Wagner's K and G at the point evaluate_flow set (docs/wagner.md, W7-W8): the modal pressure
 * p = -d/dt (S a') = K - S a'' with S = W G and K = -c' W (dG/dc) a'. */
static void wagner_hydro(hs_model *m)
{
    const size_t nm = m->nm;
    hsi_wagner_added_mass(m->wagner, m->G, m->dG);
    const double cdot = m->flow.c_dot;
    for (size_t i = 0; i < nm; i++) {
        double s = 0.0;
        for (size_t j = 0; j < nm; j++) s += m->dG[i * nm + j] * m->da[j];
        m->K[i] = -cdot * (i == 0 ? 2.0 : 1.0) * s;
    }
    m->point = POINT_PROJECTED;
}

/* K and the added mass G of the current point, for either flow. */
static void build_hydro(hs_model *m)
{
    if (m->opt.flow == HS_FLOW_WAGNER) {
        wagner_hydro(m);
        return;
    }
    build_projection(m);
    build_added_mass(m);
}

int hs_model_hydro(hs_model *m, double t, const double *y, double *K, double *S)
{
    int s = evaluate_flow(m, t, y);
    if (s) return s;
    build_hydro(m);
    const size_t nm = m->nm;
    if (K) memcpy(K, m->K, nm * sizeof *K);
    if (S)
        for (size_t i = 0; i < nm; i++)
            for (size_t j = 0; j < nm; j++) S[i * nm + j] = (i == 0 ? 2.0 : 1.0) * m->G[i * nm + j];
    return HS_SUCCESS;
}

/* Eqs (25)-(28). (I + gamma S) a'' = gamma K - D1 a + D2 b is solved in its symmetric form
 *     (W^-1 + gamma G) a'' = W^-1 (gamma K - D1 a + D2 b),   S = W G, W = diag(2, 1, ...),
 * whose matrix is positive definite, so a Cholesky factorisation suffices and fails exactly
 * when the model does.
 *
 * A uniform downward body force F per unit shell mass enters eqs (23)-(24) of mode 1 only, as
 * -F in both (docs/model.md, "Imposed speed"). The accelerations are linear in F:
 *     a'' = a''_free + F z,   (W^-1 + gamma G) z = -e_1,   b_1'' = s_1 - F,
 * with s_1 = (D2 a - D3 b)_1 the force-free b_1'' of eq (26). Free motion is F = 0.
 * The imposed speed picks the F for which the centre of mass, whose downward displacement is
 * -(a_1 + b_1)/2, does not accelerate: a_1'' + b_1'' = 0 gives F = (a''_free,1 + s_1)/(1 - z_1),
 * and 1 - z_1 >= 1 because z_1 = -[(W^-1 + gamma G)^-1]_11 < 0. b_1'' is then stored as
 * -a_1'' so that the centre of mass keeps its speed to round-off. */
/* The freely falling rigid circle: mass z'' = force = pi R p_0, with p_0 = K_0 - 4 G_00 z''
 * (the uniform descent is mode 0 with a_0 = 2z, and S_00 = 2 G_00). */
static int rigid_free_rhs(hs_model *m, double *ydot)
{
    const double piR = HS_PI * m->nd.R;
    m->rzdd = piR * m->K[0] / (m->mass + 4.0 * piR * m->G[0]);
    memset(m->acc, 0, m->nm * sizeof *m->acc);
    m->acc[0] = 2.0 * m->rzdd;
    ydot[m->lay.a] = m->rzd;
    ydot[m->lay.da] = m->rzdd;
    ydot[m->lay.c] = m->flow.c_dot;
    m->point = POINT_ACCELERATION;
    return HS_SUCCESS;
}

/* y = alpha A x + beta y for a symmetric n x n A (row-major or column-major alike): OpenBLAS's
 * kernel, several times the portable build's loop at these sizes */
static void symmetric_apply(size_t n, double alpha, const double *A, const double *x, double beta, double *y)
{
    const hsi_lapack_int in = (hsi_lapack_int)n, inc = 1;
    dgemv_("T", &in, &in, &alpha, A, &in, x, &inc, &beta, y, &inc, 1);
}

/* q = M p, M = W^-1 + gamma G of the current point */
static void mass_apply(const hs_model *m, const double *p, double *q)
{
    const size_t nm = m->nm;
    q[0] = 0.5 * p[0];
    memcpy(q + 1, p + 1, (nm - 1) * sizeof *q);
    symmetric_apply(nm, m->nd.gamma, m->G, p, 1.0, q);
}

static double max_abs(const double *v, size_t n)
{
    double a = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double x = fabs(v[i]);
        a = x > a ? x : a;
    }
    return a;
}

/* The conjugate-gradient solve of M x = b (b in x on entry) preconditioned by the reference's
 * inverse M0^-1: its residual falls like the drift |M0^-1 M - I| per iteration, or faster where
 * the drift's spectrum clusters. Converged when the true residual's largest component is at most
 * HS_MASS_CG_TOL (|M0|_inf |x|_inf + |b|_inf) (normwise backward error, the direct solve's level;
 * the reference's norm stands for M's, which differs by the drift, a few per cent at most);
 * the recurrence's residual only proposes that test. At most HS_MASS_CG_MAXIT iterations, then
 * (or where p^T M p <= 0: M is then not positive definite) HS_ESINGULAR and b back in x, for
 * the direct solve to decide. Deterministic: the same M, M0 and b give the same x. */
static int mass_cg(hs_model *m, double *x)
{
    const size_t nm = m->nm;
    double *b = m->cg_b, *r = m->cg_r, *z = m->cg_z, *p = m->cg_p, *q = m->cg_q;
    const double *Minv = m->M0inv;
    memcpy(b, x, nm * sizeof *b);
    const double bmax = max_abs(b, nm);
    symmetric_apply(nm, 1.0, Minv, b, 0.0, x);
    int iters = 0, status;
    for (;;) {
        mass_apply(m, x, q);
        for (size_t i = 0; i < nm; i++) r[i] = b[i] - q[i];
        const double tol = HS_MASS_CG_TOL * (m->M0norm * max_abs(x, nm) + bmax);
        if (max_abs(r, nm) <= tol) {
            status = HS_SUCCESS;
            break;
        }
        if (iters >= HS_MASS_CG_MAXIT) {
            status = HS_ESINGULAR;
            break;
        }
        /* (re)start from the true residual */
        symmetric_apply(nm, 1.0, Minv, r, 0.0, z);
        memcpy(p, z, nm * sizeof *p);
        double rz = hsi_dot(r, z, nm);
        status = HS_SUCCESS;
        while (iters < HS_MASS_CG_MAXIT) {
            iters++;
            mass_apply(m, p, q);
            const double pq = hsi_dot(p, q, nm);
            if (!(pq > 0.0) || !isfinite(pq)) {
                status = HS_ESINGULAR;
                break;
            }
            const double alpha = rz / pq;
            for (size_t i = 0; i < nm; i++) {
                x[i] += alpha * p[i];
                r[i] -= alpha * q[i];
            }
            if (max_abs(r, nm) <= tol) break; /* proposed; the true residual decides */
            symmetric_apply(nm, 1.0, Minv, r, 0.0, z);
            const double rz1 = hsi_dot(r, z, nm);
            const double beta = rz1 / rz;
            rz = rz1;
            for (size_t i = 0; i < nm; i++) p[i] = z[i] + beta * p[i];
        }
        if (status) break;
    }
    m->solve.solves++;
    m->solve.iterations += iters;
    if (status) {
        m->solve.fallbacks++;
        memcpy(x, b, nm * sizeof *b);
    }
    return status;
}

/* M x = b (b in x): by conjugate gradients when a reference is set, else (or when they do not
 * converge) by Cholesky, factorising at the first call of a right-hand side (*factored). */
static int mass_solve(hs_model *m, double *x, int *factored)
{
    if (m->has_ref && !*factored) {
        if (!mass_cg(m, x)) return HS_SUCCESS;
    }
    const size_t nm = m->nm;
    double *L = m->L;
    if (!*factored) {
        const double gamma = m->nd.gamma;
        for (size_t i = 0; i < nm; i++) {
            for (size_t j = 0; j <= i; j++) L[i * nm + j] = gamma * m->G[i * nm + j];
            L[i * nm + i] += i == 0 ? 0.5 : 1.0;
        }
        const int s = hs_cholesky(nm, L);
        if (s) return s;
        *factored = 1;
    }
    hs_cholesky_solve(nm, L, x);
    return HS_SUCCESS;
}

int hs_model_set_mass_reference(hs_model *m, const double *M0)
{
    m->has_ref = 0;
    if (M0 == NULL) return HS_SUCCESS;
    if (m->opt.structure != HS_STRUCTURE_ELASTIC) return HS_EINVAL;
    const size_t nm = m->nm;
    double *L = m->L;
    memcpy(L, M0, nm * nm * sizeof *L);
    m->M0norm = 0.0;
    for (size_t i = 0; i < nm; i++) {
        double row = 0.0;
        for (size_t j = 0; j < nm; j++) row += fabs(M0[i * nm + j]);
        m->M0norm = fmax(m->M0norm, row);
    }
    const int s = hs_cholesky(nm, L);
    if (s) return s;
    /* the inverse column by column: applied as a matrix-vector product, it vectorises where
     * the two triangular solves run one row after the other */
    double *col = m->cg_z;
    for (size_t j = 0; j < nm; j++) {
        memset(col, 0, nm * sizeof *col);
        col[j] = 1.0;
        hs_cholesky_solve(nm, L, col);
        for (size_t i = 0; i < nm; i++) m->M0inv[i * nm + j] = col[i];
    }
    /* exactly symmetric, so that the preconditioner is */
    for (size_t i = 0; i < nm; i++)
        for (size_t j = 0; j < i; j++) {
            const double v = 0.5 * (m->M0inv[i * nm + j] + m->M0inv[j * nm + i]);
            m->M0inv[i * nm + j] = m->M0inv[j * nm + i] = v;
        }
    m->has_ref = m->N >= HS_MASS_CG_MIN_MODES;
    return HS_SUCCESS;
}

hs_mass_solve_stats hs_model_mass_solve_stats(const hs_model *m) { return m->solve; }

int hs_model_rhs(hs_model *m, double t, const double *y, double *ydot)
{
    int s = evaluate_flow(m, t, y);
    if (s) return s;
    const hs_layout *l = &m->lay;
    m->body_force = 0.0;
    if (m->opt.structure == HS_STRUCTURE_RIGID) {
        /* no added mass: the rigid circle's speed is given */
        if (m->opt.flow == HS_FLOW_WAGNER)
            wagner_hydro(m);
        else
            build_projection(m);
        ydot[l->c] = m->flow.c_dot;
        return HS_SUCCESS;
    }
    build_hydro(m);
    if (m->opt.structure == HS_STRUCTURE_RIGID_FREE) return rigid_free_rhs(m, ydot);
    const size_t nm = m->nm;
    const double gamma = m->nd.gamma;
    double *x = m->acc;
    for (size_t i = 0; i < nm; i++) {
        const double wi = i == 0 ? 0.5 : 1.0;
        x[i] = wi * (gamma * m->K[i] - m->kaa[i] * m->a[i] - m->kab[i] * m->bcur[i]);
    }
    int factored = 0;
    s = mass_solve(m, x, &factored);
    if (s) {
        m->point = POINT_NONE;
        return s;
    }

    memcpy(ydot + l->a, y + l->da, nm * sizeof *ydot);
    memcpy(ydot + l->b, y + l->db, (nm - 1) * sizeof *ydot);
    for (size_t n = 1; n < nm; n++) ydot[l->db + n - 1] = -(m->kab[n] * m->a[n] + m->kbb[n] * m->bcur[n]);
    if (m->opt.motion == HS_MOTION_CONSTANT_VELOCITY) {
        double *z = m->zunit;
        memset(z, 0, nm * sizeof *z);
        z[1] = -1.0;
        if ((s = mass_solve(m, z, &factored))) {
            m->point = POINT_NONE;
            return s;
        }
        const double s1 = ydot[l->db];
        const double F = (x[1] + s1) / (1.0 - z[1]);
        for (size_t i = 0; i < nm; i++) x[i] += F * z[i];
        ydot[l->db] = -x[1];
        m->body_force = F;
    }
    memcpy(ydot + l->da, x, nm * sizeof *ydot);
    ydot[l->c] = m->flow.c_dot;
    m->point = POINT_ACCELERATION;
    return HS_SUCCESS;
}

const hs_flow *hs_model_flow(const hs_model *m) { return &m->flow; }

double hs_model_shape(const hs_model *m, double x) { return kinematics_at(m, fabs(x), 0).H - 1.0; }

/* u is odd in x: U(-x) = -U(x), H(-x) = H(x). Under Wagner's flow the horizontal velocity
 * phi_x on the plate, sum_j a_j' d(phi_j)/dx, singular at the contact point (NaN there). */
double hs_model_velocity(const hs_model *m, double x)
{
    const double ax = fabs(x);
    double u;
    if (m->opt.flow == HS_FLOW_WAGNER) {
        if (!(ax < m->flow.c)) return (double)NAN;
        hsi_wagner_slope(m->wagner, ax, m->wphi);
        u = 0.0;
        for (size_t j = 0; j < m->nm; j++) u += m->da[j] * m->wphi[j];
    } else {
        const point_kin k = kinematics_at(m, ax, 0);
        u = k.U / k.H;
    }
    return x < 0.0 ? -u : u;
}

/* W^-1 + gamma G, the matrix of eq (25) in its symmetric form (see hs_model_rhs), from the
 * added mass of the current point; the motion's constraint is not in it. */
int hs_model_mass(const hs_model *m, double *M)
{
    if (m->opt.structure != HS_STRUCTURE_ELASTIC || (m->point != POINT_ACCELERATION && m->point != POINT_PROJECTED))
        return HS_EINVAL;
    const size_t nm = m->nm;
    const double gamma = m->nd.gamma;
    for (size_t i = 0; i < nm; i++)
        for (size_t j = 0; j < nm; j++) M[i * nm + j] = gamma * m->G[i * nm + j] + (i == j ? (i ? 1.0 : 0.5) : 0.0);
    return HS_SUCCESS;
}

const double *hs_model_acceleration(const hs_model *m)
{
    if (m->opt.structure != HS_STRUCTURE_ELASTIC || m->point != POINT_ACCELERATION) return NULL;
    return m->acc;
}

static int has_acceleration(const hs_model *m)
{
    return m->opt.structure == HS_STRUCTURE_RIGID ? m->point >= POINT_PROJECTED : m->point == POINT_ACCELERATION;
}

/* Wagner's pressure at 0 <= x < c (docs/wagner.md, W13): p = -phi_t at fixed x,
 * -sum_j a_j'' phi_j - c' sum_j a_j' d(phi_j)/dc, with the modal velocities and accelerations
 * (the rigid circles' as mode 0). */
static double wagner_pressure(const hs_model *m, double x)
{
    hsi_wagner_potential(m->wagner, x, m->wphi, m->wdphi);
    double acc = 0.0, vel = 0.0;
    for (size_t j = 0; j < m->nm; j++) {
        acc += m->acc[j] * m->wphi[j];
        vel += m->da[j] * m->wdphi[j];
    }
    return -acc - m->flow.c_dot * vel;
}

/* int_0^c u_t, eq (10) at the centre: the rule on [0, c] is the model's own, so H, U, f_t and
 * the sine tables of the current point serve, where the general path below pays a libm
 * sincos and an N-term sum per node (the centre pressure is taken at every sample). */
static double centre_integral(const hs_model *m)
{
    const size_t Q = (size_t)m->Q, nq = m->nq;
    const double R = m->nd.R;
    const double a0 = m->opt.structure == HS_STRUCTURE_ELASTIC ? 0.5 * m->acc[0] : m->rzdd;
    /* int U(a'')/H = -a0 int xi/H - R sum_n (a_n''/n) int sin(n xi/R)/H */
    double integral = 0.0;
    for (size_t q = 0; q < Q; q++) {
        const double ih = m->invH[q];
        integral -= m->om[q] * (a0 * m->xi[q] * ih + m->U[q] * m->ft[q] * ih * ih);
    }
    if (m->opt.structure == HS_STRUCTURE_ELASTIC)
        for (size_t n = 1; n < m->nm; n++) {
            const double *sn = m->stab + n * nq;
            double s[4] = {0.0, 0.0, 0.0, 0.0};
            size_t q = 0;
            for (; q + 4 <= Q; q += 4)
                for (size_t j = 0; j < 4; j++) s[j] += m->om[q + j] * m->invH[q + j] * sn[q + j];
            for (; q < Q; q++) s[0] += m->om[q] * m->invH[q] * sn[q];
            integral -= R * m->acc[n] * m->rinv[n] * ((s[0] + s[2]) + (s[1] + s[3]));
        }
    return integral;
}

/* Eq (10): p(x) = p_c + (u_c^2 - u(x)^2)/2 + int_x^c u_t, with
 * u_t = U(xi; a'')/H - U(xi; a') f_t / H^2, the inner integral by the model's Gauss rule on
 * [x, c]. */
int hs_model_pressure(const hs_model *m, double x, double *p)
{
    if (!has_acceleration(m)) return HS_EINVAL;
    const double c = m->flow.c, ax = fabs(x);
    if (ax > c) {
        *p = 0.0;
        return HS_SUCCESS;
    }
    if (m->opt.flow == HS_FLOW_WAGNER) {
        /* the outer solution's singularity at the contact point is the jet root's c'^2/2 */
        *p = ax < c ? wagner_pressure(m, ax) : m->flow.p_c;
        return HS_SUCCESS;
    }
    if (ax == 0.0) { /* u(0) = 0 by symmetry */
        *p = m->flow.p_c + 0.5 * m->flow.u_c * m->flow.u_c + centre_integral(m);
        return HS_SUCCESS;
    }
    const point_kin kx = kinematics_at(m, ax, 0);
    const double ux = kx.U / kx.H;
    const double half = 0.5 * (c - ax);
    double integral = 0.0;
    for (int q = 0; q < m->Q; q++) {
        const double xi = ax + half * (1.0 + m->z[q]);
        const point_kin k = kinematics_at(m, xi, 1);
        integral += half * m->w[q] * (k.Uacc / k.H - k.U * k.ft / (k.H * k.H));
    }
    *p = m->flow.p_c + 0.5 * (m->flow.u_c * m->flow.u_c - ux * ux) + integral;
    return HS_SUCCESS;
}

/* Eq (19): p_m = K_m - sum_n S_mn a_n'', with S = W G. */
int hs_model_modal_pressure(const hs_model *m, double *p)
{
    if (!has_acceleration(m)) return HS_EINVAL;
    const size_t nm = m->nm;
    const int rigid = m->opt.structure == HS_STRUCTURE_RIGID; /* no acceleration */
    for (size_t i = 0; i < nm; i++) {
        double s = 0.0;
        if (!rigid)
            for (size_t j = 0; j < nm; j++) s += m->G[i * nm + j] * m->acc[j];
        p[i] = m->K[i] - (i == 0 ? 2.0 : 1.0) * s;
    }
    return HS_SUCCESS;
}

int hs_model_force(const hs_model *m, double *force)
{
    if (!has_acceleration(m)) return HS_EINVAL;
    double s = 0.0;
    if (m->opt.structure != HS_STRUCTURE_RIGID)
        for (size_t j = 0; j < m->nm; j++) s += m->G[j] * m->acc[j];
    *force = HS_PI * m->nd.R * (m->K[0] - 2.0 * s);
    return HS_SUCCESS;
}

/* The body force in units of rho V^2 h' per unit length: the shell's mass per unit length
 * 2 pi R' rho0 h0 times F V^2/h', i.e. 2 pi R F / gamma. */
int hs_model_holding_force(const hs_model *m, double *force)
{
    if (!has_acceleration(m)) return HS_EINVAL;
    *force = m->opt.structure == HS_STRUCTURE_ELASTIC ? 2.0 * HS_PI * m->nd.R * m->body_force / m->nd.gamma : 0.0;
    return HS_SUCCESS;
}
