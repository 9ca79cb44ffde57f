// The one atomic writer every summary, checkpoint, scene and table goes through.
#include "common/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sage {
namespace {

namespace fs = std::filesystem;

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path ScratchDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("sage_atomic_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(AtomicFileTest, ReplacesTheWholeFileAndLeavesNoTemporary) {
  const fs::path dir = ScratchDir("replace");
  const fs::path path = dir / "summary.json";
  WriteFileAtomically(path.string(), std::string(100000, 'a'));
  WriteFileAtomically(path.string(), "{\"done\": true}\n");
  EXPECT_EQ(Read(path), "{\"done\": true}\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
  fs::remove_all(dir);
}

TEST(AtomicFileTest, AFailedWriteNamesTheFileAndKeepsTheOldContents) {
  const fs::path dir = ScratchDir("fail");
  const fs::path missing = dir / "no_such_folder" / "summary.json";
  try {
    WriteFileAtomically(missing.string(), "x");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string() + ": cannot write"), std::string::npos)
        << e.what();
  }
  // A target that is a folder cannot be replaced: the folder stays, no temporary is left.
  const fs::path folder = dir / "taken";
  fs::create_directories(folder / "inside");
  EXPECT_THROW(WriteFileAtomically(folder.string(), "x"), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(folder / "inside"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sage
