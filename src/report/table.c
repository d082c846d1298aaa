/* report/table: .sto and .csv column tables. */
#include "report/table.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/sto.h"

static void fill_col0(rpt_table *tb) {
  tb->col0 = malloc(sizeof(double) * (size_t)(tb->nrows > 0 ? tb->nrows : 1));
  for (long r = 0; r < tb->nrows; r++) tb->col0[r] = tb->data[r * tb->ncol];
}

int rpt_table_read_sto(rpt_table *tb, const char *path, nms_error *err) {
  memset(tb, 0, sizeof *tb);
  int ncol = 0;
  char **names = NULL;
  double *data = NULL;
  long n = sto_read(path, &ncol, &names, &data, err);
  if (n < 0) return -1;
  tb->ncol = ncol;
  tb->nrows = n;
  tb->names = names;
  tb->data = data;
  for (int c = 0; c < ncol; c++)
    if (!tb->names[c]) tb->names[c] = strdup("");
  fill_col0(tb);
  return 0;
}

/* splits one CSV line in place; returns the number of fields */
static int split_csv(char *line, char **field, int max) {
  int n = 0;
  char *p = line;
  for (;;) {
    if (n < max) field[n] = p;
    n++;
    char *q = p;
    while (*q && *q != ',' && *q != '\n' && *q != '\r') q++;
    char c = *q;
    *q = '\0';
    if (c != ',') break;
    p = q + 1;
  }
  return n;
}

int rpt_table_read_csv(rpt_table *tb, const char *path, nms_error *err) {
  memset(tb, 0, sizeof *tb);
  FILE *f = fopen(path, "r");
  if (!f) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: cannot open", path);
    return -1;
  }
  char *line = NULL;
  size_t cap = 0;
  enum { MAXF = 256 };
  char *field[MAXF];
  if (getline(&line, &cap, f) <= 0) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: line 1: no header", path);
    free(line);
    fclose(f);
    return -1;
  }
  int ncol = split_csv(line, field, MAXF);
  if (ncol > MAXF) ncol = MAXF;
  tb->ncol = ncol;
  tb->names = calloc((size_t)ncol, sizeof(char *));
  for (int c = 0; c < ncol; c++) tb->names[c] = strdup(field[c]);
  long rcap = 128;
  tb->data = malloc(sizeof(double) * (size_t)(rcap * ncol));
  long lineno = 1;
  while (getline(&line, &cap, f) > 0) {
    lineno++;
    if (line[0] == '\n' || line[0] == '\r' || line[0] == '\0') continue;
    if (tb->nrows == rcap) {
      rcap *= 2;
      tb->data = realloc(tb->data, sizeof(double) * (size_t)(rcap * ncol));
    }
    int nf = split_csv(line, field, MAXF);
    for (int c = 0; c < ncol; c++) {
      double v = NAN;
      if (c < nf && field[c][0]) {
        char *end;
        v = strtod(field[c], &end);
        if (end == field[c]) v = NAN;
      }
      tb->data[tb->nrows * ncol + c] = v;
    }
    tb->nrows++;
  }
  free(line);
  fclose(f);
  (void)lineno;
  fill_col0(tb);
  return 0;
}

void rpt_table_free(rpt_table *tb) {
  if (tb->names) sto_free_names(tb->names, tb->ncol);
  free(tb->data);
  free(tb->col0);
  memset(tb, 0, sizeof *tb);
}

int rpt_table_find(const rpt_table *tb, const char *name) {
  for (int c = 0; c < tb->ncol; c++)
    if (tb->names[c] && !strcmp(tb->names[c], name)) return c;
  return -1;
}

void rpt_table_column(const rpt_table *tb, int c, double *out) {
  for (long r = 0; r < tb->nrows; r++) out[r] = tb->data[r * tb->ncol + c];
}
