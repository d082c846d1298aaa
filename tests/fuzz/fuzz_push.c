/* libFuzzer target: the --push spec parser (src/push.c). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"

static nms_model *M;

int LLVMFuzzerInitialize(int *argc, char ***argv) {
  nms_error err;
  M = nms_model_load("models/hase2002.xml", &err);
  if (!M) abort();
  return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char spec[1024];
  if (size >= sizeof spec) size = sizeof spec - 1;
  memcpy(spec, data, size);
  spec[size] = '\0';
  nms_push p;
  nms_error err;
  if (nms_push_parse(M, spec, "fuzz", &p, &err) == 0) {
    if (!(p.t_s >= 0) || !(p.dur_s > 0) || !isfinite(p.f_N[0] + p.f_N[1] + p.f_N[2])) abort();
    if (p.body <= 0 || p.body >= M->mj->nbody) abort();
  } else if (err.code != NMS_ERR_INPUT || !strstr(err.msg, "fuzz")) {
    abort();
  }
  return 0;
}
