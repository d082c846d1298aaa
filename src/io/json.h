/* io/json: a cJSON object written as DIR/NAME through a temporary file and a rename, so that a
 * half-written file never looks complete. */
#ifndef NMS_IO_JSON_H
#define NMS_IO_JSON_H

#include <cjson/cJSON.h>

#include "nmsgait.h"

/* Writes and deletes o. */
int nms_json_write(cJSON *o, const char *dir, const char *name, nms_error *err);

#endif
