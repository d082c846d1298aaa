/* The committed model files are the generator's output for the committed anatomy data: the
 * paper's model, and its variant with the limits' tissue damping (Makefile LIMIT_TAU). */
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "testutil.h"

static void test_model_matches_generator(void **st) {
  char path[64], cmd[512];
  snprintf(path, sizeof path, "/tmp/nmsgait_model_check_%d.xml", (int)getpid());
  snprintf(cmd, sizeof cmd, "python3 tools/gen_model.py data/anatomy %s && cmp -s %s models/hase2002.xml",
           path, path);
  if (system(cmd) != 0) fail_msg("models/hase2002.xml differs from `make model` output; run make model");
  snprintf(cmd, sizeof cmd, "python3 tools/gen_model.py --limit-tau 0.005 data/anatomy %s && "
           "cmp -s %s models/hase2002-limit-damping.xml", path, path);
  if (system(cmd) != 0)
    fail_msg("models/hase2002-limit-damping.xml differs from `make model` output; run make model");
  snprintf(cmd, sizeof cmd, "rm -f %s", path);
  if (system(cmd)) fail_msg("cleanup failed");
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_model_matches_generator)};
  return cmocka_run_group_tests_name("model_file", tests, NULL, NULL);
}
