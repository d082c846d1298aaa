/* Helpers shared by the command-line front ends (the files in cli/). */
#ifndef NMS_CLI_COMMON_H
#define NMS_CLI_COMMON_H

#include <stddef.h>

/* A default path (models/..., params/..., data/..., web): the working directory's, else the one
 * beside the executable (build/nmsgait -> ../rel, build/mpi/... -> ../../rel).  Returns rel
 * when neither exists, so that the error names the path the user would expect. */
const char *cli_find_default(const char *rel, char *buf, size_t cap);

#endif
