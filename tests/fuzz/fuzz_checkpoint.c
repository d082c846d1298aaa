/* libFuzzer target: the search checkpoint reader (src/search/optimize.c, nms_optimize_peek).
 * A damaged checkpoint must be refused with NMS_ERR_INPUT naming the file, never crash. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "search/optimize.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char dir[64], path[96];
  snprintf(dir, sizeof dir, "/tmp/nmsgait_fuzz_ck_%d", (int)getpid());
  mkdir(dir, 0777);
  snprintf(path, sizeof path, "%s/checkpoint", dir);
  FILE *f = fopen(path, "wb");
  if (!f) return 0;
  fwrite(data, 1, size, f);
  fclose(f);
  nms_optimize_options o;
  nms_error err;
  memset(&err, 0, sizeof err);
  int done = 0;
  if (nms_optimize_peek(dir, &o, &done, &err) != 0) {
    if (err.code != NMS_ERR_INPUT || !strstr(err.msg, "checkpoint")) abort();
  } else if (done < 0) {
    abort();
  }
  unlink(path);
  return 0;
}
