/* The gait report (src/report, docs/report.md): event detection with chatter, cycle
 * normalization, mean and SD, the reference set's names and signs, and a whole report on
 * a synthetic kinematic walk with known events (numbers, figures that decode, JSON without
 * NaN), on a run without a gait cycle, and the 3-D playback in headless Chromium. */
#define _GNU_SOURCE /* nftw, mkdtemp */
#include <cairo.h>
#include <cjson/cJSON.h>
#include <arpa/inet.h>
#include <ftw.h>
#include <netinet/in.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/sto.h"
#include "report/analysis.h"
#include "report/mapping.h"
#include "report/report.h"
#include "testutil.h"

#define DT 0.01      /* output sampling of the synthetic runs (s), as simulate's default */
#define BODY_KG 68.0 /* models/hase2002.xml */
#define BW (BODY_KG * 9.81)

/* ------------------------------------------------------------------------ helpers */
static int rm_entry(const char *p, const struct stat *sb, int flag, struct FTW *ftw) {
  (void)sb, (void)flag, (void)ftw;
  return remove(p);
}
static void rm_tree(const char *dir) {
  if (!getenv("NMS_KEEP_TEST_OUTPUT")) nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
}

/* one stance of the synthetic walk: A sin(pi s / D) for 0 <= s <= D */
static double bump(double s, double D, double A) { return s >= 0 && s <= D ? A * sin(M_PI * s / D) : 0.0; }
/* where that bump crosses thr after its start (and, mirrored, before its end) */
static double bump_cross(double D, double A, double thr) { return D / M_PI * asin(thr / A); }

/* ------------------------------------------------------------------------ events */
static void test_events_clean(void **st) {
  const double T = 1.1, D = 0.66, A = 733, t0 = 0.3;
  const long n = 800;
  double t[800], fz[800];
  for (long i = 0; i < n; i++) {
    t[i] = i * DT;
    fz[i] = 0;
    for (int k = 0; k < 8; k++) fz[i] += bump(t[i] - (t0 + k * T), D, A);
  }
  rpt_event_rule r;
  rpt_event_rule_default(&r);
  assert_close(r.threshold_N, 20, 0);
  rpt_contact c[16];
  int nc = rpt_contacts(t, fz, n, &r, c, 16);
  assert_int_equal(nc, 7); /* the stance starting at 8.0 s is outside the data */
  const double s20 = bump_cross(D, A, 20);
  for (int k = 0; k < nc; k++) {
    assert_true(c[k].has_on);
    assert_close(c[k].on_s, t0 + k * T + s20, DT);  /* within one sample */
    assert_close(c[k].on_s, t0 + k * T + s20, 1e-3); /* and in fact much closer */
    assert_true(c[k].has_off);
    assert_close(c[k].off_s, t0 + k * T + D - s20, DT);
  }
}

static void test_events_chatter(void **st) {
  const double T = 1.1, D = 0.66, A = 733, t0 = 0.3;
  const long n = 800;
  double t[800], fz[800];
  uint64_t seed = 42;
  long bounce_last[8], nb = 0;
  for (long i = 0; i < n; i++) {
    t[i] = i * DT;
    fz[i] = 0;
  }
  for (int k = 0; k < 7; k++) {
    double b = t0 + k * T;
    long i0 = (long)ceil(b / DT - 1e-9);
    for (long i = 0; i < n; i++) fz[i] += bump(t[i] - b, D, A);
    /* heel strike: the force hovers around 20 N (17/23, below 20 + 5) for 6 samples */
    for (int j = 1; j <= 6; j++) fz[i0 - j] = (j % 2) ? 17.0 : 23.0;
    /* toe-off: the foot leaves, touches again for 2 samples (60 N) after a 20 ms gap */
    long i1 = (long)floor((b + D) / DT) + 1; /* first sample after the stance */
    fz[i1 + 2] = fz[i1 + 3] = 60.0;
    bounce_last[nb++] = i1 + 3;
    /* mid-swing: one spike of 200 N (shorter than min_on) */
    fz[(long)floor((b + D + 0.2) / DT)] = 200.0;
    /* noise below the hysteresis on the stance */
    for (long i = i0; i < i1; i++)
      if (fz[i] > 40) fz[i] += test_rand(&seed, -3, 3);
  }
  rpt_event_rule r;
  rpt_event_rule_default(&r);
  rpt_contact c[32];
  int nc = rpt_contacts(t, fz, n, &r, c, 32);
  assert_int_equal(nc, 7); /* no contact from the spikes, the bounces merged */
  const double s20 = bump_cross(D, A, 20);
  for (int k = 0; k < nc; k++) {
    assert_close(c[k].on_s, t0 + k * T + s20, DT);
    /* toe-off = the last downward crossing: between the bounce's last sample and the next */
    long j = bounce_last[k];
    double expect = t[j] + (60.0 - 20.0) / 60.0 * DT;
    assert_close(c[k].off_s, expect, DT);
    assert_close(c[k].off_s, expect, 1e-9);
  }
  /* without hysteresis and minimum durations the chatter would count as contacts */
  rpt_event_rule raw = {20, 0, 0, 0};
  assert_true(rpt_contacts(t, fz, n, &raw, c, 32) > 3 * 7);
}

static void test_events_edges(void **st) {
  /* on at the first sample (no heel strike), still on at the last (no toe-off) */
  double t[5] = {0, 0.1, 0.2, 0.3, 0.4}, fz[5] = {300, 300, 300, 300, 300};
  rpt_event_rule r;
  rpt_event_rule_default(&r);
  rpt_contact c[2];
  assert_int_equal(rpt_contacts(t, fz, 5, &r, c, 2), 1);
  assert_false(c[0].has_on);
  assert_false(c[0].has_off);
  double z[5] = {0};
  assert_int_equal(rpt_contacts(t, z, 5, &r, c, 2), 0);
  assert_int_equal(rpt_contacts(t, z, 0, &r, c, 2), 0);
}

/* ------------------------------------------------------------------------ cycles */
static void test_normalize_sin(void **st) {
  const double T = 1.13, t0 = 0.237;
  double t[300], y[300], out[RPT_NPT];
  for (int i = 0; i < 300; i++) {
    t[i] = i * DT;
    y[i] = sin(2 * M_PI * (t[i] - t0) / T);
  }
  rpt_normalize(t, y, 300, t0, t0 + T, out);
  /* linear interpolation: error <= DT^2 / 8 * max|y''| = 3.9e-4 */
  const double tol = DT * DT / 8 * pow(2 * M_PI / T, 2) * 1.01;
  assert_true(tol < 4e-4);
  for (int k = 0; k < RPT_NPT; k++) assert_close(out[k], sin(2 * M_PI * k / 100.0), tol);
  /* a cycle past the data: NaN there, not extrapolated */
  rpt_normalize(t, y, 300, 2.5, 3.5, out);
  assert_true(isfinite(out[0]));
  assert_true(isnan(out[100]));
  /* resampling a 51-point reference to 101 points */
  double x51[51], y51[51];
  for (int i = 0; i < 51; i++) x51[i] = 2.0 * i, y51[i] = 3.0 * x51[i] + 1;
  rpt_resample(x51, y51, 51, out);
  for (int k = 0; k < RPT_NPT; k++) assert_close(out[k], 3.0 * k + 1, 1e-12);
}

static void test_mean_sd(void **st) {
  double cyc[3 * RPT_NPT], mean[RPT_NPT], sd[RPT_NPT];
  const double v[3] = {1, 2, 6};
  for (int c = 0; c < 3; c++)
    for (int k = 0; k < RPT_NPT; k++) cyc[c * RPT_NPT + k] = v[c] + k;
  cyc[2 * RPT_NPT + 50] = NAN; /* one cycle lacks one point */
  rpt_mean_sd(cyc, 3, mean, sd);
  for (int k = 0; k < RPT_NPT; k++) {
    if (k == 50) {
      assert_close(mean[k], 1.5 + k, 1e-12);
      assert_close(sd[k], sqrt(0.5), 1e-12);
    } else {
      assert_close(mean[k], 3 + k, 1e-12);
      assert_close(sd[k], sqrt(7.0), 1e-12); /* ((1-3)^2 + (2-3)^2 + (6-3)^2) / 2 = 7 */
    }
  }
  rpt_mean_sd(cyc, 1, mean, sd);
  assert_close(mean[7], 8, 0);
  assert_true(isnan(sd[7])); /* no SD from one cycle */
  /* Pearson and RMS */
  double a[RPT_NPT], b[RPT_NPT], c[RPT_NPT];
  for (int k = 0; k < RPT_NPT; k++) a[k] = k, b[k] = 2.0 * k + 1, c[k] = 5 - 0.5 * k;
  assert_close(rpt_pearson(a, b, RPT_NPT, NULL), 1, 1e-12);
  assert_close(rpt_pearson(a, c, RPT_NPT, NULL), -1, 1e-12);
  for (int k = 0; k < RPT_NPT; k++) b[k] = a[k] + ((k % 2) ? 0.5 : -0.5);
  assert_close(rpt_rms_diff(a, b, RPT_NPT), 0.5, 1e-12);
  for (int k = 0; k < RPT_NPT; k++) b[k] = 3;
  assert_true(isnan(rpt_pearson(a, b, RPT_NPT, NULL))); /* constant: no correlation */
  /* double support: overlap of two contact lists */
  rpt_contact R[1] = {{0.0, 0.6, 1, 1}}, L[2] = {{-0.5, 0.1, 1, 1}, {0.5, 1.1, 1, 1}};
  assert_close(rpt_overlap(R, 1, L, 2, 0.0, 1.0), 0.2, 1e-12);
}

/* ------------------------------------------------------------------------ run writers */
static const char *const COORDS[NMS_NQ] = {
    "pelvis_rotation", "pelvis_list", "pelvis_tilt", "lumbar_bending", "lumbar_rotation",
    "lumbar_lower_flexion", "lumbar_upper_flexion", "thorax_flexion", "hip_rotation_r",
    "hip_adduction_r", "hip_flexion_r", "knee_flexion_r", "ankle_dorsiflexion_r", "hip_rotation_l",
    "hip_adduction_l", "hip_flexion_l", "knee_flexion_l", "ankle_dorsiflexion_l", "shoulder_flexion_r",
    "elbow_flexion_r", "shoulder_flexion_l", "elbow_flexion_l", "pelvis_tx", "pelvis_ty", "pelvis_tz"};
enum { C_TILT = 2, C_LLF = 5, C_LUF = 6, C_THF = 7, C_HIPF_R = 10, C_KNEE_R = 11, C_ANK_R = 12,
       C_HIPF_L = 15, C_KNEE_L = 16, C_ANK_L = 17, C_SHO_R = 18, C_SHO_L = 20, C_TX = 22, C_TY = 23, C_TZ = 24 };

static const char *const GRF_COLS[10] = {"ground_force_r_vx", "ground_force_r_vy", "ground_force_r_vz",
                                         "ground_force_r_px", "ground_force_r_py", "ground_force_l_vx",
                                         "ground_force_l_vy", "ground_force_l_vz", "ground_force_l_px",
                                         "ground_force_l_py"};
static const char *const MOM_COLS[12] = {
    "hip_flexion_r_muscle_moment", "hip_flexion_r_passive_moment", "knee_flexion_r_muscle_moment",
    "knee_flexion_r_passive_moment", "ankle_dorsiflexion_r_muscle_moment", "ankle_dorsiflexion_r_passive_moment",
    "hip_flexion_l_muscle_moment", "hip_flexion_l_passive_moment", "knee_flexion_l_muscle_moment",
    "knee_flexion_l_passive_moment", "ankle_dorsiflexion_l_muscle_moment", "ankle_dorsiflexion_l_passive_moment"};
static const char *const MUSCLES[3] = {"L01R_gluteus_maximus", "L17R_soleus", "L01L_gluteus_maximus"};

static void units_of(const char *const *cols, int n, const char **u, int angle_deg) {
  for (int i = 0; i < n; i++) u[i] = angle_deg ? (strncmp(cols[i], "pelvis_t", 8) ? "deg" : "m") : "-";
}

/* The synthetic walk: period T, right stance bumps starting at T0 + k T (D long, peak A),
 * left ones half a period later; the pelvis moves at V; every angle is periodic. */
#define W_T 1.1
#define W_D 0.66
#define W_A (1.1 * BW)
#define W_T0 0.3
#define W_V 1.3
static double w_phase(double t, int left) { return 2 * M_PI * (t - W_T0 - (left ? 0.5 * W_T : 0)) / W_T; }
static double w_hip(double t, int left) { return 10 + 20 * sin(w_phase(t, left)); }
static double w_hip_d(double t, int left) { return 20 * 2 * M_PI / W_T * cos(w_phase(t, left)); }
static double w_knee(double t, int left) { return 30 + 25 * sin(w_phase(t, left) - 1.0); }
static double w_knee_d(double t, int left) { return 25 * 2 * M_PI / W_T * cos(w_phase(t, left) - 1.0); }
static double w_ank(double t, int left) { return 5 * sin(w_phase(t, left) + 0.5); }
static double w_ank_d(double t, int left) { return 5 * 2 * M_PI / W_T * cos(w_phase(t, left) + 0.5); }
static double w_hipmom(double t, int left) { return 30 * sin(w_phase(t, left) + 0.3); }
static double w_fz(double t, int left) {
  double f = 0, off = left ? 0.5 * W_T : 0;
  for (int k = -1; k < 12; k++) f += bump(t - (W_T0 + off + k * W_T), W_D, W_A);
  return f;
}

static void write_summary(const char *dir, const char *extra) {
  char p[600];
  snprintf(p, sizeof p, "%s/summary.json", dir);
  FILE *f = fopen(p, "w");
  fprintf(f, "{\"fell\": false, \"fall_time_s\": null, \"fall_cause\": null, \"sim_time_s\": 7.99, "
             "\"specific_power\": 0.31, \"tension_rate\": 1234.5, \"criterion\": 2.5, "
             "\"cost_of_transport_J_per_kg_m\": 3.04, \"model\": \"%s\"%s}\n",
          TEST_MODEL, extra ? extra : "");
  fclose(f);
}

/* writes coordinates, speeds, grf, moments, muscles .sto and summary.json; n rows */
static void write_fake_walk(const char *dir, long n) {
  nms_error err;
  sto_writer w[5];
  const char *u[64];
  units_of(COORDS, NMS_NQ, u, 1);
  assert_int_equal(sto_open(&w[0], dir, "coordinates", NMS_NQ, COORDS, u, 1, &err), 0);
  assert_int_equal(sto_open(&w[1], dir, "speeds", NMS_NQ, COORDS, u, 1, &err), 0);
  const char *ug[10];
  for (int i = 0; i < 10; i++) ug[i] = (i % 5) < 3 ? "N" : "m";
  assert_int_equal(sto_open(&w[2], dir, "grf", 10, GRF_COLS, ug, 0, &err), 0);
  const char *um[12];
  for (int i = 0; i < 12; i++) um[i] = "Nm";
  assert_int_equal(sto_open(&w[3], dir, "moments", 12, MOM_COLS, um, 0, &err), 0);
  char mnames[12][80];
  const char *mc[12], *mu[12];
  for (int m = 0; m < 3; m++) {
    const char *suf[4] = {"force", "stim", "length", "velocity"};
    for (int k = 0; k < 4; k++) {
      snprintf(mnames[4 * m + k], 80, "%s_%s", MUSCLES[m], suf[k]);
      mc[4 * m + k] = mnames[4 * m + k];
      mu[4 * m + k] = "-";
    }
  }
  assert_int_equal(sto_open(&w[4], dir, "muscles", 12, mc, mu, 0, &err), 0);
  for (long i = 0; i < n; i++) {
    double t = i * DT, q[NMS_NQ] = {0}, qd[NMS_NQ] = {0};
    for (int s = 0; s < 2; s++) {
      q[s ? C_HIPF_L : C_HIPF_R] = w_hip(t, s);
      qd[s ? C_HIPF_L : C_HIPF_R] = w_hip_d(t, s);
      q[s ? C_KNEE_L : C_KNEE_R] = w_knee(t, s);
      q[s ? C_ANK_L : C_ANK_R] = w_ank(t, s);
      qd[s ? C_KNEE_L : C_KNEE_R] = w_knee_d(t, s);
      qd[s ? C_ANK_L : C_ANK_R] = w_ank_d(t, s);
      q[s ? C_SHO_L : C_SHO_R] = -0.5 * (w_hip(t, s) - 10);
    }
    q[C_TILT] = 3;
    q[C_TX] = W_V * t;
    qd[C_TX] = W_V;
    q[C_TY] = 0;
    q[C_TZ] = 0.93;
    sto_row(&w[0], t, q);
    sto_row(&w[1], t, qd);
    double g[10];
    for (int s = 0; s < 2; s++) {
      double fz = w_fz(t, s);
      g[5 * s + 0] = -0.15 * fz * sin(w_phase(t, s));
      g[5 * s + 1] = (s ? -0.05 : 0.05) * fz;
      g[5 * s + 2] = fz;
      g[5 * s + 3] = W_V * t;
      g[5 * s + 4] = s ? 0.0835 : -0.0835;
    }
    sto_row(&w[2], t, g);
    double mo[12];
    for (int s = 0; s < 2; s++) {
      mo[6 * s + 0] = w_hipmom(t, s) - 2.0; /* muscle + passive = w_hipmom */
      mo[6 * s + 1] = 2.0;
      mo[6 * s + 2] = 20 * sin(w_phase(t, s));
      mo[6 * s + 3] = 0;
      mo[6 * s + 4] = -40 * sin(w_phase(t, s) - 2);
      mo[6 * s + 5] = 0;
    }
    sto_row(&w[3], t, mo);
    double mv[12];
    for (int m = 0; m < 3; m++) {
      mv[4 * m + 0] = 300 * (m + 1) * fmax(0, sin(w_phase(t, m == 2) + m));
      mv[4 * m + 1] = 0.1;
      mv[4 * m + 2] = 0.2;
      mv[4 * m + 3] = 0;
    }
    sto_row(&w[4], t, mv);
  }
  for (int k = 0; k < 5; k++) assert_int_equal(sto_close(&w[k], &err), 0);
  write_summary(dir, NULL);
}

static void report_opts(nms_report_options *o) {
  nms_report_options_default(o);
  o->model_path = TEST_MODEL;
  o->reference_dir = "data/gait-reference";
  o->web_dir = "web";
}

/* ------------------------------------------------------------------------ signs */
static void test_sign_conversions(void **st) {
  char dir[] = "/tmp/nms_report_signs_XXXXXX";
  assert_non_null(mkdtemp(dir));
  nms_error err;
  sto_writer w;
  const char *u[64];
  units_of(COORDS, NMS_NQ, u, 1);
  assert_int_equal(sto_open(&w, dir, "coordinates", NMS_NQ, COORDS, u, 1, &err), 0);
  double q[NMS_NQ] = {0};
  q[C_HIPF_R] = 10;   /* hip flexion +10 deg */
  q[C_TILT] = 5;      /* the model's pelvis pitches forward 5 deg = anterior tilt */
  q[C_LLF] = 1, q[C_LUF] = 2, q[C_THF] = 3; /* spine flexion 6 deg */
  q[0] = 4, q[1] = -2; /* pelvis rotation, list: same sign as OpenSim */
  q[C_KNEE_R] = 40, q[C_ANK_R] = -7;
  for (int i = 0; i < 3; i++) sto_row(&w, i * DT, q);
  assert_int_equal(sto_close(&w, &err), 0);
  const char *mc[8] = {"hip_flexion_r_muscle_moment", "hip_flexion_r_passive_moment", "knee_flexion_r_muscle_moment",
                       "knee_flexion_r_passive_moment", "ankle_dorsiflexion_r_muscle_moment",
                       "ankle_dorsiflexion_r_passive_moment", "hip_adduction_r_muscle_moment",
                       "hip_adduction_r_passive_moment"};
  const char *mu[8] = {"Nm", "Nm", "Nm", "Nm", "Nm", "Nm", "Nm", "Nm"};
  assert_int_equal(sto_open(&w, dir, "moments", 8, mc, mu, 0, &err), 0);
  double mo[8] = {60, 8, 34, 0, 70, -2, 10, 3.6}; /* hip flexion moment +68 N m in all */
  for (int i = 0; i < 3; i++) sto_row(&w, i * DT, mo);
  assert_int_equal(sto_close(&w, &err), 0);
  const char *gu[10] = {"N", "N", "N", "m", "m", "N", "N", "N", "m", "m"};
  assert_int_equal(sto_open(&w, dir, "grf", 10, GRF_COLS, gu, 0, &err), 0);
  double g[10] = {0.2 * BW, 0.1 * BW, BW, 0, 0, -0.1 * BW, -0.05 * BW, 0.5 * BW, 0, 0};
  for (int i = 0; i < 3; i++) sto_row(&w, i * DT, g);
  assert_int_equal(sto_close(&w, &err), 0);
  const char *muc[2] = {"L01R_gluteus_maximus_force", "L01L_gluteus_maximus_force"};
  assert_int_equal(sto_open(&w, dir, "muscles", 2, muc, mu, 0, &err), 0);
  double mv[2] = {123, 456};
  for (int i = 0; i < 3; i++) sto_row(&w, i * DT, mv);
  assert_int_equal(sto_close(&w, &err), 0);

  rpt_run run;
  assert_int_equal(rpt_run_load(&run, dir, &err), 0);
  run.mass_kg = BODY_KG;
  struct {
    const char *name;
    double expect;
  } cases[] = {
      {"hip_flexion_r_deg", 10},
      {"knee_flexion_r_deg", 40},
      {"ankle_dorsiflexion_r_deg", -7},
      {"pelvis_tilt_deg", -5},
      {"pelvis_rotation_deg", 4},
      {"pelvis_list_deg", -2},
      {"lumbar_extension_deg", -6},
      {"hip_extension_moment_r_Nm_per_kg", -1},
      {"knee_extension_moment_r_Nm_per_kg", -0.5},
      {"ankle_plantarflexion_moment_r_Nm_per_kg", -1},
      {"hip_abduction_moment_r_Nm_per_kg", -0.2},
      {"Fz_vertical_R_BW", 1},
      {"Fx_anteroposterior_R_BW", 0.2},
      {"Fy_mediolateral_R_BW", -0.1},  /* the model's +Y is left; the reference's + is right */
      {"Fy_mediolateral_L_BW", 0.05},
      {"Fx_anteroposterior_L_BW", -0.1},
      {"Fz_vertical_L_BW", 0.5},
      {"L01R_gluteus_maximus_N", 123},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    double *y;
    const double *t;
    long n;
    if (rpt_series(&run, cases[i].name, &y, &t, &n)) fail_msg("%s: not available", cases[i].name);
    assert_int_equal(n, 3);
    for (long r = 0; r < n; r++)
      if (fabs(y[r] - cases[i].expect) > 1e-6)
        fail_msg("%s = %.9g, expected %.9g", cases[i].name, y[r], cases[i].expect);
    free(y);
  }
  /* hip rotation moments missing: the column is unavailable, not zero */
  double *y;
  const double *t;
  long n;
  assert_int_equal(rpt_series(&run, "hip_internal_rotation_moment_r_Nm_per_kg", &y, &t, &n), -1);
  /* right-leg muscles only */
  char names[8][64];
  assert_int_equal(rpt_right_leg_muscles(&run, names, 8), 1);
  assert_string_equal(names[0], "L01R_gluteus_maximus");
  assert_null(rpt_spec_find("subtalar_angle_r_deg"));
  rpt_run_free(&run);
  rm_tree(dir);
}

/* ------------------------------------------------------------------------ whole report */
static void check_png(const char *dir, const char *base, int w, int h) {
  char p[600];
  snprintf(p, sizeof p, "%s/%s.png", dir, base);
  struct stat sb;
  if (stat(p, &sb) != 0 || sb.st_size < 1000) fail_msg("%s: missing or tiny", p);
  cairo_surface_t *s = cairo_image_surface_create_from_png(p);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) fail_msg("%s: does not decode as PNG", p);
  int W = cairo_image_surface_get_width(s), H = cairo_image_surface_get_height(s);
  if (w > 0 && (W != w || H != h)) fail_msg("%s: %dx%d, expected %dx%d", p, W, H, w, h);
  assert_true(W >= 600 && H >= 250);
  /* drawn on: not one colour */
  cairo_surface_flush(s);
  const unsigned char *px = cairo_image_surface_get_data(s);
  int stride = cairo_image_surface_get_stride(s);
  long dark = 0;
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++)
      if (px[y * stride + 4 * x + 1] < 128) dark++;
  if (dark < 500) fail_msg("%s: %ld dark pixels: blank?", p, dark);
  cairo_surface_destroy(s);
  snprintf(p, sizeof p, "%s/%s.svg", dir, base);
  char *svg = slurp_or_null(p);
  if (!svg) fail_msg("%s: missing", p);
  assert_true(strlen(svg) > 1000);
  assert_true(!strncmp(svg, "<?xml", 5) || !strncmp(svg, "<svg", 4));
  assert_non_null(strstr(svg, "</svg>"));
  free(svg);
}

static void assert_no_nan_text(const char *path) {
  char *s = slurp_or_null(path);
  if (!s) fail_msg("%s: missing", path);
  for (char *p = s; *p; p++) *p = (char)(*p >= 'A' && *p <= 'Z' ? *p + 32 : *p);
  if (strstr(s, "nan") && strstr(s, ": nan")) fail_msg("%s contains NaN", path);
  /* JSON numbers never spell nan or inf; strings may, keys do not */
  const char *bad[] = {":\tnan", ":\t-nan", ":\tinf", ":\t-inf", ": nan", ": inf", "[nan", ",nan", "[inf", ",inf"};
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++)
    if (strstr(s, bad[i])) fail_msg("%s contains '%s'", path, bad[i]);
  free(s);
}

/* the CSV's column c at row k (1-based data row), NaN for an empty cell */
static double csv_cell(char **lines, int row, int col) {
  char *line = strdup(lines[row]);
  char *p = line;
  for (int c = 0; c < col && p; c++) {
    p = strchr(p, ',');
    if (p) p++;
  }
  double v = NAN;
  if (p && *p && *p != ',' && *p != '\n') v = strtod(p, NULL);
  free(line);
  return v;
}

static int csv_col(const char *header, const char *name) {
  char *h = strdup(header), *save = NULL;
  int c = 0, found = -1;
  for (char *tok = strtok_r(h, ",\n", &save); tok; tok = strtok_r(NULL, ",\n", &save), c++)
    if (!strcmp(tok, name)) found = c;
  free(h);
  return found;
}

static char *fake_dir;

static void test_fake_walk_report(void **st) {
  static char dir[] = "/tmp/nms_report_walk_XXXXXX";
  assert_non_null(mkdtemp(dir));
  fake_dir = dir;
  write_fake_walk(dir, 800);
  nms_report_options o;
  report_opts(&o);
  nms_report_result r;
  nms_error err = {0};
  int rc = nms_report(dir, &o, &r, &err);
  if (rc) fail_msg("nms_report: %s", err.msg);
  if (r.warnings[0]) print_message("report notes: %s\n", r.warnings);
  /* events: right stances start at 0.3 + k 1.1 s (k = 0..6), the 20 N crossing s20 later */
  const double s20 = bump_cross(W_D, W_A, 20);
  assert_true(r.complete);
  assert_int_equal(r.right_heel_strikes, 7);
  assert_int_equal(r.cycles_total, 6);  /* 0.3 ... 5.8 s; the one from 6.9 s ends after the data */
  assert_int_equal(r.cycles_used, 4);   /* those starting after 2 s */
  assert_close(r.mass_kg, BODY_KG, 1e-6);
  assert_close(r.cycle_time_s, W_T, 1e-6);
  assert_close(r.cadence_steps_per_min, 120 / W_T, 1e-4);
  assert_close(r.speed_mps, W_V, 1e-6);
  assert_close(r.stride_length_m, W_V * W_T, 1e-6); /* right ankle, periodic angles */
  assert_close(r.step_width_m, 2 * 0.0835, 1e-6);   /* no ab/adduction: the hip centres' width */
  const double stance = W_D - 2 * s20;
  assert_close(r.stance_fraction, stance / W_T, 1e-4);
  assert_close(r.double_support_fraction, 2 * (stance - 0.5 * W_T) / W_T, 1e-4);
  assert_true(r.figures_written == 12);
  assert_true(r.playback_viewer);

  /* gait_cycle.csv: 101 rows, reference names and signs */
  char p[600];
  snprintf(p, sizeof p, "%s/gait_cycle.csv", dir);
  char *csv = slurp_or_null(p);
  assert_non_null(csv);
  char *lines[200];
  int nl = 0;
  for (char *save = NULL, *l = strtok_r(csv, "\n", &save); l && nl < 200; l = strtok_r(NULL, "\n", &save)) lines[nl++] = l;
  assert_int_equal(nl, 102);
  const char *must[] = {"cycle_pct", "pelvis_tilt_deg", "pelvis_list_deg", "pelvis_rotation_deg", "hip_flexion_r_deg",
                        "hip_adduction_r_deg", "hip_rotation_r_deg", "knee_flexion_r_deg", "ankle_dorsiflexion_r_deg",
                        "hip_flexion_l_deg", "knee_flexion_l_deg", "ankle_dorsiflexion_l_deg", "lumbar_extension_deg",
                        "lumbar_bending_deg", "lumbar_rotation_deg", "Fz_vertical_R_BW", "Fx_anteroposterior_R_BW",
                        "Fy_mediolateral_R_BW", "Fz_vertical_L_BW", "hip_extension_moment_r_Nm_per_kg",
                        "knee_extension_moment_r_Nm_per_kg", "ankle_plantarflexion_moment_r_Nm_per_kg",
                        "hip_flexion_r_deg_sd", "Fz_vertical_R_BW_sd", "L01R_gluteus_maximus_N",
                        "L01R_gluteus_maximus_N_sd", "L17R_soleus_N"};
  for (size_t i = 0; i < sizeof must / sizeof must[0]; i++)
    if (csv_col(lines[0], must[i]) < 0) fail_msg("gait_cycle.csv has no column %s", must[i]);
  assert_int_equal(csv_col(lines[0], "subtalar_angle_r_deg"), -1);
  assert_int_equal(csv_col(lines[0], "L01L_gluteus_maximus_N"), -1); /* right leg only */
  int c_hip = csv_col(lines[0], "hip_flexion_r_deg"), c_hip_sd = csv_col(lines[0], "hip_flexion_r_deg_sd");
  int c_hipl = csv_col(lines[0], "hip_flexion_l_deg"), c_tilt = csv_col(lines[0], "pelvis_tilt_deg");
  int c_mom = csv_col(lines[0], "hip_extension_moment_r_Nm_per_kg"), c_fz = csv_col(lines[0], "Fz_vertical_R_BW");
  int c_lumb = csv_col(lines[0], "lumbar_bending_deg");
  int c_hiprot = csv_col(lines[0], "hip_internal_rotation_moment_r_Nm_per_kg");
  for (int k = 0; k <= 100; k++) {
    assert_close(csv_cell(lines, k + 1, 0), k, 0);
    double t = W_T0 + s20 + W_T * k / 100.0; /* a time of the first cycle at k % */
    assert_close(csv_cell(lines, k + 1, c_hip), w_hip(t, 0), 0.05);
    assert_close(csv_cell(lines, k + 1, c_hipl), w_hip(t, 1), 0.05);
    assert_true(csv_cell(lines, k + 1, c_hip_sd) < 1e-3); /* identical cycles */
    assert_close(csv_cell(lines, k + 1, c_tilt), -3, 1e-6);
    assert_close(csv_cell(lines, k + 1, c_mom), -w_hipmom(t, 0) / BODY_KG, 0.01);
    assert_close(csv_cell(lines, k + 1, c_fz), w_fz(t, 0) / BW, 0.01);
    assert_close(csv_cell(lines, k + 1, c_lumb), 0, 1e-9);
    assert_true(isnan(csv_cell(lines, k + 1, c_hiprot))); /* not in this run: empty cell */
  }
  assert_close(csv_cell(lines, 1, c_fz), 20 / BW, 0.002); /* 0 %: the heel strike, 20 N */
  free(csv);

  /* gait.json: numbers, nulls, no NaN */
  snprintf(p, sizeof p, "%s/gait.json", dir);
  assert_no_nan_text(p);
  char *js = slurp_or_null(p);
  cJSON *j = cJSON_Parse(js);
  free(js);
  assert_non_null(j);
  assert_true(cJSON_IsTrue(cJSON_GetObjectItem(j, "complete_gait_cycle")));
  assert_close(cJSON_GetObjectItem(j, "cycle_time_s")->valuedouble, W_T, 1e-6);
  assert_close(cJSON_GetObjectItem(j, "n_cycles_used")->valuedouble, 4, 0);
  assert_close(cJSON_GetObjectItem(j, "cost_of_transport_J_per_kg_m")->valuedouble, 3.04, 1e-12);
  assert_close(cJSON_GetObjectItem(j, "S_specific_power")->valuedouble, 0.31, 1e-12);
  assert_close(cJSON_GetObjectItem(j, "D_tension_rate")->valuedouble, 1234.5, 1e-12);
  assert_close(cJSON_GetObjectItem(j, "C_criterion")->valuedouble, 2.5, 1e-12);
  assert_true(cJSON_IsNull(cJSON_GetObjectItem(j, "speed_m_per_s_sd")) ||
              cJSON_GetObjectItem(j, "speed_m_per_s_sd")->valuedouble < 1e-6);
  const cJSON *hs = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "events_s"), "right_heel_strike");
  assert_int_equal(cJSON_GetArraySize(hs), 7);
  for (int k = 0; k < 7; k++) assert_close(cJSON_GetArrayItem(hs, k)->valuedouble, W_T0 + k * W_T + s20, DT);
  const cJSON *cv = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "curves"), "hip_flexion_r_deg");
  assert_non_null(cv);
  assert_string_equal(cJSON_GetObjectItem(cv, "reference_file")->valuestring, "kinematics.csv");
  double rr = cJSON_GetObjectItem(cv, "pearson_r")->valuedouble;
  assert_true(rr >= -1 && rr <= 1);
  assert_true(cJSON_GetObjectItem(cv, "rms_difference")->valuedouble > 0);
  cJSON_Delete(j);

  /* figures: PNG decodes (sizes of the layouts), SVG is an SVG document */
  check_png(dir, "fig4_stick", 0, 0);
  check_png(dir, "fig5_phase", 1400, 520);
  /* Fig. 7: 80 px + columns x panel width; 110 px + rows x panel height + 10 */
  check_png(dir, "fig7a_muscles", 1000, 330); /* 2 right-leg muscles, 1 row (at least 1000 wide) */
  check_png(dir, "fig7b_moments", 1070, 580); /* 5 panels, 3 columns of 330 x 230 */
  check_png(dir, "fig7c_angles", 1400, 810);  /* 11 panels, 4 columns */
  check_png(dir, "fig7d_grf", 1070, 350);

  /* report.html and playback.json */
  snprintf(p, sizeof p, "%s/report.html", dir);
  char *html = slurp_or_null(p);
  assert_non_null(html);
  assert_non_null(strstr(html, "1.39"));
  assert_non_null(strstr(html, "fig7c_angles.png"));
  assert_non_null(strstr(html, "playback.html"));
  free(html);
  snprintf(p, sizeof p, "%s/playback.json", dir);
  assert_no_nan_text(p);
  js = slurp_or_null(p);
  j = cJSON_Parse(js);
  free(js);
  assert_non_null(j);
  assert_int_equal(cJSON_GetObjectItem(j, "n_frames")->valueint, 400); /* 8 s at 50 frames/s */
  const cJSON *fr = cJSON_GetObjectItem(j, "frames");
  assert_int_equal(cJSON_GetArraySize(fr), 400);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetArrayItem(fr, 0)), 22 * 3);
  /* frame 0, point 0 (the pelvis origin) at pelvis_tx/ty/tz */
  assert_close(cJSON_GetArrayItem(cJSON_GetArrayItem(fr, 10), 0)->valuedouble, W_V * 0.2, 1e-4);
  assert_close(cJSON_GetArrayItem(cJSON_GetArrayItem(fr, 10), 2)->valuedouble, 0.93, 1e-4);
  cJSON_Delete(j);
  const char *files[] = {"playback.html", "playback.js", "three.classic.js", "three.LICENSE", "playback_data.js"};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
    struct stat sb;
    snprintf(p, sizeof p, "%s/%s", dir, files[i]);
    if (stat(p, &sb) != 0 || sb.st_size == 0) fail_msg("%s missing", p);
  }
}

static void test_no_cycle_run(void **st) {
  char dir[] = "/tmp/nms_report_fall_XXXXXX";
  assert_non_null(mkdtemp(dir));
  /* both feet loaded, then the body sinks and one foot lifts: 0.4 s, no gait cycle */
  nms_error err;
  sto_writer w[2];
  const char *u[64];
  units_of(COORDS, NMS_NQ, u, 1);
  assert_int_equal(sto_open(&w[0], dir, "coordinates", NMS_NQ, COORDS, u, 1, &err), 0);
  const char *ug[10];
  for (int i = 0; i < 10; i++) ug[i] = "N";
  assert_int_equal(sto_open(&w[1], dir, "grf", 10, GRF_COLS, ug, 0, &err), 0);
  for (int i = 0; i < 40; i++) {
    double t = i * DT, q[NMS_NQ] = {0}, g[10] = {0};
    q[C_KNEE_R] = q[C_KNEE_L] = 150 * t;
    q[C_HIPF_R] = q[C_HIPF_L] = 60 * t;
    q[C_TZ] = 0.95 - 0.6 * t * t;
    g[2] = t < 0.1 ? 330 : t < 0.2 ? 0 : 400;
    g[7] = 330 + 100 * t;
    sto_row(&w[0], t, q);
    sto_row(&w[1], t, g);
  }
  for (int k = 0; k < 2; k++) assert_int_equal(sto_close(&w[k], &err), 0);
  write_summary(dir, ", \"body_mass_kg\": 70.0");
  nms_report_options o;
  report_opts(&o);
  nms_report_result r;
  assert_int_equal(nms_report(dir, &o, &r, &err), 0);
  assert_false(r.complete);
  assert_int_equal(r.cycles_used, 0);
  assert_non_null(strstr(r.message, "no complete gait cycle"));
  assert_true(isnan(r.cycle_time_s));
  assert_close(r.mass_kg, 70.0, 0); /* summary.json's mass wins */
  char p[600];
  snprintf(p, sizeof p, "%s/gait.json", dir);
  assert_no_nan_text(p);
  char *js = slurp_or_null(p);
  cJSON *j = cJSON_Parse(js);
  free(js);
  assert_non_null(j);
  assert_false(cJSON_IsTrue(cJSON_GetObjectItem(j, "complete_gait_cycle")));
  assert_true(cJSON_IsNull(cJSON_GetObjectItem(j, "cycle_time_s")));
  assert_true(cJSON_IsNull(cJSON_GetObjectItem(j, "stance_fraction")));
  assert_non_null(strstr(cJSON_GetObjectItem(j, "message")->valuestring, "no complete gait cycle"));
  const cJSON *cv = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "curves"), "knee_flexion_r_deg");
  assert_true(cJSON_IsNull(cJSON_GetObjectItem(cv, "pearson_r")));
  cJSON_Delete(j);
  snprintf(p, sizeof p, "%s/gait_cycle.csv", dir);
  char *csv = slurp_or_null(p);
  int nl = 0;
  for (char *c = csv; *c; c++) nl += *c == '\n';
  assert_int_equal(nl, 102);
  assert_non_null(strstr(csv, "\n50,,")); /* cycle_pct 50 and empty cells */
  free(csv);
  check_png(dir, "fig4_stick", 0, 0);
  check_png(dir, "fig5_phase", 1400, 520);
  check_png(dir, "fig7c_angles", 1400, 810);
  snprintf(p, sizeof p, "%s/report.html", dir);
  char *html = slurp_or_null(p);
  assert_non_null(strstr(html, "no complete gait cycle"));
  free(html);
  rm_tree(dir);
}

static void test_cli(void **st) {
  char cmd[1400];
  const char *bin = getenv("NMSGAIT_BIN") ? getenv("NMSGAIT_BIN") : "build/nmsgait";
  if (access(bin, X_OK) != 0) skip();
  snprintf(cmd, sizeof cmd, "%s report --no-figures --no-playback %s > /dev/null", bin, fake_dir);
  int s = system(cmd);
  assert_true(WIFEXITED(s) && WEXITSTATUS(s) == 0);
  snprintf(cmd, sizeof cmd, "%s report /nonexistent/run > /dev/null 2>&1", bin);
  s = system(cmd);
  assert_true(WIFEXITED(s) && WEXITSTATUS(s) == 2);
}

/* ------------------------------------------------------------------------ browser */
static int in_path(const char *name, char *out, size_t cap) {
  const char *path = getenv("PATH");
  if (!path) path = "/usr/bin:/bin";
  char *dup = strdup(path), *save = NULL;
  int found = 0;
  for (char *d = strtok_r(dup, ":", &save); d && !found; d = strtok_r(NULL, ":", &save)) {
    snprintf(out, cap, "%s/%s", d, name);
    found = access(out, X_OK) == 0;
  }
  free(dup);
  return found;
}

static int free_port(void) {
  int s = socket(AF_INET, SOCK_STREAM, 0);
  struct sockaddr_in a = {0};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t l = sizeof a;
  if (bind(s, (struct sockaddr *)&a, sizeof a) || getsockname(s, (struct sockaddr *)&a, &l)) {
    close(s);
    return -1;
  }
  int port = ntohs(a.sin_port);
  close(s);
  return port;
}

static int port_open(int port) {
  int s = socket(AF_INET, SOCK_STREAM, 0);
  struct sockaddr_in a = {0};
  a.sin_family = AF_INET;
  a.sin_port = htons((unsigned short)port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  int ok = connect(s, (struct sockaddr *)&a, sizeof a) == 0;
  close(s);
  return ok;
}

typedef struct {
  long frame, nframes, advanced;
  char renderer[16], source[16];
} page_state;

/* headless Chromium on url: --dump-dom after budget_ms of virtual time, the title parsed */
static int page_title(const char *chromium, const char *url, int budget_ms, const char *tmp, page_state *ps) {
  char cmd[3000], out[600], prof[600];
  snprintf(out, sizeof out, "%s/dom_%d.html", tmp, budget_ms);
  snprintf(prof, sizeof prof, "%s/profile_dom_%d_%c", tmp, budget_ms, url[0]);
  snprintf(cmd, sizeof cmd,
           "timeout 120 %s --headless --no-sandbox --disable-gpu --disable-background-networking "
           "--disable-component-update --disable-sync --no-first-run --user-data-dir=%s --window-size=900,650 "
           "--virtual-time-budget=%d --dump-dom '%s' > %s 2>/dev/null",
           chromium, prof, budget_ms, url, out);
  if (system(cmd) != 0) return -1;
  char *dom = slurp_or_null(out);
  if (!dom) return -1;
  char *t = strstr(dom, "<title>");
  int ok = t && sscanf(t, "<title>nmsgait playback: frame %ld of %ld, advanced %ld (%15[^,], %15[^)])", &ps->frame,
                       &ps->nframes, &ps->advanced, ps->renderer, ps->source) == 5;
  if (!ok) print_message("page title not understood: %.200s\n", t ? t : "(no title)");
  free(dom);
  return ok ? 0 : -1;
}

static void test_playback_browser(void **st) {
  char chromium[600], python[600];
  if (!in_path("chromium", chromium, sizeof chromium) && !in_path("chromium-browser", chromium, sizeof chromium)) {
    print_message("SKIP: chromium not found (Debian: apt-get install -y chromium): the 3-D playback page was not "
                  "tested in a browser\n");
    skip();
  }
  if (!in_path("python3", python, sizeof python)) {
    print_message("SKIP: python3 not found: no local server for the playback page test\n");
    skip();
  }
  assert_non_null(fake_dir);
  char tmp[] = "/tmp/nms_report_browser_XXXXXX";
  assert_non_null(mkdtemp(tmp));
  int port = free_port();
  assert_true(port > 0);
  pid_t srv = fork();
  if (srv == 0) {
    char ps[16];
    snprintf(ps, sizeof ps, "%d", port);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(python, "python3", "-m", "http.server", ps, "--bind", "127.0.0.1", "--directory", fake_dir, (char *)NULL);
    _exit(127);
  }
  int up = 0;
  for (int i = 0; i < 100 && !(up = port_open(port)); i++) usleep(100000);
  if (!up) {
    kill(srv, SIGTERM);
    waitpid(srv, NULL, 0);
    fail_msg("the local server on port %d did not start", port);
  }
  char url[700], cmd[3000], shot[600];
  snprintf(url, sizeof url, "http://127.0.0.1:%d/playback.html", port);
  /* a screenshot after a second: the canvas is drawn on (pixels vary) */
  snprintf(shot, sizeof shot, "%s/shot.png", tmp);
  snprintf(cmd, sizeof cmd,
           "timeout 120 %s --headless --no-sandbox --disable-gpu --disable-background-networking "
           "--disable-component-update --disable-sync --no-first-run --user-data-dir=%s/profile_shot "
           "--window-size=900,650 --virtual-time-budget=1000 --screenshot=%s '%s' > /dev/null 2>&1",
           chromium, tmp, shot, url);
  int rc = system(cmd);
  page_state a = {0}, b = {0}, f = {0};
  int ra = page_title(chromium, url, 500, tmp, &a);
  int rb = page_title(chromium, url, 2000, tmp, &b);
  char furl[700];
  snprintf(furl, sizeof furl, "file://%s/playback.html", fake_dir);
  int rf = page_title(chromium, furl, 1000, tmp, &f);
  kill(srv, SIGTERM);
  waitpid(srv, NULL, 0);
  assert_int_equal(rc, 0);
  cairo_surface_t *s = cairo_image_surface_create_from_png(shot);
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) fail_msg("%s: no screenshot", shot);
  int W = cairo_image_surface_get_width(s), H = cairo_image_surface_get_height(s);
  const unsigned char *px = cairo_image_surface_get_data(s);
  int stride = cairo_image_surface_get_stride(s);
  /* the lower right part of the page: only the canvas is there */
  double sum = 0, sum2 = 0;
  long n = 0;
  unsigned seen[64] = {0};
  int distinct = 0;
  for (int y = H / 3; y < H; y++)
    for (int x = W / 2; x < W; x++) {
      const unsigned char *q = px + y * stride + 4 * x;
      double lum = 0.299 * q[2] + 0.587 * q[1] + 0.114 * q[0];
      sum += lum, sum2 += lum * lum, n++;
      unsigned key = ((q[2] >> 6) << 4) | ((q[1] >> 6) << 2) | (q[0] >> 6);
      if (!seen[key]++) distinct++;
    }
  double mean = sum / n, sdv = sqrt(fmax(0, sum2 / n - mean * mean));
  cairo_surface_destroy(s);
  print_message("playback: screenshot %dx%d, canvas luminance SD %.1f, %d colour classes; http: frame %ld/%ld "
                "advanced %ld -> %ld (%s, %s); file: advanced %ld (%s)\n",
                W, H, sdv, distinct, b.frame, b.nframes, a.advanced, b.advanced, b.renderer, b.source, f.advanced,
                f.source);
  if (sdv < 3 || distinct < 3) fail_msg("the canvas looks blank (luminance SD %.2f, %d colour classes)", sdv, distinct);
  assert_int_equal(ra, 0);
  assert_int_equal(rb, 0);
  assert_int_equal(b.nframes, 400);
  assert_string_equal(b.source, "json");  /* served: loaded playback.json */
  assert_true(a.advanced > 0);
  assert_true(b.advanced > a.advanced + 20); /* 1.5 s more at 50 frames/s: about 75 more */
  assert_int_equal(rf, 0);
  assert_string_equal(f.source, "embedded"); /* file://: from playback_data.js */
  assert_true(f.advanced > 10);
  rm_tree(tmp);
}

/* LeakSanitizer (make test-asan): fontconfig keeps its configuration until FcFini, which
 * cairo never calls; that is not a leak of ours */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libfontconfig.so\n"; }

static int teardown_all(void **st) {
  if (fake_dir) rm_tree(fake_dir);
  cairo_debug_reset_static_data(); /* cairo's font caches, for LeakSanitizer (make test-asan) */
  return 0;
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_events_clean),
      cmocka_unit_test(test_events_chatter),
      cmocka_unit_test(test_events_edges),
      cmocka_unit_test(test_normalize_sin),
      cmocka_unit_test(test_mean_sd),
      cmocka_unit_test(test_sign_conversions),
      cmocka_unit_test(test_fake_walk_report),
      cmocka_unit_test(test_no_cycle_run),
      cmocka_unit_test(test_cli),
      cmocka_unit_test(test_playback_browser),
  };
  return cmocka_run_group_tests(tests, NULL, teardown_all);
}
