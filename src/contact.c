/* contact: ground reaction forces (A4). */
#include "contact.h"

#include <math.h>
#include <string.h>

#include "body.h"

void contact_reset(nms_data *d) {
  memset(d->contact_active, 0, sizeof d->contact_active);
  memset(d->contact_rest, 0, sizeof d->contact_rest);
}

void contact_forces(const nms_model *m, nms_data *d, double mu, double *qfrc) {
  const double xi1 = NMS_XI1_N_PER_M, xi2 = NMS_XI2_NS_PER_M;
  double moment[2][2] = {{0, 0}, {0, 0}};
  memset(d->grf, 0, sizeof d->grf);
  for (int j = 0; j < NMS_NCONTACT; j++) {
    const double *h = body_site_pos(d, m->contact_site[j]);
    double hd[3];
    double *G = d->contact_force[j];
    memcpy(d->contact_pos[j], h, sizeof(double) * 3);
    d->contact_slipping[j] = 0;
    if (h[2] >= 0.0) {
      G[0] = G[1] = G[2] = 0.0;
      memset(d->contact_vel[j], 0, sizeof d->contact_vel[j]);
      continue;
    }
    body_site_velocity(m, d, m->contact_site[j], hd);
    memcpy(d->contact_vel[j], hd, sizeof hd);
    /* a point that touched down during this step has its rest point where it is now */
    const double *h0 = d->contact_active[j] ? d->contact_rest[j] : h;
    G[0] = -xi1 * (h[0] - h0[0]) - xi2 * hd[0];
    G[1] = -xi1 * (h[1] - h0[1]) - xi2 * hd[1];
    G[2] = -xi1 * h[2] + xi2 * fmax(-hd[2], 0.0);
    if (mu > 0.0) {
      double gt = hypot(G[0], G[1]), lim = mu * G[2];
      if (gt > lim && gt > 0.0) {
        G[0] *= lim / gt;
        G[1] *= lim / gt;
        d->contact_slipping[j] = 1;
      }
    }
    int foot = m->contact_foot[j];
    body_point_force(m, d, m->foot_body[foot], G, h, qfrc);
    for (int k = 0; k < 3; k++) d->grf[foot][k] += G[k];
    moment[foot][0] += G[2] * h[0];
    moment[foot][1] += G[2] * h[1];
  }
  for (int f = 0; f < 2; f++) {
    if (d->grf[f][2] > 1e-9) {
      d->cop[f][0] = moment[f][0] / d->grf[f][2];
      d->cop[f][1] = moment[f][1] / d->grf[f][2];
    } else {
      d->cop[f][0] = d->cop[f][1] = 0.0;
    }
  }
}

void contact_commit(const nms_model *m, nms_data *d, double mu) {
  (void)m;
  for (int j = 0; j < NMS_NCONTACT; j++) {
    const double *h = d->contact_pos[j];
    if (h[2] >= 0.0) {
      d->contact_active[j] = 0;
      continue;
    }
    if (!d->contact_active[j]) {
      d->contact_active[j] = 1;
      d->contact_rest[j][0] = h[0];
      d->contact_rest[j][1] = h[1];
    } else if (mu > 0.0 && d->contact_slipping[j]) {
      /* rest point moved so that the spring-damper force equals the friction limit */
      for (int k = 0; k < 2; k++)
        d->contact_rest[j][k] =
            h[k] + (d->contact_force[j][k] + NMS_XI2_NS_PER_M * d->contact_vel[j][k]) / NMS_XI1_N_PER_M;
    }
  }
}
