// BVH importer: grammar, conventions (units, Z-up, rotation order), the
// reference-frame skip, every malformed input, and the two real CMU files.
#include "gait/offline/bvh_importer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "gait/core/fk.h"
#include "gait/offline/leg_map_detect.h"
#include "test_support.h"

namespace gait {
namespace {

constexpr char kSource[] = "test.bvh";

// Joins lines with '\n' so that line k of the text is element k - 1: the
// malformed-input tests name the exact line they expect in the message.
std::string lines(std::initializer_list<const char*> ls) {
  std::string s;
  for (const char* l : ls) {
    s += l;
    s += '\n';
  }
  return s;
}

Result<Character> parse(const std::string& text, BvhImportOptions options = {}) {
  return parse_bvh(text, kSource, options);
}

std::vector<Transform> model_of(const Character& c, int frame) {
  std::vector<Transform> model(c.skeleton.joint_count());
  EXPECT_TRUE(local_to_model(c.skeleton, c.clip.frame(frame), model).ok());
  return model;
}

void expect_near(const Vec3& got, const Vec3& want, float tol = 1e-4f) {
  EXPECT_NEAR(got.x, want.x, tol);
  EXPECT_NEAR(got.y, want.y, tol);
  EXPECT_NEAR(got.z, want.z, tol);
}

// A parse error whose message is "test.bvh:<line>: expected ...".
void expect_parse_error(const Result<Character>& r, int line) {
  ASSERT_FALSE(r.ok()) << "parsed although malformed";
  EXPECT_EQ(r.status().code(), StatusCode::kParseError) << r.status().to_string();
  const std::string prefix = std::string(kSource) + ":" + std::to_string(line) + ": expected ";
  EXPECT_EQ(r.status().message().rfind(prefix, 0), 0u)
      << "message '" << r.status().message() << "' should start with '" << prefix << "'";
}

// One root with a rotating child at (0, 0, 1); `channels` is the root's
// CHANNELS line and `frames` its frame lines ('\n'-separated, `count` of them).
// scale 1 and up Y (raw_units) keep file values.
std::string two_joint(const char* channels, const char* frames, int count = 1) {
  return std::string("HIERARCHY\nROOT Root\n{\n  OFFSET 0 0 0\n  ") + channels +
         "\n  JOINT Child\n  {\n    OFFSET 0 0 1\n    CHANNELS 0\n  }\n}\n"
         "MOTION\nFrames: " +
         std::to_string(count) + "\nFrame Time: 0.1\n" + frames + "\n";
}

BvhImportOptions raw_units() {
  BvhImportOptions o;
  o.scale = 1.0f;
  o.up = UpAxis::kY;
  return o;
}

// ------------------------------------------------------------- grammar ----

TEST(BvhGrammar, ZxyAndZyxComposeInListedOrder) {
  // Child (0,0,1), all by hand. Frame 0, Z = X = Y = 90 degrees:
  //   Rz*Rx*Ry: Ry -> (1,0,0), Rx keeps it, Rz -> (0,1,0).
  //   Rz*Ry*Rx: Rx -> (0,-1,0), Ry keeps it, Rz -> (1,0,0).
  // Frame 1, Z = 0, X = Y = 90: Rx*Ry gives (1,0,0), Ry*Rx gives (0,-1,0).
  auto zxy = parse(two_joint("CHANNELS 3 Zrotation Xrotation Yrotation", "90 90 90\n0 90 90", 2),
                   raw_units());
  ASSERT_TRUE(zxy.ok()) << zxy.status().to_string();
  expect_near(model_of(*zxy, 0)[1].translation, Vec3(0, 1, 0));
  expect_near(model_of(*zxy, 1)[1].translation, Vec3(1, 0, 0));

  auto zyx = parse(two_joint("CHANNELS 3 Zrotation Yrotation Xrotation", "90 90 90\n0 90 90", 2),
                   raw_units());
  ASSERT_TRUE(zyx.ok()) << zyx.status().to_string();
  expect_near(model_of(*zyx, 0)[1].translation, Vec3(1, 0, 0));
  expect_near(model_of(*zyx, 1)[1].translation, Vec3(0, -1, 0));
}

TEST(BvhGrammar, SingleAxisRotationsFollowTheRightHandRule) {
  // +90 about Z takes +X to +Y; the child sits at +Z, so use Y then X.
  auto y = parse(two_joint("CHANNELS 1 Yrotation", "90"), raw_units());
  ASSERT_TRUE(y.ok()) << y.status().to_string();
  expect_near(model_of(*y, 0)[1].translation, Vec3(1, 0, 0));  // about Y: +Z -> +X
  auto x = parse(two_joint("CHANNELS 1 Xrotation", "90"), raw_units());
  ASSERT_TRUE(x.ok()) << x.status().to_string();
  expect_near(model_of(*x, 0)[1].translation, Vec3(0, -1, 0));  // about X: +Z -> -Y
}

TEST(BvhGrammar, RepeatedAxesAndCaseInsensitiveNamesCompose) {
  // Z X Z Euler with X = 0: the two Z turns add up to 90 degrees about Z;
  // then Y 90 takes the child (+Z) to +X... composed as Rz(45)*Rz(45)*Ry(90).
  auto r = parse(two_joint("CHANNELS 3 zrotation ZROTATION Yrotation", "45 45 90"), raw_units());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  // Ry(90) (0,0,1) = (1,0,0); Rz(90) (1,0,0) = (0,1,0).
  expect_near(model_of(*r, 0)[1].translation, Vec3(0, 1, 0));
}

TEST(BvhGrammar, EndSitesBecomeJointsWithoutChannels) {
  const std::string text = lines({
      "HIERARCHY",
      "ROOT Hips",
      "{",
      "  OFFSET 0 0 0",
      "  CHANNELS 4 Xposition Yposition Zposition Yrotation",
      "  JOINT Foot",
      "  {",
      "    OFFSET 0 -1 0",
      "    CHANNELS 1 Xrotation",
      "    End Site",
      "    {",
      "      OFFSET 0 0 0.25",
      "    }",
      "  }",
      "}",
      "MOTION",
      "Frames: 2",
      "Frame Time: 0.5",
      "1 2 3 0 0",
      "1 2 3 0 90",
  });
  auto r = parse(text, raw_units());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  const Character& c = *r;
  ASSERT_EQ(c.skeleton.joint_count(), 3);
  EXPECT_EQ(c.skeleton.names[2], "Foot_End");
  EXPECT_EQ(c.skeleton.parents[2], 1);
  expect_near(c.skeleton.rest[2].translation, Vec3(0, 0, 0.25f));
  EXPECT_EQ(c.clip.joint_count, 3);
  EXPECT_EQ(c.clip.frame_count, 2);
  EXPECT_FLOAT_EQ(c.clip.fps, 2.0f);
  // The tip follows the foot's rotation: X 90 takes (0,0,0.25) to (0,-0.25,0).
  expect_near(model_of(c, 0)[2].translation, Vec3(1, 1, 3.25f));
  expect_near(model_of(c, 1)[2].translation, Vec3(1, 0.75f, 3));
}

TEST(BvhGrammar, EndSiteNameClashGetsASuffix) {
  const std::string text = lines({
      "HIERARCHY",
      "ROOT A",
      "{",
      "  OFFSET 0 0 0",
      "  CHANNELS 1 Yrotation",
      "  End Site",
      "  {",
      "    OFFSET 0 1 0",
      "  }",
      "  JOINT A_End",
      "  {",
      "    OFFSET 1 0 0",
      "  }",
      "}",
      "MOTION",
      "Frames: 1",
      "Frame Time: 0.1",
      "0",
  });
  auto r = parse(text, raw_units());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  ASSERT_EQ(r->skeleton.joint_count(), 3);
  EXPECT_EQ(r->skeleton.names[1], "A_End2");  // the real joint keeps "A_End"
  EXPECT_EQ(r->skeleton.names[2], "A_End");
}

TEST(BvhGrammar, PositionChannelsOnAChildReplaceTheirOffsetComponent) {
  const std::string text = lines({
      "HIERARCHY",
      "ROOT Root",
      "{",
      "  OFFSET 5 5 5",
      "  CHANNELS 3 Xposition Yposition Zposition",
      "  JOINT Slider",
      "  {",
      "    OFFSET 1 2 3",
      "    CHANNELS 2 Yposition Zrotation",
      "  }",
      "}",
      "MOTION",
      "Frames: 1",
      "Frame Time: 0.1",
      "10 20 30 7 90",
  });
  auto r = parse(text, raw_units());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  const auto f = r->clip.frame(0);
  expect_near(f[0].translation, Vec3(10, 20, 30));  // root: from its channels
  expect_near(f[1].translation, Vec3(1, 7, 3));     // Y from the channel, X/Z offset
  expect_near(r->skeleton.rest[1].translation, Vec3(1, 2, 3));
  // Zrotation 90 on the slider is its local rotation: +X -> +Y.
  expect_near(f[1].rotation * Vec3(1, 0, 0), Vec3(0, 1, 0));
}

TEST(BvhGrammar, MultipleRootsAreAllRoots) {
  const std::string text = lines({
      "HIERARCHY",
      "ROOT First",
      "{",
      "  OFFSET 0 0 0",
      "  CHANNELS 1 Xposition",
      "}",
      "ROOT Second",
      "{",
      "  OFFSET 0 0 0",
      "  CHANNELS 2 Yposition Xrotation",
      "  JOINT Kid",
      "  {",
      "    OFFSET 0 1 0",
      "  }",
      "}",
      "MOTION",
      "Frames: 1",
      "Frame Time: 0.1",
      "4 5 0",
  });
  auto r = parse(text, raw_units());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  ASSERT_EQ(r->skeleton.joint_count(), 3);
  EXPECT_EQ(r->skeleton.parents[0], kNoJoint);
  EXPECT_EQ(r->skeleton.parents[1], kNoJoint);
  EXPECT_EQ(r->skeleton.parents[2], 1);
  EXPECT_FLOAT_EQ(r->clip.frame(0)[0].translation.x, 4.0f);
  EXPECT_FLOAT_EQ(r->clip.frame(0)[1].translation.y, 5.0f);
}

TEST(BvhGrammar, AcceptsCrlfTabsBomAndNumberForms) {
  // Braces glued to names, a UTF-8 BOM, CRLF, tabs, "+1", ".5", "1e1".
  const std::string text =
      "\xEF\xBB\xBFHIERARCHY\r\nROOT Root{\r\n\tOFFSET +1 .5 -0\r\n\tCHANNELS 3 "
      "Xposition Yposition Zposition\r\n}\r\nMOTION\r\nFrames:\t2\r\nFrame Time:\t.25\r\n"
      "1e1 .5 -2\r\n+3 0 0\r\n\r\n";
  auto r = parse(text, raw_units());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->skeleton.names[0], "Root");
  expect_near(r->skeleton.rest[0].translation, Vec3(1, 0.5f, 0));
  expect_near(r->clip.frame(0)[0].translation, Vec3(10, 0.5f, -2));
  expect_near(r->clip.frame(1)[0].translation, Vec3(3, 0, 0));
  EXPECT_FLOAT_EQ(r->clip.fps, 4.0f);
}

TEST(BvhGrammar, JointNamesMayHoldSpaces) {
  auto r = parse(lines({"HIERARCHY", "ROOT Left Hip", "{", "OFFSET 0 0 0", "CHANNELS 1 Xrotation",
                        "}", "MOTION", "Frames: 1", "Frame Time: 1", "0"}),
                 raw_units());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->skeleton.names[0], "Left Hip");
}

TEST(BvhGrammar, CharacterNamesComeFromTheSource) {
  auto r = parse_bvh(two_joint("CHANNELS 1 Xrotation", "0"), "some/dir/walk_01.bvh", raw_units());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->name, "walk_01");
  EXPECT_EQ(r->source, "some/dir/walk_01.bvh");
  EXPECT_EQ(r->clip_name, "bvh");
  EXPECT_FALSE(r->mesh.has_value());
  for (const Transform& t : r->skeleton.rest)
    EXPECT_FLOAT_EQ(std::abs(t.rotation.w), 1.0f);  // rest rotations are identity
}

// --------------------------------------------------------------- units ----

// A humanoid with CMU names; `leg` is each of thigh and shin in file units,
// `up` the file's up axis ('y' or 'z'). Hips translation (0, 0.95 m, 0)
// scaled to the same unit.
std::string humanoid(float leg, char up, float hips_height) {
  auto v = [&](float side, float along_up) {
    std::ostringstream o;
    if (up == 'y')
      o << side << " " << along_up << " 0";
    else
      o << side << " 0 " << along_up;
    return o.str();
  };
  std::ostringstream s;
  s << "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n"
       " CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
  for (const char* side : {"Left", "Right"}) {
    const float x = side[0] == 'L' ? 0.1f * leg : -0.1f * leg;
    s << " JOINT " << side << "UpLeg\n {\n  OFFSET " << v(x, -0.05f * leg) << "\n"
      << "  CHANNELS 3 Zrotation Xrotation Yrotation\n"
      << "  JOINT " << side << "Leg\n  {\n   OFFSET " << v(0, -leg) << "\n"
      << "   CHANNELS 3 Zrotation Xrotation Yrotation\n"
      << "   JOINT " << side << "Foot\n   {\n    OFFSET " << v(0, -leg) << "\n"
      << "    CHANNELS 3 Zrotation Xrotation Yrotation\n"
      << "    End Site\n    {\n     OFFSET " << v(0, -0.1f * leg) << "\n    }\n"
      << "   }\n  }\n }\n";
  }
  s << " JOINT Spine\n {\n  OFFSET " << v(0, 0.6f * leg) << "\n"
    << "  CHANNELS 3 Zrotation Xrotation Yrotation\n"
    << "  JOINT Head\n  {\n   OFFSET " << v(0, 0.6f * leg) << "\n"
    << "   CHANNELS 3 Zrotation Xrotation Yrotation\n"
    << "   End Site\n   {\n    OFFSET " << v(0, 0.2f * leg) << "\n   }\n  }\n }\n}\n";
  s << "MOTION\nFrames: 1\nFrame Time: 0.0333333\n";
  s << (up == 'y' ? "0 " : "0 0 ") << hips_height << (up == 'y' ? " 0" : "") << " 0 0 0";
  for (int i = 0; i < 8 * 3; ++i) s << " 0";  // 8 joints below the hips
  s << "\n";
  return s.str();
}

Skeleton raw_skeleton_of(const std::string& text) {
  auto r = parse(text, raw_units());
  EXPECT_TRUE(r.ok()) << r.status().to_string();
  return r.ok() ? r->skeleton : Skeleton{};
}

TEST(BvhUnits, CentimetreLegsSnapToCentimetres) {
  // Thigh + shin = 88 cm: 0.9 / 88 = 0.0102, snapped to exactly 0.01.
  const std::string text = humanoid(44.0f, 'y', 95.0f);
  EXPECT_FLOAT_EQ(detect_bvh_scale(raw_skeleton_of(text)), 0.01f);
  auto r = parse(text);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  expect_near(r->skeleton.rest[r->skeleton.find("LeftLeg")].translation, Vec3(0, -0.44f, 0));
  expect_near(r->clip.frame(0)[0].translation, Vec3(0, 0.95f, 0));
}

TEST(BvhUnits, InchAndCmuLegsSnapToTheirUnits) {
  // 2 x 18 in = 36 in: 0.9 / 36 = 0.025 -> 0.0254.
  EXPECT_FLOAT_EQ(detect_bvh_scale(raw_skeleton_of(humanoid(18.0f, 'y', 37.0f))), 0.0254f);
  // 2 x 7.5 CMU units: 0.9 / 15 = 0.06 -> 0.056444.
  EXPECT_FLOAT_EQ(detect_bvh_scale(raw_skeleton_of(humanoid(7.5f, 'y', 17.0f))), 0.056444f);
  // Metres stay metres: 2 x 0.42 m.
  EXPECT_FLOAT_EQ(detect_bvh_scale(raw_skeleton_of(humanoid(0.42f, 'y', 0.9f))), 1.0f);
}

TEST(BvhUnits, UnrecognizedUnitScalesTheLegToNinetyCentimetres) {
  // 2 x 2.5 units: 0.9 / 5 = 0.18, more than 30% from every known unit.
  EXPECT_NEAR(detect_bvh_scale(raw_skeleton_of(humanoid(2.5f, 'y', 5.0f))), 0.18f, 1e-6f);
}

TEST(BvhUnits, WithoutLegsTheFigureHeightIsUsed) {
  // No leg names: a 100-unit tall chain is scaled to 1.7 m (0.017, no unit
  // within 30%); a 170-unit one lands on centimetres.
  auto chain = [](float height) {
    std::ostringstream s;
    s << "HIERARCHY\nROOT Base\n{\n OFFSET 0 0 0\n CHANNELS 1 Yrotation\n"
      << " JOINT Top\n {\n  OFFSET 0 " << height << " 0\n }\n}\n"
      << "MOTION\nFrames: 1\nFrame Time: 0.1\n0\n";
    return s.str();
  };
  EXPECT_NEAR(detect_bvh_scale(raw_skeleton_of(chain(100.0f))), 0.017f, 1e-6f);
  EXPECT_FLOAT_EQ(detect_bvh_scale(raw_skeleton_of(chain(170.0f))), 0.01f);
}

TEST(BvhUnits, GivenScaleIsUsedAsIs) {
  BvhImportOptions o;
  o.scale = 0.5f;
  auto r = parse(humanoid(44.0f, 'y', 95.0f), o);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  expect_near(r->skeleton.rest[r->skeleton.find("LeftLeg")].translation, Vec3(0, -22, 0));
  expect_near(r->clip.frame(0)[0].translation, Vec3(0, 47.5f, 0));
}

TEST(BvhUnits, NegativeOrNonFiniteScaleIsRejected) {
  BvhImportOptions o;
  o.scale = -1.0f;
  auto r = parse(humanoid(44.0f, 'y', 95.0f), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  o.scale = std::nanf("");
  r = parse(humanoid(44.0f, 'y', 95.0f), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
}

// ---------------------------------------------------------------- Z up ----

TEST(BvhUpAxis, ZUpSkeletonIsDetectedAndTurnedYUp) {
  // Hips 95 cm up along the file's +Z, no rotation.
  const std::string text = humanoid(44.0f, 'z', 95.0f);
  auto r = parse(text);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  const Character& c = *r;
  const auto model = model_of(c, 0);
  const int hips = c.skeleton.find("Hips"), head = c.skeleton.find("Head");
  const int foot = c.skeleton.find("LeftFoot");
  EXPECT_NEAR(model[hips].translation.y, 0.95f, 1e-4f);
  EXPECT_GT(model[head].translation.y, model[hips].translation.y + 0.4f);
  EXPECT_LT(model[foot].translation.y, model[hips].translation.y - 0.8f);
  // The basis change is a rotation, not a mirror: file +X stays +X (the
  // left leg was at +X in the file).
  EXPECT_GT(model[foot].translation.x, 0.0f);
  expect_near(c.skeleton.rest[c.skeleton.find("LeftLeg")].translation, Vec3(0, -0.44f, 0));
}

TEST(BvhUpAxis, ZUpRootTranslationAndRotationAreConverted) {
  // Root at file (1, 2, 3): +Z -> +Y and +Y -> -Z give (1, 3, -2). A turn
  // of 90 degrees about the file's up (Z) is a yaw about +Y: the left leg
  // (file +X) swings to file +Y, which is Gait -Z.
  std::string text = humanoid(44.0f, 'z', 95.0f);
  // Replace the frame line: position 100 200 300 cm, Zrotation 90.
  text = text.substr(0, text.rfind("Frame Time"));
  text += "Frame Time: 0.0333333\n100 200 300 90 0 0";
  for (int i = 0; i < 8 * 3; ++i) text += " 0";
  text += "\n";
  auto r = parse(text);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  const auto model = model_of(*r, 0);
  const int hips = r->skeleton.find("Hips"), up_leg = r->skeleton.find("LeftUpLeg");
  expect_near(model[hips].translation, Vec3(1, 3, -2));
  // LeftUpLeg rest offset (4.4, 0, -2.2) cm in the file -> (0.044, -0.022, 0)
  // in Gait; after the yaw of +90 degrees about +Y: (0, -0.022, -0.044).
  expect_near(model[up_leg].translation - model[hips].translation, Vec3(0, -0.022f, -0.044f));
  // The rotation is a pure yaw about +Y.
  const Quat q = r->clip.frame(0)[hips].rotation;
  expect_near(q * Vec3(0, 1, 0), Vec3(0, 1, 0));
  EXPECT_NEAR(yaw_of(q), 0.5f * kPi, 1e-4f);
}

TEST(BvhUpAxis, YUpSkeletonIsLeftAlone) {
  auto r = parse(humanoid(44.0f, 'y', 95.0f));
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  expect_near(r->skeleton.rest[r->skeleton.find("Head")].translation, Vec3(0, 0.264f, 0));
}

TEST(BvhUpAxis, ExplicitAxisOverridesDetection) {
  BvhImportOptions o;
  o.up = UpAxis::kY;  // taken at its word: the Z-up file stays as it is
  auto r = parse(humanoid(44.0f, 'z', 95.0f), o);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  expect_near(r->skeleton.rest[r->skeleton.find("Head")].translation, Vec3(0, 0, 0.264f));
  o.up = UpAxis::kZ;  // and a Y-up file is converted when told it is Z-up
  r = parse(humanoid(44.0f, 'y', 95.0f), o);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  expect_near(r->skeleton.rest[r->skeleton.find("Head")].translation, Vec3(0, 0, -0.264f));
}

// --------------------------------------------------- reference frame ----

// Root with X rotation per frame (degrees) and a child at +Y.
std::string x_rotation_clip(std::initializer_list<float> degrees) {
  std::ostringstream s;
  s << "HIERARCHY\nROOT Root\n{\n OFFSET 0 0 0\n CHANNELS 1 Xrotation\n"
    << " JOINT Tip\n {\n  OFFSET 0 1 0\n  CHANNELS 1 Zrotation\n }\n}\n"
    << "MOTION\nFrames: " << degrees.size() << "\nFrame Time: 0.01\n";
  for (float d : degrees) s << d << " " << 0.5f * d << "\n";
  return s.str();
}

TEST(BvhReferenceFrame, LeadingTPoseIsSkipped) {
  const std::string text = x_rotation_clip({0, 30, 31, 32, 33, 34});
  auto r = parse(text, raw_units());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->clip.frame_count, 5);
  // The first kept frame is file frame 1 (30 degrees about X).
  const Quat want = glm::angleAxis(30.0f * kPi / 180.0f, Vec3(1, 0, 0));
  EXPECT_NEAR(std::abs(glm::dot(r->clip.frame(0)[0].rotation, want)), 1.0f, 1e-5f);
}

TEST(BvhReferenceFrame, SmoothStartIsKept) {
  // Frame 0 is near zero but flows into frame 1 like any other frame.
  auto r = parse(x_rotation_clip({0, 2, 4, 6, 8, 10}), raw_units());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->clip.frame_count, 6);
}

TEST(BvhReferenceFrame, NonZeroFirstFrameIsKept) {
  // A jump at the start, but frame 0 is not a zero pose.
  auto r = parse(x_rotation_clip({60, 30, 31, 32, 33, 34}), raw_units());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->clip.frame_count, 6);
}

TEST(BvhReferenceFrame, ExplicitRangeIsHonoured) {
  BvhImportOptions o = raw_units();
  o.first_frame = 0;
  auto r = parse(x_rotation_clip({0, 30, 31, 32, 33, 34}), o);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->clip.frame_count, 6);
  o.first_frame = 2;
  o.last_frame = 3;
  r = parse(x_rotation_clip({0, 30, 31, 32, 33, 34}), o);
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  ASSERT_EQ(r->clip.frame_count, 2);
  const Quat want = glm::angleAxis(32.0f * kPi / 180.0f, Vec3(1, 0, 0));
  EXPECT_NEAR(std::abs(glm::dot(r->clip.frame(1)[0].rotation, want)), 1.0f, 1e-5f);
}

TEST(BvhReferenceFrame, RangeOutsideTheFileIsRejected) {
  BvhImportOptions o = raw_units();
  o.first_frame = 6;
  auto r = parse(x_rotation_clip({0, 30, 31, 32, 33, 34}), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kOutOfRange);
  o.first_frame = 3;
  o.last_frame = 2;
  r = parse(x_rotation_clip({0, 30, 31, 32, 33, 34}), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kOutOfRange);
  o.first_frame = -2;
  o.last_frame = -1;
  r = parse(x_rotation_clip({0, 30, 31, 32, 33, 34}), o);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kOutOfRange);
}

// ----------------------------------------------------------- malformed ----

// A valid file to break one piece at a time (line numbers in comments).
std::vector<std::string> good_lines() {
  return {
      "HIERARCHY",                                                                 // 1
      "ROOT Hips",                                                                 // 2
      "{",                                                                         // 3
      "  OFFSET 0 0 0",                                                            // 4
      "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation",  // 5
      "  JOINT Leg",                                                               // 6
      "  {",                                                                       // 7
      "    OFFSET 0 -1 0",                                                         // 8
      "    CHANNELS 3 Zrotation Xrotation Yrotation",                              // 9
      "    End Site",                                                              // 10
      "    {",                                                                     // 11
      "      OFFSET 0 -1 0",                                                       // 12
      "    }",                                                                     // 13
      "  }",                                                                       // 14
      "}",                                                                         // 15
      "MOTION",                                                                    // 16
      "Frames: 2",                                                                 // 17
      "Frame Time: 0.1",                                                           // 18
      "0 1 0 0 0 0 0 0 0",                                                         // 19
      "0 1 0 0 0 0 10 0 0",                                                        // 20
  };
}

std::string join(const std::vector<std::string>& ls) {
  std::string s;
  for (const std::string& l : ls) s += l + "\n";
  return s;
}

// good_lines() with line `line` (1-based) replaced by `text`.
std::string with_line(int line, const std::string& text) {
  auto ls = good_lines();
  ls[line - 1] = text;
  return join(ls);
}

// good_lines() cut after `count` lines.
std::string first_lines(int count) {
  auto ls = good_lines();
  ls.resize(count);
  return join(ls);
}

TEST(BvhMalformed, TheBaseFileIsValid) {
  auto r = parse(join(good_lines()), raw_units());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->clip.frame_count, 2);
}

TEST(BvhMalformed, EmptyText) { expect_parse_error(parse(""), 1); }

TEST(BvhMalformed, MissingHierarchyKeyword) {
  expect_parse_error(parse(with_line(1, "HIERARCHIE")), 1);
}

TEST(BvhMalformed, EndOfFileInsideTheHierarchy) {
  // Cut after "OFFSET 0 -1 0" of Leg: the file ends on line 8.
  expect_parse_error(parse(first_lines(8)), 8);
}

TEST(BvhMalformed, EndOfFileInsideAnEndSite) { expect_parse_error(parse(first_lines(11)), 11); }

TEST(BvhMalformed, MissingMotion) { expect_parse_error(parse(first_lines(15)), 15); }

TEST(BvhMalformed, MissingFramesLine) { expect_parse_error(parse(first_lines(16)), 16); }

TEST(BvhMalformed, MissingFrameTimeLine) { expect_parse_error(parse(first_lines(17)), 17); }

TEST(BvhMalformed, FewerFrameLinesThanFrames) { expect_parse_error(parse(first_lines(19)), 19); }

TEST(BvhMalformed, FrameLineWithTooFewValues) {
  // Also what a file truncated mid-line looks like.
  expect_parse_error(parse(with_line(20, "0 1 0 0 0 0 10")), 20);
}

TEST(BvhMalformed, FrameLineWithTooManyValues) {
  expect_parse_error(parse(with_line(19, "0 1 0 0 0 0 0 0 0 0")), 19);
}

TEST(BvhMalformed, MoreFrameLinesThanFrames) {
  auto ls = good_lines();
  ls.push_back("0 1 0 0 0 0 0 0 0");
  expect_parse_error(parse(join(ls)), 21);
}

TEST(BvhMalformed, ChannelsWithFewerNamesThanTheCount) {
  expect_parse_error(parse(with_line(9, "    CHANNELS 3 Zrotation Xrotation")), 9);
}

TEST(BvhMalformed, ChannelsWithMoreNamesThanTheCount) {
  expect_parse_error(parse(with_line(9, "    CHANNELS 2 Zrotation Xrotation Yrotation")), 9);
}

TEST(BvhMalformed, ChannelCountNotANumber) {
  expect_parse_error(parse(with_line(9, "    CHANNELS three Zrotation Xrotation Yrotation")), 9);
}

TEST(BvhMalformed, UnknownChannelName) {
  expect_parse_error(parse(with_line(9, "    CHANNELS 3 Zrotation Wrotation Yrotation")), 9);
}

TEST(BvhMalformed, NonNumericOffset) {
  expect_parse_error(parse(with_line(8, "    OFFSET 0 minus1 0")), 8);
}

TEST(BvhMalformed, OffsetWithTwoValues) {
  expect_parse_error(parse(with_line(8, "    OFFSET 0 -1")), 8);
}

TEST(BvhMalformed, NonFiniteOffset) {
  expect_parse_error(parse(with_line(8, "    OFFSET 0 inf 0")), 8);
}

TEST(BvhMalformed, MissingOffset) {
  expect_parse_error(parse(with_line(8, "")), 14);  // found at Leg's '}'
}

TEST(BvhMalformed, NonNumericFrameValue) {
  expect_parse_error(parse(with_line(20, "0 1 0 0 0 0 ten 0 0")), 20);
}

TEST(BvhMalformed, NumberWithTrailingGarbage) {
  expect_parse_error(parse(with_line(20, "0 1 0 0 0 0 10x 0 0")), 20);
}

TEST(BvhMalformed, NanFrameValue) {
  expect_parse_error(parse(with_line(20, "0 1 0 0 0 0 nan 0 0")), 20);
}

TEST(BvhMalformed, InfiniteFrameValue) {
  expect_parse_error(parse(with_line(19, "0 inf 0 0 0 0 0 0 0")), 19);
}

TEST(BvhMalformed, FrameValueBeyondFloatRange) {
  expect_parse_error(parse(with_line(19, "0 1e39 0 0 0 0 0 0 0")), 19);
}

TEST(BvhMalformed, UnknownKeywordInAJoint) {
  expect_parse_error(parse(with_line(9, "    CHANNEL 3 Zrotation Xrotation Yrotation")), 9);
}

TEST(BvhMalformed, ExtraClosingBrace) {
  auto ls = good_lines();
  ls.insert(ls.begin() + 15, "}");  // a second '}' after the root closes, line 16
  expect_parse_error(parse(join(ls)), 16);
}

TEST(BvhMalformed, MissingClosingBrace) {
  auto ls = good_lines();
  ls.erase(ls.begin() + 14);  // drop the root's '}': MOTION (now line 15) is inside it
  expect_parse_error(parse(join(ls)), 15);
}

TEST(BvhMalformed, MissingOpeningBrace) {
  expect_parse_error(parse(with_line(7, "")), 8);  // OFFSET where '{' belongs
}

TEST(BvhMalformed, ZeroFrames) { expect_parse_error(parse(with_line(17, "Frames: 0")), 17); }

TEST(BvhMalformed, NegativeFrames) { expect_parse_error(parse(with_line(17, "Frames: -2")), 17); }

TEST(BvhMalformed, NonNumericFrames) {
  expect_parse_error(parse(with_line(17, "Frames: many")), 17);
}

TEST(BvhMalformed, AbsurdFrameCountOnAShortFile) {
  // Must be a parse error (at the end of the two frame lines present), not
  // an attempt to allocate for 10^11 frames.
  expect_parse_error(parse(with_line(17, "Frames: 99999999999")), 17);
  expect_parse_error(parse(with_line(17, "Frames: 2000000000")), 20);
}

TEST(BvhMalformed, ZeroFrameTime) { expect_parse_error(parse(with_line(18, "Frame Time: 0")), 18); }

TEST(BvhMalformed, NegativeFrameTime) {
  expect_parse_error(parse(with_line(18, "Frame Time: -0.01")), 18);
}

TEST(BvhMalformed, NonFiniteFrameTime) {
  expect_parse_error(parse(with_line(18, "Frame Time: inf")), 18);
  expect_parse_error(parse(with_line(18, "Frame Time: nan")), 18);
  expect_parse_error(parse(with_line(18, "Frame Time: 1e-300")), 18);  // fps overflows
}

TEST(BvhMalformed, JointWithoutName) {
  expect_parse_error(parse(with_line(6, "  JOINT")), 6);
  expect_parse_error(parse(with_line(6, "  JOINT {")), 6);
}

TEST(BvhMalformed, RootWithoutName) { expect_parse_error(parse(with_line(2, "ROOT")), 2); }

TEST(BvhMalformed, DuplicateJointName) {
  expect_parse_error(parse(with_line(6, "  JOINT Hips")), 6);
}

TEST(BvhMalformed, NoChannelsAtAll) {
  auto ls = good_lines();
  ls[4] = "  CHANNELS 0";
  ls[8] = "    CHANNELS 0";
  ls[18] = "x";
  ls[19] = "x";
  expect_parse_error(parse(join(ls)), 18);
}

TEST(BvhMalformed, BinaryGarbageNeverCrashes) {
  // Every prefix of a valid file, and the file with one byte flipped at
  // each position, must give a Status (never crash, never hang).
  const std::string good = join(good_lines());
  for (size_t n = 0; n < good.size(); ++n) {
    auto r = parse(good.substr(0, n));
    if (!r.ok()) {
      EXPECT_EQ(r.status().code(), StatusCode::kParseError) << n;
    }
  }
  for (size_t i = 0; i < good.size(); ++i) {
    std::string bad = good;
    bad[i] = static_cast<char>(bad[i] ^ 0x5a);
    auto r = parse(bad);
    if (!r.ok()) {
      EXPECT_EQ(r.status().code(), StatusCode::kParseError) << i;
    }
  }
}

TEST(BvhMalformed, MissingFileIsNotFound) {
  const std::string path = (test::temp_dir("bvh") / "does_not_exist.bvh").string();
  auto r = import_bvh(path);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_NE(r.status().message().find(path), std::string::npos) << r.status().message();
}

TEST(BvhMalformed, ErrorsFromAFileNameThePath) {
  const std::filesystem::path path = test::temp_dir("bvh") / "broken.bvh";
  {
    std::ofstream out(path, std::ios::binary);
    out << with_line(9, "    CHANNELS 3 Zrotation Wrotation Yrotation");
  }
  auto r = import_bvh(path.string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kParseError);
  EXPECT_EQ(r.status().message().rfind(path.string() + ":9: expected ", 0), 0u)
      << r.status().message();
  EXPECT_NE(r.status().message().find("'Wrotation'"), std::string::npos);
}

// ----------------------------------------------------------- real data ----

struct RealFile {
  const char* file;
  float scale;   // the unit the file is known to be in (data README)
  float travel;  // net hips travel along +Z, metres (data README)
};

int frames_in_header(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("Frames:", 0) == 0) return std::stoi(line.substr(7));
  return -1;
}

class BvhRealData : public ::testing::TestWithParam<RealFile> {};

TEST_P(BvhRealData, ImportsInMetresYUpWithoutTheTPose) {
  GAIT_REQUIRE_DATA(data);
  const RealFile& f = GetParam();
  const std::filesystem::path path = data / "bvh" / f.file;
  auto r = import_bvh(path.string());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  const Character& c = *r;
  EXPECT_EQ(c.source, path.string());
  EXPECT_EQ(c.name, path.stem().string());
  EXPECT_NEAR(c.clip.fps, 120.0f, 0.01f);
  // The T-pose frame 0 is dropped; the first kept frame is file frame 1.
  const int file_frames = frames_in_header(path);
  ASSERT_GT(file_frames, 2);
  EXPECT_EQ(c.clip.frame_count, file_frames - 1);
  BvhImportOptions all;
  all.first_frame = 0;
  auto full = import_bvh(path.string(), all);
  ASSERT_TRUE(full.ok()) << full.status().to_string();
  ASSERT_EQ(full->clip.frame_count, file_frames);
  for (int j = 0; j < c.skeleton.joint_count(); ++j)
    EXPECT_NEAR(std::abs(glm::dot(c.clip.frame(0)[j].rotation, full->clip.frame(1)[j].rotation)),
                1.0f, 1e-6f)
        << j;

  // Scale: the raw skeleton (scale 1, as read) is detected in its known unit.
  auto raw = import_bvh(path.string(), raw_units());
  ASSERT_TRUE(raw.ok()) << raw.status().to_string();
  const float scale = detect_bvh_scale(raw->skeleton);
  EXPECT_FLOAT_EQ(scale, f.scale);

  // Hip height above the lowest point of either foot (foot joint and below):
  // in the rest pose, and in the first kept frame of the clip.
  auto legs = detect_leg_map(c.skeleton);
  ASSERT_TRUE(legs.ok()) << legs.status().to_string();
  auto hip_height = [&](const std::vector<Transform>& model) {
    float lowest = model[legs->hips].translation.y;
    for (int j = 0; j < c.skeleton.joint_count(); ++j)
      for (const LegJoints& leg : legs->legs)
        if (c.skeleton.is_descendant(j, leg.foot))
          lowest = std::min(lowest, model[j].translation.y);
    return model[legs->hips].translation.y - lowest;
  };
  std::vector<Transform> rest(c.skeleton.joint_count());
  ASSERT_TRUE(local_to_model(c.skeleton, c.skeleton.rest, rest).ok());
  const float rest_height = hip_height(rest);
  const float clip_height = hip_height(model_of(c, 0));
  EXPECT_GE(rest_height, 0.8f);
  EXPECT_LE(rest_height, 1.05f);
  EXPECT_GE(clip_height, 0.8f);
  EXPECT_LE(clip_height, 1.05f);

  // The hips walk along +Z by the known distance (±15%).
  const Vec3 start = model_of(c, 0)[legs->hips].translation;
  const Vec3 end = model_of(c, c.clip.frame_count - 1)[legs->hips].translation;
  const Vec3 travel = end - start;
  EXPECT_NEAR(travel.z, f.travel, 0.15f * f.travel);
  EXPECT_LT(std::abs(travel.x), 0.1f * travel.z);  // along +Z, not across
  std::cout << "[ measured ] " << f.file << ": scale " << scale << ", hip height rest "
            << rest_height << " m, first frame " << clip_height << " m, travel (" << travel.x
            << ", " << travel.y << ", " << travel.z << ") m\n";
}

INSTANTIATE_TEST_SUITE_P(BvhCmu, BvhRealData,
                         ::testing::Values(RealFile{"cmu_02_01_walk.bvh", 0.056444f, 3.4f},
                                           RealFile{"cmu_16_15_walk.bvh", 0.01f, 4.2f}),
                         [](const ::testing::TestParamInfo<RealFile>& info) {
                           return info.index == 0 ? std::string("Cmu02_01")
                                                  : std::string("Daz16_15");
                         });

TEST(BvhRealDataDaz, FeetKeepTheirTips) {
  GAIT_REQUIRE_DATA(data);
  auto r = import_bvh((data / "bvh" / "cmu_16_15_walk.bvh").string());
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  const int foot = r->skeleton.find("lFoot"), tip = r->skeleton.find("lFoot_End");
  ASSERT_NE(foot, kNoJoint);
  ASSERT_NE(tip, kNoJoint);
  EXPECT_EQ(r->skeleton.parents[tip], foot);
  EXPECT_EQ(r->skeleton.joint_count(), 43 + 14);
}

}  // namespace
}  // namespace gait
