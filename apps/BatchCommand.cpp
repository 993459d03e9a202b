// `galm batch`: many models in one run, each job in its own child process (src/batch).
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "apps/Commands.h"
#include "batch/Batch.h"
#include "batch/JobFile.h"
#include "batch/MpiFarm.h"
#include "common/AtomicFile.h"
#include "common/Error.h"

namespace galm::apps {

namespace {

struct BatchArgs {
  std::string jobFile;
  std::string runDir;
  int jobs = 0;
  bool force = false;
  std::string shard;
  std::string merge;
  int slurm = 0;
};

// `galm mesh`'s options, from its own command line definition (their one source of truth).
batch::OptionKind meshOptionKind(const std::string& name) {
  static CLI::App app;
  static const bool registered = (addMeshCommand(app), true);
  (void)registered;
  const CLI::Option* o = app.get_subcommand("mesh")->get_option_no_throw("--" + name);
  if (!o || o->get_positional()) return batch::OptionKind::Unknown;
  return o->get_type_size() == 0 ? batch::OptionKind::Flag : batch::OptionKind::Value;
}

// "I/N" (1 <= I <= N), from --shard or from Slurm's job array variables.
std::pair<int, int> shardOf(const std::string& text) {
  std::string s = text;
  if (s.empty()) {
    const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
    const char* count = std::getenv("SLURM_ARRAY_TASK_COUNT");
    if (!id || !count) return {1, 1};
    const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
    const int first = min ? std::atoi(min) : 1;
    s = std::to_string(std::atoi(id) - first + 1) + "/" + count;
  }
  const size_t slash = s.find('/');
  int i = 0, n = 0;
  try {
    if (slash == std::string::npos) throw Error(ErrorKind::Usage, "--shard " + s + ": expected I/N, as 2/8");
    i = std::stoi(s.substr(0, slash));
    n = std::stoi(s.substr(slash + 1));
  } catch (const std::exception&) {
    throw Error(ErrorKind::Usage, "--shard " + s + ": expected I/N, as 2/8");
  }
  if (n < 1 || i < 1 || i > n) throw Error(ErrorKind::Usage, "--shard " + s + ": I must be between 1 and N");
  return {i, n};
}

int runBatchCommand(const BatchArgs& a) {
  const std::string exe = std::filesystem::canonical("/proc/self/exe").string();
  if (!a.merge.empty()) return batch::mergeRun(a.merge, std::cout);
  if (a.jobFile.empty()) throw Error(ErrorKind::Usage, "batch: a job file is required (or --merge RUN_DIR)");
  const std::vector<batch::Job> jobs = batch::readJobFile(a.jobFile, meshOptionKind);
  batch::BatchOptions o;
  o.runDir = !a.runDir.empty() ? a.runDir : (std::filesystem::path(a.jobFile).parent_path() /
                                              (std::filesystem::path(a.jobFile).stem().string() + ".run")).string();
  if (a.slurm > 0) {
    std::filesystem::create_directories(o.runDir);
    const std::string script = (std::filesystem::path(o.runDir) / "batch.sbatch").string();
    writeTextAtomically(script, batch::slurmScript(std::filesystem::absolute(a.jobFile).string(),
                                                   std::filesystem::absolute(o.runDir).string(), a.slurm, exe));
    std::cout << script << "\n";
    return 0;
  }
  o.executable = exe;
  o.jobs = a.jobs > 0 ? a.jobs : batch::defaultParallelJobs(jobs);
  o.force = a.force;
  std::tie(o.shardIndex, o.shardCount) = shardOf(a.shard);
  if (batch::underMpi()) return batch::runBatchMpi(jobs, o, std::cout);
  return batch::runBatch(jobs, o, std::cout);
}

}  // namespace

Command addBatchCommand(CLI::App& app) {
  auto args = std::make_shared<BatchArgs>();
  CLI::App* sub = app.add_subcommand("batch", "Mesh every job of a job file, each in its own process (docs/batch.md)");
  sub->add_option("jobs", args->jobFile, "Job file (YAML): defaults and jobs");
  sub->add_option("-o,--output", args->runDir, "Run folder (default: JOBS.run beside the job file)");
  sub->add_option("-j,--jobs", args->jobs, "Jobs at once (default: the cores, as the memory limits allow)")
      ->check(CLI::PositiveNumber);
  sub->add_flag("--force", args->force, "Redo the jobs an earlier run finished");
  sub->add_option("--shard", args->shard,
                  "Run the I-th of N shares of the jobs (I/N; default from SLURM_ARRAY_TASK_ID and "
                  "SLURM_ARRAY_TASK_COUNT when set)");
  sub->add_option("--merge", args->merge, "Join the shards' ledgers of this run folder into its summary");
  sub->add_option("--slurm", args->slurm, "Write RUN_DIR/batch.sbatch: a Slurm job array of this many shards")
      ->check(CLI::PositiveNumber);
  return [args] { return runBatchCommand(*args); };
}

}  // namespace galm::apps
