#pragma once
/// `fedem-run CASE.yaml [-o OUT.h5] [--threads N] [--set k=v]... [--check] [--resume]
/// [--overwrite] [--summary FILE.json] [--quiet]`: load, validate, run and report a case.
/// Exit status: 0 success, 1 failed run (instability, a fatal stage not converged, an error
/// while running), 2 bad input (nothing written), 130 interrupted (checkpoint written).
namespace fedem::app {

int run_case_main(int argc, char** argv);

}  // namespace fedem::app
