/* io/json: atomic JSON files. */
#include "io/json.h"

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

int nms_json_write(cJSON *o, const char *dir, const char *name, nms_error *err) {
  char *text = cJSON_Print(o);
  cJSON_Delete(o);
  char path[1100], tmp[1100];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  snprintf(tmp, sizeof tmp, "%s/.%s.tmp", dir, name);
  FILE *f = fopen(tmp, "w");
  int ok = f && text && fputs(text, f) >= 0 && fputc('\n', f) != EOF;
  if (f) ok &= fclose(f) == 0;
  free(text);
  if (!ok || rename(tmp, path) != 0) {
    unlink(tmp);
    nms_error_set(err, NMS_ERR_INTERNAL, "%s: writing failed", path);
    return -1;
  }
  return 0;
}
