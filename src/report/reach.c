/* report/reach: the muscle groups' reach over a run's postures (reach.h). */
#include "report/reach.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "body.h"
#include "controller.h"
#include "model.h"
#include "muscle.h"
#include "peripheral.h"
#include "report/kinematics.h"
#include "report/table.h"

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* the rates of a speeds.sto row in qpos order (deg/s for the angles, m/s for the slides) */
static void row_to_qvel(const nms_model *m, const rpt_table *sp, long row, double *qd) {
  for (int i = 0; i < NMS_NQ; i++) {
    const nms_coord *c = &m->coord[i];
    int col = rpt_table_find(sp, c->label);
    double v = col >= 0 ? sp->data[row * sp->ncol + col] : 0.0;
    qd[c->qpos] = isfinite(v) ? (c->is_angle ? v * M_PI / 180.0 : v) : 0.0;
  }
}

int nms_reach(const char *run_dir, const char *model_path, int every, nms_reach_result *res,
              nms_error *err) {
  memset(res, 0, sizeof *res);
  if (every < 1) every = 1;
  nms_model *m = nms_model_load(model_path ? model_path : "models/hase2002.xml", err);
  if (!m) return NMS_ERR_INPUT;
  char path[1200];
  rpt_table co = {0}, sp = {0}, ne = {0};
  snprintf(path, sizeof path, "%s/coordinates.sto", run_dir);
  if (rpt_table_read_sto(&co, path, err)) {
    nms_model_free(m);
    return NMS_ERR_INPUT;
  }
  nms_error e2;
  snprintf(path, sizeof path, "%s/speeds.sto", run_dir);
  int have_sp = rpt_table_read_sto(&sp, path, &e2) == 0 && sp.nrows == co.nrows;
  snprintf(path, sizeof path, "%s/neural.sto", run_dir);
  int have_ne = rpt_table_read_sto(&ne, path, &e2) == 0 && ne.nrows == co.nrows;
  nms_data *d = nms_data_make(m, err);
  long nsamp = co.nrows > 0 ? (co.nrows - 1) / every + 1 : 0;
  /* capacities by group, DOF and direction, one value per sample */
  double *cap = d ? malloc(sizeof(double) * (size_t)(nsamp > 0 ? nsamp : 1) * NMS_NGROUP *
                           NMS_MAX_GROUP_DOF * 2)
                  : NULL;
  int rc = 0;
  if (!d || !cap) {
    if (d) nms_error_set(err, NMS_ERR_INTERNAL, "out of memory"); /* else nms_data_make's */
    rc = NMS_ERR_INTERNAL;
    goto done;
  }
  /* the command columns c_<paper>_<label> of each group's DOF */
  int ccol[NMS_NGROUP][NMS_MAX_GROUP_DOF];
  int has_cmd[NMS_NGROUP];
  for (int g = 0; g < NMS_NGROUP; g++) {
    const nms_group *G = &m->group[g];
    has_cmd[g] = have_ne;
    for (int i = 0; i < G->ndof; i++) {
      const nms_coord *c = &m->coord[m->coord_of_qpos[G->qpos[i]]];
      char name[96];
      snprintf(name, sizeof name, "c_%d_%s", c->paper_index, c->label);
      ccol[g][i] = have_ne ? rpt_table_find(&ne, name) : -1;
      if (ccol[g][i] < 0) has_cmd[g] = 0;
    }
  }
  double share_sum[NMS_NGROUP] = {0};
  long s = 0;
  for (long r = 0; r < co.nrows; r += every, s++) {
    double q[NMS_NQ], qd[NMS_NQ] = {0};
    rpt_row_to_qpos(m, &co, r, q);
    if (have_sp) row_to_qvel(m, &sp, r, qd);
    body_set_state(m, d, q, qd);
    muscle_geometry(m, d, qd);
    for (int g = 0; g < NMS_NGROUP; g++) {
      const nms_group *G = &m->group[g];
      double A[NMS_MAX_GROUP_DOF * NMS_MAX_GROUP_MUSCLE];
      nms_group_matrix(m, d, g, 0, A, NULL);
      for (int i = 0; i < G->ndof; i++)
        for (int k = 0; k < 2; k++)
          cap[((g * NMS_MAX_GROUP_DOF + i) * 2 + k) * nsamp + s] =
              peripheral_capacity(G->ndof, G->nmuscle, A, NMS_STIM_MAX, i, k ? -1 : 1);
      if (!has_cmd[g]) continue;
      double c[NMS_MAX_GROUP_DOF], cs[NMS_MAX_GROUP_DOF];
      int finite = 1;
      for (int i = 0; i < G->ndof; i++) {
        c[i] = ne.data[r * ne.ncol + ccol[g][i]];
        finite &= isfinite(c[i]);
      }
      if (!finite) continue;
      res->with_command[g]++;
      double share = 1.0;
      if (!peripheral_reachable(G->ndof, G->nmuscle, A, c, NMS_STIM_MAX, NULL)) {
        res->out_of_reach[g]++;
        /* the largest share of the command along its direction within reach */
        double lo = 0.0, hi = 1.0, lambda[NMS_MAX_GROUP_DOF] = {0};
        for (int it = 0; it < 30; it++) {
          double mid = 0.5 * (lo + hi);
          for (int i = 0; i < G->ndof; i++) cs[i] = mid * c[i];
          if (peripheral_reachable(G->ndof, G->nmuscle, A, cs, NMS_STIM_MAX, lambda)) lo = mid;
          else hi = mid;
        }
        share = lo;
      }
      share_sum[g] += share;
    }
  }
  res->samples = nsamp;
  for (int g = 0; g < NMS_NGROUP; g++)
    res->mean_share[g] = res->with_command[g] ? share_sum[g] / res->with_command[g] : NAN;
  /* reach.csv, written whole to a temporary and renamed */
  char tmp[1300];
  snprintf(path, sizeof path, "%s/reach.csv", run_dir);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!f) {
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: cannot write", tmp);
    rc = NMS_ERR_INTERNAL;
    goto done;
  }
  fprintf(f, "group,dof,direction,mean_Nm,min_Nm,p10_Nm,below_10Nm_share,samples\n");
  double *v = malloc(sizeof(double) * (size_t)(nsamp > 0 ? nsamp : 1));
  for (int g = 0; v && g < NMS_NGROUP; g++) {
    const nms_group *G = &m->group[g];
    for (int i = 0; i < G->ndof; i++)
      for (int k = 0; k < 2; k++) {
        const double *x = cap + ((g * NMS_MAX_GROUP_DOF + i) * 2 + k) * nsamp;
        double sum = 0.0;
        long below = 0;
        for (long j = 0; j < nsamp; j++) {
          v[j] = x[j];
          sum += x[j];
          below += x[j] < 10.0;
        }
        qsort(v, (size_t)nsamp, sizeof *v, cmp_double);
        fprintf(f, "%s,%s,%c,%.6g,%.6g,%.6g,%.6g,%ld\n", nms_group_name[g],
                m->coord[m->coord_of_qpos[G->qpos[i]]].label, k ? '-' : '+',
                nsamp ? sum / nsamp : NAN, nsamp ? v[0] : NAN, nsamp ? v[nsamp / 10] : NAN,
                nsamp ? (double)below / nsamp : NAN, nsamp);
      }
  }
  int bad = !v || ferror(f);
  free(v);
  if (fclose(f) || bad || rename(tmp, path)) {
    remove(tmp);
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: cannot write", path);
    rc = NMS_ERR_INTERNAL;
  }
done:
  free(cap);
  if (d) nms_data_free(d);
  rpt_table_free(&co);
  rpt_table_free(&sp);
  rpt_table_free(&ne);
  nms_model_free(m);
  return rc;
}
