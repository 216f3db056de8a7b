#include "method_factory.hpp"

#include "moccd/moccd_method.hpp"

// The reference methods are built when their folder is (src/reference), each when its header is
// there.
#if MOCCD_HAVE_REFERENCE && __has_include("moccd/reference/particle_filter_method.hpp")
#include "moccd/reference/particle_filter_method.hpp"
#define MOCCD_HAVE_PF 1
#endif
#if MOCCD_HAVE_REFERENCE && __has_include("moccd/reference/active_contour_method.hpp")
#include "moccd/reference/active_contour_method.hpp"
#define MOCCD_HAVE_AC 1
#endif

namespace moccd {
namespace eval {

std::unique_ptr<TrackingMethod> make_method(const EvalOptions& options, std::string& error) {
  if (options.method == "moccd") {
    // --config, --set, --filters and --cameras, merged by parse_options.
    return std::make_unique<MoccdMethod>(options.tracker.config());
  }
#if MOCCD_HAVE_PF
  if (options.method == "pf") return make_particle_filter_method(ParticleFilterParams{});
#endif
#if MOCCD_HAVE_AC
  if (options.method == "ac") {
    // The same Kalman filter framework as the MOCCD: the bank comes from --filters too.
    ActiveContourParams params;
    params.model_count = static_cast<int>(options.filters.size());
    for (int i = 0; i < params.model_count; ++i) params.models[i] = options.filters[i];
    return make_active_contour_method(params);
  }
#endif
  error = "--method " + options.method + ": this method is not part of this build";
  return nullptr;
}

}  // namespace eval
}  // namespace moccd
