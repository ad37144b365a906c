// Skipping a test that cannot run here (no mpirun): exit code 77, which ctest reports as skipped
// (SKIP_RETURN_CODE, set for every test in tests/CMakeLists.txt), never as a pass. Each ctest entry
// runs one test case, so only that case is skipped; a run of the whole binary stops there.
#pragma once
#include <cstdlib>
#include <iostream>
#include <string>

namespace gp::test {

inline constexpr int kSkipReturnCode = 77;

[[noreturn]] inline void skip_test(const std::string& why) {
  std::cout << "SKIP: " << why << std::endl;
  std::exit(kSkipReturnCode);
}

}  // namespace gp::test
