#pragma once
// The command line's spelling of the library's fields (errors.hpp): the flag,
// with the part of its value where the flag takes several. main.cpp's catch
// shows every InputError with it, so the library never names a flag.
#include "dualpeg/errors.hpp"

namespace dualpeg::cli {

inline constexpr FieldSpelling kFlagSpelling[] = {
    // design.hpp's kDesignFields
    {"error_box", "--error-box"},
    {"error_box.eps", "--error-box EPS"},
    {"error_box.theta", "--error-box THETA"},
    {"mu_range", "--mu-range"},
    {"bounds.kx", "--bounds KX"},
    {"bounds.ktheta", "--bounds KTHETA"},
    {"bounds.lc", "--bounds LC"},
    {"box_points", "--box-points"},
    {"mu_points", "--mu-points"},
    {"objective", "--objective"},
    {"reference_points", "--reference-points"},
    {"global_evaluations", "--global-evaluations"},
    {"local_evaluations", "--local-evaluations"},
    {"ipopt_iterations", "--max-iterations"},
    // insertion.hpp's validate
    {"error.eps0", "--error EPS0"},
    {"depth_max", "depth-max"},  // as the messages have always written it
    // geometry.hpp's check_mode_condition
    {"any_spacing", "--any-spacing"},
};

}  // namespace dualpeg::cli
