/* The committed model files are the generator's output for the committed anatomy data: the
 * paper's model, and its variant with the limits' tissue damping (Makefile LIMIT_TAU). */
#include <stdlib.h>

#include "testutil.h"

static void test_model_matches_generator(void **st) {
  int rc = system("python3 tools/gen_model.py data/anatomy /tmp/nmsgait_model_check.xml && "
                  "cmp -s /tmp/nmsgait_model_check.xml models/hase2002.xml");
  if (rc != 0) fail_msg("models/hase2002.xml differs from `make model` output; run make model");
  rc = system("python3 tools/gen_model.py --limit-tau 0.005 data/anatomy /tmp/nmsgait_model_check.xml && "
              "cmp -s /tmp/nmsgait_model_check.xml models/hase2002-limit-damping.xml");
  if (rc != 0) fail_msg("models/hase2002-limit-damping.xml differs from `make model` output; run make model");
  if (system("rm -f /tmp/nmsgait_model_check.xml")) fail_msg("cleanup failed");
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_model_matches_generator)};
  return cmocka_run_group_tests_name("model_file", tests, NULL, NULL);
}
