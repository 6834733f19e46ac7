#include "core/recording/base64.h"

#include <gtest/gtest.h>

#include <string>

namespace parallax::recording {
namespace {

TEST(Base64Test, MatchesTheRfc4648Vectors) {
  // RFC 4648, section 10.
  const std::pair<std::string, std::string> vectors[] = {{"", ""},         {"f", "Zg=="},     {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},  {"foob", "Zm9vYg=="}, {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, encoded] : vectors) {
    EXPECT_EQ(base64Encode(plain), encoded);
    EXPECT_EQ(base64Decode(encoded), plain);
  }
}

TEST(Base64Test, EveryByteValueSurvivesARoundTrip) {
  std::string bytes;
  for (int i = 0; i < 256; ++i) bytes += static_cast<char>(i);
  for (std::size_t n = 0; n <= bytes.size(); n += 37) {
    const std::string part = bytes.substr(0, n);
    EXPECT_EQ(base64Decode(base64Encode(part)), part) << n;
  }
  EXPECT_EQ(base64Encode(std::string("\xff\xfe\xfd", 3)), "//79");
}

TEST(Base64Test, RefusesWhatIsNotBase64) {
  EXPECT_FALSE(base64Decode("Zm9"));       // not a multiple of four
  EXPECT_FALSE(base64Decode("Zm9v!A=="));  // outside the alphabet
  EXPECT_FALSE(base64Decode("Zg=a"));      // padding before data
  EXPECT_FALSE(base64Decode("Zg==Zm9v"));  // padding before the end
}

}  // namespace
}  // namespace parallax::recording
