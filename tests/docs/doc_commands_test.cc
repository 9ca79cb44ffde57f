// Every bash block of the README and the docs: the programs it names are built, every option it
// passes is one the program lists in --help, every repository file it reads exists, and the
// blocks marked `<!-- doc-test: run -->` run from the source tree and exit 0.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const fs::path kSource = SAGE_SOURCE_DIR;
const fs::path kBinary = SAGE_BINARY_DIR;

struct CommandBlock {
  std::string file;  // relative to the source tree
  int line = 0;      // of the opening fence
  bool run = false;  // marked <!-- doc-test: run -->
  std::string text;
};

// The documents users are told to run commands from.
std::vector<std::string> DocumentFiles() {
  std::vector<std::string> files = {"README.md",
                                    "checkpoints/README.md",
                                    "checkpoints/tables/README.md",
                                    "experiments/results/README.md",
                                    "harness/PLAN_FILE.md",
                                    "world/SCENARIO.md"};
  for (const auto& entry : fs::directory_iterator(kSource / "docs")) {
    if (entry.path().extension() == ".md") {
      files.push_back(fs::relative(entry.path(), kSource).string());
    }
  }
  return files;
}

std::vector<CommandBlock> BashBlocks(const std::string& file) {
  std::ifstream in(kSource / file);
  std::vector<CommandBlock> blocks;
  std::string line, previous;
  int number = 0;
  CommandBlock* open = nullptr;
  while (std::getline(in, line)) {
    ++number;
    if (open != nullptr) {
      if (line.rfind("```", 0) == 0) {
        open = nullptr;
      } else {
        open->text += line + "\n";
      }
    } else if (line == "```bash" || line == "```sh") {
      blocks.push_back({file, number, previous == "<!-- doc-test: run -->", ""});
      open = &blocks.back();
    }
    if (!line.empty()) previous = line;
  }
  return blocks;
}

// Shell words of a block: comments dropped, continuation lines joined, separators as words.
std::vector<std::string> Words(const std::string& text) {
  std::string joined;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    bool quoted = false;
    for (size_t i = 0; i < line.size(); ++i) {
      if (line[i] == '\'' || line[i] == '"') quoted = !quoted;
      if (line[i] == '#' && !quoted && (i == 0 || line[i - 1] == ' ')) {
        line.resize(i);
        break;
      }
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    if (!line.empty() && line.back() == '\\') {
      line.pop_back();
      joined += line + " ";
    } else {
      joined += line + " ; ";
    }
  }
  std::vector<std::string> words;
  std::istringstream in(joined);
  std::string word;
  while (in >> word) {
    // A trailing separator glued to a word ("wait;", "&") is a word of its own.
    while (!word.empty() && (word.back() == ';' || word.back() == '&') && word.size() > 1) {
      words.push_back(word.substr(0, word.size() - 1));
      word = std::string(1, word.back());
    }
    words.push_back(word);
  }
  return words;
}

bool IsSeparator(const std::string& w) {
  return w == ";" || w == "&" || w == "&&" || w == "||" || w == "|" || w == ":::" || w == "do" ||
         w == "done" || w == "then" || w == "fi";
}

std::string Output(const std::string& command, int* status) {
  std::array<char, 4096> buffer{};
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  while (size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  const int raw = pclose(pipe);
  if (status != nullptr) *status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return out;
}

// A word that names a file of the repository: a relative path whose first component is one of
// the tree's folders, with no shell expansion or placeholder in it.
bool IsRepositoryPath(const std::string& w) {
  static const std::set<std::string> kFolders = {"scenarios", "experiments", "checkpoints", "data",
                                                 "docs",      "scripts",     "tests",       "mjcf"};
  if (w.find_first_of("<>${}*") != std::string::npos) return false;
  const size_t slash = w.find('/');
  return slash != std::string::npos && kFolders.count(w.substr(0, slash)) > 0;
}

bool IsOutputOption(const std::string& option) {
  static const std::set<std::string> kOutputs = {"-o", "--out", "--output", "--export",
                                                 "--cells-dir"};
  return kOutputs.count(option) > 0;
}

TEST(DocCommandsTest, ProgramsOptionsAndFilesOfEveryBlockExist) {
  std::map<std::string, std::string> help;  // program -> its --help text
  int blocks = 0, programs = 0;
  for (const std::string& file : DocumentFiles()) {
    for (const CommandBlock& block : BashBlocks(file)) {
      ++blocks;
      const std::string where = block.file + ":" + std::to_string(block.line);
      const std::vector<std::string> words = Words(block.text);
      std::string program;
      for (size_t i = 0; i < words.size(); ++i) {
        const std::string& w = words[i];
        if (IsSeparator(w)) {
          program.clear();
          continue;
        }
        if (w.rfind("build/", 0) == 0) {
          program = w;
          ++programs;
          const fs::path binary = kBinary / w.substr(6);
          ASSERT_TRUE(fs::exists(binary)) << where << ": " << w << " is not built";
          if (!help.count(w)) help[w] = Output(binary.string() + " --help 2>&1", nullptr);
          continue;
        }
        if (w.rfind("./scripts/", 0) == 0 || w.rfind("scripts/", 0) == 0) {
          const fs::path script = kSource / (w[0] == '.' ? w.substr(2) : w);
          EXPECT_TRUE(fs::exists(script)) << where << ": " << w << " does not exist";
          continue;
        }
        std::string option = w, value;
        if (w.rfind("--", 0) == 0 && w.find('=') != std::string::npos) {
          option = w.substr(0, w.find('='));
          value = w.substr(w.find('=') + 1);
        }
        if (!program.empty() && option.rfind("--", 0) == 0) {
          EXPECT_NE(help[program].find(option), std::string::npos)
              << where << ": " << program << " has no option " << option;
        }
        const bool after_output = i > 0 && IsOutputOption(words[i - 1]);
        const std::string& path = value.empty() ? w : value;
        if (!after_output && IsRepositoryPath(path)) {
          EXPECT_TRUE(fs::exists(kSource / path)) << where << ": " << path << " does not exist";
        }
      }
    }
  }
  RecordProperty("blocks", blocks);
  EXPECT_GE(blocks, 10);
  EXPECT_GE(programs, 20);
}

// The blocks marked to run: from the source tree, where their `build/` paths are this build's.
TEST(DocCommandsTest, BlocksMarkedToRunExitZero) {
  if (fs::weakly_canonical(kSource / "build") != fs::weakly_canonical(kBinary)) {
    GTEST_SKIP() << "the docs' commands name build/, this build is " << kBinary;
  }
  int ran = 0;
  for (const std::string& file : DocumentFiles()) {
    for (const CommandBlock& block : BashBlocks(file)) {
      if (!block.run) continue;
      ++ran;
      const fs::path script = fs::temp_directory_path() / "sage_doc_block.sh";
      {
        std::ofstream out(script);
        out << "set -euo pipefail\ncd '" << kSource.string() << "'\n" << block.text;
      }
      int status = -1;
      const std::string output = Output("bash " + script.string() + " 2>&1", &status);
      EXPECT_EQ(status, 0) << block.file << ":" << block.line << "\n" << block.text << output;
      fs::remove(script);
    }
  }
  EXPECT_GE(ran, 2) << "the README's and PERFORMANCE.md's quick blocks are marked to run";
}

}  // namespace
