/* io/params: defaults, reader, writer, search vector and docs of the neural parameters.
 * Every list of search parameters is derived from NMS_SEARCH_FAMILIES (params.h). */
#include "io/params.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Default values ------------------------------------------------------------------------- */

/* Distinct oscillators 13-16 are the knee and ankle pairs; all others are trunk, hip and
 * shoulder pairs (nms_osc_distinct in cpg.h). */
static int knee_or_ankle(int i) { return i >= 13 && i <= 16; }

static double def_tau(int i) { return knee_or_ankle(i) ? 0.025 : 0.05; }
static double def_tau2(int i) { return knee_or_ankle(i) ? 0.3 : 0.6; }
static double def_lambda(int i) { return (i % 2) ? 10.0 : -10.0; }
static double def_beta(int i) {
  (void)i;
  return 2.5;
}
static double def_u0(int i) {
  (void)i;
  return 5.5;
}
static double def_alpha(int i) {
  (void)i;
  return 0.0;
}

#define DEFAULT_OMEGA 1e-10
#define DELTA_PAIR (-2.0)   /* mutual inhibition inside a pair, Taga 1991 w_fe [R] */
#define DELTA_HIP_RL (-1.0) /* right <-> left hip flexion, like to like, Taga 1991 w_rl [R] */

static void delta_default(double d[NMS_NOSC + 1][NMS_NOSC + 1]) {
  memset(d, 0, sizeof(double) * (NMS_NOSC + 1) * (NMS_NOSC + 1));
  for (int n = 1; n < NMS_NOSC; n += 2) d[n][n + 1] = d[n + 1][n] = DELTA_PAIR;
  d[11][17] = d[17][11] = DELTA_HIP_RL;
  d[12][18] = d[18][12] = DELTA_HIP_RL;
}

/* The family table -------------------------------------------------------------------------- */

typedef struct {
  const char *name;
  int count, base, vec0, positive;
  const char *unit;
  double lo, hi;
  const char *desc, *source;
  size_t offset;
  double (*def)(int i);
} family;

/* clang-format off */
static const family fams[] = {
#define X(field, decl, count, base, pos, unit, lo, hi, desc, src)                              \
  {#field, count, base, NMS_V_##field, pos, unit, lo, hi, desc, src,                           \
   offsetof(nms_neural, field), def_##field},
    NMS_SEARCH_FAMILIES(X)
#undef X
};
/* clang-format on */
enum { NFAM = sizeof fams / sizeof fams[0] };

#define X(field, decl, count, base, ...)                                                  \
  _Static_assert(sizeof(((nms_neural *)0)->field) == ((base) + (count)) * sizeof(double), \
                 "member " #field " does not hold base + count values");
NMS_SEARCH_FAMILIES(X)
#undef X

typedef struct {
  const char *name;
  int count;
  size_t off_val, off_set;
  const char *unit, *desc;
} init_block;

static const init_block iblocks[] = {
#define X(b, count, unit, desc) \
  {#b, count, offsetof(nms_params, init_##b), offsetof(nms_params, init_##b##_set), unit, desc},
    NMS_INIT_BLOCKS(X)
#undef X
};
enum { NIBLOCK = sizeof iblocks / sizeof iblocks[0] };

static double *iblock_val(nms_params *p, int b) {
  return (double *)((char *)p + iblocks[b].off_val);
}
static const double *iblock_cval(const nms_params *p, int b) {
  return (const double *)((const char *)p + iblocks[b].off_val);
}
static uint64_t *iblock_set(nms_params *p, int b) {
  return (uint64_t *)((char *)p + iblocks[b].off_set);
}
static uint64_t iblock_cset(const nms_params *p, int b) {
  return *(const uint64_t *)((const char *)p + iblocks[b].off_set);
}

/* Family of search-vector index k, and the 1-based index i inside it. */
static const family *fam_of(int k, int *i) {
  for (int f = 0; f < NFAM; f++)
    if (k >= fams[f].vec0 && k < fams[f].vec0 + fams[f].count) {
      *i = k - fams[f].vec0 + 1;
      return &fams[f];
    }
  return NULL;
}

static double *val_ptr(nms_neural *n, int k) {
  int i;
  const family *f = fam_of(k, &i);
  return (double *)((char *)n + f->offset) + f->base + (i - 1);
}

static double val_get(const nms_neural *n, int k) {
  int i;
  const family *f = fam_of(k, &i);
  return ((const double *)((const char *)n + f->offset))[f->base + (i - 1)];
}

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* Shortest "%.Ng" text that reads back to v, for messages: num(v).s (C11 temporary). */
typedef struct {
  char s[32];
} numtxt;
static numtxt num(double v) {
  numtxt t;
  for (int prec = 1; prec <= 17; prec++) {
    snprintf(t.s, sizeof t.s, "%.*g", prec, v);
    if (strtod(t.s, NULL) == v) break;
  }
  return t;
}

/* Names and descriptions ------------------------------------------------------------------- */

const char *nms_param_name(int k, char *buf, size_t cap) {
  int i;
  const family *f = (k >= 0 && k < NMS_NSEARCH) ? fam_of(k, &i) : NULL;
  if (!f || !buf || cap == 0) return NULL;
  if (f->count > 1)
    snprintf(buf, cap, "%s_%d", f->name, i);
  else
    snprintf(buf, cap, "%s", f->name);
  return buf;
}

/* s is a canonical decimal index (digits, no leading zero, at most 6 digits)? */
static int parse_index(const char *s, long *out) {
  size_t n = strlen(s);
  if (n == 0 || n > 6 || (s[0] == '0' && n > 1)) return 0;
  for (size_t j = 0; j < n; j++)
    if (!isdigit((unsigned char)s[j])) return 0;
  *out = strtol(s, NULL, 10);
  return 1;
}

int nms_param_index(const char *name) {
  if (!name) return -1;
  for (int f = 0; f < NFAM; f++) {
    size_t len = strlen(fams[f].name);
    if (fams[f].count == 1) {
      if (strcmp(name, fams[f].name) == 0) return fams[f].vec0;
      continue;
    }
    long i;
    if (strncmp(name, fams[f].name, len) == 0 && name[len] == '_' &&
        parse_index(name + len + 1, &i) && i >= 1 && i <= fams[f].count)
      return fams[f].vec0 + (int)i - 1;
  }
  return -1;
}

/* Name of the DOF of each distinct pair (distinct oscillators 2p-1, 2p); the joint numbers
 * come from cpg.h (nms_osc_joint). */
static const char *const pair_name[NMS_NOSC_DISTINCT / 2 + 1] = {
    "",
    "lumbar lateral bending",
    "lumbar axial rotation",
    "lower lumbar flexion",
    "upper lumbar flexion",
    "thorax flexion",
    "hip flexion",
    "knee",
    "ankle",
    "hip ab/adduction",
    "hip rotation",
    "shoulders (q21 in antiphase)",
};

/* Where each alpha enters A8 (the right-side equation where there are two), and its unit:
 * feed_n is dimensionless (it adds to u_n), so a gain on an angle is 1/rad, etc. */
static const struct {
  const char *feed, *term, *unit;
} alpha_info[NMS_NALPHA + 1] = {
    {"", "", ""},
    {"feed_1 (q4 lateral bending)", "q4", "1/rad"},
    {"feed_1 (q4 lateral bending)", "dq4", "s/rad"},
    {"feed_1 (q4 lateral bending)", "theta_x6 + theta_x7 + theta_x8", "1/rad"},
    {"feed_1 (q4 lateral bending)", "dtheta_x6 + dtheta_x7 + dtheta_x8", "s/rad"},
    {"feed_1 (q4 lateral bending)", "C_ogy - q_y", "1/m"},
    {"feed_1 (q4 lateral bending)", "dC_ogy", "s/m"},
    {"feed_3 (q5 axial rotation)", "q5 + 0.1 dq5", "1/rad"},
    {"feed_3 (q5 axial rotation)", "g_r - g_l", "-"},
    {"feed_3 (q5 axial rotation)", "theta_z3 + 0.1 dtheta_z3", "1/rad"},
    {"feed_3 (q5 axial rotation)", "theta_z8 + 0.1 dtheta_z8", "1/rad"},
    {"feed_5 (q6 lumbar flexion; OCR: feed_6)", "theta_y6 - neutral", "1/rad"},
    {"feed_5 (q6 lumbar flexion; OCR: feed_6)", "dtheta_y6", "s/rad"},
    {"feed_5 (q6 lumbar flexion; OCR: feed_6)", "q6 - neutral", "1/rad"},
    {"feed_5 (q6 lumbar flexion; OCR: feed_6)", "dq6", "s/rad"},
    {"feed_7 (q7 upper lumbar flexion)", "theta_y7 - neutral", "1/rad"},
    {"feed_7 (q7 upper lumbar flexion)", "dtheta_y7", "s/rad"},
    {"feed_7 (q7 upper lumbar flexion)", "q7 - neutral", "1/rad"},
    {"feed_7 (q7 upper lumbar flexion)", "dq7", "s/rad"},
    {"feed_9 (q8 thorax flexion; OCR: feed_8)", "theta_y8 - neutral", "1/rad"},
    {"feed_9 (q8 thorax flexion; OCR: feed_8)", "dtheta_y8", "s/rad"},
    {"feed_9 (q8 thorax flexion; OCR: feed_8)", "q8 - neutral", "1/rad"},
    {"feed_9 (q8 thorax flexion; OCR: feed_8)", "dq8", "s/rad"},
    {"feed_11/17 (hip flexion)", "(theta_y11 + alpha_24)^3, own thigh", "1/rad^3"},
    {"feed_11/17 (hip flexion)", "thigh-angle offset inside the cubic terms", "rad"},
    {"feed_11/17 (hip flexion)", "(theta_y16 + alpha_24)^3, other thigh", "1/rad^3"},
    {"feed_11/17 (hip flexion)", "theta_y12 g_r, own shank in stance", "1/rad"},
    {"feed_11/17 (hip flexion)", "g_r, stance", "-"},
    {"feed_11/17 (hip flexion)", "(theta_y3 - neutral) g_r, pelvis pitch in stance", "1/rad"},
    {"feed_11/17 (hip flexion)", "(theta_y3 - neutral)(1 - g_r), pelvis pitch in swing", "1/rad"},
    {"feed_11/17 (hip flexion)", "dtheta_y3 g_r", "s/rad"},
    {"feed_11/17 (hip flexion)", "dtheta_y3 (1 - g_r)", "s/rad"},
    {"feed_13/19 (knee)", "theta_y11 unit((1 - g_r) + g_l)", "1/rad"},
    {"feed_13/19 (knee)", "theta_y17 unit((1 - g_r) + g_l), as printed", "1/rad"},
    {"feed_13/19 (knee)", "(theta_y11 + alpha_35)^3 (1 - g_r)", "1/rad^3"},
    {"feed_13/19 (knee)", "thigh-angle offset inside the cubic term", "rad"},
    {"feed_13/19 (knee)", "q12 g_r", "1/rad"},
    {"feed_13/19 (knee)", "(g_r - g_l) unit(p_x18 - p_x13)", "-"},
    {"feed_15/21 (ankle)", "theta_y11 g_r", "1/rad"},
    {"feed_15/21 (ankle)", "theta_y12 g_r", "1/rad"},
    {"feed_15/21 (ankle)", "theta_y12^3 g_r", "1/rad^3"},
    {"feed_15/21 (ankle)", "(dtheta_x13 - dtheta_x12) g_r", "s/rad"},
    {"feed_15/21 (ankle)", "g_r", "-"},
    {"feed_15/21 (ankle)", "1 - g_r", "-"},
    {"feed_23/25 (hip ab/adduction)", "theta_x3 g_r", "1/rad"},
    {"feed_23/25 (hip ab/adduction)", "dtheta_x3 g_r", "s/rad"},
    {"feed_23/25 (hip ab/adduction)", "g_r - g_l", "-"},
    {"feed_23/25 (hip ab/adduction)", "C_ogy - p_y13 - alpha_48", "1/m"},
    {"feed_23/25 (hip ab/adduction)", "lateral offset inside the alpha_47 term", "m"},
    {"feed_23/25 (hip ab/adduction)", "p_y12", "1/m"},
    {"feed_23/25 (hip ab/adduction)", "dC_ogy", "s/m"},
    {"feed_27/29 (hip rotation)", "(theta_z13 + 0.1 dtheta_z13)(1 - g_r) max(p_x13 - p_x11, 0)",
     "1/(rad m)"},
    {"feed_27/29 (hip rotation)", "(theta_z3 + 0.1 dtheta_z3) g_r", "1/rad"},
    {"feed_31 (shoulders)", "theta_y19^3 - theta_y21^3", "1/rad^3"},
    {"feed_31 (shoulders)", "g_r - g_l", "-"},
    {"feed_31 (shoulders)", "theta_z8 + q1 + 0.2 dtheta_z8 + 0.2 dq1", "1/rad"},
    {"feed_elbow,R/L (to c_i of the elbow directly)", "q20 + alpha_57 + 0.1 dq20", "N m/rad"},
    {"feed_elbow,R/L (to c_i of the elbow directly)", "elbow-angle offset", "rad"},
};

/* "osc 11, 17 (q11, q16): hip flexion, flexor side" for distinct oscillator i. */
static void distinct_text(int i, char *buf, size_t cap) {
  char osc[64] = "", joint[64] = "";
  size_t no = 0, nj = 0;
  for (int o = 1; o <= NMS_NOSC; o++)
    if (nms_osc_distinct(o) == i && no < sizeof osc && nj < sizeof joint) {
      no += (size_t)snprintf(osc + no, sizeof osc - no, "%s%d", no ? ", " : "", o);
      nj += (size_t)snprintf(joint + nj, sizeof joint - nj, "%sq%d", nj ? ", " : "",
                             nms_osc_joint(o));
    }
  snprintf(buf, cap, "osc %s (%s): %s, %s side", osc, joint, pair_name[(i + 1) / 2],
           (i % 2) ? "flexor" : "extensor");
}

/* Unit of search-vector index k. */
static const char *unit_of(int k) {
  int i;
  const family *f = fam_of(k, &i);
  return f->vec0 == NMS_V_alpha ? alpha_info[i].unit : f->unit;
}

/* Meaning of index k, without the unit. */
static void meaning(int k, char *buf, size_t cap) {
  int i;
  const family *f = fam_of(k, &i);
  if (f->vec0 == NMS_V_alpha)
    snprintf(buf, cap, "%s: %s", alpha_info[i].feed, alpha_info[i].term);
  else if (f->count == NMS_NOSC_DISTINCT)
    distinct_text(i, buf, cap);
  else
    snprintf(buf, cap, "%s", f->desc);
}

const char *nms_param_describe(int k, char *buf, size_t cap) {
  if (k < 0 || k >= NMS_NSEARCH || !buf || cap == 0) return NULL;
  char m[256];
  meaning(k, m, sizeof m);
  snprintf(buf, cap, "%s [%s]", m, unit_of(k));
  return buf;
}

/* Defaults and the search vector ---------------------------------------------------------- */

void nms_params_default(nms_params *p) {
  memset(p, 0, sizeof *p);
  for (int f = 0; f < NFAM; f++)
    for (int i = 1; i <= fams[f].count; i++) {
      int k = fams[f].vec0 + i - 1;
      *val_ptr(&p->p, k) = fams[f].def(i);
      p->lo[k] = fams[f].lo;
      p->hi[k] = fams[f].hi;
      p->searched[k] = 1;
    }
  delta_default(p->delta);
  p->omega = DEFAULT_OMEGA;
}

int nms_params_to_vector(const nms_params *p, double *v) {
  for (int k = 0; k < NMS_NSEARCH; k++) v[k] = val_get(&p->p, k);
  return NMS_NSEARCH;
}

void nms_params_from_vector(nms_params *p, const double *v) {
  for (int k = 0; k < NMS_NSEARCH; k++) *val_ptr(&p->p, k) = v[k];
}

/* Reader --------------------------------------------------------------------------------- */

enum { IT_SEARCH, IT_DELTA, IT_OMEGA, IT_INIT, IT_BOUNDS, IT_FIXED, IT_STATE, IT_BAD };

typedef struct {
  int kind;
  int k;         /* IT_SEARCH */
  int n, m;      /* IT_DELTA */
  int b, idx;    /* IT_INIT */
  char why[200]; /* IT_BAD */
} item;

/* Classifies a name token. */
static void classify(const char *name, item *it) {
  memset(it, 0, sizeof *it);
  it->kind = IT_BAD;
  long i, j;
  if (strchr(name, '*')) {
    snprintf(it->why, sizeof it->why, "a '*' pattern is allowed only after 'bounds' and 'fixed'");
    return;
  }
  if (!strcmp(name, "bounds")) {
    it->kind = IT_BOUNDS;
    return;
  }
  if (!strcmp(name, "fixed")) {
    it->kind = IT_FIXED;
    return;
  }
  if (!strcmp(name, "state_file")) {
    it->kind = IT_STATE;
    return;
  }
  if (!strcmp(name, "omega")) {
    it->kind = IT_OMEGA;
    return;
  }
  for (int f = 0; f < NFAM; f++) {
    const family *F = &fams[f];
    size_t len = strlen(F->name);
    if (F->count == 1) {
      if (!strcmp(name, F->name)) {
        it->kind = IT_SEARCH;
        it->k = F->vec0;
        return;
      }
      continue;
    }
    if (!strcmp(name, F->name)) {
      snprintf(it->why, sizeof it->why, "unknown name (%s needs an index: %s_1..%s_%d)", F->name,
               F->name, F->name, F->count);
      return;
    }
    if (strncmp(name, F->name, len) == 0 && name[len] == '_' && parse_index(name + len + 1, &i)) {
      if (i < 1 || i > F->count) {
        snprintf(it->why, sizeof it->why, "index %ld is out of range 1..%d", i, F->count);
        return;
      }
      it->kind = IT_SEARCH;
      it->k = F->vec0 + (int)i - 1;
      return;
    }
  }
  if (!strncmp(name, "delta_", 6)) {
    char tmp[64];
    snprintf(tmp, sizeof tmp, "%s", name + 6);
    char *us = strchr(tmp, '_');
    if (us) *us = '\0';
    if (!us || !parse_index(tmp, &i) || !parse_index(us + 1, &j)) {
      snprintf(it->why, sizeof it->why, "unknown name (expected delta_N_M, N and M in 1..%d)",
               NMS_NOSC);
      return;
    }
    if (i < 1 || i > NMS_NOSC || j < 1 || j > NMS_NOSC) {
      snprintf(it->why, sizeof it->why, "index %ld is out of range 1..%d",
               (i < 1 || i > NMS_NOSC) ? i : j, NMS_NOSC);
      return;
    }
    if (i == j) {
      snprintf(it->why, sizeof it->why,
               "index out of range: N = M = %ld, an oscillator has no connection to itself", i);
      return;
    }
    it->kind = IT_DELTA;
    it->n = (int)i;
    it->m = (int)j;
    return;
  }
  if (!strncmp(name, "init_", 5)) {
    for (int b = 0; b < NIBLOCK; b++) {
      size_t len = strlen(iblocks[b].name);
      const char *s = name + 5;
      if (strncmp(s, iblocks[b].name, len) || s[len] != '_') continue;
      if (!parse_index(s + len + 1, &i)) break;
      if (i < 1 || i > iblocks[b].count) {
        snprintf(it->why, sizeof it->why, "index %ld is out of range 1..%d", i, iblocks[b].count);
        return;
      }
      it->kind = IT_INIT;
      it->b = b;
      it->idx = (int)i;
      return;
    }
    snprintf(it->why, sizeof it->why,
             "unknown name (expected init_q_N or init_qd_N with N in 1..%d, init_u_N or init_z_N "
             "with N in 1..%d)",
             NMS_NQ, NMS_NOSC);
    return;
  }
  snprintf(it->why, sizeof it->why, "unknown name");
}

typedef struct {
  nms_params p;
  const char *main_path;
  int line_val[NMS_NSEARCH];
  int line_bexact[NMS_NSEARCH], line_bpat[NMS_NSEARCH];
  double bexact[NMS_NSEARCH][2], bpat[NMS_NSEARCH][2];
  char bpat_name[NMS_NSEARCH][64]; /* the pattern that gave bpat */
  int line_fixed[NMS_NSEARCH];
  int line_delta[NMS_NOSC + 1][NMS_NOSC + 1];
  int line_omega;
  int line_init[NIBLOCK][NMS_NOSC + 1];
  int line_state;       /* line of state_file in the main file */
  int line_init_inline; /* first inline init_* line in the main file */
  int ninit;            /* init_* values read from the state file */
} rctx;

#define FAIL(file, line, field, ...)                                                      \
  do {                                                                                    \
    char what_[1100];                                                                     \
    snprintf(what_, sizeof what_, __VA_ARGS__);                                           \
    nms_error_set(err, NMS_ERR_INPUT, "%s:%d: field '%s': %s", file, line, field, what_); \
    return -1;                                                                            \
  } while (0)

/* strtod over the whole token; finite values only. */
static int parse_value(const char *file, int line, const char *field, const char *tok, double *v,
                       nms_error *err) {
  char *end;
  errno = 0;
  double x = strtod(tok, &end);
  if (end == tok || *end) FAIL(file, line, field, "'%s' is not a number", tok);
  if (!isfinite(x)) FAIL(file, line, field, "'%s' is not a finite number", tok);
  *v = x;
  return 0;
}

/* Search-vector indices that NAME (exact or `prefix*`) names, into ks; returns their count or
 * -1 with err set. */
static int match_names(const char *file, int line, const char *field, const char *name, int *ks,
                       nms_error *err) {
  const char *star = strchr(name, '*');
  if (star) {
    if (star[1]) FAIL(file, line, field, "'*' may only end the name");
    size_t len = (size_t)(star - name);
    int n = 0;
    char buf[64];
    for (int k = 0; k < NMS_NSEARCH; k++)
      if (!strncmp(nms_param_name(k, buf, sizeof buf), name, len)) ks[n++] = k;
    if (n == 0) FAIL(file, line, field, "the pattern '%s' matches no search parameter", name);
    return n;
  }
  item it;
  classify(name, &it);
  if (it.kind == IT_BAD) FAIL(file, line, field, "%s", it.why);
  if (it.kind != IT_SEARCH) FAIL(file, line, field, "'%s' is not a search parameter", name);
  ks[0] = it.k;
  return 1;
}

/* Directory part of path joined with rel (rel unchanged if absolute or path has no '/'). */
static void resolve_rel(const char *path, const char *rel, char *out, size_t cap) {
  const char *slash = strrchr(path, '/');
  if (rel[0] == '/' || !slash)
    snprintf(out, cap, "%s", rel);
  else
    snprintf(out, cap, "%.*s/%s", (int)(slash - path), path, rel);
}

static int parse_file(rctx *c, const char *path, int state_only, nms_error *err);

static int handle_line(rctx *c, const char *file, int line, char **tok, int ntok, int state_only,
                       nms_error *err) {
  item it;
  classify(tok[0], &it);
  const char *name = tok[0];
  if (state_only && it.kind != IT_INIT) {
    if (it.kind == IT_BAD && !strncmp(name, "init_", 5)) FAIL(file, line, name, "%s", it.why);
    FAIL(file, line, name, "a state file may contain only init_* lines");
  }
  switch (it.kind) {
    case IT_BAD:
      FAIL(file, line, name, "%s", it.why);
    case IT_SEARCH:
    case IT_DELTA:
    case IT_OMEGA:
    case IT_INIT: {
      if (ntok < 2) FAIL(file, line, name, "missing value");
      if (ntok > 2) FAIL(file, line, name, "unexpected '%s' after the value", tok[2]);
      double v;
      if (parse_value(file, line, name, tok[1], &v, err)) return -1;
      int *seen = it.kind == IT_SEARCH  ? &c->line_val[it.k]
                  : it.kind == IT_DELTA ? &c->line_delta[it.n][it.m]
                  : it.kind == IT_OMEGA ? &c->line_omega
                                        : &c->line_init[it.b][it.idx];
      if (*seen) FAIL(file, line, name, "duplicate name (first given on line %d)", *seen);
      *seen = line;
      if (it.kind == IT_SEARCH) {
        int i;
        const family *f = fam_of(it.k, &i);
        if (f->positive && !(v > 0))
          FAIL(file, line, name, "%s is not > 0 (a time constant)", num(v).s);
        *val_ptr(&c->p.p, it.k) = v;
      } else if (it.kind == IT_DELTA) {
        c->p.delta[it.n][it.m] = v;
      } else if (it.kind == IT_OMEGA) {
        if (v < 0) FAIL(file, line, name, "%s is negative; omega must be >= 0", num(v).s);
        c->p.omega = v;
      } else {
        if (!state_only) {
          if (c->line_state)
            FAIL(file, line, name,
                 "inline init_* lines and state_file (line %d) exclude each other", c->line_state);
          if (!c->line_init_inline) c->line_init_inline = line;
        } else {
          c->ninit++;
        }
        iblock_val(&c->p, it.b)[it.idx] = v;
        *iblock_set(&c->p, it.b) |= (uint64_t)1 << it.idx;
        c->p.has_init = 1;
      }
      return 0;
    }
    case IT_BOUNDS:
    case IT_FIXED: {
      int isb = it.kind == IT_BOUNDS;
      if (ntok < 2) FAIL(file, line, name, "missing parameter name");
      char field[128];
      snprintf(field, sizeof field, "%s %s", name, tok[1]);
      int want = isb ? 4 : 2;
      if (ntok < want) FAIL(file, line, field, "missing value%s", ntok == 2 ? "s LO HI" : " HI");
      if (ntok > want)
        FAIL(file, line, field, "unexpected '%s' after the %s", tok[want],
             isb ? "value HI" : "name");
      double lo = 0, hi = 0;
      if (isb) {
        if (parse_value(file, line, field, tok[2], &lo, err)) return -1;
        if (parse_value(file, line, field, tok[3], &hi, err)) return -1;
        if (!(lo < hi)) FAIL(file, line, field, "LO %s is not below HI %s", num(lo).s, num(hi).s);
      }
      int ks[NMS_NSEARCH];
      int n = match_names(file, line, field, tok[1], ks, err);
      if (n < 0) return -1;
      int pat = strchr(tok[1], '*') != NULL;
      for (int j = 0; j < n; j++) {
        int k = ks[j], i;
        char pn[64];
        nms_param_name(k, pn, sizeof pn);
        if (!isb) {
          if (c->line_fixed[k])
            FAIL(file, line, field, "duplicate name: %s is already fixed on line %d", pn,
                 c->line_fixed[k]);
          c->line_fixed[k] = line;
          c->p.searched[k] = 0;
          continue;
        }
        int *seen = pat ? &c->line_bpat[k] : &c->line_bexact[k];
        if (*seen)
          FAIL(file, line, field, "duplicate name: %s already has bounds from %s on line %d", pn,
               pat ? "a pattern" : "its name", *seen);
        const family *f = fam_of(k, &i);
        if (f->positive && !(lo > 0))
          FAIL(file, line, field, "LO %s is not > 0 for %s (a time constant)", num(lo).s, pn);
        *seen = line;
        double *b = pat ? c->bpat[k] : c->bexact[k];
        b[0] = lo;
        b[1] = hi;
        if (pat) snprintf(c->bpat_name[k], sizeof c->bpat_name[k], "%s", tok[1]);
      }
      return 0;
    }
    case IT_STATE: {
      if (ntok < 2) FAIL(file, line, name, "missing value (the path of the state file)");
      if (ntok > 2) FAIL(file, line, name, "unexpected '%s' after the path", tok[2]);
      if (c->line_state)
        FAIL(file, line, name, "duplicate name (first given on line %d)", c->line_state);
      if (c->line_init_inline)
        FAIL(file, line, name, "state_file and inline init_* lines (line %d) exclude each other",
             c->line_init_inline);
      c->line_state = line;
      char sp[sizeof c->p.state_file];
      resolve_rel(file, tok[1], sp, sizeof sp);
      FILE *f = fopen(sp, "r");
      if (!f) FAIL(file, line, name, "cannot open the state file '%s': %s", sp, strerror(errno));
      fclose(f);
      snprintf(c->p.state_file, sizeof c->p.state_file, "%s", sp);
      if (parse_file(c, sp, 1, err)) return -1;
      if (c->ninit == 0) FAIL(file, line, name, "the state file '%s' has no init_* lines", sp);
      return 0;
    }
  }
  return 0;
}

#define MAX_TOK 8

static int parse_file(rctx *c, const char *path, int state_only, nms_error *err) {
  FILE *f = fopen(path, "r");
  if (!f) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: cannot open the parameter file: %s", path,
                  strerror(errno));
    return -1;
  }
  char *buf = NULL;
  size_t cap = 0;
  int line = 0, rc = 0;
  while (getline(&buf, &cap, f) >= 0) {
    line++;
    char *hash = strchr(buf, '#');
    if (hash) *hash = '\0';
    char *tok[MAX_TOK];
    int ntok = 0;
    for (char *s = buf;;) {
      while (*s && isspace((unsigned char)*s)) s++;
      if (!*s) break;
      if (ntok < MAX_TOK) tok[ntok] = s;
      ntok++;
      while (*s && !isspace((unsigned char)*s)) s++;
      if (*s) *s++ = '\0';
    }
    if (ntok == 0) continue;
    if ((rc = handle_line(c, path, line, tok, ntok, state_only, err)) != 0) break;
  }
  if (!rc && ferror(f)) {
    nms_error_set(err, NMS_ERR_INPUT, "%s:%d: reading the file failed", path, line);
    rc = -1;
  }
  free(buf);
  fclose(f);
  return rc;
}

/* Bounds and value checks that need the whole file. */
static int finish(rctx *c, nms_error *err) {
  const char *file = c->main_path;
  nms_params *p = &c->p;
  for (int k = 0; k < NMS_NSEARCH; k++) {
    char pn[64], field[128];
    nms_param_name(k, pn, sizeof pn);
    int bl = c->line_bexact[k] ? c->line_bexact[k] : c->line_bpat[k];
    double v = val_get(&p->p, k);
    char vtxt[64];
    if (c->line_val[k])
      snprintf(vtxt, sizeof vtxt, "line %d", c->line_val[k]);
    else
      snprintf(vtxt, sizeof vtxt, "the default");
    if (bl) {
      const double *b = c->line_bexact[k] ? c->bexact[k] : c->bpat[k];
      p->lo[k] = b[0];
      p->hi[k] = b[1];
      if (!(v >= b[0] && v <= b[1])) {
        snprintf(field, sizeof field, "bounds %s", c->line_bexact[k] ? pn : c->bpat_name[k]);
        FAIL(file, bl, field, "the value of %s, %s (%s), is outside [%s, %s]", pn, num(v).s, vtxt,
             num(b[0]).s, num(b[1]).s);
      }
    } else if (p->searched[k] && !(v >= p->lo[k] && v <= p->hi[k])) {
      FAIL(file, c->line_val[k], pn,
           "%s is outside the default search bounds [%s, %s]; add 'bounds %s LO HI' or "
           "'fixed %s'",
           num(v).s, num(p->lo[k]).s, num(p->hi[k]).s, pn, pn);
    }
  }
  return 0;
}

int nms_params_read(const char *path, nms_params *out, nms_error *err) {
  rctx *c = calloc(1, sizeof *c);
  if (!c) {
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: out of memory", path);
    return -1;
  }
  nms_params_default(&c->p);
  c->main_path = path;
  int rc = parse_file(c, path, 0, err);
  if (!rc) rc = finish(c, err);
  if (!rc) *out = c->p;
  free(c);
  return rc;
}

/* Check and writer ------------------------------------------------------------------------ */

int nms_params_check(const nms_params *p, nms_error *err) {
  nms_params d;
  nms_params_default(&d);
  char pn[64];
  for (int k = 0; k < NMS_NSEARCH; k++) {
    int i;
    const family *f = fam_of(k, &i);
    double v = val_get(&p->p, k), lo = p->lo[k], hi = p->hi[k];
    nms_param_name(k, pn, sizeof pn);
    if (!isfinite(v) || !isfinite(lo) || !isfinite(hi)) {
      nms_error_set(err, NMS_ERR_INPUT, "parameter '%s': value %g or bounds [%g, %g] not finite",
                    pn, v, lo, hi);
      return -1;
    }
    if (!(lo < hi) || (f->positive && !(lo > 0 && v > 0))) {
      nms_error_set(err, NMS_ERR_INPUT, "parameter '%s': value %s, bounds [%s, %s]: %s", pn,
                    num(v).s, num(lo).s, num(hi).s,
                    !(lo < hi) ? "LO is not below HI" : "a time constant must be > 0");
      return -1;
    }
    int explicit_b = !same_bits(lo, d.lo[k]) || !same_bits(hi, d.hi[k]);
    if ((p->searched[k] || explicit_b) && !(v >= lo && v <= hi)) {
      nms_error_set(err, NMS_ERR_INPUT, "parameter '%s': value %s is outside its bounds [%s, %s]",
                    pn, num(v).s, num(lo).s, num(hi).s);
      return -1;
    }
  }
  for (int n = 1; n <= NMS_NOSC; n++)
    for (int m = 1; m <= NMS_NOSC; m++)
      if (!isfinite(p->delta[n][m]) || (n == m && p->delta[n][m] != 0)) {
        nms_error_set(err, NMS_ERR_INPUT, "delta_%d_%d = %g: %s", n, m, p->delta[n][m],
                      n == m ? "self-connections must be 0" : "not finite");
        return -1;
      }
  if (!isfinite(p->omega) || p->omega < 0) {
    nms_error_set(err, NMS_ERR_INPUT, "omega = %g: must be finite and >= 0", p->omega);
    return -1;
  }
  int any = 0;
  for (int b = 0; b < NIBLOCK; b++) {
    uint64_t set = iblock_cset(p, b), valid = ((((uint64_t)1 << iblocks[b].count) - 1) << 1);
    if (set & ~valid) {
      nms_error_set(err, NMS_ERR_INPUT, "init_%s_set has bits outside 1..%d", iblocks[b].name,
                    iblocks[b].count);
      return -1;
    }
    for (int i = 1; i <= iblocks[b].count; i++)
      if (((set >> i) & 1) && !isfinite(iblock_cval(p, b)[i])) {
        nms_error_set(err, NMS_ERR_INPUT, "init_%s_%d = %g: not finite", iblocks[b].name, i,
                      iblock_cval(p, b)[i]);
        return -1;
      }
    any |= set != 0;
  }
  if (!!p->has_init != any) {
    nms_error_set(err, NMS_ERR_INPUT, "has_init is %d but %s init_*_set bit is set", p->has_init,
                  any ? "an" : "no");
    return -1;
  }
  return 0;
}

static void write_body(FILE *f, const nms_params *p) {
  nms_params d;
  nms_params_default(&d);
  char pn[64], desc[320];
  fprintf(
      f,
      "# nmsgait neural parameters (Hase & Yamazaki 2002, A.6-A.9), written by nms_params_write.\n"
      "# One 'name value' per line; format and meaning: docs/parameters.md.\n");
  for (int fi = 0; fi < NFAM; fi++) {
    const family *F = &fams[fi];
    fprintf(f, "\n# %s [%s]; default bounds [%g, %g]\n", F->desc, F->unit, F->lo, F->hi);
    for (int i = 1; i <= F->count; i++) {
      int k = F->vec0 + i - 1;
      nms_param_name(k, pn, sizeof pn);
      nms_param_describe(k, desc, sizeof desc);
      fprintf(f, "%s %.17g  # %s\n", pn, val_get(&p->p, k), desc);
    }
  }
  fprintf(f, "\n# C = 1/(S + omega D) (eq. 1)\nomega %.17g\n", p->omega);
  int header = 0;
  for (int n = 1; n <= NMS_NOSC; n++)
    for (int m = 1; m <= NMS_NOSC; m++)
      if (n != m && !same_bits(p->delta[n][m], d.delta[n][m])) {
        if (!header++)
          fprintf(f, "\n# A6: delta_N_M, weight from oscillator M to N, where not the default\n");
        fprintf(f, "delta_%d_%d %.17g\n", n, m, p->delta[n][m]);
      }
  header = 0;
  for (int fi = 0; fi < NFAM; fi++) {
    const family *F = &fams[fi];
    int k0 = F->vec0, ndiff = 0, nsame = 0, nfixed = 0;
    for (int k = k0; k < k0 + F->count; k++) {
      int diff = !same_bits(p->lo[k], d.lo[k]) || !same_bits(p->hi[k], d.hi[k]);
      ndiff += diff;
      nsame += diff && same_bits(p->lo[k], p->lo[k0]) && same_bits(p->hi[k], p->hi[k0]);
      nfixed += !p->searched[k];
    }
    if ((ndiff || nfixed) && !header++) fprintf(f, "\n# Search controls, where not the default\n");
    if (F->count > 1 && nsame == F->count) {
      fprintf(f, "bounds %s_* %.17g %.17g\n", F->name, p->lo[k0], p->hi[k0]);
    } else {
      for (int k = k0; k < k0 + F->count; k++)
        if (!same_bits(p->lo[k], d.lo[k]) || !same_bits(p->hi[k], d.hi[k]))
          fprintf(f, "bounds %s %.17g %.17g\n", nms_param_name(k, pn, sizeof pn), p->lo[k],
                  p->hi[k]);
    }
    if (F->count > 1 && nfixed == F->count) {
      fprintf(f, "fixed %s_*\n", F->name);
    } else {
      for (int k = k0; k < k0 + F->count; k++)
        if (!p->searched[k]) fprintf(f, "fixed %s\n", nms_param_name(k, pn, sizeof pn));
    }
  }
  if (p->has_init) {
    fprintf(f, "\n# Initial state\n");
    for (int b = 0; b < NIBLOCK; b++)
      for (int i = 1; i <= iblocks[b].count; i++)
        if ((iblock_cset(p, b) >> i) & 1)
          fprintf(f, "init_%s_%d %.17g\n", iblocks[b].name, i, iblock_cval(p, b)[i]);
  }
}

int nms_params_write(const char *path, const nms_params *p, nms_error *err) {
  nms_error e;
  if (nms_params_check(p, &e)) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: not written: %s", path, e.msg);
    return -1;
  }
  char tmp[1100];
  if (snprintf(tmp, sizeof tmp, "%s.XXXXXX", path) >= (int)sizeof tmp) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: path too long", path);
    return -1;
  }
  int fd = mkstemp(tmp);
  if (fd < 0) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: cannot create the temporary file '%s': %s", path, tmp,
                  strerror(errno));
    return -1;
  }
  (void)fchmod(fd, 0644); /* mkstemp makes 0600 */
  FILE *f = fdopen(fd, "w");
  if (!f) {
    close(fd);
    unlink(tmp);
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: fdopen failed: %s", tmp, strerror(errno));
    return -1;
  }
  write_body(f, p);
  int bad = ferror(f) != 0;
  bad |= fclose(f) != 0;
  if (bad || rename(tmp, path) != 0) {
    int e2 = errno;
    unlink(tmp);
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: writing the parameter file failed: %s", path,
                  strerror(e2));
    return -1;
  }
  return 0;
}

/* Markdown ------------------------------------------------------------------------------- */

int nms_params_markdown(FILE *f) {
  nms_params d;
  nms_params_default(&d);
  char pn[64], m[320];
  fprintf(f,
          "<!-- generated by nms_params_markdown() in src/io/params.c from NMS_SEARCH_FAMILIES; "
          "do not edit by hand -->\n\n");
  fprintf(f,
          "### Search parameter families\n\n"
          "| family | names | vector index | unit | default bounds | meaning | default value and "
          "source |\n|---|---|---|---|---|---|---|\n");
  for (int fi = 0; fi < NFAM; fi++) {
    const family *F = &fams[fi];
    if (F->count > 1)
      snprintf(pn, sizeof pn, "`%s_1`..`%s_%d`", F->name, F->name, F->count);
    else
      snprintf(pn, sizeof pn, "`%s`", F->name);
    char idx[32];
    if (F->count > 1)
      snprintf(idx, sizeof idx, "%d..%d", F->vec0, F->vec0 + F->count - 1);
    else
      snprintf(idx, sizeof idx, "%d", F->vec0);
    fprintf(f, "| %s | %s | %s | %s | [%g, %g] | %s | %s |\n", F->name, pn, idx, F->unit, F->lo,
            F->hi, F->desc, F->source);
  }
  fprintf(f,
          "\n### All %d search parameters\n\n"
          "| k | name | default | bounds | unit | meaning |\n|---|---|---|---|---|---|\n",
          NMS_NSEARCH);
  for (int k = 0; k < NMS_NSEARCH; k++) {
    meaning(k, m, sizeof m);
    fprintf(f, "| %d | `%s` | %g | [%g, %g] | %s | %s |\n", k, nms_param_name(k, pn, sizeof pn),
            val_get(&d.p, k), d.lo[k], d.hi[k], unit_of(k), m);
  }
  fprintf(f,
          "\n### Oscillator map (`nms_osc_distinct`, `nms_osc_joint` in src/cpg.h)\n\n"
          "| oscillator n | distinct k (index of tau, tau2, lambda) | DOF | side |\n"
          "|---|---|---|---|\n");
  for (int n = 1; n <= NMS_NOSC; n++) {
    int i = nms_osc_distinct(n);
    fprintf(f, "| %d | %d | q%d %s | %s |\n", n, i, nms_osc_joint(n), pair_name[(i + 1) / 2],
            (n % 2) ? "flexor" : "extensor");
  }
  fprintf(f,
          "\n### Default connection weights (`delta_N_M`, from oscillator M to N)\n\n"
          "Every pair not listed is 0.\n\n"
          "| N | M | delta_N_M | delta_M_N | connection | source |\n|---|---|---|---|---|---|\n");
  for (int n = 1; n <= NMS_NOSC; n++)
    for (int mm = n + 1; mm <= NMS_NOSC; mm++)
      if (d.delta[n][mm] != 0 || d.delta[mm][n] != 0) {
        int pair = (n % 2) && mm == n + 1;
        fprintf(f, "| %d | %d | %g | %g | %s | %s |\n", n, mm, d.delta[n][mm], d.delta[mm][n],
                pair ? "mutual inhibition inside the pair" : "right-left hip flexion, like to like",
                pair ? "Taga 1991 w_fe [R]" : "Taga 1991 w_rl [R]");
      }
  fprintf(f, "\n### Initial state\n\n| name | N | unit | meaning |\n|---|---|---|---|\n");
  for (int b = 0; b < NIBLOCK; b++)
    fprintf(f, "| `init_%s_N` | 1..%d | %s | %s |\n", iblocks[b].name, iblocks[b].count,
            iblocks[b].unit, iblocks[b].desc);
  fprintf(f, "\nOther constants: `omega` default %g.\n", d.omega);
  return ferror(f) ? -1 : 0;
}
