// A contact sheet of a sequence folder: a few frames of every camera, half size, with the ground
// truth p1 (elbow, red), p2 (wrist, green) and p3 (fingertip, blue) projected through the rig.yaml
// written there. It reads only the written files, so it also shows that they agree.
#pragma once

#include <string>

#include "moccd/status.hpp"

namespace moccd {
namespace render {

Status make_contact_sheet(const std::string& dir, const std::string& png_path, int frames_shown,
                          std::string& error);

}  // namespace render
}  // namespace moccd
