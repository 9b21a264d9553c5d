// The ground-truth firewall (docs/design.md): nothing under system/ may include a header from
// sim/, scenes/, eval/, hil/ or random/, and system/CMakeLists.txt may link no library of ours but
// the messages.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::vector<std::string> ForbiddenIncludes(const fs::path& root) {
  // Also relative spellings such as "../sim/world.hpp" or "../../eval/run.hpp".
  const std::regex include(R"re(^\s*#\s*include\s*[<"]\s*(\.\./)*(sim|scenes|eval|hil|random)/)re");
  std::vector<std::string> bad;
  for (const auto& entry : fs::recursive_directory_iterator(root / "system")) {
    if (!entry.is_regular_file()) continue;
    const auto ext = entry.path().extension().string();
    if (ext != ".hpp" && ext != ".cpp" && ext != ".h") continue;
    std::ifstream in(entry.path());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (std::regex_search(line, include))
        bad.push_back(entry.path().string() + ":" + std::to_string(n));
    }
  }
  return bad;
}

TEST(Firewall, SystemIncludesNothingFromTheSimulatorSide) {
  const fs::path root(SYLVA_SOURCE_DIR);
  ASSERT_TRUE(fs::exists(root / "system")) << root;
  const auto bad = ForbiddenIncludes(root);
  EXPECT_TRUE(bad.empty()) << "forbidden include at " << (bad.empty() ? "" : bad.front());
}

TEST(Firewall, TheCheckCatchesAForbiddenInclude) {
  // The scanner itself must find a violation when there is one.
  const fs::path tmp = fs::temp_directory_path() / "sylva_firewall_probe";
  fs::create_directories(tmp / "system");
  std::ofstream(tmp / "system" / "bad.cpp")
      << "#include \"sim/world/world.hpp\"\n#include \"../../eval/run.hpp\"\n"
      << "#include \"system/msgs/time.hpp\"\n";
  EXPECT_EQ(ForbiddenIncludes(tmp).size(), 2u);
  fs::remove_all(tmp);
}

TEST(Firewall, SystemLibrariesLinkNothingOfOursButTheMessages) {
  std::ifstream in(fs::path(SYLVA_SOURCE_DIR) / "system" / "CMakeLists.txt");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::regex ours(R"re(sylva(::|_)(\w+))re");
  int links = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), ours); it != std::sregex_iterator();
       ++it) {
    if ((*it)[1] == "_") continue;  // sylva_library(...), the function that makes a library
    EXPECT_EQ((*it)[2], "msgs") << "system/ must not link " << it->str();
    ++links;
  }
  EXPECT_GE(links, 1);  // the stack links the messages
}

}  // namespace
