// dualpeg CLI — where the installed data lives (derivations/, geometries/).
//
// Relocatable: nothing of the source or install path is compiled in. The data
// directory is, in this order,
//   1. $DUALPEG_DATA_DIR, when set and not empty;
//   2. the executable's directory (/proc/self/exe) joined with the relative
//      path from bin/ to share/dualpeg fixed at configure time (normally
//      "../share/dualpeg"). Installed, that is PREFIX/share/dualpeg wherever
//      the prefix was moved; in the build tree build/cli/../share/dualpeg,
//      whose entries link to the source folders (top-level CMakeLists.txt).
//
// Typical use:
//   std::string derivations = (data_dir() / "derivations").string();
#pragma once

#include <filesystem>

namespace dualpeg::cli {

// The data directory as above. Does not check that it exists: the reader of a
// file in it reports the full path when it is missing.
std::filesystem::path data_dir();

}  // namespace dualpeg::cli
