// The method --method names, configured from the command line.
#pragma once

#include <memory>
#include <string>

#include "moccd/tracking_method.hpp"
#include "options.hpp"

namespace moccd {
namespace eval {

// nullptr with a reason when the method cannot be built (a reference method missing from this
// build).
std::unique_ptr<TrackingMethod> make_method(const EvalOptions& options, std::string& error);

}  // namespace eval
}  // namespace moccd
