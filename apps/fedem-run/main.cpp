/// fedem-run: command-line driver. `fedem-run CASE.yaml ...` runs a case (run_case.cpp);
/// `--demo NAME` is reserved for demonstrations (the sample-preparation demo fills it in).
#include <cstring>
#include <iostream>

#include "run_case.hpp"

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--demo") == 0 || std::strncmp(argv[i], "--demo=", 7) == 0) {
      std::cerr << "fedem-run: no demonstration is available in this build\n";
      return 2;
    }
  }
  return fedem::app::run_case_main(argc, argv);
}
