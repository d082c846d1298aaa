/* nmsgait reach RUN_DIR: the muscle groups' reach over a run's postures (src/report/reach.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common.h"
#include "model.h"
#include "report/reach.h"

static void reach_usage(FILE *f) {
  fprintf(f,
          "usage: nmsgait reach RUN_DIR [--model FILE] [--every N]\n"
          "  at every N-th sample (default 1) of RUN_DIR/coordinates.sto and speeds.sto, the\n"
          "  largest pure moment each muscle group gives about each of its DOF, both ways\n"
          "  (stimulus <= 1, the group's other DOF at 0), into RUN_DIR/reach.csv; and, from\n"
          "  neural.sto, how often each group's command was out of its reach\n");
}

int cmd_reach(int argc, char **argv) {
  const char *dir = NULL, *model = NULL;
  long every = 1;
  for (int i = 2; i < argc; i++) {
    const char *a = argv[i];
    if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
      reach_usage(stdout);
      return 0;
    }
    if (!strcmp(a, "--model") || !strcmp(a, "--every")) {
      if (i + 1 >= argc) {
        fprintf(stderr, "nmsgait reach: option %s needs a value\n", a);
        return NMS_ERR_INPUT;
      }
      const char *v = argv[++i];
      if (!strcmp(a, "--model")) {
        model = v;
        continue;
      }
      char *end;
      errno = 0;
      every = strtol(v, &end, 10);
      if (end == v || *end || errno || every < 1 || every > 1000000) {
        fprintf(stderr, "nmsgait reach: option --every: '%s' is not a whole number >= 1\n", v);
        return NMS_ERR_INPUT;
      }
      continue;
    }
    if (a[0] == '-') {
      fprintf(stderr, "nmsgait reach: unknown option '%s' (see nmsgait reach --help)\n", a);
      return NMS_ERR_INPUT;
    }
    if (dir) {
      fprintf(stderr, "nmsgait reach: one RUN_DIR only ('%s' and '%s')\n", dir, a);
      return NMS_ERR_INPUT;
    }
    dir = a;
  }
  if (!dir) {
    reach_usage(stderr);
    return NMS_ERR_INPUT;
  }
  char buf[1100];
  if (!model) model = cli_find_default("models/hase2002.xml", buf, sizeof buf);
  nms_reach_result r;
  nms_error err = {0};
  int rc = nms_reach(dir, model, (int)every, &r, &err);
  if (rc) {
    fprintf(stderr, "nmsgait reach: %s\n", err.msg);
    return rc;
  }
  printf("%ld samples\n", r.samples);
  for (int g = 0; g < NMS_NGROUP; g++) {
    if (!r.with_command[g]) {
      printf("%-10s no command in neural.sto\n", nms_group_name[g]);
      continue;
    }
    printf("%-10s command out of reach at %5.1f %% of the samples; on average %.3f of it within "
           "reach\n", nms_group_name[g], 100.0 * r.out_of_reach[g] / r.with_command[g],
           r.mean_share[g]);
  }
  printf("capacities by DOF: %s/reach.csv\n", dir);
  return 0;
}
