/* Tests of io/params: defaults, search vector, reader errors, writer round trip, state files,
 * and that params/taga.par and docs/parameters.md match the program.
 *   test_params              runs the tests (from the repository root, as make test does)
 *   test_params --markdown   prints the generated section of docs/parameters.md */
#define _GNU_SOURCE
#include <dirent.h>
#include <ftw.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "testutil.h"
#include "io/params.h"

typedef struct {
  char dir[64];
  int n; /* files written so far, for unique names */
} fixture;

static int rm_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw) {
  (void)sb, (void)flag, (void)ftw;
  return remove(path);
}

static int setup(void **state) {
  fixture *fx = calloc(1, sizeof *fx);
  snprintf(fx->dir, sizeof fx->dir, "/tmp/nms_test_params_XXXXXX");
  if (!fx || !mkdtemp(fx->dir)) return -1;
  *state = fx;
  return 0;
}

static int teardown(void **state) {
  fixture *fx = *state;
  nftw(fx->dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
  free(fx);
  return 0;
}

/* Writes text to DIR/name (creating one level of subdirectory if name has one). */
static void put_file(const fixture *fx, const char *name, const char *text, char *path,
                     size_t cap) {
  snprintf(path, cap, "%s/%s", fx->dir, name);
  char *slash = strrchr(path, '/');
  if (slash > path + strlen(fx->dir)) {
    *slash = '\0';
    mkdir(path, 0755);
    *slash = '/';
  }
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  fputs(text, f);
  assert_int_equal(fclose(f), 0);
}

static int bits_equal(const void *a, const void *b, size_t n) { return memcmp(a, b, n) == 0; }

/* Every value field equal bit for bit. */
static void assert_params_equal(const nms_params *a, const nms_params *b) {
  assert_true(bits_equal(&a->p, &b->p, sizeof a->p));
  assert_true(bits_equal(a->lo, b->lo, sizeof a->lo));
  assert_true(bits_equal(a->hi, b->hi, sizeof a->hi));
  assert_true(bits_equal(a->searched, b->searched, sizeof a->searched));
  assert_true(bits_equal(a->delta, b->delta, sizeof a->delta));
  assert_true(bits_equal(&a->omega, &b->omega, sizeof a->omega));
  assert_int_equal(a->has_init, b->has_init);
  assert_true(bits_equal(a->init_q, b->init_q, sizeof a->init_q));
  assert_true(bits_equal(a->init_qd, b->init_qd, sizeof a->init_qd));
  assert_true(bits_equal(a->init_u, b->init_u, sizeof a->init_u));
  assert_true(bits_equal(a->init_z, b->init_z, sizeof a->init_z));
  assert_true(a->init_q_set == b->init_q_set && a->init_qd_set == b->init_qd_set);
  assert_true(a->init_u_set == b->init_u_set && a->init_z_set == b->init_z_set);
}

/* Defaults ------------------------------------------------------------------------------- */

static void test_defaults(void **state) {
  (void)state;
  nms_params p;
  nms_params_default(&p);
  /* oscillator map: 32 -> 22, each distinct used by 1 (trunk) or 2 (legs, hips) oscillators,
   * shoulders once */
  int uses[NMS_NOSC_DISTINCT + 1] = {0};
  for (int n = 1; n <= NMS_NOSC; n++) {
    int i = nms_osc_distinct(n);
    assert_in_range(i, 1, NMS_NOSC_DISTINCT);
    assert_int_equal(i % 2, n % 2); /* odd n = flexor side = odd distinct */
    uses[i]++;
  }
  for (int i = 1; i <= NMS_NOSC_DISTINCT; i++)
    assert_int_equal(uses[i], (i <= 10 || i >= 21) ? 1 : 2);
  assert_int_equal(nms_osc_distinct(17), 11);
  assert_int_equal(nms_osc_distinct(26), 18);
  assert_int_equal(nms_osc_distinct(29), 19);
  assert_int_equal(nms_osc_distinct(32), 22);
  for (int i = 1; i <= NMS_NOSC_DISTINCT; i++) {
    int ka = i >= 13 && i <= 16; /* knee and ankle */
    assert_true(p.p.tau[i - 1] == (ka ? 0.025 : 0.05));
    assert_true(p.p.tau2[i - 1] == (ka ? 0.3 : 0.6));
    assert_true(p.p.lambda[i - 1] == ((i % 2) ? 10.0 : -10.0));
  }
  assert_true(p.p.beta == 2.5 && p.p.u0 == 5.5);
  for (int i = 0; i <= NMS_NALPHA; i++) assert_true(p.p.alpha[i] == 0.0);
  for (int k = 0; k < NMS_NSEARCH; k++) {
    assert_int_equal(p.searched[k], 1);
    double v[NMS_NSEARCH];
    nms_params_to_vector(&p, v);
    assert_true(v[k] >= p.lo[k] && v[k] <= p.hi[k]);
  }
  assert_true(p.lo[0] == 0.005 && p.hi[0] == 0.5);                  /* tau */
  assert_true(p.lo[NMS_V_tau2] == 0.05 && p.hi[NMS_V_tau2] == 3.0); /* tau2 */
  assert_true(p.lo[NMS_V_lambda] == -200 && p.hi[NMS_V_lambda_last] == 200);
  assert_true(p.lo[NMS_V_beta] == 0.5 && p.hi[NMS_V_beta] == 5.0);
  assert_true(p.lo[NMS_V_u0] == 0.0 && p.hi[NMS_V_u0] == 20.0);
  assert_true(p.lo[NMS_V_alpha] == -50 && p.hi[NMS_V_alpha_last] == 50);
  /* delta: -2 inside the 16 pairs, -1 between the hip-flexion pairs like to like, else 0 */
  int nonzero = 0;
  for (int n = 1; n <= NMS_NOSC; n++)
    for (int m = 1; m <= NMS_NOSC; m++) {
      double d = p.delta[n][m];
      if (d != 0) nonzero++;
      int pair = (n + 1) / 2 == (m + 1) / 2 && n != m;
      int hip = (n == 11 && m == 17) || (n == 17 && m == 11) || (n == 12 && m == 18) ||
                (n == 18 && m == 12);
      assert_true(d == (pair ? -2.0 : hip ? -1.0 : 0.0));
    }
  assert_int_equal(nonzero, 32 + 4);
  assert_true(p.omega == 1e-10);
  assert_int_equal(p.has_init, 0);
  assert_true(p.init_q_set == 0 && p.init_z_set == 0);
  nms_error err;
  assert_int_equal(nms_params_check(&p, &err), 0);
}

/* Search vector -------------------------------------------------------------------------- */

static void test_vector(void **state) {
  (void)state;
  assert_int_equal(NMS_V_tau, 0);
  assert_int_equal(NMS_V_tau2, 22);
  assert_int_equal(NMS_V_lambda, 44);
  assert_int_equal(NMS_V_beta, 66);
  assert_int_equal(NMS_V_u0, 67);
  assert_int_equal(NMS_V_alpha, 68);
  assert_int_equal(NMS_V_alpha_last, 124);
  nms_params p;
  nms_params_default(&p);
  double v[NMS_NSEARCH], w[NMS_NSEARCH];
  for (int k = 0; k < NMS_NSEARCH; k++) v[k] = k + 0.5;
  nms_params_from_vector(&p, v);
  assert_true(p.p.tau[0] == 0.5);      /* 0 = tau_1 */
  assert_true(p.p.tau[21] == 21.5);    /* 21 = tau_22 */
  assert_true(p.p.tau2[0] == 22.5);    /* 22 = tau2_1 */
  assert_true(p.p.lambda[0] == 44.5);  /* 44 = lambda_1 */
  assert_true(p.p.lambda[21] == 65.5); /* 65 = lambda_22 */
  assert_true(p.p.beta == 66.5);
  assert_true(p.p.u0 == 67.5);
  assert_true(p.p.alpha[1] == 68.5);   /* 68 = alpha_1 */
  assert_true(p.p.alpha[57] == 124.5); /* 124 = alpha_57 */
  assert_true(p.p.alpha[0] == 0.0);    /* unused */
  assert_int_equal(nms_params_to_vector(&p, w), NMS_NSEARCH);
  assert_memory_equal(v, w, sizeof v);
  /* from_vector(to_vector(p)) with random values is the identity */
  uint64_t s = 12345;
  for (int k = 0; k < NMS_NSEARCH; k++) v[k] = test_rand(&s, -1e3, 1e3);
  nms_params q;
  nms_params_default(&q);
  nms_params_from_vector(&q, v);
  nms_params_to_vector(&q, w);
  assert_memory_equal(v, w, sizeof v);
  nms_params r = q;
  nms_params_from_vector(&r, w);
  assert_memory_equal(&r.p, &q.p, sizeof r.p);

  char buf[32];
  assert_string_equal(nms_param_name(0, buf, sizeof buf), "tau_1");
  assert_string_equal(nms_param_name(21, buf, sizeof buf), "tau_22");
  assert_string_equal(nms_param_name(22, buf, sizeof buf), "tau2_1");
  assert_string_equal(nms_param_name(44, buf, sizeof buf), "lambda_1");
  assert_string_equal(nms_param_name(66, buf, sizeof buf), "beta");
  assert_string_equal(nms_param_name(67, buf, sizeof buf), "u0");
  assert_string_equal(nms_param_name(68, buf, sizeof buf), "alpha_1");
  assert_string_equal(nms_param_name(79, buf, sizeof buf), "alpha_12");
  assert_string_equal(nms_param_name(124, buf, sizeof buf), "alpha_57");
  assert_null(nms_param_name(125, buf, sizeof buf));
  assert_null(nms_param_name(-1, buf, sizeof buf));
  for (int k = 0; k < NMS_NSEARCH; k++)
    assert_int_equal(nms_param_index(nms_param_name(k, buf, sizeof buf)), k);
  assert_int_equal(nms_param_index("tau_23"), -1);
  assert_int_equal(nms_param_index("tau_03"), -1);
  assert_int_equal(nms_param_index("beta_1"), -1);
  assert_int_equal(nms_param_index("alpha"), -1);
  char d[320];
  assert_non_null(strstr(nms_param_describe(10, d, sizeof d),
                         "osc 11, 17 (q11, q16): hip flexion, flexor side"));
  assert_non_null(strstr(nms_param_describe(68 + 22, d, sizeof d), "alpha_24"));
  assert_non_null(strstr(nms_param_describe(68 + 22, d, sizeof d), "1/rad^3"));
}

/* Round trip ----------------------------------------------------------------------------- */

static void random_params(nms_params *p, uint64_t *s) {
  nms_params_default(p);
  double v[NMS_NSEARCH];
  for (int k = 0; k < NMS_NSEARCH; k++) {
    if (test_rand(s, 0, 1) < 0.2) { /* non-default bounds on a fifth */
      double lo = p->lo[k], hi = p->hi[k];
      p->lo[k] = lo + (hi - lo) * test_rand(s, 0, 0.3);
      p->hi[k] = hi - (hi - lo) * test_rand(s, 0, 0.3);
    }
    v[k] = test_rand(s, p->lo[k], p->hi[k]);
    if (test_rand(s, 0, 1) < 0.1) p->searched[k] = 0;
  }
  v[NMS_V_alpha + 2] = 5e-324; /* subnormal */
  v[NMS_V_alpha + 3] = -0.0;   /* sign of zero */
  v[NMS_V_alpha + 4] = 1e-300;
  v[NMS_V_lambda] = -199.99999999999997; /* inside the default bounds, which lambda_1 keeps */
  p->lo[NMS_V_lambda] = -200.0;
  p->hi[NMS_V_lambda] = 200.0;
  nms_params_from_vector(p, v);
  /* all alpha fixed, to exercise the family line */
  for (int k = NMS_V_alpha; k <= NMS_V_alpha_last; k++) p->searched[k] = 0;
  /* all tau2 with the same non-default bounds */
  for (int k = NMS_V_tau2; k <= NMS_V_tau2_last; k++) {
    p->lo[k] = 0.1;
    p->hi[k] = 2.0 + 1.0 / 3.0;
    p->p.tau2[k - NMS_V_tau2] = test_rand(s, 0.1, 2.0);
  }
  for (int j = 0; j < 20; j++) {
    int n = 1 + (int)test_rand(s, 0, NMS_NOSC), m = 1 + (int)test_rand(s, 0, NMS_NOSC);
    if (n != m) p->delta[n][m] = test_rand(s, -3, 3);
  }
  p->delta[3][4] = -0.0;
  p->delta[1][5] = -0.0; /* differs from the default +0 only in its bits */
  p->delta[1][2] = 0.0;  /* a default connection removed */
  p->omega = test_rand(s, 0, 1e-9);
  p->has_init = 1;
  for (int i = 1; i <= NMS_NQ; i++)
    if (i % 3) {
      p->init_q[i] = test_rand(s, -1, 1);
      p->init_q_set |= (uint64_t)1 << i;
    }
  p->init_qd[25] = test_rand(s, -1, 1);
  p->init_qd_set |= (uint64_t)1 << 25;
  for (int i = 1; i <= NMS_NOSC; i++) {
    p->init_u[i] = test_rand(s, -5, 5);
    p->init_z[i] = test_rand(s, 0, 5);
  }
  p->init_u_set = p->init_z_set = ((((uint64_t)1 << 32) - 1) << 1);
}

static void test_roundtrip(void **state) {
  fixture *fx = *state;
  uint64_t s = 0x9e3779b97f4a7c15ULL;
  for (int rep = 0; rep < 20; rep++) {
    nms_params a, b, c;
    random_params(&a, &s);
    char path[128], path2[128];
    snprintf(path, sizeof path, "%s/rt%d.par", fx->dir, rep);
    snprintf(path2, sizeof path2, "%s/rt%d_again.par", fx->dir, rep);
    nms_error err = {0};
    if (nms_params_write(path, &a, &err)) fail_msg("write: %s", err.msg);
    if (nms_params_read(path, &b, &err)) fail_msg("read: %s", err.msg);
    assert_params_equal(&a, &b);
    /* writing what was read gives the same bytes */
    if (nms_params_write(path2, &b, &err)) fail_msg("write: %s", err.msg);
    char *t1 = slurp_or_null(path), *t2 = slurp_or_null(path2);
    assert_non_null(t1);
    assert_non_null(t2);
    assert_string_equal(t1, t2);
    if (rep == 0) {
      assert_non_null(strstr(t1, "fixed alpha_*\n"));
      assert_non_null(strstr(t1, "bounds tau2_* 0.10000000000000001 2.3333333333333335\n"));
      assert_non_null(strstr(t1, "delta_1_2 0\n"));
      assert_non_null(strstr(t1, "delta_3_4 -0\n"));
      assert_non_null(strstr(t1, "delta_1_5 -0\n"));
      assert_non_null(strstr(t1, "alpha_3 4.9406564584124654e-324"));
    }
    free(t1);
    free(t2);
    /* defaults only: no delta, bounds, fixed or init lines */
    nms_params_default(&a);
    if (nms_params_write(path, &a, &err)) fail_msg("write: %s", err.msg);
    if (nms_params_read(path, &c, &err)) fail_msg("read: %s", err.msg);
    assert_params_equal(&a, &c);
    t1 = slurp_or_null(path);
    assert_null(strstr(t1, "\ndelta_"));
    assert_null(strstr(t1, "\nbounds"));
    assert_null(strstr(t1, "\nfixed"));
    assert_null(strstr(t1, "\ninit_"));
    free(t1);
  }
  /* no temporary file is left behind: every entry ends in .par */
  DIR *dir = opendir(fx->dir);
  assert_non_null(dir);
  int nfile = 0;
  for (struct dirent *de; (de = readdir(dir));) {
    if (de->d_name[0] == '.' && (!de->d_name[1] || !strcmp(de->d_name, ".."))) continue;
    size_t n = strlen(de->d_name);
    if (n < 4 || strcmp(de->d_name + n - 4, ".par")) fail_msg("left behind: %s", de->d_name);
    nfile++;
  }
  closedir(dir);
  assert_int_equal(nfile, 40);
}

static void test_write_refuses(void **state) {
  fixture *fx = *state;
  nms_params p;
  nms_params_default(&p);
  nms_error err = {0};
  char path[128];
  snprintf(path, sizeof path, "%s/refused.par", fx->dir);
  p.p.tau[2] = 0.9; /* searched, outside [0.005, 0.5] */
  assert_int_equal(nms_params_write(path, &p, &err), -1);
  assert_int_equal(err.code, NMS_ERR_INPUT);
  assert_non_null(strstr(err.msg, "tau_3"));
  assert_int_equal(access(path, F_OK), -1);
  p.searched[2] = 0; /* fixed: fine */
  assert_int_equal(nms_params_write(path, &p, &err), 0);
  nms_params q;
  assert_int_equal(nms_params_read(path, &q, &err), 0);
  assert_params_equal(&p, &q);
  p.has_init = 1; /* no init bit set */
  assert_int_equal(nms_params_write(path, &p, &err), -1);
  assert_non_null(strstr(err.msg, "has_init"));
  p.has_init = 0;
  assert_int_equal(nms_params_write("/nonexistent_dir_nms/x.par", &p, &err), -1);
  assert_non_null(strstr(err.msg, "/nonexistent_dir_nms/x.par"));
}

/* Reader --------------------------------------------------------------------------------- */

static void test_comments_blank(void **state) {
  fixture *fx = *state;
  char path[128];
  put_file(fx, "comments.par",
           "# a comment line\n"
           "\n"
           "   \t\n"
           "tau_3 0.125   # after the value\n"
           "\ttau2_4\t0.75\t\n"
           "beta 3#no space before the hash\n"
           "    # indented comment\n"
           "u0 7.25\r\n"
           "lambda_22 -12.5e0\n"
           "alpha_57 1e-3\n"
           "delta_2_1 -1.5\n"
           "delta_11_17 0\n"
           "omega 2e-9\n"
           "fixed lambda_22 # comment after a control\n"
           "bounds u0 1 10\n"
           "# last line without a newline\n"
           "alpha_1 -0.5",
           path, sizeof path);
  nms_params p, d;
  nms_params_default(&d);
  nms_error err = {0};
  if (nms_params_read(path, &p, &err)) fail_msg("%s", err.msg);
  assert_true(p.p.tau[2] == 0.125 && p.p.tau2[3] == 0.75 && p.p.beta == 3.0 && p.p.u0 == 7.25);
  assert_true(p.p.lambda[21] == -12.5 && p.p.alpha[57] == 1e-3 && p.p.alpha[1] == -0.5);
  assert_true(p.delta[2][1] == -1.5 && p.delta[1][2] == -2.0 && p.delta[11][17] == 0.0);
  assert_true(p.delta[17][11] == -1.0);
  assert_true(p.omega == 2e-9);
  assert_int_equal(p.searched[NMS_V_lambda_last], 0);
  assert_true(p.lo[NMS_V_u0] == 1.0 && p.hi[NMS_V_u0] == 10.0);
  /* everything else is the default */
  assert_true(p.p.tau[0] == d.p.tau[0] && p.p.tau[12] == d.p.tau[12] && p.p.alpha[2] == 0.0);
  assert_int_equal(p.has_init, 0);
  /* an empty file gives the defaults */
  put_file(fx, "empty.par", "", path, sizeof path);
  assert_int_equal(nms_params_read(path, &p, &err), 0);
  assert_params_equal(&p, &d);
}

typedef struct {
  const char *text;
  int line;
  const char *field;
  const char *what;
} bad_case;

static void test_errors(void **state) {
  fixture *fx = *state;
  static const bad_case cases[] = {
      {"beta 2\nfoo 1\n", 2, "foo", "unknown name"},
      {"tau 0.1\n", 1, "tau", "unknown name"},
      {"tau_03 0.1\n", 1, "tau_03", "unknown name"},
      {"delta_3 -1\n", 1, "delta_3", "unknown name"},
      {"# c\ntau_3 0.1\n\ntau_3 0.2\n", 4, "tau_3", "duplicate"},
      {"omega 1\nomega 1\n", 2, "omega", "duplicate"},
      {"delta_1_2 -1\ndelta_1_2 -1\n", 2, "delta_1_2", "duplicate"},
      {"beta\n", 1, "beta", "missing value"},
      {"beta   # the value is only in a comment\n", 1, "beta", "missing value"},
      {"tau_3 abc\n", 1, "tau_3", "'abc' is not a number"},
      {"tau_3 0.1x\n", 1, "tau_3", "'0.1x' is not a number"},
      {"u0 nan\n", 1, "u0", "'nan' is not a finite number"},
      {"u0 -inf\n", 1, "u0", "'-inf' is not a finite number"},
      {"u0 1e999\n", 1, "u0", "'1e999' is not a finite number"},
      {"beta 2 3\n", 1, "beta", "unexpected '3' after the value"},
      {"tau_1 -0.1\n", 1, "tau_1", "is not > 0"},
      {"omega -1\n", 1, "omega", "negative"},
      {"tau_23 0.1\n", 1, "tau_23", "index 23 is out of range 1..22"},
      {"tau_0 0.1\n", 1, "tau_0", "index 0 is out of range 1..22"},
      {"alpha_58 1\n", 1, "alpha_58", "index 58 is out of range 1..57"},
      {"delta_33_1 -1\n", 1, "delta_33_1", "index 33 is out of range 1..32"},
      {"delta_1_33 -1\n", 1, "delta_1_33", "index 33 is out of range 1..32"},
      {"delta_5_5 -1\n", 1, "delta_5_5", "out of range"},
      {"init_q_26 0\n", 1, "init_q_26", "index 26 is out of range 1..25"},
      {"init_u_33 0\n", 1, "init_u_33", "index 33 is out of range 1..32"},
      {"init_x_1 0\n", 1, "init_x_1", "unknown name"},
      {"tau_* 0.1\n", 1, "tau_*", "pattern"},
      {"bounds beta 3 2\n", 1, "bounds beta", "LO 3 is not below HI 2"},
      {"bounds beta 2 2\n", 1, "bounds beta", "is not below"},
      {"bounds beta x 4\n", 1, "bounds beta", "'x' is not a number"},
      {"bounds beta 1 nan\n", 1, "bounds beta", "not a finite number"},
      {"bounds beta 1\n", 1, "bounds beta", "missing value HI"},
      {"bounds beta\n", 1, "bounds beta", "missing values LO HI"},
      {"bounds\n", 1, "bounds", "missing parameter name"},
      {"bounds beta 1 4 5\n", 1, "bounds beta", "unexpected '5'"},
      {"bounds beta 3 4\n", 1, "bounds beta", "2.5 (the default), is outside [3, 4]"},
      {"bounds tau_* 0.01 1\ntau_3 2\n", 1, "bounds tau_*", "the value of tau_3, 2 (line 2)"},
      {"tau_3 0.9\n", 1, "tau_3", "outside the default search bounds"},
      {"bounds tau_* 0.01 1\nbounds tau_3 0.2 0.3\n", 2, "bounds tau_3", "outside [0.2, 0.3]"},
      {"bounds tau_23 0.1 0.2\n", 1, "bounds tau_23", "out of range"},
      {"bounds omega 0 1\n", 1, "bounds omega", "not a search parameter"},
      {"bounds tau_* 0 1\n", 1, "bounds tau_*", "LO 0 is not > 0 for tau_1"},
      {"bounds tau_3 0.01 1\nbounds tau_3 0.01 1\n", 2, "bounds tau_3", "duplicate"},
      {"bounds tau* 0.01 1\nbounds tau_* 0.01 1\n", 2, "bounds tau_*", "duplicate"},
      {"fixed nothing_*\n", 1, "fixed nothing_*", "matches no search parameter"},
      {"fixed al*pha\n", 1, "fixed al*pha", "'*' may only end the name"},
      {"fixed alpha_*\nfixed alpha_3\n", 2, "fixed alpha_3", "duplicate"},
      {"fixed beta u0\n", 1, "fixed beta", "unexpected 'u0'"},
      {"fixed\n", 1, "fixed", "missing parameter name"},
      {"state_file\n", 1, "state_file", "missing value"},
      {"state_file a b\n", 1, "state_file", "unexpected 'b'"},
  };
  const int ncase = (int)(sizeof cases / sizeof cases[0]);
  for (int i = 0; i < ncase; i++) {
    char name[32], path[128], want[160];
    snprintf(name, sizeof name, "bad%02d.par", i);
    put_file(fx, name, cases[i].text, path, sizeof path);
    nms_params p;
    nms_params_default(&p);
    p.p.beta = 42.0; /* sentinel: left unchanged on error */
    nms_error err = {0};
    if (nms_params_read(path, &p, &err) != -1) fail_msg("case %d (%s): accepted", i, cases[i].text);
    assert_int_equal(err.code, NMS_ERR_INPUT);
    assert_true(p.p.beta == 42.0);
    snprintf(want, sizeof want, "%s:%d: field '%s': ", path, cases[i].line, cases[i].field);
    if (!strstr(err.msg, want) || !strstr(err.msg, cases[i].what))
      fail_msg("case %d: message \"%s\"\n  expected \"%s\" and \"%s\"", i, err.msg, want,
               cases[i].what);
  }
  /* the example of the brief, literally */
  char path[128];
  put_file(fx, "x.par", "beta 2.5\n\n\n\n\n\n\n\n\n\n\ntau_3 abc\n", path, sizeof path);
  nms_params p;
  nms_error err = {0};
  assert_int_equal(nms_params_read(path, &p, &err), -1);
  char want[200];
  snprintf(want, sizeof want, "%s:12: field 'tau_3': 'abc' is not a number", path);
  assert_string_equal(err.msg, want);
  /* a file that cannot be opened */
  snprintf(path, sizeof path, "%s/no_such.par", fx->dir);
  assert_int_equal(nms_params_read(path, &p, &err), -1);
  assert_int_equal(err.code, NMS_ERR_INPUT);
  assert_non_null(strstr(err.msg, path));
  assert_non_null(strstr(err.msg, "cannot open"));
}

static void test_patterns(void **state) {
  fixture *fx = *state;
  char path[128];
  put_file(fx, "pat.par",
           "bounds tau_3 0.02 0.2   # exact name wins over the pattern, whatever the order\n"
           "bounds tau_* 0.01 1\n"
           "fixed alpha_*\n"
           "bounds alpha_24 -1 1\n"
           "fixed beta\n"
           "bounds lambda_1* -100 100\n" /* lambda_1, lambda_10..lambda_19 */
           "tau_5 0.9\n",                /* inside the new bounds */
           path, sizeof path);
  nms_params p;
  nms_error err = {0};
  if (nms_params_read(path, &p, &err)) fail_msg("%s", err.msg);
  for (int i = 1; i <= 22; i++) {
    int k = NMS_V_tau + i - 1;
    assert_true(p.lo[k] == (i == 3 ? 0.02 : 0.01) && p.hi[k] == (i == 3 ? 0.2 : 1.0));
    assert_true(p.lo[NMS_V_tau2 + i - 1] == 0.05 &&
                p.hi[NMS_V_tau2 + i - 1] == 3.0); /* not tau_* */
    int l1 = i == 1 || (i >= 10 && i <= 19);
    assert_true(p.lo[NMS_V_lambda + i - 1] == (l1 ? -100 : -200));
  }
  assert_true(p.p.tau[4] == 0.9);
  for (int k = 0; k < NMS_NSEARCH; k++)
    assert_int_equal(p.searched[k], !(k >= NMS_V_alpha || k == NMS_V_beta));
  assert_true(p.lo[NMS_V_alpha + 23] == -1 && p.hi[NMS_V_alpha + 23] == 1); /* alpha_24 */
  assert_true(p.lo[NMS_V_alpha + 22] == -50);                               /* alpha_23 */

  put_file(fx, "pat2.par", "bounds tau* 0.01 2\nfixed *\n", path, sizeof path);
  if (nms_params_read(path, &p, &err)) fail_msg("%s", err.msg);
  for (int k = 0; k < NMS_NSEARCH; k++) {
    assert_int_equal(p.searched[k], 0);
    if (k < NMS_V_lambda)
      assert_true(p.lo[k] == 0.01 && p.hi[k] == 2);
    else
      assert_true(p.hi[k] != 2);
  }
  /* a fixed parameter may lie outside the default bounds, not outside explicit ones */
  put_file(fx, "pat3.par", "fixed tau_3\ntau_3 0.9\nlambda_2 -300\nfixed lambda_*\n", path,
           sizeof path);
  if (nms_params_read(path, &p, &err)) fail_msg("%s", err.msg);
  assert_true(p.p.tau[2] == 0.9 && p.p.lambda[1] == -300 && p.searched[2] == 0);
}

static void test_state_file(void **state) {
  fixture *fx = *state;
  char path[128], spath[128];
  /* the state file lies beside the .par file, in a directory that is not the cwd */
  put_file(fx, "run/init.state",
           "# state picked from the middle of a walk\n"
           "init_q_1 0.25\n"
           "init_q_23 1.5   # qx\n"
           "init_q_25 0.93\n"
           "init_qd_23 1.39\n"
           "init_u_1 0.5\n"
           "init_u_32 -0.75\n"
           "init_z_7 0.125\n",
           spath, sizeof spath);
  put_file(fx, "run/walk.par", "beta 3\nstate_file init.state\n", path, sizeof path);
  nms_params p;
  nms_error err = {0};
  if (nms_params_read(path, &p, &err)) fail_msg("%s", err.msg);
  assert_int_equal(p.has_init, 1);
  assert_true(p.p.beta == 3.0);
  assert_true(p.init_q[1] == 0.25 && p.init_q[23] == 1.5 && p.init_q[25] == 0.93 &&
              p.init_q[2] == 0);
  assert_true(p.init_qd[23] == 1.39 && p.init_u[1] == 0.5 && p.init_u[32] == -0.75 &&
              p.init_z[7] == 0.125);
  assert_true(p.init_q_set == (((uint64_t)1 << 1) | ((uint64_t)1 << 23) | ((uint64_t)1 << 25)));
  assert_true(p.init_qd_set == ((uint64_t)1 << 23));
  assert_true(p.init_u_set == (((uint64_t)1 << 1) | ((uint64_t)1 << 32)));
  assert_true(p.init_z_set == ((uint64_t)1 << 7));
  assert_string_equal(p.state_file, spath);

  /* a subdirectory, relative to the .par file */
  put_file(fx, "run/states/s2.state", "init_z_32 2\n", spath, sizeof spath);
  put_file(fx, "run/walk2.par", "state_file states/s2.state\n", path, sizeof path);
  if (nms_params_read(path, &p, &err)) fail_msg("%s", err.msg);
  assert_true(p.has_init == 1 && p.init_z[32] == 2.0 && p.init_z_set == ((uint64_t)1 << 32));
  assert_true(p.init_q_set == 0 && p.init_u_set == 0);

  /* written back, the state is inline and reads the same */
  char wpath[128];
  snprintf(wpath, sizeof wpath, "%s/run/written.par", fx->dir);
  assert_int_equal(nms_params_write(wpath, &p, &err), 0);
  nms_params q;
  assert_int_equal(nms_params_read(wpath, &q, &err), 0);
  assert_params_equal(&p, &q);
  assert_string_equal(q.state_file, "");

  /* inline */
  put_file(fx, "inline.par", "init_q_24 -0.5\ninit_qd_1 0.1\n", path, sizeof path);
  if (nms_params_read(path, &p, &err)) fail_msg("%s", err.msg);
  assert_true(p.has_init == 1 && p.init_q[24] == -0.5 && p.init_qd[1] == 0.1);
  assert_true(p.init_q_set == ((uint64_t)1 << 24) && p.init_qd_set == 2);

  /* errors: name the right file, line and field */
  struct {
    const char *par, *state, *file, *field, *what;
    int line;
  } bad[] = {
      {"state_file missing.state\n", NULL, "par", "state_file", "cannot open the state file", 1},
      {"state_file e1.state\n", "init_q_1 0\nbeta 2\n", "state", "beta", "only init_* lines", 2},
      {"state_file e2.state\n", "state_file other\n", "state", "state_file", "only init_* lines",
       1},
      {"state_file e3.state\n", "init_q_1 0\ninit_q_1 1\n", "state", "init_q_1", "duplicate", 2},
      {"state_file e4.state\n", "init_q_99 0\n", "state", "init_q_99", "out of range", 1},
      {"state_file e5.state\n", "init_u_1 x\n", "state", "init_u_1", "is not a number", 1},
      {"state_file e6.state\n", "# nothing\n", "par", "state_file", "has no init_* lines", 1},
      {"state_file e7.state\ninit_q_1 0\n", "init_q_2 0\n", "par", "init_q_1", "exclude each other",
       2},
      {"init_q_1 0\nstate_file e8.state\n", "init_q_2 0\n", "par", "state_file",
       "exclude each other", 2},
      {"state_file e9.state\nstate_file e9.state\n", "init_q_2 0\n", "par", "state_file",
       "duplicate", 2},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    char name[64], want[300];
    snprintf(name, sizeof name, "sdir/e%zu.par", i);
    put_file(fx, name, bad[i].par, path, sizeof path);
    if (bad[i].state) {
      snprintf(name, sizeof name, "sdir/e%zu.state", i);
      put_file(fx, name, bad[i].state, spath, sizeof spath);
    } else {
      snprintf(spath, sizeof spath, "%s/sdir/missing.state", fx->dir);
    }
    if (nms_params_read(path, &p, &err) != -1) fail_msg("state case %zu accepted", i);
    assert_int_equal(err.code, NMS_ERR_INPUT);
    snprintf(want, sizeof want, "%s:%d: field '%s': ", strcmp(bad[i].file, "par") ? spath : path,
             bad[i].line, bad[i].field);
    if (!strstr(err.msg, want) || !strstr(err.msg, bad[i].what))
      fail_msg("state case %zu: \"%s\"\n  expected \"%s\" and \"%s\"", i, err.msg, want,
               bad[i].what);
    if (!bad[i].state) assert_non_null(strstr(err.msg, spath)); /* names the missing file */
  }
}

/* The shipped file and the generated docs ----------------------------------------------- */

static void test_default_par(void **state) {
  (void)state;
  if (access("params/taga.par", R_OK)) skip();
  nms_params p, d;
  nms_error err = {0};
  if (nms_params_read("params/taga.par", &p, &err)) fail_msg("%s", err.msg);
  nms_params_default(&d);
  assert_params_equal(&p, &d);
  /* it lists every search parameter and the default delta entries */
  char *t = slurp_or_null("params/taga.par");
  char line[64];
  for (int k = 0; k < NMS_NSEARCH; k++) {
    char nm[32];
    snprintf(line, sizeof line, "\n%s ", nms_param_name(k, nm, sizeof nm));
    if (!strstr(t, line)) fail_msg("params/taga.par lacks %s", nm);
  }
  for (int n = 1; n <= NMS_NOSC; n++)
    for (int m = 1; m <= NMS_NOSC; m++)
      if (d.delta[n][m] != 0) {
        snprintf(line, sizeof line, "\ndelta_%d_%d ", n, m);
        if (!strstr(t, line)) fail_msg("params/taga.par lacks delta_%d_%d", n, m);
      }
  free(t);
}

#define DOC "docs/parameters.md"
#define BEGIN_MARK "<!-- BEGIN generated: build/tests/test_params --markdown -->\n"
#define END_MARK "<!-- END generated -->\n"

static void test_markdown_doc(void **state) {
  (void)state;
  char *gen = NULL;
  size_t len = 0;
  FILE *m = open_memstream(&gen, &len);
  assert_int_equal(nms_params_markdown(m), 0);
  fclose(m);
  assert_non_null(strstr(gen, "| 66 | `beta` | 2.5 | [0.5, 5] |"));
  assert_non_null(strstr(gen, "| 124 | `alpha_57` |"));
  char *doc = slurp_or_null(DOC);
  if (!doc) {
    free(gen);
    skip();
  }
  char *b = strstr(doc, BEGIN_MARK), *e = b ? strstr(b, END_MARK) : NULL;
  if (!b || !e) fail_msg(DOC " lacks the markers of the generated section");
  b += strlen(BEGIN_MARK);
  *e = '\0';
  if (strcmp(b, gen))
    fail_msg(DOC ": the generated section is out of date; regenerate it (see the doc)");
  free(doc);
  free(gen);
}

int main(int argc, char **argv) {
  if (argc > 1 && !strcmp(argv[1], "--markdown")) return nms_params_markdown(stdout) ? 1 : 0;
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_defaults),       cmocka_unit_test(test_vector),
      cmocka_unit_test(test_roundtrip),      cmocka_unit_test(test_write_refuses),
      cmocka_unit_test(test_comments_blank), cmocka_unit_test(test_errors),
      cmocka_unit_test(test_patterns),       cmocka_unit_test(test_state_file),
      cmocka_unit_test(test_default_par),    cmocka_unit_test(test_markdown_doc),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
