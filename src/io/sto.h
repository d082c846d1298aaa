/* io/sto: OpenSim Storage (.sto) files, streamed row by row.
 * The file is written under a temporary name and renamed when closed, so a run that stops
 * half way never leaves a file that looks complete. */
#ifndef NMS_IO_STO_H
#define NMS_IO_STO_H

#include <stdio.h>

#include "nmsgait.h"

typedef struct {
  FILE *f;
  char tmp_path[1100];
  char path[1100];
  long nrows;
  long nrows_offset;
  int ncol;
} sto_writer;

/* cols: ncol names (without "time"); units: ncol unit strings. */
int sto_open(sto_writer *w, const char *dir, const char *name, int ncol, const char *const *cols,
             const char *const *units, int in_degrees, nms_error *err);
void sto_row(sto_writer *w, double t, const double *vals);
int sto_close(sto_writer *w, nms_error *err);
void sto_abort(sto_writer *w);

/* Reads a .sto file written by sto_open (for tests and the report): returns the number of
 * rows, fills *names (ncol+1 including time) and *data (row-major, malloc'd). */
long sto_read(const char *path, int *ncol, char ***names, double **data, nms_error *err);
void sto_free_names(char **names, int ncol);

#endif
