#include "hairfab/util/error.h"

#include <gtest/gtest.h>

#include "hairfab/util/check.h"
#include "hairfab/util/parallel.h"
#include "hairfab/util/rng.h"

namespace hairfab {
namespace {

TEST(Error, IoErrorNamesFileLineAndOffset) {
  IoError e("hair.data", "expected 12 bytes", {.byte_offset = 40, .line = std::nullopt});
  EXPECT_EQ(std::string(e.what()), "hair.data (byte 40): expected 12 bytes");
  IoError t("cams.txt", "bad camera model", {.byte_offset = std::nullopt, .line = 7});
  EXPECT_EQ(std::string(t.what()), "cams.txt:7: bad camera model");
}

TEST(Error, CheckThrowsInternalError) {
  EXPECT_THROW(HAIRFAB_CHECK(1 + 1 == 3), InternalError);
  EXPECT_NO_THROW(HAIRFAB_CHECK(1 + 1 == 2));
}

TEST(Parallel, ExceptionPropagates) {
  EXPECT_THROW(parallel_for(0, 1000,
                            [](std::size_t i) {
                              if (i == 517) throw InvalidData("boom");
                            }),
               InvalidData);
}

TEST(Rng, DeterministicPerItem) {
  Rng a = Rng::for_item(42, 7), b = Rng::for_item(42, 7), c = Rng::for_item(42, 8);
  double x = a.uniform();
  EXPECT_EQ(x, b.uniform());
  EXPECT_NE(x, c.uniform());
  Rng r(1);
  double sum = 0;
  for (int i = 0; i < 10000; ++i) sum += r.uniform();
  EXPECT_NEAR(sum / 10000, 0.5, 0.02);
}

}  // namespace
}  // namespace hairfab
