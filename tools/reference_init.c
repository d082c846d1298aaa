/* reference_init: an initial state from measured walking (data/gait-reference), for the
 * search's first generations: the joint angles and rates of the reference at a cycle phase,
 * the pelvis moving forward at a given speed, lowered until the lower foot rests on its
 * springs.  Prints init_* lines for a .par file.
 *
 *   reference_init [--model FILE] [--kinematics CSV] [--phase PCT] [--speed M_S]
 *                  [--cycle-time S] [--params FILE]
 *
 * With --params, also the oscillator states: the rhythm generator of that file run alone (no
 * feedback) for 30 s from a start that favours the right flexor and the left extensor
 * neurons, so that the two legs' pairs settle in antiphase; the state printed is the one
 * where the right hip extensor neuron's output peaks (the right leg in stance, as at right
 * heel strike).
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
      rows[n][c] = strtod(p, &p);
      if (*p == ',') p++;
    }
    n++;
  }
  fclose(f);
  return n;
}

int main(int argc, char **argv) {
  const char *model = "models/hase2002.xml", *kin = "data/gait-reference/kinematics.csv";
  const char *params = NULL;
  double phase = 0, speed = 1.2, cycle = 1.234;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!strcmp(argv[i], "--model")) model = argv[i + 1];
    else if (!strcmp(argv[i], "--kinematics")) kin = argv[i + 1];
    else if (!strcmp(argv[i], "--phase")) phase = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--speed")) speed = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--cycle-time")) cycle = atof(argv[i + 1]);
    else if (!strcmp(argv[i], "--params")) params = argv[i + 1];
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
