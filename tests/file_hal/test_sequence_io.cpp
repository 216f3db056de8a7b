#include <unistd.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "moccd/io/sequence.hpp"
#include "sequence_fixture.hpp"

#include <CppUTest/TestHarness.h>

using moccd::GroundTruthRow;
using moccd::Rig;
using moccd::SequenceInfo;
using moccd::Status;
using moccd::Vec3;
using moccd::test::SmallSequence;
using moccd::test::TempDir;
using moccd::test::write_small_sequence;
using moccd::test::write_text;

namespace {

const char* kGood =
    "version: 1\nname: s03_screw_fist\nframes: 120\nfps: 15\nforearm_length: 0.27\n"
    "hand_length: 0.19\ninit: [0.10, -0.05, 1.20, 0.05, 1.70, 0.02, 1.65, 0.045, 0.042]\n"
    "configuration: fist\nmotion: screw\n";

std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  std::string s = text;
  const std::size_t at = s.find(from);
  if (at == std::string::npos) return s;
  return s.replace(at, from.size(), to);
}

}  // namespace

TEST_GROUP(SequenceIo) {
  TempDir dir;
  SequenceInfo info;
  Rig rig;
  std::string error;

  void setup() override { write_small_sequence(dir.path(), SmallSequence{}); }

  void expect_error(const std::string& yaml, Status status, const char* words) {
    write_text(dir.file("sequence.yaml"), yaml);
    const Status s = moccd::load_sequence(dir.path(), info, rig, error);
    LONGS_EQUAL(static_cast<int>(status), static_cast<int>(s));
    if (std::strstr(error.c_str(), words) == nullptr) FAIL(error.c_str());
    CHECK_TRUE(error.find("sequence.yaml") != std::string::npos);
  }

  void expect_truth_error(const std::string& csv, const char* words) {
    write_text(dir.file("groundtruth.csv"), csv);
    std::vector<GroundTruthRow> rows;
    LONGS_EQUAL(static_cast<int>(Status::kFormatError),
                static_cast<int>(moccd::load_ground_truth(dir.path(), rows, error)));
    if (std::strstr(error.c_str(), words) == nullptr) FAIL(error.c_str());
  }
};

TEST(SequenceIo, ReadsTheDocumentedExample) {
  write_text(dir.file("sequence.yaml"), kGood);
  LONGS_EQUAL(0, static_cast<int>(moccd::load_sequence(dir.path() + "/", info, rig, error)));
  STRCMP_EQUAL("s03_screw_fist", info.name.c_str());
  STRCMP_EQUAL(dir.path().c_str(), info.dir.c_str());
  LONGS_EQUAL(120, info.frames);
  DOUBLES_EQUAL(15, info.fps, 0);
  DOUBLES_EQUAL(0.27, info.person.forearm_length, 0);
  DOUBLES_EQUAL(0.19, info.person.hand_length, 0);
  DOUBLES_EQUAL(1.70, info.init(moccd::kBeta1), 0);
  DOUBLES_EQUAL(0.042, info.init(moccd::kR4), 0);
  STRCMP_EQUAL("fist", info.configuration.c_str());
  STRCMP_EQUAL("screw", info.motion.c_str());
  LONGS_EQUAL(3, info.camera_count);
  LONGS_EQUAL(3, rig.camera_count);
  LONGS_EQUAL(8, rig.cameras[2].intrinsics().width);
}

TEST(SequenceIo, DescriptiveKeysAreOptional) {
  write_text(dir.file("sequence.yaml"), replaced(replaced(kGood, "configuration: fist\n", ""), "motion: screw\n", ""));
  LONGS_EQUAL(0, static_cast<int>(moccd::load_sequence(dir.path(), info, rig, error)));
  CHECK_TRUE(info.configuration.empty());
}

TEST(SequenceIo, MissingKeyIsNamed) { expect_error(replaced(kGood, "fps: 15\n", ""), Status::kFormatError, "missing key 'fps'"); }

TEST(SequenceIo, InitOfWrongLengthNamesTheLine) {
  expect_error(replaced(kGood, "0.045, 0.042]", "0.045]"), Status::kFormatError, "sequence.yaml:7: 'init' must be a list of 9");
}

TEST(SequenceIo, InitEntryNotANumber) {
  expect_error(replaced(kGood, "1.65,", "abc,"), Status::kFormatError, "'init' entry 6 is not a finite number");
}

TEST(SequenceIo, NonPositiveRadius) {
  expect_error(replaced(kGood, "0.045, 0.042]", "0.045, -0.04]"), Status::kFormatError, "radii r1 and r4 must be positive");
}

TEST(SequenceIo, FramesMustBeWhole) {
  expect_error(replaced(kGood, "frames: 120", "frames: 12.5"), Status::kFormatError, "sequence.yaml:3: 'frames'");
  expect_error(replaced(kGood, "frames: 120", "frames: 0"), Status::kFormatError, "'frames'");
}

TEST(SequenceIo, ImplausibleLengths) {
  expect_error(replaced(kGood, "forearm_length: 0.27", "forearm_length: 27"), Status::kFormatError, "'forearm_length'");
  expect_error(replaced(kGood, "hand_length: 0.19", "hand_length: nan"), Status::kFormatError, "'hand_length' must be a finite");
}

TEST(SequenceIo, UnknownVersion) { expect_error(replaced(kGood, "version: 1", "version: 2"), Status::kUnsupported, "version 2"); }

TEST(SequenceIo, NotYaml) { expect_error("version: 1\nname: [x\n", Status::kFormatError, "not valid YAML"); }

TEST(SequenceIo, NotAMap) { expect_error("- 1\n- 2\n", Status::kFormatError, "top level must be a map"); }

TEST(SequenceIo, OversizedFileIsRefused) {
  expect_error(std::string(kGood) + "# " + std::string(1 << 20, 'x') + "\n", Status::kFormatError, "larger than");
}

TEST(SequenceIo, MissingRigIsNamed) {
  write_text(dir.file("sequence.yaml"), kGood);
  ::unlink(dir.file("rig.yaml").c_str());
  CHECK_FALSE(moccd::ok(moccd::load_sequence(dir.path(), info, rig, error)));
  CHECK_TRUE(error.find("rig.yaml") != std::string::npos);
}

TEST(SequenceIo, SaveThenLoadSequenceInfo) {
  SequenceInfo out;
  out.name = "round_trip";
  out.frames = 33;
  out.fps = 12.5;
  out.person.forearm_length = 0.2612345;
  out.person.hand_length = 0.1023456789;
  for (int i = 0; i < moccd::kPhiDim; ++i) out.init(i) = 0.01 * (i + 1) + 0.000001 * i;
  out.configuration = "cup";
  out.motion = "depth";
  LONGS_EQUAL(0, static_cast<int>(moccd::save_sequence_info(dir.path(), out, error)));
  LONGS_EQUAL(0, static_cast<int>(moccd::load_sequence(dir.path(), info, rig, error)));
  STRCMP_EQUAL("round_trip", info.name.c_str());
  LONGS_EQUAL(33, info.frames);
  DOUBLES_EQUAL(12.5, info.fps, 0);
  DOUBLES_EQUAL(out.person.forearm_length, info.person.forearm_length, 1e-12);
  DOUBLES_EQUAL(out.person.hand_length, info.person.hand_length, 1e-12);
  for (int i = 0; i < moccd::kPhiDim; ++i) DOUBLES_EQUAL(out.init(i), info.init(i), 1e-6);
  STRCMP_EQUAL("depth", info.motion.c_str());
}

TEST(SequenceIo, GroundTruthRoundTripWithGaps) {
  std::vector<GroundTruthRow> out;
  for (int f : {0, 1, 2, 5, 9}) {
    GroundTruthRow row;
    row.frame = f;
    row.points.p1 = Vec3(0.1 * f, -0.05, 1.2 + 1e-7 * f);
    row.points.p2 = Vec3(0.37, -0.041 * f, 1.188);
    row.points.p3 = Vec3(0.56, -0.03, 1.18 - 0.001 * f);
    out.push_back(row);
  }
  LONGS_EQUAL(0, static_cast<int>(moccd::save_ground_truth(dir.path(), out, error)));
  std::vector<GroundTruthRow> rows;
  LONGS_EQUAL(0, static_cast<int>(moccd::load_ground_truth(dir.path(), rows, error)));
  LONGS_EQUAL(5, rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    LONGS_EQUAL(out[i].frame, rows[i].frame);
    CHECK_TRUE((rows[i].points.p1 - out[i].points.p1).norm() < 1e-9);
    CHECK_TRUE((rows[i].points.p2 - out[i].points.p2).norm() < 1e-9);
    CHECK_TRUE((rows[i].points.p3 - out[i].points.p3).norm() < 1e-9);
  }
}

TEST(SequenceIo, GroundTruthErrorsNameTheLine) {
  const std::string header = "frame,p1_x,p1_y,p1_z,p2_x,p2_y,p2_z,p3_x,p3_y,p3_z\n";
  expect_truth_error("frame,x\n", "groundtruth.csv:1: header");
  expect_truth_error(header + "0,1,2,3,4,5,6,7,8,9\n0,1,2,3,4,5,6,7,8,9\n", "groundtruth.csv:3: frame 0 does not follow frame 0");
  expect_truth_error(header + "0,1,2,3,4,5,6,7,8\n", "groundtruth.csv:2: expected 10");
  expect_truth_error(header + "0,1,2,3,4,5,6,7,8,x\n", "groundtruth.csv:2: expected 10");
  expect_truth_error(header + "1.5,1,2,3,4,5,6,7,8,9\n", "groundtruth.csv:2: frame must be a whole number");
  expect_truth_error("", "empty file");
}

TEST(SequenceIo, MissingGroundTruth) {
  std::vector<GroundTruthRow> rows;
  LONGS_EQUAL(static_cast<int>(Status::kMissing), static_cast<int>(moccd::load_ground_truth(dir.path(), rows, error)));
  CHECK_TRUE(error.find("groundtruth.csv") != std::string::npos);
}

// The image names of dataset-format.md: cam<c>/<frame in six digits>.pgm below the folder.
TEST(SequenceIo, FrameImagePaths) {
  char path[32];
  CHECK_TRUE(moccd::frame_image_path("seq", 2, 17, path, sizeof path));
  STRCMP_EQUAL("seq/cam2/000017.pgm", path);
  CHECK_TRUE(moccd::frame_image_path("", 0, 1234567, path, sizeof path));
  STRCMP_EQUAL("/cam0/1234567.pgm", path);
  // 24 characters and the terminator: 24 bytes are one too few.
  CHECK_FALSE(moccd::frame_image_path("sequence", 1, 5, path, 24));
  CHECK_TRUE(moccd::frame_image_path("sequence", 1, 5, path, 25));
  STRCMP_EQUAL("sequence/cam1/000005.pgm", path);
}
