/* report/kinematics: stick points from body_set_state. */
#include "report/kinematics.h"

#include <math.h>
#include <string.h>

#include "body.h"
#include "model.h"

const char *const rpt_point_names[RPT_NPOINT] = {
    "pelvis",     "hip_r",   "hip_l",   "lumbar_lower", "lumbar_upper", "thorax",  "neck",    "head",
    "shoulder_r", "elbow_r", "hand_r",  "shoulder_l",   "elbow_l",      "hand_l",  "knee_r",  "ankle_r",
    "heel_r",     "toe_r",   "knee_l",  "ankle_l",      "heel_l",       "toe_l"};

const rpt_segment rpt_segments[] = {
    {RPT_P_HIP_R, RPT_P_PELVIS, RPT_SIDE_TRUNK},
    {RPT_P_PELVIS, RPT_P_HIP_L, RPT_SIDE_TRUNK},
    {RPT_P_PELVIS, RPT_P_LUMBAR_LOWER, RPT_SIDE_TRUNK},
    {RPT_P_LUMBAR_LOWER, RPT_P_LUMBAR_UPPER, RPT_SIDE_TRUNK},
    {RPT_P_LUMBAR_UPPER, RPT_P_THORAX, RPT_SIDE_TRUNK},
    {RPT_P_THORAX, RPT_P_NECK, RPT_SIDE_TRUNK},
    {RPT_P_NECK, RPT_P_HEAD, RPT_SIDE_TRUNK},
    {RPT_P_NECK, RPT_P_SHOULDER_R, RPT_SIDE_RIGHT},
    {RPT_P_SHOULDER_R, RPT_P_ELBOW_R, RPT_SIDE_RIGHT},
    {RPT_P_ELBOW_R, RPT_P_HAND_R, RPT_SIDE_RIGHT},
    {RPT_P_NECK, RPT_P_SHOULDER_L, RPT_SIDE_LEFT},
    {RPT_P_SHOULDER_L, RPT_P_ELBOW_L, RPT_SIDE_LEFT},
    {RPT_P_ELBOW_L, RPT_P_HAND_L, RPT_SIDE_LEFT},
    {RPT_P_HIP_R, RPT_P_KNEE_R, RPT_SIDE_RIGHT},
    {RPT_P_KNEE_R, RPT_P_ANKLE_R, RPT_SIDE_RIGHT},
    {RPT_P_ANKLE_R, RPT_P_HEEL_R, RPT_SIDE_RIGHT},
    {RPT_P_HEEL_R, RPT_P_TOE_R, RPT_SIDE_RIGHT},
    {RPT_P_TOE_R, RPT_P_ANKLE_R, RPT_SIDE_RIGHT},
    {RPT_P_HIP_L, RPT_P_KNEE_L, RPT_SIDE_LEFT},
    {RPT_P_KNEE_L, RPT_P_ANKLE_L, RPT_SIDE_LEFT},
    {RPT_P_ANKLE_L, RPT_P_HEEL_L, RPT_SIDE_LEFT},
    {RPT_P_HEEL_L, RPT_P_TOE_L, RPT_SIDE_LEFT},
    {RPT_P_TOE_L, RPT_P_ANKLE_L, RPT_SIDE_LEFT},
};
const int rpt_nsegment = (int)(sizeof rpt_segments / sizeof rpt_segments[0]);

void rpt_row_to_qpos(const nms_model *m, const rpt_table *coord, long row, double *qpos) {
  memcpy(qpos, m->q_stand, sizeof(double) * NMS_NQ);
  for (int i = 0; i < NMS_NQ; i++) {
    const nms_coord *c = &m->coord[i];
    int col = rpt_table_find(coord, c->label);
    if (col < 0) continue;
    double v = coord->data[row * coord->ncol + col];
    if (!isfinite(v)) continue;
    if (c->is_angle) qpos[c->qpos] = v * M_PI / 180.0;
    else qpos[c->qpos] = v - m->mj->body_pos[3 * m->pelvis_body + (c->paper_index - 23)];
  }
}

static int site(const nms_model *m, const char *name) { return mj_name2id(m->mj, mjOBJ_SITE, name); }
static int body(const nms_model *m, const char *name) { return mj_name2id(m->mj, mjOBJ_BODY, name); }

static void copy3(double *dst, const double *src) { memcpy(dst, src, 3 * sizeof(double)); }
static void mid3(double *dst, const double *a, const double *b) {
  for (int k = 0; k < 3; k++) dst[k] = 0.5 * (a[k] + b[k]);
}

int rpt_stick_points(const nms_model *m, const rpt_table *coord, double *out, nms_error *err) {
  nms_data *d = nms_data_make(m, err);
  if (!d) return -1;
  const char *bname[RPT_NPOINT] = {0};
  bname[RPT_P_PELVIS] = "pelvis";
  bname[RPT_P_HIP_R] = "thigh_r";
  bname[RPT_P_HIP_L] = "thigh_l";
  bname[RPT_P_LUMBAR_LOWER] = "lumbar_lower";
  bname[RPT_P_LUMBAR_UPPER] = "lumbar_upper";
  bname[RPT_P_THORAX] = "thorax";
  bname[RPT_P_SHOULDER_R] = "upper_arm_r";
  bname[RPT_P_ELBOW_R] = "forearm_r";
  bname[RPT_P_SHOULDER_L] = "upper_arm_l";
  bname[RPT_P_ELBOW_L] = "forearm_l";
  bname[RPT_P_KNEE_R] = "shank_r";
  bname[RPT_P_ANKLE_R] = "foot_r";
  bname[RPT_P_KNEE_L] = "shank_l";
  bname[RPT_P_ANKLE_L] = "foot_l";
  int bid[RPT_NPOINT];
  for (int p = 0; p < RPT_NPOINT; p++) bid[p] = bname[p] ? body(m, bname[p]) : -1;
  const int s_head = site(m, "fallcheck_head"), s_hand_r = site(m, "fallcheck_hand_r"),
            s_hand_l = site(m, "fallcheck_hand_l");
  const int s_heel[2][2] = {{site(m, "contact_r_heel_med"), site(m, "contact_r_heel_lat")},
                            {site(m, "contact_l_heel_med"), site(m, "contact_l_heel_lat")}};
  const int s_toe[2][2] = {{site(m, "contact_r_toe_med"), site(m, "contact_r_toe_lat")},
                           {site(m, "contact_l_toe_med"), site(m, "contact_l_toe_lat")}};
  double q[NMS_NQ], qd[NMS_NQ] = {0};
  for (long r = 0; r < coord->nrows; r++) {
    rpt_row_to_qpos(m, coord, r, q);
    body_set_state(m, d, q, qd);
    double *P = out + r * RPT_NPOINT * 3;
    for (int p = 0; p < RPT_NPOINT; p++) {
      const double *x = bid[p] > 0 ? body_xpos(d, bid[p]) : body_xpos(d, m->pelvis_body);
      copy3(P + 3 * p, x);
    }
    mid3(P + 3 * RPT_P_NECK, P + 3 * RPT_P_SHOULDER_R, P + 3 * RPT_P_SHOULDER_L);
    if (s_head >= 0) copy3(P + 3 * RPT_P_HEAD, body_site_pos(d, s_head));
    if (s_hand_r >= 0) copy3(P + 3 * RPT_P_HAND_R, body_site_pos(d, s_hand_r));
    if (s_hand_l >= 0) copy3(P + 3 * RPT_P_HAND_L, body_site_pos(d, s_hand_l));
    for (int f = 0; f < 2; f++) {
      int heel = f ? RPT_P_HEEL_L : RPT_P_HEEL_R, toe = f ? RPT_P_TOE_L : RPT_P_TOE_R;
      int ankle = f ? RPT_P_ANKLE_L : RPT_P_ANKLE_R;
      if (s_heel[f][0] >= 0 && s_heel[f][1] >= 0)
        mid3(P + 3 * heel, body_site_pos(d, s_heel[f][0]), body_site_pos(d, s_heel[f][1]));
      else copy3(P + 3 * heel, P + 3 * ankle);
      if (s_toe[f][0] >= 0 && s_toe[f][1] >= 0)
        mid3(P + 3 * toe, body_site_pos(d, s_toe[f][0]), body_site_pos(d, s_toe[f][1]));
      else copy3(P + 3 * toe, P + 3 * ankle);
    }
  }
  nms_data_free(d);
  return 0;
}
