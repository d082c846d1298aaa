/* passive: joint moments of soft tissue (A2). */
#include "passive.h"

#include <math.h>

double passive_moment(const double k[7], double q, double qd) {
  return k[0] * exp(-k[1] * (q - k[2])) - k[3] * exp(-k[4] * (k[5] - q)) - k[6] * qd;
}

void passive_moments(const nms_model *m, const double *q, const double *qd, double *n) {
  for (int i = 0; i < NMS_NQ; i++) {
    const nms_coord *c = &m->coord[i];
    n[c->qpos] = (c->paper_index >= 4 && c->paper_index <= 22)
                     ? passive_moment(c->passive, q[c->qpos], qd[c->qpos])
                     : 0.0;
  }
}
