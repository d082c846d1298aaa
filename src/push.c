/* push: external forces on a segment over a time window (paper 3.2). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

static int parse_number(const char *s, double *out) {
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE || !isfinite(v)) return -1;
  *out = v;
  return 0;
}

int nms_push_parse(const nms_model *m, const char *spec, const char *where, nms_push *out,
                   nms_error *err) {
  memset(out, 0, sizeof *out);
  out->body = m->pelvis_body;
  out->t_s = out->dur_s = NAN;
  char buf[512];
  if (strlen(spec) >= sizeof buf) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: push spec is longer than %zu characters", where, sizeof buf - 1);
    return -1;
  }
  strcpy(buf, spec);
  int seen[6] = {0};
  static const char *keys[] = {"t", "dur", "fx", "fy", "fz", "body"};
  char *save = NULL;
  for (char *item = strtok_r(buf, ",", &save); item; item = strtok_r(NULL, ",", &save)) {
    char *eq = strchr(item, '=');
    if (!eq) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: field '%s': expected key=value", where, item);
      return -1;
    }
    *eq = '\0';
    const char *key = item, *val = eq + 1;
    int k = -1;
    for (int i = 0; i < 6; i++)
      if (strcmp(key, keys[i]) == 0) k = i;
    if (k < 0) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: field '%s': unknown key (known: t, dur, fx, fy, fz, body)",
                    where, key);
      return -1;
    }
    if (seen[k]++) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: field '%s': given twice", where, key);
      return -1;
    }
    if (k == 5) {
      out->body = nms_model_body_id(m, val);
      if (out->body < 0) {
        nms_error_set(err, NMS_ERR_INPUT, "%s: field 'body': no segment named '%s' in %s", where, val,
                      m->path);
        return -1;
      }
      continue;
    }
    double v;
    if (parse_number(val, &v)) {
      nms_error_set(err, NMS_ERR_INPUT, "%s: field '%s': '%s' is not a number", where, key, val);
      return -1;
    }
    if (k == 0) out->t_s = v;
    if (k == 1) out->dur_s = v;
    if (k >= 2) out->f_N[k - 2] = v;
  }
  if (!seen[0] || !seen[1]) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: field '%s': required", where, !seen[0] ? "t" : "dur");
    return -1;
  }
  if (out->t_s < 0 || out->dur_s <= 0) {
    nms_error_set(err, NMS_ERR_INPUT, "%s: field '%s': must be %s", where, out->t_s < 0 ? "t" : "dur",
                  out->t_s < 0 ? ">= 0" : "> 0");
    return -1;
  }
  return 0;
}
