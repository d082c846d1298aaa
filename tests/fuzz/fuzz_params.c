/* libFuzzer target: the .par reader (src/io/params.c) on arbitrary bytes.  It must never
 * crash, leak or read out of bounds; an error must name the file and a line. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/params.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char path[64];
  snprintf(path, sizeof path, "/tmp/nmsgait_fuzz_params_%d.par", (int)getpid());
  FILE *f = fopen(path, "wb");
  if (!f) return 0;
  fwrite(data, 1, size, f);
  fclose(f);
  nms_params p;
  nms_error err;
  memset(&err, 0, sizeof err);
  if (nms_params_read(path, &p, &err) != 0) {
    /* a clear message: it names a file (this one, or the state file it points to) and a line
     * or the reason */
    if (err.code != NMS_ERR_INPUT || !strchr(err.msg, ':') || err.msg[0] != '/') abort();
  } else {
    /* what was read must write and read back to the same values */
    char out[80];
    snprintf(out, sizeof out, "%s.out", path);
    nms_params q;
    if (nms_params_write(out, &p, &err) == 0) {
      if (nms_params_read(out, &q, &err) != 0) abort();
      double a[NMS_NSEARCH], b[NMS_NSEARCH];
      nms_params_to_vector(&p, a);
      nms_params_to_vector(&q, b);
      if (memcmp(a, b, sizeof a) != 0) abort();
      unlink(out);
    }
  }
  unlink(path);
  return 0;
}
