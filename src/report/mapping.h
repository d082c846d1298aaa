/* report/mapping: the run's outputs as the reference set's columns, names and signs
 * (data/gait-reference/SOURCES.md, docs/model.md; the table is in docs/report.md). */
#ifndef NMS_REPORT_MAPPING_H
#define NMS_REPORT_MAPPING_H

#include "report/table.h"

enum { RPT_SRC_COORD, RPT_SRC_MOMENT, RPT_SRC_GRF, RPT_SRC_MUSCLE, RPT_NSRC };
enum { RPT_PER_NONE, RPT_PER_KG, RPT_PER_BW };
enum { RPT_FIG_ANGLE, RPT_FIG_MOMENT, RPT_FIG_GRF, RPT_FIG_MUSCLE };

typedef struct {
  const char *name;     /* gait_cycle.csv column, = the reference column */
  const char *ref_file; /* reference file in data/gait-reference, NULL: none */
  const char *unit;
  const char *label;    /* panel title */
  int fig;
  int src;
  double sign;          /* value = sign * sum(cols) / (1, mass, or mass g) */
  int per;
  const char *cols[3];  /* summed columns of the source .sto */
  const char *rule;     /* the conversion in words (gait.json, docs) */
} rpt_spec;

extern const rpt_spec rpt_specs[];
extern const int rpt_nspec;
const rpt_spec *rpt_spec_find(const char *name);

/* EMG envelope of the reference (emg_envelope.csv, another subject) for a muscle name of
 * the model, NULL if none. */
const char *rpt_emg_for_muscle(const char *muscle);

/* A run directory's tables. */
typedef struct {
  char dir[1024];
  rpt_table tab[RPT_NSRC];
  int have[RPT_NSRC];
  rpt_table speed;
  int have_speed;
  double mass_kg; /* set by the caller (summary.json, the model, or 68 kg) */
  char missing[512]; /* files that could not be read, for the report */
} rpt_run;

/* Reads what exists of coordinates, speeds, grf, moments and muscles .sto in dir.
 * Fails (NMS_ERR_INPUT) only when none of them can be read. */
int rpt_run_load(rpt_run *run, const char *dir, nms_error *err);
void rpt_run_free(rpt_run *run);

/* The time series of a gait_cycle.csv column: a spec name, or "<muscle>_N" (muscle force,
 * N).  On success *out is malloc'd (n values, the times of *t).  -1: the run lacks it. */
int rpt_series(const rpt_run *run, const char *name, double **out, const double **t, long *n);

/* Right-leg muscles of the run (muscles.sto columns L..R_<name>_force): names into
 * names[][64], returns the count. */
int rpt_right_leg_muscles(const rpt_run *run, char names[][64], int max);

#endif
