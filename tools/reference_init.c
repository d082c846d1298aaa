/* reference_init: an initial state from measured walking (data/gait-reference), for the
 * search's first generations: the joint angles and rates of the reference at a cycle phase,
 * the pelvis moving forward at a given speed, lowered until the lower foot rests on its
 * springs.  Prints init_* lines for a .par file.
 *
 *   reference_init [--model FILE] [--kinematics CSV] [--phase PCT] [--speed M_S]
 *                  [--cycle-time S] [--params FILE] [--fit DIR --write OUT.par]
 *
 * With --params, also the oscillator states: the rhythm generator of that file run alone (no
 * feedback) for 30 s from a start that favours the right flexor and the left extensor
 * neurons, so that the two legs' pairs settle in antiphase; the state printed is the one
 * where the right hip extensor neuron's output peaks (the right leg in stance, as at right
 * heel strike).
 *
 * With --fit DIR --write OUT.par, writes a whole parameter file instead: --params's values
 * with the initial body state above and the legs' rhythm fitted to the measured moments in DIR
 * (fit_cpg below).
 *
 * Signs (data/gait-reference/SOURCES.md -> docs/model.md): pelvis_tilt + = posterior, ours
 * q3 + = anterior, so q3 = -tilt; list and rotation and lumbar bending/rotation keep their
 * sign; hips, knees and ankles keep their sign.  The lumbar extension is left at 0 (the
 * reference is relative to another model's neutral frame). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "body.h"
#include "controller.h"
#include "cpg.h"
#include "io/params.h"
#include "model.h"

#define MAXROW 128
#define MAXCOL 32

static int read_csv(const char *path, char names[MAXCOL][48], int *ncol, double rows[MAXROW][MAXCOL]) {
  FILE *f = fopen(path, "r");
  if (!f) return -1;
  char line[4096];
  int n = 0;
  if (!fgets(line, sizeof line, f)) return -1;
  char *save, *tok = strtok_r(line, ",\r\n", &save);
  *ncol = 0;
  while (tok && *ncol < MAXCOL) {
    snprintf(names[(*ncol)++], 48, "%s", tok);
    tok = strtok_r(NULL, ",\r\n", &save);
  }
  while (n < MAXROW && fgets(line, sizeof line, f)) {
    char *p = line;
    for (int c = 0; c < *ncol; c++) {
      char *end;
      rows[n][c] = strtod(p, &end);
      if (end == p) rows[n][c] = NAN; /* a blank cell: no data (moments_3d_partial.csv) */
      p = end;
      if (*p == ',') p++;
    }
    n++;
  }
  fclose(f);
  return n;
}

/* --fit: the legs' rhythm fitted to measured walking.
 *  1. Every leg pair (distinct 11-20: hip flexion, knee, ankle, hip ab/adduction, hip
 *     rotation) gets the hip pair's tau and tau', and the right-left hip weights are set to 0,
 *     so that every leg pair is the same isolated oscillator, with one period T: the legs'
 *     pairs then keep the phases they start with, and their rhythms agree.  (With the
 *     defaults they did not: the coupled hips ran at 2.22 s, the knees and ankles at 0.56 s,
 *     the ab/adduction and rotation pairs at 1.13 s.)
 *  2. For each pair, the phase offset and the two gains that make c = lambda_a max(u_a, 0) +
 *     lambda_b max(u_b, 0) best follow (least squares over one period, mapped onto the gait
 *     cycle) the inverse-dynamics moment of measured walking (DIR/moments.csv and
 *     DIR/moments_3d_partial.csv, right leg, per kg times the model's mass).
 *  3. Initial oscillator states: each right-leg pair at its fitted phase of the cycle at right
 *     heel strike, each left-leg pair half a cycle on; the other pairs as the settled run
 *     leaves them.
 *  4. The trunk's and the shoulders' gains become +-2 N m (no measured moment to fit them to).
 * The fit's R^2 per pair goes to stderr. */
#define MAXS 20000
static int fit_cpg(nms_params *p, const char *dir, double mass_kg) {
  for (int n = 13; n <= 20; n++) { /* tau[n - 1] is tau_n */
    p->p.tau[n - 1] = p->p.tau[n % 2 ? 10 : 11];
    p->p.tau2[n - 1] = p->p.tau2[n % 2 ? 10 : 11];
  }
  p->delta[11][17] = p->delta[17][11] = p->delta[12][18] = p->delta[18][12] = 0.0;
  nms_error err;
  nms_controller c;
  if (nms_controller_make(p, &c, &err)) {
    fprintf(stderr, "reference_init: %s\n", err.msg);
    return -1;
  }
  /* settle the whole network, then record one period of the hip pair 11/12 (u, z) */
  double u[NMS_NOSC + 1] = {0}, z[NMS_NOSC + 1] = {0}, du[NMS_NOSC + 1], dz[NMS_NOSC + 1];
  for (int n = 1; n <= NMS_NOSC; n++) u[n] = n % 2 ? 0.5 : 0.0;
  const double h = 0.4e-3;
  for (long k = 0; k < (long)(25.0 / h); k++) {
    cpg_derivative(&c.cpg, u, z, NULL, du, dz);
    for (int n = 1; n <= NMS_NOSC; n++) u[n] += h * du[n], z[n] += h * dz[n];
  }
  static double rec[MAXS][4]; /* u11, u12, z11, z12 */
  int N = 0;
  double prev = u[11] - u[12];
  for (int k = 0; k < 3 * MAXS && N < MAXS; k++) {
    cpg_derivative(&c.cpg, u, z, NULL, du, dz);
    for (int n = 1; n <= NMS_NOSC; n++) u[n] += h * du[n], z[n] += h * dz[n];
    /* one period: from one upward crossing of u11 - u12 (the flexor taking over) to the next */
    int up = prev < 0 && u[11] - u[12] >= 0;
    prev = u[11] - u[12];
    if (up && N > 0) break;
    if (up || N > 0) {
      rec[N][0] = u[11], rec[N][1] = u[12], rec[N][2] = z[11], rec[N][3] = z[12];
      N++;
    }
  }
  if (N < 100 || N >= MAXS) {
    fprintf(stderr, "reference_init: --fit: no period found in the free rhythm\n");
    return -1;
  }
  /* distinct pair, right and left oscillators, moment column and sign to ours (flexion,
   * adduction, internal rotation +) */
  static const struct { int d, right, left; const char *file, *col; double sign; const char *what; } pr[] = {
      {11, 11, 17, "moments.csv", "hip_extension_moment_r_Nm_per_kg", -1, "hip flexion"},
      {13, 13, 19, "moments.csv", "knee_extension_moment_r_Nm_per_kg", -1, "knee flexion"},
      {15, 15, 21, "moments.csv", "ankle_plantarflexion_moment_r_Nm_per_kg", -1, "ankle dorsiflexion"},
      {17, 23, 25, "moments_3d_partial.csv", "hip_abduction_moment_r_Nm_per_kg", -1, "hip adduction"},
      {19, 27, 29, "moments_3d_partial.csv", "hip_internal_rotation_moment_r_Nm_per_kg", 1, "hip internal rotation"}};
  fprintf(stderr, "reference_init: --fit: period of the legs' pairs %.3f s\n", N * h);
  for (size_t k = 0; k < sizeof pr / sizeof pr[0]; k++) {
    char path[1024], names[MAXCOL][48];
    static double rows[MAXROW][MAXCOL];
    int ncol;
    snprintf(path, sizeof path, "%s/%s", dir, pr[k].file);
    int nrow = read_csv(path, names, &ncol, rows), col = -1;
    for (int j = 0; j < ncol; j++)
      if (!strcmp(names[j], pr[k].col)) col = j;
    if (nrow < 3 || col < 0) {
      fprintf(stderr, "reference_init: %s: cannot read column %s\n", path, pr[k].col);
      return -1;
    }
    double best_r2 = -INFINITY, best_la = 0, best_lb = 0;
    int best_s = 0;
    for (int sh = 0; sh < N; sh += N / 200 + 1) {
      double saa = 0, sab = 0, sbb = 0, sam = 0, sbm = 0, smm = 0, sm = 0;
      int nvalid = 0;
      for (int i = 0; i < N; i++) {
        double pct = 100.0 * i / N, f = pct - floor(pct);
        int r0 = (int)floor(pct);
        if (r0 >= nrow - 1) r0 = nrow - 2;
        double M = pr[k].sign * mass_kg * (rows[r0][col] + f * (rows[r0 + 1][col] - rows[r0][col]));
        if (!isfinite(M)) continue; /* no data there: the sample does not enter the fit */
        nvalid++;
        const double *x = rec[(i + sh) % N];
        double ya = x[0] > 0 ? x[0] : 0, yb = x[1] > 0 ? x[1] : 0;
        saa += ya * ya, sab += ya * yb, sbb += yb * yb, sam += ya * M, sbm += yb * M;
        smm += M * M, sm += M;
      }
      double det = saa * sbb - sab * sab;
      if (!(fabs(det) > 1e-12 * saa * sbb)) continue;
      double la = (sam * sbb - sbm * sab) / det, lb = (sbm * saa - sam * sab) / det;
      double sse = smm - 2 * (la * sam + lb * sbm) + la * la * saa + 2 * la * lb * sab + lb * lb * sbb;
      if (nvalid < N / 4) continue;
      double r2 = 1 - sse / (smm - sm * sm / nvalid);
      if (r2 > best_r2) best_r2 = r2, best_la = la, best_lb = lb, best_s = sh;
    }
    p->p.lambda[pr[k].d - 1] = best_la; /* lambda_d */
    p->p.lambda[pr[k].d] = best_lb;     /* lambda_(d+1) */
    const double *xr = rec[best_s], *xl = rec[(best_s + N / 2) % N];
    int R = pr[k].right, L = pr[k].left;
    u[R] = xr[0], u[R + 1] = xr[1], z[R] = xr[2], z[R + 1] = xr[3];
    u[L] = xl[0], u[L + 1] = xl[1], z[L] = xl[2], z[L + 1] = xl[3];
    fprintf(stderr, "  %-22s lambda_%d %8.2f  lambda_%d %8.2f  phase %5.1f %%  R^2 %.2f\n",
            pr[k].what, pr[k].d, best_la, pr[k].d + 1, best_lb, 100.0 * best_s / N, best_r2);
  }
  for (int n = 1; n <= NMS_NOSC; n++) p->init_u[n] = u[n], p->init_z[n] = z[n];
  p->init_u_set = p->init_z_set = ((1ULL << NMS_NOSC) - 1) << 1;
  /* the shoulders and the trunk: +-10 N m per unit output gave +-30 N m, which threw the arms
   * above the horizontal (an arm's weight is about 10 N m held horizontal) and drove the
   * spine, with no feedback yet, into postures where 80 % of the trunk's commands were out of
   * reach; +-2 N m lets the arms swing and leaves the trunk's posture to the feedback terms
   * that the search sets */
  for (int n = 1; n <= 22; n++)
    if (n <= 10 || n >= 21) p->p.lambda[n - 1] = n % 2 ? 2.0 : -2.0;
  fprintf(stderr, "  trunk and shoulders    lambda_1..10, 21, 22 = +-2  (set, not fitted)\n");
  return 0;
}

int main(int argc, char **argv) {
  const char *model = "models/hase2002.xml", *kin = "data/gait-reference/kinematics.csv";
  const char *params = NULL, *fit_dir = NULL, *write_path = NULL;
  double phase = 0, speed = 1.2, cycle = 1.234;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!strcmp(argv[i], "--model")) model = argv[i + 1];
    else if (!strcmp(argv[i], "--kinematics")) kin = argv[i + 1];
    else if (!strcmp(argv[i], "--phase")) phase = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--speed")) speed = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--cycle-time")) cycle = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--params")) params = argv[i + 1];
    else if (!strcmp(argv[i], "--fit")) fit_dir = argv[i + 1];
    else if (!strcmp(argv[i], "--write")) write_path = argv[i + 1];
    else {
      fprintf(stderr, "reference_init: unknown option '%s'\n", argv[i]);
      return 2;
    }
  }
  char names[MAXCOL][48];
  static double rows[MAXROW][MAXCOL];
  int ncol, nrow = read_csv(kin, names, &ncol, rows);
  if (nrow < 3) {
    fprintf(stderr, "reference_init: %s: cannot read\n", kin);
    return 2;
  }
  nms_error err;
  nms_model *m = nms_model_load(model, &err);
  if (!m) {
    fprintf(stderr, "reference_init: %s\n", err.msg);
    return 2;
  }
  /* paper index <- (column, sign) */
  static const struct { int q; const char *col; double sign; } map[] = {
      {1, "pelvis_rotation_deg", 1},  {2, "pelvis_list_deg", 1},        {3, "pelvis_tilt_deg", -1},
      {4, "lumbar_bending_deg", 1},   {5, "lumbar_rotation_deg", 1},    {9, "hip_rotation_r_deg", 1},
      {10, "hip_adduction_r_deg", 1}, {11, "hip_flexion_r_deg", 1},     {12, "knee_flexion_r_deg", 1},
      {13, "ankle_dorsiflexion_r_deg", 1}, {14, "hip_rotation_l_deg", 1}, {15, "hip_adduction_l_deg", 1},
      {16, "hip_flexion_l_deg", 1},   {17, "knee_flexion_l_deg", 1},    {18, "ankle_dorsiflexion_l_deg", 1}};
  int r = (int)floor(phase + 0.5) % (nrow - 1);
  int rp = (r + 1) % (nrow - 1), rm = (r + nrow - 2) % (nrow - 1);
  double dt = cycle / (nrow - 1); /* one row per percent */
  double q[NMS_NQ], qd[NMS_NQ];
  memcpy(q, m->q_stand, sizeof q);
  memset(qd, 0, sizeof qd);
  for (size_t k = 0; k < sizeof map / sizeof map[0]; k++) {
    int c = -1;
    for (int j = 0; j < ncol; j++)
      if (!strcmp(names[j], map[k].col)) c = j;
    if (c < 0) {
      fprintf(stderr, "reference_init: %s: no column %s\n", kin, map[k].col);
      return 2;
    }
    int qi = m->coord[map[k].q - 1].qpos;
    if (!isfinite(rows[r][c]) || !isfinite(rows[rp][c]) || !isfinite(rows[rm][c])) {
      fprintf(stderr, "reference_init: %s: column %s has no value near row %d\n", kin, map[k].col, r + 2);
      return 2;
    }
    q[qi] = map[k].sign * rows[r][c] * M_PI / 180;
    qd[qi] = map[k].sign * (rows[rp][c] - rows[rm][c]) / (2 * dt) * M_PI / 180;
  }
  qd[m->coord[22].qpos] = speed;
  /* lower the body until its lowest contact point sits at the two-foot static deflection */
  nms_data *d = nms_data_make(m, &err);
  body_set_state(m, d, q, qd);
  double zmin = INFINITY;
  for (int j = 0; j < NMS_NCONTACT; j++) zmin = fmin(zmin, body_site_pos(d, m->contact_site[j])[2]);
  q[m->coord[24].qpos] -= zmin + m->mass_kg * NMS_GRAVITY / (NMS_NCONTACT * NMS_XI1_N_PER_M);
  if (fit_dir) {
    if (!params || !write_path) {
      fprintf(stderr, "reference_init: --fit needs --params and --write\n");
      return 2;
    }
    nms_params p;
    if (nms_params_read(params, &p, &err)) {
      fprintf(stderr, "reference_init: %s\n", err.msg);
      return 2;
    }
    for (int i = 1; i <= NMS_NQ; i++) {
      const nms_coord *c = &m->coord[i - 1];
      p.init_q[i] = q[c->qpos] + (i > 22 ? m->mj->body_pos[3 * m->pelvis_body + (i - 23)] : 0.0);
      p.init_qd[i] = qd[c->qpos];
    }
    p.has_init = 1;
    p.init_q_set = p.init_qd_set = ((1ULL << NMS_NQ) - 1) << 1;
    p.state_file[0] = '\0';
    if (fit_cpg(&p, fit_dir, m->mass_kg)) return 2;
    if (nms_params_write(write_path, &p, &err)) {
      fprintf(stderr, "reference_init: %s\n", err.msg);
      return 2;
    }
    nms_data_free(d);
    nms_model_free(m);
    return 0;
  }
  printf("# initial state from %s at %.0f %% of the cycle, %.2f m/s forward (tools/reference_init.c)\n",
         kin, phase, speed);
  for (int i = 1; i <= NMS_NQ; i++) {
    const nms_coord *c = &m->coord[i - 1];
    double v = q[c->qpos] + (i > 22 ? m->mj->body_pos[3 * m->pelvis_body + (i - 23)] : 0.0);
    printf("init_q_%d %.17g\n", i, v);
  }
  for (int i = 1; i <= NMS_NQ; i++) printf("init_qd_%d %.17g\n", i, qd[m->coord[i - 1].qpos]);
  if (params) {
    nms_controller *c = nms_controller_load(params, &err);
    if (!c) {
      fprintf(stderr, "reference_init: %s\n", err.msg);
      return 2;
    }
    double u[NMS_NOSC + 1] = {0}, z[NMS_NOSC + 1] = {0}, du[NMS_NOSC + 1], dz[NMS_NOSC + 1];
    for (int n = 1; n <= NMS_NOSC; n++) {
      int leg_left = (n >= 17 && n <= 22) || n == 25 || n == 26 || n == 29 || n == 30;
      u[n] = (n % 2 == 1) != leg_left ? 0.5 : 0.0; /* right: flexor side; left: extensor */
    }
    const double h = 0.4e-3;
    double best = -1, ub[NMS_NOSC + 1], zb[NMS_NOSC + 1];
    for (long k = 0; k < (long)(30.0 / h); k++) {
      cpg_derivative(&c->cpg, u, z, NULL, du, dz);
      for (int n = 1; n <= NMS_NOSC; n++) u[n] += h * du[n], z[n] += h * dz[n];
      double y12 = u[12] > 0 ? u[12] : 0; /* right hip extensor output */
      if (k * h > 25.0 && y12 > best) {
        best = y12;
        memcpy(ub, u, sizeof u);
        memcpy(zb, z, sizeof z);
      }
    }
    printf("# oscillator states: %s's rhythm generator alone, settled 25 s, at the peak of the right hip extensor\n",
           params);
    for (int n = 1; n <= NMS_NOSC; n++) printf("init_u_%d %.17g\n", n, ub[n]);
    for (int n = 1; n <= NMS_NOSC; n++) printf("init_z_%d %.17g\n", n, zb[n]);
    nms_controller_free(c);
  }
  nms_data_free(d);
  nms_model_free(m);
  return 0;
}
