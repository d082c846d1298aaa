/* Energy (A11-A13) and the criterion (eq. 1-3): rates by hand for isometric, shortening and
 * lengthening muscles, and S, D, C of a whole run recomputed from its .sto outputs. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "energy.h"
#include "io/sto.h"
#include "model.h"
#include "muscle.h"
#include "testutil.h"

static void test_rates_by_hand(void **st) {
  /* w = 0.5 kg, A = 0.002 m^2, s = 0.4, f_L = 0.9, F = 300 N */
  nms_energy_rate iso = energy_muscle_rate(0.5, 0.002, 0.4, 0.9, 0.0, 300);
  assert_close(iso.activation_W, 0.1 * 0.5 * 0.4, 1e-15);        /* 0.02 W */
  assert_close(iso.maintenance_W, 40.0 * 0.5 * 0.9 * 0.4, 1e-12); /* 7.2 W */
  assert_close(iso.shortening_W, 0.0, 0.0);
  assert_close(iso.work_W, 0.0, 0.0);
  /* shortening at 0.2 m/s: E_S = 0.2 * 0.25 * A eta f_L s = 0.2*0.25*0.002*5e5*0.9*0.4 = 18 W,
   * E_W = 0.2 * 300 = 60 W */
  nms_energy_rate sh = energy_muscle_rate(0.5, 0.002, 0.4, 0.9, -0.2, 300);
  assert_close(sh.shortening_W, 18.0, 1e-12);
  assert_close(sh.work_W, 60.0, 1e-12);
  assert_close(sh.maintenance_W, 7.2, 1e-12);
  /* lengthening: no shortening heat, no positive work (A11 sets both to 0) */
  nms_energy_rate le = energy_muscle_rate(0.5, 0.002, 0.4, 0.9, 0.2, 300);
  assert_close(le.shortening_W, 0.0, 0.0);
  assert_close(le.work_W, 0.0, 0.0);
  assert_close(le.activation_W + le.maintenance_W, 7.22, 1e-12);
  /* A13 for 68 kg: 0.685 * 68 + 29.8 = 76.38 W */
  assert_close(energy_basal_rate(68.0), 76.38, 1e-12);
}

static long read_sto(const char *dir, const char *name, int *ncol, char ***names, double **data) {
  char path[512];
  nms_error err;
  snprintf(path, sizeof path, "%s/%s.sto", dir, name);
  long n = sto_read(path, ncol, names, data, &err);
  if (n < 0) fail_msg("%s", err.msg);
  return n;
}

static int col(char **names, int ncol, const char *name) {
  for (int c = 0; c < ncol; c++)
    if (!strcmp(names[c], name)) return c;
  fail_msg("no column %s", name);
  return -1;
}

static double json_number(const char *text, const char *key) {
  char k[128];
  snprintf(k, sizeof k, "\"%s\":", key);
  const char *p = strstr(text, k);
  if (!p) fail_msg("summary.json lacks %s", key);
  p += strlen(k);
  while (*p == ' ' || *p == '\t') p++;
  if (!strncmp(p, "null", 4)) return NAN;
  return strtod(p, NULL);
}

/* a run with outputs at every step: S (eq. 2), D (eq. 3) and C (eq. 1) from the columns */
static void test_criterion_from_outputs(void **st) {
  char dir[] = "/tmp/nmsgait_energy_XXXXXX";
  assert_non_null(mkdtemp(dir));
  char cmd[1024];
  /* a push forward makes the body travel, so that S is defined */
  const char *bin = getenv("NMSGAIT_BIN") ? getenv("NMSGAIT_BIN") : "build/nmsgait";
  snprintf(cmd, sizeof cmd,
           "%s simulate --params params/taga.par --duration 0.3 --output-rate 2500 --push t=0,dur=0.3,fx=150 "
           "--out %s > /dev/null", bin, dir);
  assert_int_equal(system(cmd), 0);
  nms_error err;
  nms_model *m = nms_model_load(TEST_MODEL, &err);
  assert_non_null(m);
  int nm, nc;
  char **mn, **cn;
  double *md, *cd;
  long rows = read_sto(dir, "muscles", &nm, &mn, &md);
  long rows_c = read_sto(dir, "coordinates", &nc, &cn, &cd);
  assert_int_equal(rows, rows_c);
  assert_true(rows > 10);
  const double h = md[nm] - md[0];
  assert_close(h, 0.0004, 1e-12);
  double energy = 0, tension = 0;
  for (long r = 0; r + 1 < rows; r++) { /* the run integrates over steps 0..N-1 */
    double rate = energy_basal_rate(m->mass_kg);
    for (int i = 0; i < m->nmuscle; i++) {
      char nm_[160];
      const nms_muscle *mu = &m->muscle[i];
      snprintf(nm_, sizeof nm_, "%s_force", mu->name);
      int cf = col(mn, nm, nm_);
      double F = md[r * nm + cf], s = md[r * nm + cf + 1], L = md[r * nm + cf + 2], v = md[r * nm + cf + 3];
      nms_energy_rate e = energy_muscle_rate(mu->mass_kg, mu->pcsa_m2, s, muscle_fl(L / mu->rest_length_m), v, F);
      rate += e.activation_W + e.maintenance_W + e.shortening_W + e.work_W;
      if (r > 0) {
        double Fd = (F - md[(r - 1) * nm + cf]) / h / mu->pcsa_m2;
        tension += Fd * Fd * h;
      }
    }
    energy += rate * h;
  }
  int cx = col(cn, nc, "pelvis_tx");
  double dist = cd[(rows - 1) * nc + cx] - cd[cx];
  double T = cd[(rows - 1) * nc] - cd[0];
  double S = energy / (NMS_GRAVITY * m->mass_kg * dist), D = tension / T;
  char path[600], text[16384];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  FILE *f = fopen(path, "r");
  size_t n = fread(text, 1, sizeof text - 1, f);
  text[n] = 0;
  fclose(f);
  printf("  from the outputs: S = %.6g, D = %.6g over %.3f m, %.3f s\n", S, D, dist, T);
  assert_true(dist > 0.01);
  assert_close(json_number(text, "specific_power"), S, 1e-6 * S);
  assert_close(json_number(text, "tension_rate"), D, 1e-6 * D + 1e-9);
  double omega = json_number(text, "omega");
  double C = json_number(text, "criterion");
  assert_close(C, 1.0 / (S + omega * D), 1e-6 * C);
  sto_free_names(mn, nm);
  sto_free_names(cn, nc);
  free(md);
  free(cd);
  nms_model_free(m);
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  assert_int_equal(system(cmd), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rates_by_hand),
      cmocka_unit_test(test_criterion_from_outputs),
  };
  return cmocka_run_group_tests_name("energy", tests, NULL, NULL);
}
