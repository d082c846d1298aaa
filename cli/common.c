/* Helpers shared by the command-line front ends. */
#include "common.h"

#include <stdio.h>
#include <string.h>
#include <unistd.h>

const char *cli_find_default(const char *rel, char *buf, size_t cap) {
  if (access(rel, R_OK) == 0) return rel;
  char exe[1024];
  ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) return rel;
  exe[n] = '\0';
  char *slash = strrchr(exe, '/');
  if (!slash) return rel;
  *slash = '\0';
  static const char *const up[] = {"..", "../.."};
  for (int k = 0; k < 2; k++) {
    snprintf(buf, cap, "%s/%s/%s", exe, up[k], rel);
    if (access(buf, R_OK) == 0) return buf;
  }
  return rel;
}
