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
  for (std::size_t n; (n = std::fread(buf.data(), 1, buf.size(), p)) > 0;)
    out.append(buf.data(), n);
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
  std::ofstream(tmp / "sylva_cli_bad.yaml")
      << "seed: 1\nflight:\n  lawnmower:\n    altitude_m: -3\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "subcommand"},
      {"fly", "fly"},
      {"run /nonexistent/scenario.yaml", "/nonexistent/scenario.yaml"},
      {"run " + (tmp / "sylva_cli_bad.yaml").string(),
       "sylva_cli_bad.yaml:4: flight.lawnmower.altitude_m"},
      {"run --set flight.plan=spiral", "flight.plan"},
      {"run --set scene.size_m=12", "scene.size_m"},
      {"scene --out " + (tmp / "x").string() + " --stand jungle", "jungle"},
      {"scene --out " + (tmp / "x").string() + " --size big", "--size big"},
      {"scene --out " + (tmp / "x").string() + " --size 0x0", "--size 0x0: each side"},
      {"scene --out " + (tmp / "x").string() + " --seed -1", "--seed -1"},
      {"slam --dataset /nonexistent/dataset --out " + (tmp / "x").string(),
       "/nonexistent/dataset: not a folder"},
      {"slam --dataset " + tmp.string() + " --out " + (tmp / "x").string(),
       "velodyne_pcd: missing"},
      {"run -q --out /dev/null/x", "--out /dev/null/x"},
      {"run -q --set flight.plan=waypoints --set flight.waypoints.points=[[0,0,0.5],[10,0,0.5]] "
       "--set scene.size_m=[40,40] --out " +
           (tmp / "sylva_cli_refused").string(),
       "refused"},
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
  const Result r =
      Sylva("run --set duration_s=5 " + file.string() + " -q --set seed=4 --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream resolved(dir / "scenario.yaml");
  const std::string text((std::istreambuf_iterator<char>(resolved)),
                         std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("seed: 4"), std::string::npos);
  EXPECT_NE(text.find("name: \"sylva_cli_small\""), std::string::npos) << text.substr(0, 200);
  std::filesystem::remove_all(dir);
  std::filesystem::remove(file);
}

TEST(Cli, ExportsADataset) {
  const auto dir = std::filesystem::temp_directory_path() / "sylva_cli_export";
  const Result r = Sylva(
      "export -q --set scene.size_m=[40,40] --set flight.lawnmower.margin_m=5 --set duration_s=2 "
      "--out " +
      dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "velodyne" / "000019.bin"));
  EXPECT_TRUE(std::filesystem::exists(dir / "gnss.nmea"));
  EXPECT_EQ(Sylva("export --out " + dir.string() + " --set sim.lidar.rotation_hz=40").code, 2);
  std::filesystem::remove_all(dir);
}

TEST(Cli, RunsAShortScenario) {
  const auto dir = std::filesystem::temp_directory_path() / "sylva_cli_run";
  const Result r = Sylva(
      "run -q --set scene.size_m=[40,40] --set flight.lawnmower.margin_m=5 --set duration_s=10 "
      "--out " +
      dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir / "gt.tum"));
  EXPECT_TRUE(std::filesystem::exists(dir / "report" / "index.html")) << r.output;
  std::filesystem::remove_all(dir);
}

TEST(Cli, SweepsAndGates) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "sylva_cli_sweep";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.yaml") << "name: tiny\nscene: {size_m: [40, 40]}\nduration_s: 3\n";
  std::ofstream(dir / "sweep.yaml") << "name: s\nbase: tiny.yaml\naxes:\n  - {key: "
                                       "sim.lidar.range_sigma_m, values: [0.01, 0.05]}\n";
  std::ofstream(dir / "pass.yaml")
      << "sweep: sweep.yaml\ncriteria:\n  - {name: all succeed, metric: success, min: 1}\n";
  std::ofstream(dir / "fail.yaml")
      << "sweep: sweep.yaml\ncriteria:\n  - {name: all succeed, metric: success, min: 1}\n"
      << "  - {name: exact, metric: ate_rmse_m, level: 0.05, max: 0.000001}\n";
  std::ofstream(dir / "bad.yaml")
      << "name: s\nbase: tiny.yaml\naxes:\n  - {key: sim.lidar.range_sigma_m, values: [-1]}\n";
  const std::string out = (dir / "out").string();

  Result r =
      Sylva("sweep " + (dir / "sweep.yaml").string() + " --out " + out + " -j 2 -q --no-report");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("2 ran now (2 ok, 0 failed)"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "results.sqlite"));
  r = Sylva("sweep " + (dir / "sweep.yaml").string() + " --out " + out + " --dry-run");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("2 runs"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("to run"), std::string::npos) << r.output;  // both done

  r = Sylva("gate " + (dir / "pass.yaml").string() + " --out " + out + " -q --no-report --junit " +
            (dir / "pass.xml").string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("PASS  all succeed"), std::string::npos) << r.output;
  r = Sylva("gate " + (dir / "fail.yaml").string() + " --out " + out + " -q --no-report --junit " +
            (dir / "fail.xml").string());
  EXPECT_EQ(r.code, 1) << r.output;
  std::ifstream xml(dir / "fail.xml");
  const std::string text((std::istreambuf_iterator<char>(xml)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("tests=\"2\" failures=\"1\""), std::string::npos) << text;
  EXPECT_NE(text.find("<failure message=\"ate_rmse_m at sim.lidar.range_sigma_m=0.05"),
            std::string::npos)
      << text;

  r = Sylva("sweep " + (dir / "bad.yaml").string() + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(Lines(r.output), 1) << r.output;
  EXPECT_NE(r.output.find("bad.yaml:4: axes[0] (sim.lidar.range_sigma_m)"), std::string::npos)
      << r.output;
  fs::remove_all(dir);
}

TEST(Cli, ScoresATrajectoryAgainstTruth) {
  const auto tmp = std::filesystem::temp_directory_path();
  const auto gt = tmp / "sylva_cli_gt.tum", est = tmp / "sylva_cli_est.tum",
             json = tmp / "sylva_cli_score.json";
  {
    std::ofstream g(gt), e(est);
    for (int i = 0; i <= 600; ++i) {
      // Along x at 1 m/s; the estimate 5 cm off in y and stamped 3 ms late.
      g << i * 0.1 << " " << i * 0.1 << " 0 10 0 0 0 1\n";
      e << i * 0.1 + 0.003 << " " << i * 0.1 << " 0.05 10 0 0 0 1\n";
    }
  }
  const Result none = Sylva("score --gt " + gt.string() + " --est " + est.string() +
                            " --align none --delta 5,10 --json " + json.string());
  EXPECT_EQ(none.code, 0) << none.output;
  EXPECT_NE(none.output.find("ATE translation        rmse    0.0500"), std::string::npos)
      << none.output;
  EXPECT_NE(none.output.find("RPE 5 m translation"), std::string::npos) << none.output;
  EXPECT_NE(none.output.find("601 matched"), std::string::npos) << none.output;
  EXPECT_TRUE(std::filesystem::exists(json));
  const Result aligned = Sylva("score --gt " + gt.string() + " --est " + est.string());
  EXPECT_EQ(aligned.code, 0);
  EXPECT_NE(aligned.output.find("rmse    0.0000"), std::string::npos)
      << aligned.output;  // SE(3) removes the offset
  // Bad input: exit 2, one line naming what is wrong.
  std::ofstream(tmp / "sylva_cli_bad.tum") << "0 0 0 0 0 0 0 1\n1 0 0 zero 0 0 0 1\n";
  for (const auto& [args, needle] : std::vector<std::pair<std::string, std::string>>{
           {"score --gt " + gt.string() + " --est " + (tmp / "sylva_cli_bad.tum").string(),
            "sylva_cli_bad.tum:2"},
           {"score --gt " + gt.string() + " --est " + est.string() + " --align affine",
            "--align: 'affine'"},
           {"score --gt " + gt.string() + " --est " + est.string() + " --delta -3", "--delta"},
           {"score --gt " + gt.string() + " --est " + gt.string() + " --max-dt 0", "--max-dt"},
       }) {
    const Result r = Sylva(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_EQ(Lines(r.output), 1) << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
  }
  for (const auto& f : {gt, est, json, tmp / "sylva_cli_bad.tum"}) std::filesystem::remove(f);
}

}  // namespace
