// Helpers of the tests of a derivation folder (derivations/*): a step's result
// by id, and the folder checked again with text appended to one of its files
// (a deliberately wrong step), copied to a temporary place first.
#pragma once

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "dualpeg/verify/checker.hpp"
#include "dualpeg/verify/paper.hpp"

namespace dualpeg_test {

inline const dualpeg::verify::StepResult& step(const dualpeg::verify::CheckReport& rep, const std::string& id) {
  const dualpeg::verify::StepResult* r = rep.find(id);
  if (!r) FAIL("no step " << id);
  return *r;
}

// The folder `folder` copied to a temporary place with `extra` appended to
// `file`, and checked.
inline dualpeg::verify::CheckReport check_with(const std::string& folder, const std::string& file,
                                               const std::string& extra) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() /
                       ("dualpeg-" + fs::path(folder).filename().string() + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::copy(folder, dir);
  std::ofstream(dir / file, std::ios::app) << extra;
  struct Remove {
    fs::path p;
    ~Remove() { fs::remove_all(p); }
  } remove{dir};
  return dualpeg::verify::check(dualpeg::verify::load_derivation_folder(dir.string()).files);
}

}  // namespace dualpeg_test
