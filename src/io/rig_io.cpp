#include "moccd/io/rig_io.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <vector>

namespace moccd {

namespace {

// Reads a whole regular file of at most kMaxRigFileBytes.
bool read_text(const std::string& path, std::string& text, std::string& error) {
  struct stat info;
  if (stat(path.c_str(), &info) != 0) {
    error = path + ": cannot read the file (" + std::strerror(errno) + ")";
    return false;
  }
  if (!S_ISREG(info.st_mode)) {
    error = path + ": not a regular file";
    return false;
  }
  if (static_cast<std::size_t>(info.st_size) > kMaxRigFileBytes) {
    error = path + ": file of " + std::to_string(info.st_size) + " bytes is larger than the limit of " +
            std::to_string(kMaxRigFileBytes) + " bytes for a calibration";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = path + ": cannot open the file";
    return false;
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) {
    error = path + ": read error";
    return false;
  }
  text = buffer.str();
  return true;
}

// Parses YAML text; parser errors give the line.
bool parse_yaml(const std::string& path, const std::string& text, YAML::Node& root, std::string& error) {
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    error = path + ": not valid YAML: line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  if (!root.IsMap()) {
    error = path + ": the document is not a map of keys";
    return false;
  }
  return true;
}

// Typed access to YAML nodes; every failure becomes "<file>: <key>: <what is wrong>".
class Reader {
 public:
  Reader(const std::string& path, std::string& error) : path_(path), error_(error) {}

  bool fail(const std::string& key, const std::string& what) {
    error_ = path_ + ": " + key + ": " + what;
    return false;
  }

  // A required key of a map.
  bool child(const YAML::Node& map, const std::string& parent, const char* key, YAML::Node* out) {
    const std::string key_path = parent.empty() ? key : parent + "." + key;
    if (!map.IsMap()) return fail(parent, "expected a map");
    const YAML::Node node = map[key];
    if (!node.IsDefined() || node.IsNull()) return fail(key_path, "missing");
    *out = node;
    return true;
  }

  bool number(const YAML::Node& node, const std::string& key, Real* out) {
    if (!node.IsScalar()) return fail(key, "expected a number");
    try {
      *out = node.as<Real>();
    } catch (const YAML::Exception&) {
      return fail(key, "'" + node.Scalar() + "' is not a number");
    }
    if (!std::isfinite(*out)) return fail(key, "'" + node.Scalar() + "' is not a finite number");
    return true;
  }

  bool integer(const YAML::Node& node, const std::string& key, long* out) {
    if (!node.IsScalar()) return fail(key, "expected an integer");
    try {
      *out = node.as<long>();
    } catch (const YAML::Exception&) {
      return fail(key, "'" + node.Scalar() + "' is not an integer");
    }
    return true;
  }

  bool text(const YAML::Node& node, const std::string& key, std::string* out) {
    if (!node.IsScalar()) return fail(key, "expected a string");
    *out = node.Scalar();
    return true;
  }

  // A flat sequence of exactly `count` finite numbers.
  bool numbers(const YAML::Node& node, const std::string& key, int count, Real* out) {
    if (!node.IsSequence()) return fail(key, "expected a list of " + std::to_string(count) + " numbers");
    if (static_cast<int>(node.size()) != count) {
      return fail(key, "expected " + std::to_string(count) + " numbers, got " + std::to_string(node.size()));
    }
    for (int i = 0; i < count; ++i) {
      if (!number(node[i], key + "[" + std::to_string(i) + "]", &out[i])) return false;
    }
    return true;
  }

  // A sequence of any length up to `capacity`, returned in *count.
  bool number_list(const YAML::Node& node, const std::string& key, int capacity, Real* out, int* count) {
    if (!node.IsSequence()) return fail(key, "expected a list of numbers");
    if (static_cast<int>(node.size()) > capacity) {
      return fail(key, "expected at most " + std::to_string(capacity) + " numbers, got " + std::to_string(node.size()));
    }
    *count = static_cast<int>(node.size());
    for (int i = 0; i < *count; ++i) {
      if (!number(node[i], key + "[" + std::to_string(i) + "]", &out[i])) return false;
    }
    return true;
  }

  bool resolution(const YAML::Node& node, const std::string& key, CameraIntrinsics* in) {
    if (!node.IsSequence() || node.size() != 2) return fail(key, "expected [width, height]");
    long w = 0, h = 0;
    if (!integer(node[0], key + "[0]", &w) || !integer(node[1], key + "[1]", &h)) return false;
    return set_resolution(key, w, h, in);
  }

  bool set_resolution(const std::string& key, long w, long h, CameraIntrinsics* in) {
    if (w <= 0 || h <= 0 || w > capacity::kMaxImageWidth || h > capacity::kMaxImageHeight) {
      return fail(key, std::to_string(w) + "x" + std::to_string(h) + " is outside 1..." +
                           std::to_string(capacity::kMaxImageWidth) + " x 1..." +
                           std::to_string(capacity::kMaxImageHeight));
    }
    in->width = static_cast<int>(w);
    in->height = static_cast<int>(h);
    return true;
  }

  bool focal_lengths(const std::string& key, const CameraIntrinsics& in) {
    if (!(in.fx > 0) || !(in.fy > 0)) {
      return fail(key, "focal lengths must be positive (fx " + format(in.fx) + ", fy " + format(in.fy) + ")");
    }
    return true;
  }

  bool rotation(const std::string& key, const Mat4& T) {
    if (T(3, 0) != 0 || T(3, 1) != 0 || T(3, 2) != 0 || T(3, 3) != 1) return fail(key, "last row is not 0 0 0 1");
    const Mat3 R = T.topLeftCorner<3, 3>();
    const Real orthogonality = (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff();
    const Real det = R.determinant();
    if (orthogonality > camera_limits::kRotationTolerance || std::abs(det - 1) > camera_limits::kRotationTolerance) {
      return fail(key, "the upper-left 3x3 block is not a rotation (|R^T R - I| = " + format(orthogonality) +
                           ", det = " + format(det) + ")");
    }
    return true;
  }

  // Adds a camera to the rig through Camera::init, whose own checks become errors of `key`.
  bool add_camera(Rig& rig, const std::string& key, const std::string& name, const CameraIntrinsics& in,
                  const Mat4& T) {
    if (rig.camera_count >= capacity::kMaxCameras) {
      return fail(key, "too many cameras (this build holds " + std::to_string(capacity::kMaxCameras) + ")");
    }
    if (!valid_name(key, name)) return false;
    if (rig.find(name.c_str()) >= 0) return fail(key, "camera name '" + name + "' appears twice");
    Message message;
    Camera& camera = rig.cameras[rig.camera_count];
    if (!ok(camera.init(in, T, message))) return fail(key, message.c_str());
    std::snprintf(rig.names[rig.camera_count], sizeof rig.names[0], "%s", name.c_str());
    ++rig.camera_count;
    return true;
  }

  // Names become folder and YAML keys: a conservative character set, no quoting needed.
  bool valid_name(const std::string& key, const std::string& name) {
    if (name.empty() || static_cast<int>(name.size()) > kMaxCameraNameLength) {
      return fail(key, "camera name '" + name + "' must have 1 to " + std::to_string(kMaxCameraNameLength) +
                           " characters");
    }
    for (char c : name) {
      const bool allowed = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                           c == '-' || c == '.';
      if (!allowed) return fail(key, "camera name '" + name + "' may hold only letters, digits, '_', '-', '.'");
    }
    return true;
  }

  static std::string format(Real v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", v);
    return buffer;
  }

 private:
  const std::string& path_;
  std::string& error_;
};

// rvec (axis times angle, as cv::Rodrigues) to a rotation matrix.
Mat3 rotation_from_rvec(const Vec3& rvec) {
  const Real angle = rvec.norm();
  if (angle == 0) return Mat3::Identity();
  return Eigen::AngleAxis<Real>(angle, rvec / angle).toRotationMatrix();
}

// An OpenCV FileStorage matrix (!!opencv-matrix: rows, cols, dt, data).
bool opencv_matrix(Reader& r, const YAML::Node& root, const char* key, int capacity, Real* out, int* rows,
                   int* cols) {
  YAML::Node node, n_rows, n_cols, data;
  if (!r.child(root, "", key, &node)) return false;
  const std::string k = key;
  if (!r.child(node, k, "rows", &n_rows) || !r.child(node, k, "cols", &n_cols) || !r.child(node, k, "data", &data)) {
    return false;
  }
  long rr = 0, cc = 0;
  if (!r.integer(n_rows, k + ".rows", &rr) || !r.integer(n_cols, k + ".cols", &cc)) return false;
  if (rr <= 0 || cc <= 0 || rr * cc > capacity) {
    return r.fail(k, std::to_string(rr) + "x" + std::to_string(cc) + " is not an expected size");
  }
  int count = 0;
  if (!r.number_list(data, k + ".data", capacity, out, &count)) return false;
  if (count != rr * cc) {
    return r.fail(k + ".data", "holds " + std::to_string(count) + " numbers for a " + std::to_string(rr) + "x" +
                                  std::to_string(cc) + " matrix");
  }
  *rows = static_cast<int>(rr);
  *cols = static_cast<int>(cc);
  return true;
}

void write_list(std::ostream& out, const Real* values, int count, int per_line, const char* indent) {
  out << '[';
  for (int i = 0; i < count; ++i) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", values[i]);
    out << buffer;
    if (i + 1 < count) out << ((i + 1) % per_line == 0 ? std::string(",\n") + indent : std::string(", "));
  }
  out << ']';
}

}  // namespace

Status load_rig(const std::string& path, Rig& rig, std::string& error) {
  rig.camera_count = 0;
  std::string text;
  YAML::Node root;
  if (!read_text(path, text, error)) return Status::kIoError;
  if (!parse_yaml(path, text, root, error)) return Status::kFormatError;
  Reader r(path, error);
  Rig loaded;
  YAML::Node version_node, cameras;
  long version = 0;
  if (!r.child(root, "", "version", &version_node) || !r.integer(version_node, "version", &version)) {
    return Status::kFormatError;
  }
  if (version != 1) {
    r.fail("version", "version " + std::to_string(version) + " is not supported (this build reads version 1)");
    return Status::kUnsupported;
  }
  if (!r.child(root, "", "cameras", &cameras)) return Status::kFormatError;
  if (!cameras.IsSequence() || cameras.size() == 0) {
    r.fail("cameras", "expected a list of at least one camera");
    return Status::kFormatError;
  }
  if (static_cast<int>(cameras.size()) > capacity::kMaxCameras) {
    r.fail("cameras", std::to_string(cameras.size()) + " cameras, this build holds at most " +
                          std::to_string(capacity::kMaxCameras));
    return Status::kFormatError;
  }
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const std::string key = "cameras[" + std::to_string(i) + "]";
    const YAML::Node c = cameras[i];
    YAML::Node name_node, resolution, intrinsics, distortion, pose;
    std::string name;
    CameraIntrinsics in;
    Real k[4], d[5], T[16];
    if (!r.child(c, key, "name", &name_node) || !r.text(name_node, key + ".name", &name) ||
        !r.child(c, key, "resolution", &resolution) || !r.resolution(resolution, key + ".resolution", &in) ||
        !r.child(c, key, "intrinsics", &intrinsics) || !r.numbers(intrinsics, key + ".intrinsics", 4, k) ||
        !r.child(c, key, "distortion", &distortion) || !r.numbers(distortion, key + ".distortion", 5, d) ||
        !r.child(c, key, "T_cam_world", &pose) || !r.numbers(pose, key + ".T_cam_world", 16, T)) {
      return Status::kFormatError;
    }
    in.fx = k[0];
    in.fy = k[1];
    in.cx = k[2];
    in.cy = k[3];
    in.k1 = d[0];
    in.k2 = d[1];
    in.p1 = d[2];
    in.p2 = d[3];
    in.k3 = d[4];
    const Mat4 pose_matrix = Eigen::Map<const Eigen::Matrix<Real, 4, 4, Eigen::RowMajor>>(T);
    if (!r.focal_lengths(key + ".intrinsics", in) || !r.rotation(key + ".T_cam_world", pose_matrix) ||
        !r.add_camera(loaded, key, name, in, pose_matrix)) {
      return Status::kFormatError;
    }
  }
  rig = loaded;
  return Status::kOk;
}

Status save_rig(const std::string& path, const Rig& rig, std::string& error) {
  if (rig.camera_count <= 0 || rig.camera_count > capacity::kMaxCameras) {
    error = path + ": a rig of " + std::to_string(rig.camera_count) + " cameras cannot be written";
    return Status::kInvalidArgument;
  }
  Reader names(path, error);
  std::ostringstream out;
  out << "version: 1\ncameras:\n";
  for (int i = 0; i < rig.camera_count; ++i) {
    const Camera& camera = rig.cameras[i];
    const std::string key = "cameras[" + std::to_string(i) + "]";
    if (!camera.initialised()) {
      names.fail(key, "camera is not initialised");
      return Status::kInvalidArgument;
    }
    if (!names.valid_name(key, rig.names[i])) return Status::kInvalidArgument;
    const CameraIntrinsics& in = camera.intrinsics();
    const Real k[4] = {in.fx, in.fy, in.cx, in.cy};
    const Real d[5] = {in.k1, in.k2, in.p1, in.p2, in.k3};
    Real T[16];
    Eigen::Map<Eigen::Matrix<Real, 4, 4, Eigen::RowMajor>> row_major(T);
    row_major = camera.T_cam_world();
    out << "  - name: " << rig.names[i] << "\n";
    out << "    resolution: [" << in.width << ", " << in.height << "]\n";
    out << "    intrinsics: ";
    write_list(out, k, 4, 4, "");
    out << "\n    distortion: ";
    write_list(out, d, 5, 5, "");
    out << "\n    T_cam_world: ";
    write_list(out, T, 16, 4, "                  ");
    out << "\n";
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) {
    error = path + ": cannot open for writing (" + std::strerror(errno) + ")";
    return Status::kIoError;
  }
  file << out.str();
  file.close();
  if (!file) {
    error = path + ": write failed";
    return Status::kIoError;
  }
  return Status::kOk;
}

Status import_opencv_calibration(const std::string& path, Rig& rig, std::string& error,
                                 const OpenCvImportOptions& options) {
  std::string text;
  if (!read_text(path, text, error)) return Status::kIoError;
  // OpenCV writes a "%YAML:1.0" directive that YAML 1.2 parsers reject; commenting it out keeps
  // the line numbers of later errors right. The !!opencv-matrix tags parse as plain tags.
  if (text.compare(0, 5, "%YAML") == 0) text.insert(0, "#");
  YAML::Node root;
  if (!parse_yaml(path, text, root, error)) return Status::kFormatError;
  Reader r(path, error);

  CameraIntrinsics in;
  YAML::Node width_node, height_node;
  long width = 0, height = 0;
  if (!r.child(root, "", "image_width", &width_node) || !r.integer(width_node, "image_width", &width) ||
      !r.child(root, "", "image_height", &height_node) || !r.integer(height_node, "image_height", &height) ||
      !r.set_resolution("image_width/image_height", width, height, &in)) {
    return Status::kFormatError;
  }
  Real K[9];
  int rows = 0, cols = 0;
  if (!opencv_matrix(r, root, "camera_matrix", 9, K, &rows, &cols)) return Status::kFormatError;
  if (rows != 3 || cols != 3) {
    r.fail("camera_matrix", "expected 3x3, got " + std::to_string(rows) + "x" + std::to_string(cols));
    return Status::kFormatError;
  }
  if (K[1] != 0 || K[3] != 0 || K[6] != 0 || K[7] != 0 || K[8] != 1) {
    r.fail("camera_matrix", "expected [fx 0 cx; 0 fy cy; 0 0 1] (skew is not supported)");
    return Status::kUnsupported;
  }
  in.fx = K[0];
  in.cx = K[2];
  in.fy = K[4];
  in.cy = K[5];
  if (!r.focal_lengths("camera_matrix", in)) return Status::kFormatError;

  constexpr int kOpenCvMaxDistortion = 14;  // k1 k2 p1 p2 k3 k4 k5 k6 s1 s2 s3 s4 tx ty
  Real d[kOpenCvMaxDistortion] = {};
  if (!opencv_matrix(r, root, "distortion_coefficients", kOpenCvMaxDistortion, d, &rows, &cols)) {
    return Status::kFormatError;
  }
  const int count = rows * cols;
  if ((rows != 1 && cols != 1) || (count != 4 && count != 5 && count != 8 && count != 12 && count != 14)) {
    r.fail("distortion_coefficients", "expected a vector of 4, 5, 8, 12 or 14 coefficients, got " +
                                          std::to_string(rows) + "x" + std::to_string(cols));
    return Status::kFormatError;
  }
  for (int i = 5; i < count; ++i) {
    if (d[i] != 0) {
      r.fail("distortion_coefficients", "coefficient " + std::to_string(i) +
                                            " is not zero: only the (k1, k2, p1, p2, k3) model is supported");
      return Status::kUnsupported;
    }
  }
  in.k1 = d[0];
  in.k2 = d[1];
  in.p1 = d[2];
  in.p2 = d[3];
  in.k3 = count >= 5 ? d[4] : 0.0;

  Mat4 T = Mat4::Identity();
  if (options.board_view >= 0) {
    constexpr int kMaxViews = 1000;
    std::vector<Real> views(kMaxViews * 6);  // init time: the heap is allowed here
    if (!opencv_matrix(r, root, "extrinsic_parameters", kMaxViews * 6, views.data(), &rows, &cols)) {
      return Status::kFormatError;
    }
    if (cols != 6) {
      r.fail("extrinsic_parameters", "expected 6 columns (rvec, tvec), got " + std::to_string(cols));
      return Status::kFormatError;
    }
    if (options.board_view >= rows) {
      r.fail("extrinsic_parameters", "board view " + std::to_string(options.board_view) + " requested, the file has " +
                                         std::to_string(rows));
      return Status::kInvalidArgument;
    }
    const Real* v = views.data() + 6 * options.board_view;
    T.topLeftCorner<3, 3>() = rotation_from_rvec(Vec3(v[0], v[1], v[2]));
    T.topRightCorner<3, 1>() = Vec3(v[3], v[4], v[5]);
  }
  const std::string name = options.name.empty() ? "cam" + std::to_string(rig.camera_count) : options.name;
  if (!r.add_camera(rig, "camera_matrix", name, in, T)) return Status::kFormatError;
  return Status::kOk;
}

Status import_kalibr_camchain(const std::string& path, Rig& rig, std::string& error,
                              const KalibrImportOptions& options) {
  rig.camera_count = 0;
  std::string text;
  YAML::Node root;
  if (!read_text(path, text, error)) return Status::kIoError;
  if (!parse_yaml(path, text, root, error)) return Status::kFormatError;
  Reader r(path, error);
  Rig loaded;
  Mat4 T_world = options.T_cam0_world;  // T_cn_world of the camera being read
  for (int n = 0;; ++n) {
    const std::string key = "cam" + std::to_string(n);
    if (!root[key].IsDefined()) {
      if (n == 0) {
        r.fail("cam0", "missing");
        return Status::kFormatError;
      }
      break;
    }
    if (n >= capacity::kMaxCameras) {
      r.fail(key, "too many cameras (this build holds " + std::to_string(capacity::kMaxCameras) + ")");
      return Status::kFormatError;
    }
    const YAML::Node cam = root[key];
    YAML::Node model_node, intrinsics, resolution, distortion_model_node;
    std::string model, distortion_model;
    CameraIntrinsics in;
    Real k[4];
    if (!r.child(cam, key, "camera_model", &model_node) || !r.text(model_node, key + ".camera_model", &model) ||
        !r.child(cam, key, "intrinsics", &intrinsics) || !r.numbers(intrinsics, key + ".intrinsics", 4, k) ||
        !r.child(cam, key, "resolution", &resolution) || !r.resolution(resolution, key + ".resolution", &in) ||
        !r.child(cam, key, "distortion_model", &distortion_model_node) ||
        !r.text(distortion_model_node, key + ".distortion_model", &distortion_model)) {
      return Status::kFormatError;
    }
    if (model != "pinhole") {
      r.fail(key + ".camera_model", "'" + model + "' is not supported (only pinhole)");
      return Status::kUnsupported;
    }
    in.fx = k[0];
    in.fy = k[1];
    in.cx = k[2];
    in.cy = k[3];
    if (!r.focal_lengths(key + ".intrinsics", in)) return Status::kFormatError;
    if (distortion_model == "radtan") {
      YAML::Node coeffs;
      Real d[4];
      if (!r.child(cam, key, "distortion_coeffs", &coeffs) || !r.numbers(coeffs, key + ".distortion_coeffs", 4, d)) {
        return Status::kFormatError;
      }
      in.k1 = d[0];
      in.k2 = d[1];
      in.p1 = d[2];
      in.p2 = d[3];
    } else if (distortion_model != "none") {
      r.fail(key + ".distortion_model", "'" + distortion_model + "' is not supported (only radtan or none)");
      return Status::kUnsupported;
    }
    if (n > 0) {
      // T_cn_cnm1 maps points of camera n-1 into camera n: a 4x4 list of rows.
      YAML::Node chain;
      const std::string chain_key = key + ".T_cn_cnm1";
      if (!r.child(cam, key, "T_cn_cnm1", &chain)) return Status::kFormatError;
      if (!chain.IsSequence() || chain.size() != 4) {
        r.fail(chain_key, "expected 4 rows of 4 numbers");
        return Status::kFormatError;
      }
      Mat4 T_n_nm1;
      for (int row = 0; row < 4; ++row) {
        Real values[4];
        if (!r.numbers(chain[row], chain_key + "[" + std::to_string(row) + "]", 4, values)) {
          return Status::kFormatError;
        }
        for (int c = 0; c < 4; ++c) T_n_nm1(row, c) = values[c];
      }
      if (!r.rotation(chain_key, T_n_nm1)) return Status::kFormatError;
      T_world = T_n_nm1 * T_world;
    }
    if (!r.add_camera(loaded, key, key, in, T_world)) return Status::kFormatError;
  }
  rig = loaded;
  return Status::kOk;
}

}  // namespace moccd
