#include "common/input_error.h"

#include <gtest/gtest.h>

#include "common/json_document.h"

namespace sage {
namespace {

TEST(InputErrorTest, ControlCharactersQuotedFromTheInputAreEscaped) {
  EXPECT_STREQ(InputError("f.json: a\nb: bad").what(), "f.json: a\\nb: bad");
  EXPECT_STREQ(InputError(std::string("x\r\ty\x01\x7f")).what(), "x\\r\\ty\\x01\\x7f");
  EXPECT_STREQ(InputError("plain: unchanged").what(), "plain: unchanged");
  EXPECT_EQ(EscapeControlCharacters("caf\xc3\xa9"), "caf\xc3\xa9") << "UTF-8 stays as it is";
}

// The first finding of json_document_fuzz (scripts/fuzz.sh): a key with an escaped newline made
// the error two lines.
TEST(InputErrorTest, FuzzFindingAKeyWithANewlineGivesAOneLineError) {
  try {
    ParseJsonDocument("{ \"comm\\n\": 8E330\\nt \"\":R", "fuzz.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.rfind("fuzz.json: comm\\n: ", 0), 0u) << message;
  }
}

}  // namespace
}  // namespace sage
