// The reduced multi-seed evaluation in CI: scripts/evaluate_accuracy.sh --quick (ci_short, seeds
// 1..3, 2 runs at once) with --check loose, i.e. accuracy_table.py's loose regression bars on every
// band's worst max position and yaw error, the minimum 3-sigma fraction and the convergence time.
// Issue 4's real targets are printed in the same table but not asserted. Paths from cmake/eval.cmake.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace {

TEST(AccuracyQuick, ReducedEvaluationStaysWithinTheLooseBars) {
  const std::string out = ACCURACY_QUICK_OUTPUT_DIR;
  const std::string log = out + ".log";
  const std::string command = std::string("rm -rf '") + out + "' && '" + EVALUATE_ACCURACY_SCRIPT +
                              "' --quick --check loose --jobs 2 --bin-dir '" + LANDING_BIN_DIR + "' --out '" + out +
                              "' > '" + log + "' 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream file(log);
  std::stringstream text;
  text << file.rdbuf();
  std::cout << text.str();
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "see " << log;
  EXPECT_NE(text.str().find("CHECK loose passed"), std::string::npos);
}

}  // namespace
