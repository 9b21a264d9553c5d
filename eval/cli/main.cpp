// sylva: the command-line front end. Bad input prints one line and exits 2.

#include <CLI/CLI.hpp>
#include <cstdio>

#include "eval/cli/commands.hpp"
#include "eval/config/config_error.hpp"
#include "eval/study/results_db.hpp"
#include "scenes/scene_file.hpp"
#include "scenes/stand.hpp"
#include "sim/flight/flight_plan.hpp"
#include "sim/world/mujoco_support.hpp"

namespace {

int Fail(const std::string& what) {
  std::fprintf(stderr, "sylva: error: %s\n", what.c_str());
  return 2;
}

std::string OneLine(std::string s) {
  for (char& c : s)
    if (c == '\n') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

using namespace sylva::eval::cli;

// --set key.path=value, repeatable, each value its own (never swallowing the positional file).
void AddSetOption(CLI::App* cmd, std::vector<std::string>* overrides, const std::string& help) {
  cmd->add_option("--set", *overrides, help)
      ->allow_extra_args(false)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

CLI::App* AddRun(CLI::App* app, RunArgs* run) {
  auto* run_cmd = app->add_subcommand(
      "run", "Run a scenario end to end into a run folder (no file: the built-in default)");
  run_cmd->add_option("scenario", run->scenario, "Scenario YAML file")->check(CLI::ExistingFile);
  run_cmd->add_option("--out,-o", run->out, "Run folder (default: runs/<scenario name>)");
  AddSetOption(run_cmd, &run->overrides, "Override a scenario key: key.path=value (repeatable)");
  run_cmd->add_flag("--quiet,-q", run->quiet, "No progress or log on stderr");
  run_cmd->add_flag("!--no-report", run->report, "Do not write OUT/report/index.html");
  return run_cmd;
}

CLI::App* AddScene(CLI::App* app, SceneArgs* scene) {
  auto* scene_cmd = app->add_subcommand(
      "scene", "Generate a forest: scene.json, scene.xml (MJCF) and topdown.png");
  scene_cmd->add_option("--stand", scene->stand, "Stand type")
      ->check(CLI::IsMember(sylva::scenes::StandTypes()));
  scene_cmd->add_option("--size", scene->size, "Size WxH in metres (default 100x100)");
  scene_cmd->add_option("--seed", scene->seed, "Random seed (a non-negative integer)");
  scene_cmd->add_option("--out,-o", scene->out, "Output folder")->required();
  AddSetOption(scene_cmd, &scene->overrides,
               "Override a stand parameter: scene.params.KEY=value (repeatable)");
  return scene_cmd;
}

CLI::App* AddExport(CLI::App* app, ExportArgs* exp) {
  auto* export_cmd = app->add_subcommand(
      "export", "Write a scenario's payload as a dataset (KITTI .bin, PCD, imu.csv, NMEA, TUM)");
  export_cmd->add_option("scenario", exp->scenario, "Scenario YAML file")->check(CLI::ExistingFile);
  export_cmd->add_option("--out,-o", exp->out, "Dataset folder")->required();
  AddSetOption(export_cmd, &exp->overrides, "Override a scenario key: key.path=value (repeatable)");
  export_cmd->add_flag("--quiet,-q", exp->quiet, "No progress on stderr");
  export_cmd->add_option("-j,--threads", exp->threads,
                         "Threads for the LiDAR (output identical for any count)");
  return export_cmd;
}

CLI::App* AddScore(CLI::App* app, ScoreArgs* score) {
  auto* score_cmd = app->add_subcommand(
      "score", "Score a trajectory against ground truth (ATE, RPE, drift; evo's definitions)");
  score_cmd->add_option("--gt", score->gt, "Ground-truth TUM file")
      ->required()
      ->check(CLI::ExistingFile);
  score_cmd->add_option("--est", score->est, "Estimated TUM file")
      ->required()
      ->check(CLI::ExistingFile);
  score_cmd->add_option("--align", score->align, "Alignment: se3 (default), sim3, yaw, none");
  score_cmd
      ->add_option("--delta", score->deltas, "RPE segment lengths in metres (default 10 20 50)")
      ->delimiter(',');
  score_cmd->add_option("--max-dt", score->max_dt_s,
                        "Association tolerance in seconds (default 0.01)");
  score_cmd->add_option("--json", score->json, "Also write the score as JSON to this file");
  return score_cmd;
}

CLI::App* AddSlam(CLI::App* app, SlamArgs* slam) {
  auto* slam_cmd = app->add_subcommand(
      "slam", "Run the SLAM stack on a dataset folder (as sylva export writes it)");
  slam_cmd->add_option("--dataset", slam->dataset, "Dataset folder")->required();
  slam_cmd->add_option("--out,-o", slam->out, "Output folder")->required();
  AddSetOption(slam_cmd, &slam->overrides,
               "Override a stack key: system.key.path=value (repeatable)");
  slam_cmd->add_flag("--quiet,-q", slam->quiet, "No progress on stderr");
  return slam_cmd;
}

CLI::App* AddSweep(CLI::App* app, SweepArgs* sweep) {
  auto* sweep_cmd = app->add_subcommand(
      "sweep", "Run a sweep (grid over scenario keys x seeds) into a results database");
  sweep_cmd->add_option("file", sweep->file, "Sweep YAML file")->check(CLI::ExistingFile);
  sweep_cmd->add_option("--out,-o", sweep->out, "Sweep folder (default: sweeps/<sweep name>)");
  sweep_cmd->add_option("-j,--jobs", sweep->jobs, "Runs at a time (separate processes)");
  sweep_cmd->add_flag("--dry-run", sweep->dry_run,
                      "List the runs (and which are finished) and stop");
  sweep_cmd->add_flag("--retry-failed", sweep->retry_failed, "Run failed runs again");
  sweep_cmd->add_flag("--quiet,-q", sweep->quiet, "No progress on stderr");
  sweep_cmd->add_flag("!--no-report", sweep->report, "Do not write OUT/report/index.html");
  sweep_cmd->add_flag("--slurm", sweep->slurm,
                      "Write OUT/slurm/sweep.sbatch (a job array, a task per grid point) and stop");
  sweep_cmd->add_option("--slurm-partition", sweep->slurm_partition,
                        "Partition for --slurm (default: the cluster's)");
  sweep_cmd->add_option("--slurm-time", sweep->slurm_time,
                        "Time limit per array task for --slurm (default 02:00:00)");
  sweep_cmd->add_option("--task", sweep->task,
                        "Run grid point N only, records to OUT/records (what a Slurm task does)");
  sweep_cmd->add_option("--merge", sweep->merge,
                        "Build DIR/results.sqlite from the Slurm tasks' records in DIR/records");
  return sweep_cmd;
}

CLI::App* AddGate(CLI::App* app, GateArgs* gate) {
  auto* gate_cmd = app->add_subcommand(
      "gate", "Run a study and check its thresholds (JUnit XML, exit code 1 on a failure)");
  gate_cmd->add_option("file", gate->file, "Gate YAML file")->required()->check(CLI::ExistingFile);
  gate_cmd->add_option("--junit", gate->junit, "Write JUnit XML here");
  gate_cmd->add_option("--out,-o", gate->out, "The study's folder (default: sweeps/<sweep name>)");
  gate_cmd->add_option("-j,--jobs", gate->jobs, "Runs at a time (separate processes)");
  gate_cmd->add_flag("--quiet,-q", gate->quiet, "No progress on stderr");
  gate_cmd->add_flag("!--no-report", gate->report, "Do not write the study's report");
  return gate_cmd;
}

// An unknown first word: one line naming the commands (CLI11 would take it as an extra
// argument); empty when the word is a command or an option.
std::string UnknownCommand(CLI::App& app, int argc, char** argv) {
  const std::string first = argc > 1 ? argv[1] : "";
  std::string names;
  bool known = false;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    names += (names.empty() ? "" : ", ") + sub->get_name();
    known = known || sub->get_name() == first;
  }
  if (first.empty() || first[0] == '-' || known) return "";
  return "unknown command '" + first + "' (commands: " + names + "; see sylva --help)";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sylva::eval::cli;
  CLI::App app{"Sylva: simulation-backed test and evaluation of multi-sensor SLAM in forests",
               "sylva"};
  app.set_version_flag("--version", "sylva 0.1.0");
  app.require_subcommand(1);
  RunArgs run;
  SceneArgs scene;
  ExportArgs exp;
  ScoreArgs score;
  SlamArgs slam;
  SweepArgs sweep;
  GateArgs gate;
  CLI::App* run_cmd = AddRun(&app, &run);
  CLI::App* scene_cmd = AddScene(&app, &scene);
  CLI::App* export_cmd = AddExport(&app, &exp);
  CLI::App* score_cmd = AddScore(&app, &score);
  CLI::App* slam_cmd = AddSlam(&app, &slam);
  CLI::App* sweep_cmd = AddSweep(&app, &sweep);
  CLI::App* gate_cmd = AddGate(&app, &gate);
  if (const std::string unknown = UnknownCommand(app, argc, argv); !unknown.empty())
    return Fail(unknown);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return Fail(OneLine(e.what()) + " (see sylva --help)");
  }

  try {
    sylva::sim::InstallMujocoHandlers();
    if (app.got_subcommand(run_cmd)) return Run(run);
    if (app.got_subcommand(scene_cmd)) return Scene(scene);
    if (app.got_subcommand(export_cmd)) return Export(exp);
    if (app.got_subcommand(score_cmd)) return Score(score);
    if (app.got_subcommand(slam_cmd)) return Slam(slam);
    if (app.got_subcommand(sweep_cmd)) return Sweep(sweep);
    if (app.got_subcommand(gate_cmd)) return Gate(gate);
  } catch (const sylva::eval::ConfigError& e) {
    return Fail(OneLine(e.what()));
  } catch (const sylva::scenes::SceneFileError& e) {
    return Fail(OneLine(e.what()));
  } catch (const sylva::sim::PlanError& e) {
    return Fail(OneLine(e.what()));
  } catch (const sylva::eval::DbError& e) {
    std::fprintf(stderr, "sylva: failed: %s\n", OneLine(e.what()).c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sylva: failed: %s\n", OneLine(e.what()).c_str());
    return 1;
  }
  return 2;
}
