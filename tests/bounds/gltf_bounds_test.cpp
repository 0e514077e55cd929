// glTF inputs whose work used to grow with the square of their size: a long
// chain of nodes (the cycle check walked up from every node; now linear,
// and more than 65536 nodes are refused before tinygltf parses them) and a
// skin of too many joints (its cap was checked after that walk). Each test here has
// a 120 s ctest timeout: a hang is the failure.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "gait/offline/gltf_importer.h"

namespace gait {
namespace {

using nlohmann::json;

// `nodes` nodes in one chain (node i is the parent of node i + 1), a skin of
// the last `joints` nodes, and a scale clip on the last node.
std::string chain_doc(int nodes, int joints) {
  std::string d = R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"nodes":[)";
  for (int i = 0; i < nodes; ++i) {
    if (i) d += ',';
    d += i + 1 < nodes ? "{\"children\":[" + std::to_string(i + 1) + "]}" : "{}";
  }
  d += R"(],"skins":[{"joints":[)";
  for (int k = nodes - joints; k < nodes; ++k) d += (k > nodes - joints ? "," : "") + std::to_string(k);
  d += R"(]}],"buffers":[{"byteLength":32,"uri":"data:application/octet-stream;base64,AAAAAAAAgD8AAIA/AACAPwAAgD8AAIA/AACAPwAAgD8="}],)"
       R"("bufferViews":[{"buffer":0,"byteLength":8},{"buffer":0,"byteOffset":8,"byteLength":24}],)"
       R"("accessors":[{"bufferView":0,"componentType":5126,"count":2,"type":"SCALAR","min":[0],"max":[1]},)"
       R"({"bufferView":1,"componentType":5126,"count":2,"type":"VEC3"}],)"
       R"("animations":[{"samplers":[{"input":0,"output":1}],"channels":[{"sampler":0,"target":{"node":)" +
       std::to_string(nodes - 1) + R"(,"path":"scale"}}]}]})";
  return d;
}

std::span<const uint8_t> as_bytes(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

TEST(GltfBounds, AChainOfSixtyThousandNodesImports) {
  const std::string doc = chain_doc(60000, 2);
  Result<Character> r = parse_gltf(as_bytes(doc), "chain.gltf");
  ASSERT_TRUE(r.ok()) << r.status().to_string();
  EXPECT_EQ(r->skeleton.joint_count(), 2);
  EXPECT_EQ(r->skeleton.parents[1], 0);
}

TEST(GltfBounds, ChainsOfAHundredThousandAndAMillionNodesAreRefusedBeforeTheyAreParsed) {
  for (int nodes : {100000, 1000000}) {
    const std::string doc = chain_doc(nodes, 2);
    Result<Character> r = parse_gltf(as_bytes(doc), "chain.gltf");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), StatusCode::kUnsupported);
    EXPECT_EQ(r.status().message(),
              "chain.gltf: more than 65536 nodes; Gait imports a character, not a scene of that "
              "size");
  }
}

TEST(GltfBounds, TheJointCapComesBeforeTheHierarchyWalk) {
  // 70,000 skin entries over a 60,000-node chain (10,000 listed twice).
  json d = json::parse(chain_doc(60000, 60000));
  for (int k = 0; k < 10000; ++k) d["skins"][0]["joints"].push_back(k);
  Result<Character> r = parse_gltf(as_bytes(d.dump()), "joints.gltf");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kUnsupported);
  EXPECT_EQ(r.status().message(), "joints.gltf: skins[0] has 70000 joints, more than 65535");
}

TEST(GltfBounds, ACycleInALongChainIsFound) {
  json d = json::parse(chain_doc(50000, 2));
  d["nodes"][49999]["children"] = json::array({25000});  // 25000 -> ... -> 49999 -> 25000
  d["nodes"][24999]["children"] = json::array();
  Result<Character> r = parse_gltf(as_bytes(d.dump()), "cycle.gltf");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kParseError);
  EXPECT_NE(r.status().message().find("the node hierarchy has a cycle"), std::string::npos)
      << r.status().message();
}

}  // namespace
}  // namespace gait
