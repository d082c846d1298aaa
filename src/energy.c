/* energy: A11-A13. */
#include "energy.h"

nms_energy_rate energy_muscle_rate(double w_kg, double pcsa_m2, double s, double fl,
                                   double Ldot_mps, double F_N) {
  nms_energy_rate r;
  r.activation_W = NMS_EPS_A * w_kg * s;       /* E_A = eps_A w s */
  r.maintenance_W = NMS_EPS_M * w_kg * fl * s; /* E_M = eps_M w f_L s */
  if (Ldot_mps < 0) {                          /* shortening */
    r.shortening_W = -Ldot_mps * NMS_EPS_S * pcsa_m2 * NMS_ETA_N_PER_M2 * fl * s;
    r.work_W = -Ldot_mps * F_N;
  } else {
    r.shortening_W = r.work_W = 0.0;
  }
  return r;
}

double energy_basal_rate(double mass_kg) { return 0.685 * mass_kg + 29.8; }

double energy_muscles_rate(const nms_model *m, const nms_data *d) {
  double sum = 0;
  for (int i = 0; i < m->nmuscle; i++) {
    nms_energy_rate r = energy_muscle_rate(m->muscle[i].mass_kg, m->muscle[i].pcsa_m2, d->stim[i],
                                           d->fl[i], d->lengthening_mps[i], d->force_N[i]);
    sum += r.activation_W + r.maintenance_W + r.shortening_W + r.work_W;
  }
  return sum;
}
