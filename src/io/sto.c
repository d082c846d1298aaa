/* io/sto: OpenSim Storage writer and reader. */
#include "io/sto.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int sto_open(sto_writer *w, const char *dir, const char *name, int ncol, const char *const *cols,
             const char *const *units, int in_degrees, nms_error *err) {
  memset(w, 0, sizeof *w);
  snprintf(w->path, sizeof w->path, "%s/%s.sto", dir, name);
  snprintf(w->tmp_path, sizeof w->tmp_path, "%s/.%s.sto.tmp", dir, name);
  w->f = fopen(w->tmp_path, "w");
  if (!w->f) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: cannot write the output file", w->tmp_path);
    return -1;
  }
  w->ncol = ncol;
  fprintf(w->f, "%s\nversion=1\n", name);
  w->nrows_offset = ftell(w->f);
  fprintf(w->f, "nRows=%010ld\nnColumns=%d\ninDegrees=%s\n", 0L, ncol + 1, in_degrees ? "yes" : "no");
  fprintf(w->f, "columnUnits=s");
  for (int i = 0; i < ncol; i++) fprintf(w->f, ",%s", units[i]);
  fprintf(w->f, "\nsource=nmsgait\nendheader\ntime");
  for (int i = 0; i < ncol; i++) fprintf(w->f, "\t%s", cols[i]);
  fputc('\n', w->f);
  return 0;
}

void sto_row(sto_writer *w, double t, const double *vals) {
  fprintf(w->f, "%.6f", t);
  for (int i = 0; i < w->ncol; i++) fprintf(w->f, "\t%.9g", vals[i]);
  fputc('\n', w->f);
  w->nrows++;
}

int sto_close(sto_writer *w, nms_error *err) {
  if (!w->f) return 0;
  int bad = fseek(w->f, w->nrows_offset, SEEK_SET) != 0;
  if (!bad) bad = fprintf(w->f, "nRows=%010ld", w->nrows) < 0;
  bad |= fclose(w->f) != 0;
  w->f = NULL;
  if (bad || rename(w->tmp_path, w->path) != 0) {
    unlink(w->tmp_path);
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: writing the output file failed", w->path);
    return -1;
  }
  return 0;
}

void sto_abort(sto_writer *w) {
  if (!w->f) return;
  fclose(w->f);
  w->f = NULL;
  unlink(w->tmp_path);
}

void sto_free_names(char **names, int ncol) {
  if (!names) return;
  for (int i = 0; i < ncol; i++) free(names[i]);
  free(names);
}

long sto_read(const char *path, int *ncol_out, char ***names_out, double **data_out, nms_error *err) {
  FILE *f = fopen(path, "r");
  if (!f) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: cannot open", path);
    return -1;
  }
  char *line = NULL;
  size_t cap = 0;
  long nrows = -1, lineno = 0;
  int ncol = -1;
  while (getline(&line, &cap, f) > 0) {
    lineno++;
    if (strncmp(line, "nRows=", 6) == 0) nrows = atol(line + 6);
    if (strncmp(line, "nColumns=", 9) == 0) ncol = atoi(line + 9);
    if (strncmp(line, "endheader", 9) == 0) break;
  }
  if (nrows < 0 || ncol < 1 || getline(&line, &cap, f) <= 0) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: line %ld: not an OpenSim storage header", path, lineno);
    free(line);
    fclose(f);
    return -1;
  }
  char **names = calloc(ncol, sizeof *names);
  double *data = malloc(sizeof(double) * (nrows > 0 ? nrows : 1) * ncol);
  char *save = NULL, *tok = strtok_r(line, "\t\n", &save);
  for (int i = 0; i < ncol && tok; i++, tok = strtok_r(NULL, "\t\n", &save)) names[i] = strdup(tok);
  for (long r = 0; r < nrows; r++) {
    if (getline(&line, &cap, f) <= 0) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: %ld rows announced, %ld found", path, nrows, r);
      sto_free_names(names, ncol);
      free(data);
      free(line);
      fclose(f);
      return -1;
    }
    char *p = line;
    for (int c = 0; c < ncol; c++) data[r * ncol + c] = strtod(p, &p);
  }
  free(line);
  fclose(f);
  *ncol_out = ncol;
  *names_out = names;
  *data_out = data;
  return nrows;
}
