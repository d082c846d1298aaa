/* report/table: a column table read from a run's .sto file or from a reference .csv. */
#ifndef NMS_REPORT_TABLE_H
#define NMS_REPORT_TABLE_H

#include "nmsgait.h"

typedef struct {
  int ncol;      /* columns, including the first (time or cycle_pct) */
  long nrows;
  char **names;
  double *data;  /* row-major nrows x ncol; blank CSV cells are NaN */
  double *col0;  /* the first column, contiguous (time or cycle_pct) */
} rpt_table;

/* Both return 0 on success; the table is empty (and needs no free) on failure. */
int rpt_table_read_sto(rpt_table *tb, const char *path, nms_error *err);
int rpt_table_read_csv(rpt_table *tb, const char *path, nms_error *err);
void rpt_table_free(rpt_table *tb);

/* Column index by exact name, -1 if absent. */
int rpt_table_find(const rpt_table *tb, const char *name);
/* Copies column c into out (nrows values). */
void rpt_table_column(const rpt_table *tb, int c, double *out);

#endif
