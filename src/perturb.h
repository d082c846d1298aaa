/* perturb: the standard push protocol and slopes (the paper 3.2: 80 N mediolateral on the
 * pelvis for 0.2 s), for a parameter set that walks. */
#ifndef NMS_PERTURB_H
#define NMS_PERTURB_H

#include "nmsgait.h"

#define NMS_PERTURB_MAX_DIR 16
#define NMS_PERTURB_MAX_SLOPE 16

typedef struct {
  double duration_s;     /* each run (60 s) */
  double push_dur_s;     /* 0.2 s */
  double step_N, max_N;  /* magnitudes step_N, 2 step_N, ... up to max_N */
  int ndir;              /* horizontal directions, evenly spaced from +X (8) */
  int nphase;            /* phases of the gait cycle (4) */
  int strike;            /* pushes start at this right heel strike plus the phase (4) */
  int nslope;
  double slope_deg[NMS_PERTURB_MAX_SLOPE];
} nms_perturb_options;

void nms_perturb_options_default(nms_perturb_options *o);

typedef struct {
  int base_fell;
  double base_fall_time_s;
  char base_fall_cause[160];
  double cycle_time_s, strike_time_s;
  int ndir;
  double dir_deg[NMS_PERTURB_MAX_DIR];
  double max_survived_N[NMS_PERTURB_MAX_DIR]; /* at every phase; 0: not even step_N */
  int nslope;
  double slope_deg[NMS_PERTURB_MAX_SLOPE];
  int slope_survived[NMS_PERTURB_MAX_SLOPE];
  double slope_fall_time_s[NMS_PERTURB_MAX_SLOPE];
  long runs;
} nms_perturb_result;

/* The base run must walk through duration_s; if it falls, the protocol stops there and says
 * so (result.base_fell).  Writes out_dir/perturb.json when out_dir is not NULL. */
int nms_perturb(const nms_model *m, const nms_controller *ctrl, const nms_options *base,
                const nms_perturb_options *po, const char *out_dir, nms_perturb_result *r,
                nms_error *err);

#endif
