/* The groups' reach over a run (report/reach.h): on a 0.02 s run (three samples), the trunk's
 * and the arms' capacities in reach.csv against a second computation here: each sample's
 * posture and rates read back from coordinates.sto and speeds.sto by column name, A10's
 * matrix assembled from the muscles' moment arms and force gains, and the LP solved by
 * enumerating its vertices (lp_vertex.h).  The command shares against the counts the
 * simulation kept (summary.json's infeasible evaluations cannot be compared sample by
 * sample, so only the bounds are checked); bad input names the file and exits with an
 * error, leaving no reach.csv. */
#include <stdlib.h>
#include <string.h>

#include "body.h"
#include "lp_vertex.h"
#include "model.h"
#include "muscle.h"
#include "report/reach.h"
#include "report/table.h"
#include "testutil.h"

static void test_reach_against_lp(void **st) {
  (void)st;
  char dir[] = "/tmp/nms_reach_XXXXXX";
  assert_non_null(mkdtemp(dir));
  char cmd[512];
  const char *bin = getenv("NMSGAIT_BIN") ? getenv("NMSGAIT_BIN") : "build/nmsgait";
  snprintf(cmd, sizeof cmd,
           "%s simulate --params params/start_reference.par --duration 0.02 --out %s/run "
           "> /dev/null", bin, dir);
  assert_int_equal(system(cmd), 0);
  char run[300];
  snprintf(run, sizeof run, "%s/run", dir);
  nms_reach_result r;
  nms_error err;
  assert_int_equal(nms_reach(run, TEST_MODEL, 1, &r, &err), 0);
  assert_int_equal(r.samples, 3);
  for (int g = 0; g < NMS_NGROUP; g++) {
    assert_int_equal(r.with_command[g], 3);
    assert_true(r.out_of_reach[g] >= 0 && r.out_of_reach[g] <= 3);
    assert_true(r.mean_share[g] >= 0 && r.mean_share[g] <= 1);
  }
  /* the second computation */
  nms_model *m = nms_model_load(TEST_MODEL, &err);
  assert_non_null(m);
  nms_data *d = nms_data_make(m, &err);
  rpt_table co, sp;
  char path[400];
  snprintf(path, sizeof path, "%s/coordinates.sto", run);
  assert_int_equal(rpt_table_read_sto(&co, path, &err), 0);
  snprintf(path, sizeof path, "%s/speeds.sto", run);
  assert_int_equal(rpt_table_read_sto(&sp, path, &err), 0);
  assert_int_equal(co.nrows, 3);
  /* capacities [group][dof][sign][sample] */
  static double want[NMS_NGROUP][NMS_MAX_GROUP_DOF][2][3];
  for (long row = 0; row < 3; row++) {
    double q[NMS_NQ], qd[NMS_NQ];
    memcpy(q, m->q_stand, sizeof q);
    for (int i = 0; i < NMS_NQ; i++) {
      const nms_coord *c = &m->coord[i];
      int kc = rpt_table_find(&co, c->label), ks = rpt_table_find(&sp, c->label);
      assert_true(kc > 0 && ks > 0);
      double vq = co.data[row * co.ncol + kc], vs = sp.data[row * sp.ncol + ks];
      q[c->qpos] = c->is_angle ? vq * M_PI / 180
                               : vq - m->mj->body_pos[3 * m->pelvis_body + (c->paper_index - 23)];
      qd[c->qpos] = c->is_angle ? vs * M_PI / 180 : vs;
    }
    body_set_state(m, d, q, qd);
    muscle_geometry(m, d, qd);
    for (int g = 2; g < NMS_NGROUP; g++) { /* the trunk and the arms: few enough muscles */
      const nms_group *G = &m->group[g];
      double A[NMS_MAX_GROUP_DOF * NMS_MAX_GROUP_MUSCLE] = {0};
      for (int k = 0; k < G->nmuscle; k++) {
        const nms_muscle *mu = &m->muscle[G->muscle[k]];
        for (int cc = 0; cc < mu->ncross; cc++)
          for (int i = 0; i < G->ndof; i++)
            if (G->qpos[i] == mu->cross_qpos[cc])
              A[i * G->nmuscle + k] += d->arm_m[G->muscle[k]][cc] * d->gain_N[G->muscle[k]];
      }
      assert_true(lp_vertex_full_rank(G->ndof, G->nmuscle, A));
      for (int i = 0; i < G->ndof; i++)
        for (int s = 0; s < 2; s++)
          want[g][i][s][row] = lp_vertex_capacity(G->ndof, G->nmuscle, A, 1.0, i, s ? -1 : 1);
    }
  }
  /* reach.csv: group,dof,direction,mean_Nm,min_Nm,... */
  snprintf(path, sizeof path, "%s/reach.csv", run);
  rpt_table rc;
  assert_int_equal(rpt_table_read_csv(&rc, path, &err), 0);
  char *text = slurp(path, NULL);
  int checked = 0;
  double worst = 0;
  for (int g = 2; g < NMS_NGROUP; g++) {
    const nms_group *G = &m->group[g];
    for (int i = 0; i < G->ndof; i++)
      for (int s = 0; s < 2; s++) {
        char key[128];
        snprintf(key, sizeof key, "\n%s,%s,%c,", nms_group_name[g],
                 m->coord[m->coord_of_qpos[G->qpos[i]]].label, s ? '-' : '+');
        char *line = strstr(text, key);
        assert_non_null(line);
        double mean = strtod(line + strlen(key), &line), mn = strtod(line + 1, NULL);
        double wm = (want[g][i][s][0] + want[g][i][s][1] + want[g][i][s][2]) / 3,
               wmin = fmin(want[g][i][s][0], fmin(want[g][i][s][1], want[g][i][s][2]));
        assert_close(mean, wm, 1e-3 * (1 + wm));
        assert_close(mn, wmin, 1e-3 * (1 + wmin));
        worst = fmax(worst, fabs(mean - wm) / (1 + wm));
        checked++;
      }
  }
  printf("  %d capacities of the trunk and the arms over 3 samples: worst relative difference "
         "from the LP %.2e\n", checked, worst);
  assert_int_equal(checked, 2 * (5 + 2 + 2));
  free(text);
  rpt_table_free(&rc);
  rpt_table_free(&co);
  rpt_table_free(&sp);
  /* bad input: a directory without a run; no reach.csv */
  snprintf(path, sizeof path, "%s/empty", dir);
  snprintf(cmd, sizeof cmd, "mkdir -p %s", path);
  assert_int_equal(system(cmd), 0);
  assert_int_not_equal(nms_reach(path, TEST_MODEL, 1, &r, &err), 0);
  assert_non_null(strstr(err.msg, "coordinates.sto"));
  char csv[450];
  snprintf(csv, sizeof csv, "%s/reach.csv", path);
  assert_null(fopen(csv, "r"));
  nms_data_free(d);
  nms_model_free(m);
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  assert_int_equal(system(cmd), 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_reach_against_lp)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
