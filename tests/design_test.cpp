// docs/design.md's table of libraries is the layout's picture: these tests compare it with the
// library targets CMake builds (build/sylva_libraries.txt, written at configure time) and every
// #include of every library folder with its arrows, so that the picture and the code cannot drift
// apart and no include points back up.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Library {
  std::string folder;           // "sim/world/" ("" when unknown)
  std::set<std::string> links;  // direct links, of ours
};
using Libraries = std::map<std::string, Library>;

std::string Read(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::set<std::string> Names(const std::string& text) {
  std::set<std::string> names;
  const std::regex name(R"(sylva::\w+)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), name); it != std::sregex_iterator();
       ++it) {
    names.insert(it->str());
  }
  return names;
}

// The rows "| `sylva::x` | `folder/` | `sylva::a`, `sylva::b` |" between the table's markers.
Libraries ParseTable(const std::string& doc) {
  Libraries libs;
  const auto begin = doc.find("<!-- libraries: begin");
  const auto end = doc.find("<!-- libraries: end");
  if (begin == std::string::npos || end == std::string::npos) return libs;
  std::istringstream rows(doc.substr(begin, end - begin));
  const std::regex row(R"(^\|\s*`(sylva::\w+)`\s*\|\s*`([^`]+)`\s*\|(.*)\|\s*$)");
  std::smatch m;
  for (std::string line; std::getline(rows, line);) {
    if (std::regex_match(line, m, row)) libs[m[1]] = {m[2], Names(m[3])};
  }
  return libs;
}

// "sylva::x: sylva::a sylva::b" lines.
Libraries ParseTargets(const std::string& text) {
  Libraries libs;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const auto colon = line.find(':', line.find("::") + 2);
    if (colon == std::string::npos) continue;
    libs[line.substr(0, colon)] = {"", Names(line.substr(colon + 1))};
  }
  return libs;
}

std::set<std::string> Reach(const Libraries& libs, const std::string& from) {
  std::set<std::string> seen;
  std::function<void(const std::string&)> visit = [&](const std::string& lib) {
    const auto it = libs.find(lib);
    if (it == libs.end()) return;
    for (const std::string& l : it->second.links) {
      if (seen.insert(l).second) visit(l);
    }
  };
  visit(from);
  return seen;
}

// The library whose folder holds `path` (the longest folder that prefixes it); "" for none.
std::string Owner(const Libraries& libs, const std::string& path) {
  std::string best, best_folder;
  for (const auto& [name, lib] : libs) {
    if (path.rfind(lib.folder, 0) == 0 && lib.folder.size() > best_folder.size())
      best = name, best_folder = lib.folder;
  }
  return best;
}

// Every quoted include of a library's files that names a header of a library it does not reach:
// "file:line: include (owner -> target)".
std::vector<std::string> BackArrows(const fs::path& root, const Libraries& libs) {
  std::vector<std::string> bad;
  const std::regex include(R"re(^\s*#\s*include\s*"([^"]+)")re");
  for (const auto& [name, lib] : libs) {
    if (!fs::exists(root / lib.folder)) continue;
    const std::set<std::string> reach = Reach(libs, name);
    for (const auto& entry : fs::recursive_directory_iterator(root / lib.folder)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".hpp" && ext != ".cpp")) continue;
      const std::string rel = fs::relative(entry.path(), root).generic_string();
      if (Owner(libs, rel) != name) continue;  // a deeper library's file
      std::ifstream in(entry.path());
      std::smatch m;
      int n = 0;
      for (std::string line; std::getline(in, line);) {
        ++n;
        if (!std::regex_search(line, m, include)) continue;
        const std::string target = Owner(libs, m[1]);
        if (target.empty() || target == name || reach.count(target)) continue;
        bad.push_back(rel + ":" + std::to_string(n) + ": " + m[1].str() + " (" + name + " -> " +
                      target + ")");
      }
    }
  }
  return bad;
}

bool Acyclic(const Libraries& libs) {
  for (const auto& [name, lib] : libs) {
    if (Reach(libs, name).count(name)) return false;
  }
  return true;
}

const fs::path kRoot(SYLVA_SOURCE_DIR);

TEST(Design, TheTableNamesEveryLibraryCMakeBuildsWithItsLinks) {
  const Libraries table = ParseTable(Read(kRoot / "docs" / "design.md"));
  const Libraries built = ParseTargets(Read(fs::path(SYLVA_BUILD_DIR) / "sylva_libraries.txt"));
  ASSERT_GE(table.size(), 15u);
  ASSERT_GE(built.size(), 15u);
  for (const auto& [name, lib] : built) {
    const auto it = table.find(name);
    ASSERT_NE(it, table.end()) << name << " is built but not in docs/design.md";
    EXPECT_EQ(it->second.links, lib.links)
        << name << ": docs/design.md and its CMakeLists.txt link different libraries";
  }
  for (const auto& [name, lib] : table) {
    EXPECT_TRUE(built.count(name)) << name << " is in docs/design.md but not built";
    EXPECT_TRUE(fs::is_directory(kRoot / lib.folder)) << name << ": no folder " << lib.folder;
  }
  EXPECT_TRUE(Acyclic(table));
}

TEST(Design, NoIncludePointsBackUp) {
  const Libraries table = ParseTable(Read(kRoot / "docs" / "design.md"));
  ASSERT_FALSE(table.empty());
  const std::vector<std::string> bad = BackArrows(kRoot, table);
  EXPECT_TRUE(bad.empty()) << bad.size() << " includes against the arrows, first "
                           << (bad.empty() ? "" : bad.front());
}

TEST(Design, TheChecksCatchADriftAndABackArrow) {
  const std::string doc =
      "<!-- libraries: begin -->\n| library | folder | links |\n|---|---|---|\n"
      "| `sylva::low` | `a/low/` | |\n| `sylva::high` | `a/high/` | `sylva::low` |\n| `sylva::a` | "
      "`a/` | `sylva::high` |\n"
      "<!-- libraries: end -->\n";
  const Libraries table = ParseTable(doc);
  ASSERT_EQ(table.size(), 3u);
  EXPECT_EQ(table.at("sylva::high").links, std::set<std::string>{"sylva::low"});
  EXPECT_EQ(Owner(table, "a/low/x.hpp"), "sylva::low");
  EXPECT_EQ(Owner(table, "a/y.hpp"), "sylva::a");
  EXPECT_EQ(Reach(table, "sylva::a"), (std::set<std::string>{"sylva::high", "sylva::low"}));
  EXPECT_TRUE(Acyclic(table));
  Libraries cyclic = table;
  cyclic["sylva::low"].links.insert("sylva::a");
  EXPECT_FALSE(Acyclic(cyclic));
  EXPECT_NE(ParseTargets("sylva::high: sylva::low\n").at("sylva::high").links,
            ParseTargets("sylva::high: \n").at("sylva::high").links);

  const fs::path tmp = fs::temp_directory_path() / "sylva_design_probe";
  fs::remove_all(tmp);
  fs::create_directories(tmp / "a" / "low");
  fs::create_directories(tmp / "a" / "high");
  std::ofstream(tmp / "a" / "high" / "ok.cpp")
      << "#include \"a/low/x.hpp\"\n#include \"a/high/ok.hpp\"\n#include <vector>\n";
  std::ofstream(tmp / "a" / "low" / "bad.cpp") << "// up\n#include \"a/high/ok.hpp\"\n";
  const std::vector<std::string> bad = BackArrows(tmp, table);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_EQ(bad[0], "a/low/bad.cpp:2: a/high/ok.hpp (sylva::low -> sylva::high)");
  fs::remove_all(tmp);
}

}  // namespace
