#include "engine/learning/named_tensor.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace tb {
namespace {

std::vector<NamedTensor> Expected() {
  return {{"layers.0.weight", {2, 3}, std::vector<float>(6, 0.f)}, {"layers.0.bias", {2}, {0.f, 0.f}}};
}

std::string MatchError(const std::vector<NamedTensor>& given) {
  try {
    CheckTensorsMatch(Expected(), given, "model.pt");
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

TEST(NamedTensor, ShapesAndPrefixes) {
  EXPECT_EQ(NumValues({64, 5}), 320);
  EXPECT_EQ(NumValues({}), 1);
  EXPECT_EQ(ShapeText({64, 5}), "[64, 5]");
  const auto prefixed = AddPrefix(Expected(), "actor.");
  EXPECT_EQ(prefixed[1].name, "actor.layers.0.bias");
  EXPECT_EQ(StripPrefix(prefixed, "actor.")[0].name, "layers.0.weight");
  EXPECT_TRUE(StripPrefix(prefixed, "critic.").empty());
  EXPECT_NE(FindTensor(prefixed, "actor.layers.0.weight"), nullptr);
  EXPECT_EQ(FindTensor(prefixed, "layers.0.weight"), nullptr);
}

TEST(NamedTensor, MatchNamesTheFileAndKey) {
  EXPECT_EQ(MatchError(Expected()), "");
  auto missing = Expected();
  missing.pop_back();
  EXPECT_EQ(MatchError(missing), "model.pt: layers.0.bias: missing parameter (expected shape [2])");
  auto shape = Expected();
  shape[0].shape = {3, 2};
  EXPECT_EQ(MatchError(shape), "model.pt: layers.0.weight: expected shape [2, 3], got [3, 2]");
  auto extra = Expected();
  extra.push_back({"log_std", {1}, {0.f}});
  EXPECT_EQ(MatchError(extra), "model.pt: log_std: unexpected parameter (not part of this architecture)");
  auto nan = Expected();
  nan[1].values[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(MatchError(nan), "model.pt: layers.0.bias: holds a NaN or infinite value");
  auto short_values = Expected();
  short_values[0].values.resize(5);
  EXPECT_EQ(MatchError(short_values), "model.pt: layers.0.weight: holds 5 values for shape [2, 3]");
}

}  // namespace
}  // namespace tb
