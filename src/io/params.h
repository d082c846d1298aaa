/* io/params: the neural parameters of the walking model (paper A.6-A.9) and their text file.
 *
 * File format (docs/parameters.md): one `name value` per line; `#` starts a comment (whole
 * line or after the value); blank lines are allowed.  Names:
 *   the 125 search parameters   tau_1..tau_22, tau2_1..tau2_22, lambda_1..lambda_22, beta, u0,
 *                               alpha_1..alpha_57 (NMS_SEARCH_FAMILIES below)
 *   delta_N_M VALUE             connection weight from oscillator M to oscillator N (1..32,
 *                               N != M); a constant, not searched; unlisted pairs keep defaults
 *   omega VALUE                 weight of the tension-rate term in C = 1/(S + omega D)
 *   state_file PATH             initial state from another file of init_* lines (PATH relative
 *                               to the directory of the file that names it); or, instead,
 *   init_q_N, init_qd_N VALUE   N = 1..25 (rad for 1..22; m, m/s for 23..25 = qx, qy, qz:
 *                               absolute pelvis position); init_u_N, init_z_N VALUE, N = 1..32
 *   bounds NAME LO HI           search bounds of a search parameter
 *   fixed NAME                  takes a search parameter out of the search
 * In `bounds` and `fixed`, a NAME ending in `*` matches every search parameter whose name
 * starts with the text before the `*` (`alpha_*`, `tau_*`, `tau*` = tau and tau2, `*` = all).
 * A parameter may receive bounds from at most one pattern line and at most one exact-name line;
 * the exact name wins.  A searched parameter's value must lie inside its bounds (default or
 * given), and any explicitly bounded parameter's value must lie inside those bounds.
 *
 * No globals: every function works on the caller's structs.  Errors go to nms_error with the
 * file, the line and the field, code NMS_ERR_INPUT (NMS_ERR_INTERNAL for failed writes).
 */
#ifndef NMS_IO_PARAMS_H
#define NMS_IO_PARAMS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "nmsgait.h"

/* NMS_NOSC (32 oscillators) and NMS_NOSC_DISTINCT (22 distinct under left/right symmetry,
 * A.9) come from cpg.h, with the oscillator map nms_osc_distinct(n): the one place the map
 * is written down (docs/parameters.md prints it).  tau, tau2 and lambda below hold distinct
 * oscillator k at [k - 1]; odd k and odd n are the flexor-side neuron of a pair. */
#include "cpg.h"

#ifndef NMS_NALPHA
#define NMS_NALPHA 57 /* feedback coefficients (A8); also in feedback.h */
#endif
#define NMS_NSEARCH 125 /* search parameters (A.9) */

/* The search parameters, declared once.  Everything else (the struct fields, the reader, the
 * writer, the search vector, the names and the Markdown table of docs/parameters.md) is
 * derived from this table.  The order of the rows is the order of the search vector.
 *   X(field, decl, count, base, positive, unit, lo, hi, desc, source)
 *   field     struct member of nms_neural and the name prefix in files ("tau" -> tau_1..)
 *   decl      array declarator of the member, empty for a scalar
 *   count     number of parameters; names carry a suffix _1.._count when count > 1
 *   base      member index of the parameter _1 (alpha[1..57]: base 1)
 *   positive  1 if the value must be > 0 (time constants)
 *   unit      unit in docs ("see table": per parameter, in the table of docs/parameters.md)
 *   lo, hi    default search bounds (our choices; the paper gives none)
 *   desc      one line for docs and file comments
 *   source    where the default value comes from (def_<field>() in params.c computes it) */
#define NMS_SEARCH_FAMILIES(X)                                                                 \
  X(tau, [NMS_NOSC_DISTINCT], NMS_NOSC_DISTINCT, 0, 1, "s", 0.005, 0.5,                        \
    "A6: time constant tau_n of the inner state u_n",                                          \
    "0.05 s for trunk, hip and shoulder pairs, 0.025 s for knee and ankle pairs: Taga 1991 "   \
    "as reimplemented (LINEAGE.md section 2, tag R)")                                          \
  X(tau2, [NMS_NOSC_DISTINCT], NMS_NOSC_DISTINCT, 0, 1, "s", 0.05, 3.0,                        \
    "A6: adaptation (fatigue) time constant tau'_n of z_n",                                    \
    "0.6 s for trunk, hip and shoulder pairs, 0.3 s for knee and ankle pairs: Taga 1991 "      \
    "as reimplemented (LINEAGE.md section 2, tag R)")                                          \
  X(lambda, [NMS_NOSC_DISTINCT], NMS_NOSC_DISTINCT, 0, 0, "N m", -200.0, 200.0,                \
    "A7: signed gain lambda_in from max(u_n, 0) to the combined stimulus c_i of its DOF",      \
    "+10 N m for odd (flexor-side) and -10 N m for even neurons: a neutral placeholder of "    \
    "ours, not from a source; the search replaces it")                                         \
  X(beta, , 1, 0, 0, "-", 0.5, 5.0, "A6: fatigue (self-inhibition) constant beta",             \
    "2.5: Taga 1991 as reimplemented (LINEAGE.md section 2, tag R)")                           \
  X(u0, , 1, 0, 0, "-", 0.0, 20.0, "A6: nonspecific (tonic) stimulus u_0 from the MLR",        \
    "5.5: Taga 1991 as reimplemented, code comment \"Fig 5A\" (LINEAGE.md section 2, tag R)")  \
  X(alpha, [NMS_NALPHA + 1], NMS_NALPHA, 1, 0, "see table", -50.0, 50.0,                       \
    "A8: sensory feedback coefficients alpha_1..alpha_57",                                     \
    "0: no sensory feedback in the first version (pure rhythm generator); the paper's values " \
    "are not given and the feedback structure differs from Taga's, so his gains do not carry " \
    "over (LINEAGE.md section 2 note)")

/* Search-vector indices: NMS_V_<field> is the index of <field>_1 (or the scalar), e.g.
 * NMS_V_tau 0, NMS_V_tau2 22, NMS_V_lambda 44, NMS_V_beta 66, NMS_V_u0 67, NMS_V_alpha 68. */
enum {
#define NMS_X_VEC(field, decl, count, ...) \
  NMS_V_##field, NMS_V_##field##_last = NMS_V_##field + (count)-1,
  NMS_SEARCH_FAMILIES(NMS_X_VEC)
#undef NMS_X_VEC
  NMS_V_END
};
_Static_assert(NMS_V_END == NMS_NSEARCH, "NMS_SEARCH_FAMILIES must list 125 parameters");

/* The values of the search parameters.  tau[0..21] = tau_1..tau_22 (distinct oscillators,
 * nms_osc_distinct), likewise tau2 and lambda; alpha[1..57], alpha[0] unused. */
typedef struct {
#define NMS_X_DECL(field, decl, ...) double field decl;
  NMS_SEARCH_FAMILIES(NMS_X_DECL)
#undef NMS_X_DECL
} nms_neural;

/* Blocks of the optional initial state.  X(block, count, unit, desc) */
#define NMS_INIT_BLOCKS(X)                                                              \
  X(q, NMS_NQ, "rad (1..22), m (23..25)",                                               \
    "generalized coordinates q_N (A.1); 23..25 = qx, qy, qz, absolute pelvis position") \
  X(qd, NMS_NQ, "rad/s (1..22), m/s (23..25)", "generalized velocities dq_N/dt")        \
  X(u, NMS_NOSC, "-", "inner state u_N of oscillator N (A6)")                           \
  X(z, NMS_NOSC, "-", "fatigue state z_N of oscillator N (A6)")

typedef struct {
  nms_neural p;                             /* values */
  double lo[NMS_NSEARCH], hi[NMS_NSEARCH];  /* search bounds, by search-vector index */
  unsigned char searched[NMS_NSEARCH];      /* 1 searched, 0 fixed (`fixed NAME`) */
  double delta[NMS_NOSC + 1][NMS_NOSC + 1]; /* delta[n][m]: from m to n, 1-based; [n][n] = 0 */
  double omega;                             /* C = 1/(S + omega D) */
  /* Initial state: has_init is 1 when any init_* value was given (inline or by state_file).
   * init_<b>[N] is 1-based (index 0 unused); bit N of init_<b>_set says that init_<b>_N was
   * given; values not given are 0. */
  int has_init;
#define NMS_X_INIT_DECL(b, count, ...) \
  double init_##b[(count) + 1];        \
  uint64_t init_##b##_set;
  NMS_INIT_BLOCKS(NMS_X_INIT_DECL)
#undef NMS_X_INIT_DECL
  char state_file[1024]; /* resolved state_file path when one was read, else "" (info only) */
} nms_params;

/* Defaults (docs/parameters.md): every parameter searched with default bounds. */
void nms_params_default(nms_params *p);

/* Reads a parameter file, starting from the defaults.  On error *p is left unchanged.
 * Returns 0, or -1 with err set (NMS_ERR_INPUT). */
int nms_params_read(const char *path, nms_params *p, nms_error *err);

/* Writes every search value with "%.17g" (write-then-read is bit for bit), omega, the delta
 * entries that differ from the defaults, bounds that differ from the defaults, fixed entries
 * and the initial state entries whose bits are set.  Writes a temporary file beside path and
 * renames it.  Refuses (NMS_ERR_INPUT) parameters that nms_params_check rejects, since the
 * file would not read back. */
int nms_params_write(const char *path, const nms_params *p, nms_error *err);

/* The checks the reader makes on a complete set: finite values, positive time constants,
 * lo < hi, searched values inside their bounds, omega >= 0.  Returns 0 or -1 with err set. */
int nms_params_check(const nms_params *p, nms_error *err);

/* Search vector: 125 doubles in the order of NMS_SEARCH_FAMILIES (tau_1..22, tau2_1..22,
 * lambda_1..22, beta, u0, alpha_1..57).  lo, hi and searched use the same indices. */
int nms_params_to_vector(const nms_params *p, double *v); /* returns NMS_NSEARCH */
void nms_params_from_vector(nms_params *p, const double *v);

/* Name of search-vector index k ("alpha_12"), written into buf; NULL if k is out of range. */
const char *nms_param_name(int k, char *buf, size_t cap);
/* Search-vector index of a name ("tau_3" -> 2), or -1. */
int nms_param_index(const char *name);
/* One line on search-vector index k: which oscillators or which A8 term, and the unit. */
const char *nms_param_describe(int k, char *buf, size_t cap);

/* Prints the generated section of docs/parameters.md (Markdown).  Returns 0, -1 on a write
 * error. */
int nms_params_markdown(FILE *f);

#endif
