/* report/internal: the state of one report, shared by report.c, figures.c and output.c. */
#ifndef NMS_REPORT_INTERNAL_H
#define NMS_REPORT_INTERNAL_H

#include <cjson/cJSON.h>

#include "report/analysis.h"
#include "report/mapping.h"
#include "report/report.h"
#include "report/table.h"

#define RPT_MAX_CONTACT 4096

/* Paper, section 3.3 */
#define PAPER_SPEED_MPS 1.39
#define PAPER_STRIDE_M 1.52
#define PAPER_STEP_WIDTH_M 0.20
#define PAPER_CYCLE_S 1.09

enum { REF_KIN, REF_GRF, REF_MOM, REF_MOM3D, REF_EMG, REF_N };
extern const char *const rpt_ref_files[REF_N];

typedef struct {
  char name[96];
  char unit[24];
  char label[96];
  int fig;
  const rpt_spec *spec; /* NULL for a muscle force */
  int available;        /* the run has its source columns */
  double mean[RPT_NPT], sd[RPT_NPT];
  int has_ref;
  char ref_file[48], ref_col[96];
  double ref[RPT_NPT];
  double r, rms;        /* Pearson r and RMS difference vs the reference (NaN: none) */
  int npair;
} rpt_curve;

typedef struct {
  double t0, t1;        /* right heel strike to the next */
  double stance;        /* right toe-off - t0, s */
  double dsupport;      /* both feet on the ground, s */
  double speed, stride, width;
  int used;
} rpt_cycle;

typedef struct {
  const char *dir;
  nms_report_options opt;
  rpt_run run;
  struct nms_model *model; /* NULL: no kinematics (Fig. 4, playback) */
  char model_path[1024];
  cJSON *summary;          /* summary.json or NULL */
  double mass_kg;
  char mass_source[128];
  rpt_event_rule rule;
  rpt_contact contact[2][RPT_MAX_CONTACT];
  int ncontact[2];
  rpt_cycle *cycle;
  int ncycle, nused;
  char cycles_rule[200];
  int complete;
  char message[320];
  double st_mean[7], st_sd[7]; /* speed, stride, width, cycle time, cadence, stance, dsupport */
  rpt_curve *curve;
  int ncurve;
  double *points;          /* coordinates rows x RPT_NPOINT x 3, NULL without a model */
  long npoint_rows;
  rpt_table ref[REF_N];
  int have_ref[REF_N];
  cJSON *ref_st;           /* spatiotemporal.json */
  cJSON *ref_met;          /* metabolic_cost.json */
  char ref_dir[1024], web_dir[1024];
  char warnings[1024];
  int figures_written, playback_viewer;
} rpt_ctx;

enum { ST_SPEED, ST_STRIDE, ST_WIDTH, ST_CYCLE, ST_CADENCE, ST_STANCE, ST_DSUPPORT };

void rpt_warn(rpt_ctx *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* figures.c */
int rpt_fig4(rpt_ctx *c, nms_error *err);
int rpt_fig5(rpt_ctx *c, nms_error *err);
int rpt_fig7(rpt_ctx *c, nms_error *err);

/* output.c */
int rpt_write_html(rpt_ctx *c, nms_error *err);
int rpt_write_playback(rpt_ctx *c, nms_error *err);
/* three.js's single-file ES module as a classic script defining the global THREE */
int rpt_wrap_esm(const char *src_path, const char *dst_path, nms_error *err);
int rpt_copy_file(const char *src, const char *dst, nms_error *err);

/* JSON number or null */
void rpt_json_num(cJSON *o, const char *key, double v);
cJSON *rpt_json_read(const char *path);
double rpt_json_get(const cJSON *o, const char *key); /* NaN if absent or not a number */

#endif
