/* report/mapping: column names and signs of the reference set.
 *
 * Signs, checked numerically against the model's kinematics (docs/report.md):
 * pelvis_rotation + moves the right hip forward and pelvis_list + lowers it, as in OpenSim;
 * pelvis_tilt + pitches the pelvis forward (anterior), the reference's is posterior: flipped.
 * lumbar_bending + bends the trunk to the right and lumbar_rotation + brings the right
 * shoulder forward, as in the reference.  The spine's three flexion joints (q6, q7, q8) sum
 * to the thorax-pelvis flexion, the reference's lumbar_extension with the sign flipped. */
#include "report/mapping.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

#define K "kinematics.csv"
#define G "grf.csv"
#define MO "moments.csv"
#define M3 "moments_3d_partial.csv"

const rpt_spec rpt_specs[] = {
    {"pelvis_tilt_deg", K, "deg", "pelvis tilt (+ posterior)", RPT_FIG_ANGLE, RPT_SRC_COORD, -1, RPT_PER_NONE, {"pelvis_tilt"}, "-pelvis_tilt"},
    {"pelvis_list_deg", K, "deg", "pelvis list (+ right side down)", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"pelvis_list"}, "+pelvis_list"},
    {"pelvis_rotation_deg", K, "deg", "pelvis rotation (+ right side forward)", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"pelvis_rotation"}, "+pelvis_rotation"},
    {"hip_flexion_r_deg", K, "deg", "right hip flexion", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"hip_flexion_r"}, "+hip_flexion_r"},
    {"hip_adduction_r_deg", K, "deg", "right hip adduction", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"hip_adduction_r"}, "+hip_adduction_r"},
    {"hip_rotation_r_deg", K, "deg", "right hip internal rotation", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"hip_rotation_r"}, "+hip_rotation_r"},
    {"knee_flexion_r_deg", K, "deg", "right knee flexion", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"knee_flexion_r"}, "+knee_flexion_r"},
    {"ankle_dorsiflexion_r_deg", K, "deg", "right ankle dorsiflexion", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"ankle_dorsiflexion_r"}, "+ankle_dorsiflexion_r"},
    {"hip_flexion_l_deg", K, "deg", "left hip flexion", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"hip_flexion_l"}, "+hip_flexion_l"},
    {"hip_adduction_l_deg", K, "deg", "left hip adduction", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"hip_adduction_l"}, "+hip_adduction_l"},
    {"hip_rotation_l_deg", K, "deg", "left hip internal rotation", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"hip_rotation_l"}, "+hip_rotation_l"},
    {"knee_flexion_l_deg", K, "deg", "left knee flexion", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"knee_flexion_l"}, "+knee_flexion_l"},
    {"ankle_dorsiflexion_l_deg", K, "deg", "left ankle dorsiflexion", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"ankle_dorsiflexion_l"}, "+ankle_dorsiflexion_l"},
    {"lumbar_extension_deg", K, "deg", "lumbar extension (thorax to pelvis)", RPT_FIG_ANGLE, RPT_SRC_COORD, -1, RPT_PER_NONE,
     {"lumbar_lower_flexion", "lumbar_upper_flexion", "thorax_flexion"}, "-(lumbar_lower_flexion + lumbar_upper_flexion + thorax_flexion)"},
    {"lumbar_bending_deg", K, "deg", "lumbar bending (+ to the right)", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"lumbar_bending"}, "+lumbar_bending"},
    {"lumbar_rotation_deg", K, "deg", "lumbar rotation (+ right side forward)", RPT_FIG_ANGLE, RPT_SRC_COORD, 1, RPT_PER_NONE, {"lumbar_rotation"}, "+lumbar_rotation"},
    {"Fz_vertical_R_BW", G, "BW", "right vertical GRF (+ up)", RPT_FIG_GRF, RPT_SRC_GRF, 1, RPT_PER_BW, {"ground_force_r_vz"}, "+ground_force_r_vz / (m g)"},
    {"Fx_anteroposterior_R_BW", G, "BW", "right fore-aft GRF (+ forward)", RPT_FIG_GRF, RPT_SRC_GRF, 1, RPT_PER_BW, {"ground_force_r_vx"}, "+ground_force_r_vx / (m g)"},
    {"Fy_mediolateral_R_BW", G, "BW", "right mediolateral GRF (+ to the right)", RPT_FIG_GRF, RPT_SRC_GRF, -1, RPT_PER_BW, {"ground_force_r_vy"}, "-ground_force_r_vy / (m g)"},
    {"Fz_vertical_L_BW", G, "BW", "left vertical GRF (+ up)", RPT_FIG_GRF, RPT_SRC_GRF, 1, RPT_PER_BW, {"ground_force_l_vz"}, "+ground_force_l_vz / (m g)"},
    {"Fx_anteroposterior_L_BW", G, "BW", "left fore-aft GRF (+ forward)", RPT_FIG_GRF, RPT_SRC_GRF, 1, RPT_PER_BW, {"ground_force_l_vx"}, "+ground_force_l_vx / (m g)"},
    {"Fy_mediolateral_L_BW", G, "BW", "left mediolateral GRF (+ to the right)", RPT_FIG_GRF, RPT_SRC_GRF, -1, RPT_PER_BW, {"ground_force_l_vy"}, "-ground_force_l_vy / (m g)"},
    {"hip_extension_moment_r_Nm_per_kg", MO, "N m/kg", "right hip extension moment", RPT_FIG_MOMENT, RPT_SRC_MOMENT, -1, RPT_PER_KG,
     {"hip_flexion_r_muscle_moment", "hip_flexion_r_passive_moment"}, "-(hip_flexion_r muscle + passive moment) / m"},
    {"knee_extension_moment_r_Nm_per_kg", MO, "N m/kg", "right knee extension moment", RPT_FIG_MOMENT, RPT_SRC_MOMENT, -1, RPT_PER_KG,
     {"knee_flexion_r_muscle_moment", "knee_flexion_r_passive_moment"}, "-(knee_flexion_r muscle + passive moment) / m"},
    {"ankle_plantarflexion_moment_r_Nm_per_kg", MO, "N m/kg", "right ankle plantarflexion moment", RPT_FIG_MOMENT, RPT_SRC_MOMENT, -1, RPT_PER_KG,
     {"ankle_dorsiflexion_r_muscle_moment", "ankle_dorsiflexion_r_passive_moment"}, "-(ankle_dorsiflexion_r muscle + passive moment) / m"},
    {"hip_extension_moment_l_Nm_per_kg", MO, "N m/kg", "left hip extension moment", RPT_FIG_MOMENT, RPT_SRC_MOMENT, -1, RPT_PER_KG,
     {"hip_flexion_l_muscle_moment", "hip_flexion_l_passive_moment"}, "-(hip_flexion_l muscle + passive moment) / m"},
    {"knee_extension_moment_l_Nm_per_kg", MO, "N m/kg", "left knee extension moment", RPT_FIG_MOMENT, RPT_SRC_MOMENT, -1, RPT_PER_KG,
     {"knee_flexion_l_muscle_moment", "knee_flexion_l_passive_moment"}, "-(knee_flexion_l muscle + passive moment) / m"},
    {"ankle_plantarflexion_moment_l_Nm_per_kg", MO, "N m/kg", "left ankle plantarflexion moment", RPT_FIG_MOMENT, RPT_SRC_MOMENT, -1, RPT_PER_KG,
     {"ankle_dorsiflexion_l_muscle_moment", "ankle_dorsiflexion_l_passive_moment"}, "-(ankle_dorsiflexion_l muscle + passive moment) / m"},
    {"hip_abduction_moment_r_Nm_per_kg", M3, "N m/kg", "right hip abduction moment", RPT_FIG_MOMENT, RPT_SRC_MOMENT, -1, RPT_PER_KG,
     {"hip_adduction_r_muscle_moment", "hip_adduction_r_passive_moment"}, "-(hip_adduction_r muscle + passive moment) / m"},
    {"hip_internal_rotation_moment_r_Nm_per_kg", M3, "N m/kg", "right hip internal rotation moment", RPT_FIG_MOMENT, RPT_SRC_MOMENT, 1, RPT_PER_KG,
     {"hip_rotation_r_muscle_moment", "hip_rotation_r_passive_moment"}, "+(hip_rotation_r muscle + passive moment) / m"},
};
const int rpt_nspec = (int)(sizeof rpt_specs / sizeof rpt_specs[0]);

const rpt_spec *rpt_spec_find(const char *name) {
  for (int i = 0; i < rpt_nspec; i++)
    if (!strcmp(rpt_specs[i].name, name)) return &rpt_specs[i];
  return NULL;
}

/* reference EMG envelope -> a substring of the model's muscle name */
static const char *const emg_map[][2] = {
    {"gluteus_maximus_norm", "gluteus_maximus"},
    {"gluteus_medius_norm", "gluteus_medius_minimus_middle"},
    {"medial_hamstrings_norm", "medial_hamstrings"},
    {"biceps_femoris_norm", "biceps_femoris_long_head"},
    {"rectus_femoris_norm", "rectus_femoris"},
    {"vastus_lateralis_norm", "vasti"},
    {"gastrocnemius_norm", "gastrocnemius"},
    {"soleus_norm", "soleus"},
    {"tibialis_anterior_norm", "ankle_dorsiflexors"},
};

const char *rpt_emg_for_muscle(const char *muscle) {
  for (size_t i = 0; i < sizeof emg_map / sizeof emg_map[0]; i++)
    if (strstr(muscle, emg_map[i][1])) return emg_map[i][0];
  return NULL;
}

static const char *const src_file[RPT_NSRC] = {"coordinates", "moments", "grf", "muscles"};

int rpt_run_load(rpt_run *run, const char *dir, nms_error *err) {
  memset(run, 0, sizeof *run);
  snprintf(run->dir, sizeof run->dir, "%s", dir);
  int any = 0;
  char path[1200];
  for (int s = 0; s < RPT_NSRC; s++) {
    nms_error e = {0};
    snprintf(path, sizeof path, "%s/%s.sto", dir, src_file[s]);
    run->have[s] = rpt_table_read_sto(&run->tab[s], path, &e) == 0;
    if (run->have[s]) any = 1;
    else {
      size_t l = strlen(run->missing);
      snprintf(run->missing + l, sizeof run->missing - l, "%s%s.sto", l ? ", " : "", src_file[s]);
    }
  }
  nms_error e = {0};
  snprintf(path, sizeof path, "%s/speeds.sto", dir);
  run->have_speed = rpt_table_read_sto(&run->speed, path, &e) == 0;
  if (!run->have_speed) {
    size_t l = strlen(run->missing);
    snprintf(run->missing + l, sizeof run->missing - l, "%sspeeds.sto", l ? ", " : "");
  }
  if (!any) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: no readable run output (coordinates.sto, grf.sto, moments.sto, muscles.sto)", dir);
    return -1;
  }
  return 0;
}

void rpt_run_free(rpt_run *run) {
  for (int s = 0; s < RPT_NSRC; s++)
    if (run->have[s]) rpt_table_free(&run->tab[s]);
  if (run->have_speed) rpt_table_free(&run->speed);
  memset(run, 0, sizeof *run);
}

int rpt_series(const rpt_run *run, const char *name, double **out, const double **t, long *n) {
  const rpt_spec *sp = rpt_spec_find(name);
  int src, col[3], ncol = 0;
  double scale = 1;
  if (sp) {
    src = sp->src;
    if (!run->have[src]) return -1;
    for (int k = 0; k < 3 && sp->cols[k]; k++) {
      col[ncol] = rpt_table_find(&run->tab[src], sp->cols[k]);
      if (col[ncol] < 0) return -1;
      ncol++;
    }
    double m = run->mass_kg > 0 ? run->mass_kg : 68.0;
    scale = sp->sign / (sp->per == RPT_PER_KG ? m : sp->per == RPT_PER_BW ? m * NMS_GRAVITY : 1.0);
  } else {
    size_t l = strlen(name);
    if (l < 3 || strcmp(name + l - 2, "_N")) return -1;
    src = RPT_SRC_MUSCLE;
    if (!run->have[src]) return -1;
    char c[128];
    snprintf(c, sizeof c, "%.*s_force", (int)(l - 2), name);
    col[0] = rpt_table_find(&run->tab[src], c);
    if (col[0] < 0) return -1;
    ncol = 1;
  }
  const rpt_table *tb = &run->tab[src];
  double *y = malloc(sizeof(double) * (size_t)(tb->nrows > 0 ? tb->nrows : 1));
  for (long r = 0; r < tb->nrows; r++) {
    double s = 0;
    for (int k = 0; k < ncol; k++) s += tb->data[r * tb->ncol + col[k]];
    y[r] = scale * s;
  }
  *out = y;
  *t = tb->col0;
  *n = tb->nrows;
  return 0;
}

int rpt_right_leg_muscles(const rpt_run *run, char names[][64], int max) {
  if (!run->have[RPT_SRC_MUSCLE]) return 0;
  const rpt_table *tb = &run->tab[RPT_SRC_MUSCLE];
  int n = 0;
  for (int c = 1; c < tb->ncol; c++) {
    const char *s = tb->names[c];
    size_t l = strlen(s);
    /* L<digits>R_<name>_force */
    if (s[0] != 'L' || l < 9 || strcmp(s + l - 6, "_force")) continue;
    size_t i = 1;
    while (isdigit((unsigned char)s[i])) i++;
    if (i == 1 || s[i] != 'R' || s[i + 1] != '_') continue;
    if (n < max) snprintf(names[n], 64, "%.*s", (int)(l - 6), s);
    n++;
  }
  return n < max ? n : max;
}
