// The sylva executable as a user runs it: exit codes and one-line errors.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

struct Result {
  int code;
  std::string output;  // stdout and stderr
};

Result Sylva(const std::string& args) {
  const std::string cmd = std::string(SYLVA_CLI) + " " + args + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

int Lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(Cli, HelpAndVersionExitZero) {
  EXPECT_EQ(Sylva("--help").code, 0);
  EXPECT_NE(Sylva("--help").output.find("run"), std::string::npos);
  EXPECT_EQ(Sylva("run --help").code, 0);
  EXPECT_NE(Sylva("--version").output.find("sylva"), std::string::npos);
}

TEST(Cli, BadInputPrintsOneLineAndExitsTwo) {
  const auto tmp = std::filesystem::temp_directory_path();
  std::ofstream(tmp / "sylva_cli_bad.yaml") << "seed: 1\nflight:\n  lawnmower:\n    altitude_m: -3\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "subcommand"},
      {"fly", "fly"},
      {"run /nonexistent/scenario.yaml", "/nonexistent/scenario.yaml"},
      {"run " + (tmp / "sylva_cli_bad.yaml").string(), "sylva_cli_bad.yaml:4: flight.lawnmower.altitude_m"},
      {"run --set flight.plan=spiral", "flight.plan"},
      {"run --set scene.size_m=12", "scene.size_m"},
      {"scene --out " + (tmp / "x").string() + " --stand jungle", "jungle"},
      {"scene --out " + (tmp / "x").string() + " --size big", "--size big"},
      {"scene --out " + (tmp / "x").string() + " --size 0x0", "--size 0x0: each side"},
      {"scene --out " + (tmp / "x").string() + " --seed -1", "--seed -1"},
      {"run -q --out /dev/null/x", "--out /dev/null/x"},
      {"run -q --set flight.plan=waypoints --set flight.waypoints.points=[[0,0,0.5],[10,0,0.5]] --set scene.size_m=[40,40] --out " +
           (tmp / "sylva_cli_refused").string(), "refused"},
  };
  for (const auto& [args, needle] : cases) {
    const Result r = Sylva(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_EQ(Lines(r.output), 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
  }
  std::filesystem::remove(tmp / "sylva_cli_bad.yaml");
  std::filesystem::remove_all(tmp / "sylva_cli_refused");
}

TEST(Cli, SetOptionsDoNotSwallowTheScenarioFile) {
  const auto dir = std::filesystem::temp_directory_path() / "sylva_cli_set_then_file";
  const auto file = std::filesystem::temp_directory_path() / "sylva_cli_small.yaml";
  std::ofstream(file) << "scene:\n  size_m: [40, 40]\nflight:\n  lawnmower:\n    margin_m: 5\n";
  const Result r = Sylva("run --set duration_s=5 " + file.string() + " -q --set seed=4 --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream resolved(dir / "scenario.yaml");
  const std::string text((std::istreambuf_iterator<char>(resolved)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("seed: 4"), std::string::npos);
  EXPECT_NE(text.find("name: \"sylva_cli_small\""), std::string::npos) << text.substr(0, 200);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(file);
}

TEST(Cli, ExportsADataset) {
  const auto dir = std::filesystem::temp_directory_path() / "sylva_cli_export";
  const Result r = Sylva("export -q --set scene.size_m=[40,40] --set flight.lawnmower.margin_m=5 --set duration_s=2 --out " +
                         dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "velodyne" / "000019.bin"));
  EXPECT_TRUE(std::filesystem::exists(dir / "gnss.nmea"));
  EXPECT_EQ(Sylva("export --out " + dir.string() + " --set sim.lidar.rotation_hz=40").code, 2);
  std::filesystem::remove_all(dir);
}

TEST(Cli, RunsAShortScenario) {
  const auto dir = std::filesystem::temp_directory_path() / "sylva_cli_run";
  const Result r = Sylva("run -q --set scene.size_m=[40,40] --set flight.lawnmower.margin_m=5 --set duration_s=10 --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "gt.tum"));
  std::filesystem::remove_all(dir);
}

}  // namespace
