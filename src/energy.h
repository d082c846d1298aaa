/* energy: metabolic rates of the muscles (A11, A12) and the rest of the body (A13). */
#ifndef NMS_ENERGY_H
#define NMS_ENERGY_H

#include "model.h"

#define NMS_EPS_A 0.1    /* activation heat coefficient, W/kg */
#define NMS_EPS_M 40.0   /* maintenance heat coefficient, W/kg */
#define NMS_EPS_S 0.25   /* shortening heat coefficient */

typedef struct {
  double activation_W, maintenance_W, shortening_W, work_W;
} nms_energy_rate;

/* A11 for one muscle: mass w (kg), pcsa A (m^2), stimulus s, f_L, dL/dt (m/s), force F (N). */
nms_energy_rate energy_muscle_rate(double w_kg, double pcsa_m2, double s, double fl,
                                   double Ldot_mps, double F_N);

/* A13: basal rate B = 0.685 M + 29.8 W. */
double energy_basal_rate(double mass_kg);

/* Sum of A11 over all muscles at the last evaluation, W. */
double energy_muscles_rate(const nms_model *m, const nms_data *d);

#endif
