// `galm batch` (src/batch): the job file's checks, and whole batches run through the command
// line: the project's samples and a dozen generated variants with -j 2, each outcome
// recorded with its status (a corrupt file, a child killed by a signal, a hang past its time
// limit, a job over its memory limit), a second run that skips everything, a touched
// attribute file that reruns exactly its job, a SIGTERM that leaves a resumable run, and
// shards merged into the serial run's summary with the same meshes.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "CliRun.h"
#include "batch/JobFile.h"
#include "common/Error.h"
#include "model/Construct.h"
#include "ScratchDir.h"

namespace fs = std::filesystem;
using namespace galm;

namespace {

// A fresh folder of this test's own (tests may run side by side).
fs::path folder() {
  const ::testing::TestInfo* t = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path p = galm::testing::scratch().path() / "batch_tests" / (std::string(t->test_suite_name()) + "." + t->name());
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

batch::OptionKind meshOption(const std::string& name) {
  if (name == "size" || name == "elements" || name == "format") return batch::OptionKind::Value;
  if (name == "allow-no-layers") return batch::OptionKind::Flag;
  return batch::OptionKind::Unknown;
}

// The error message of reading the job file `text`, or "" if it reads.
std::string jobFileError(const fs::path& dir, const std::string& text) {
  write(dir / "jobs.yaml", text);
  try {
    batch::readJobFile((dir / "jobs.yaml").string(), meshOption);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    return e.what();
  }
  return "";
}

// Twelve L-brackets, scaled by 1 to 1.55 and with their leg and fillet perturbed, as STEP.
void writeVariants(const fs::path& dir) {
  fs::create_directories(dir);
  for (int i = 0; i < 12; ++i) {
    const double s = 1.0 + 0.05 * i, leg = 0.3 + 0.01 * (i % 4), fillet = 0.25 + 0.02 * (i % 3);
    char name[32];
    std::snprintf(name, sizeof name, "lbracket_%02d.step", i);
    model::writeStep(model::makeFilletedLBracket(2.5 * s, 1 * s, leg * s, 2 * s, fillet * s, 2 * s), (dir / name).string());
  }
}

nlohmann::json summaryOf(const fs::path& run) { return nlohmann::json::parse(read(run / "summary.json")); }

std::map<std::string, std::string> statusByJob(const nlohmann::json& summary) {
  std::map<std::string, std::string> out;
  for (const auto& j : summary["jobs"]) out[j["name"].get<std::string>()] = j["status"].get<std::string>();
  return out;
}

// The pid of the galm process whose command line holds `needle`, or -1.
pid_t findProcess(const std::string& needle) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string n = e.path().filename().string();
    if (n.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmd = read(e.path() / "cmdline");
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(" mesh ") != std::string::npos && cmd.find(needle) != std::string::npos) return pid_t(std::stoi(n));
  }
  return -1;
}

// A background `galm batch ARGS` (fork and exec): its pid, to signal and wait for.
pid_t startBatch(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(GALM_EXECUTABLE), const_cast<char*>("batch")};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const FILE* f = freopen(log.c_str(), "w", stdout);
    (void)f;
    dup2(1, 2);
    execv(GALM_EXECUTABLE, argv.data());
    _exit(127);
  }
  return pid;
}

int waitFor(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(JobFile, ErrorsNameTheFileLineAndColumn) {
  const fs::path dir = folder();
  write(dir / "a.step", "x");
  EXPECT_NE(jobFileError(dir, "jobs:\n  - model: a.step\n    options: {sizee: 2}\n").find("jobs.yaml:3:15: 'sizee' is no option of galm mesh"),
            std::string::npos);
  EXPECT_NE(jobFileError(dir, "jobs:\n  - model: missing.step\n").find("jobs.yaml:2:12: model 'missing.step' not found"),
            std::string::npos);
  EXPECT_NE(jobFileError(dir, "defaults:\n  memory: lots\njobs:\n  - model: a.step\n").find("jobs.yaml:2:11: memory:"),
            std::string::npos);
  EXPECT_NE(jobFileError(dir, "jobs:\n  - model: a.step\n    timeout: -1\n").find("jobs.yaml:3:14: timeout:"), std::string::npos);
  EXPECT_NE(jobFileError(dir, "jobs:\n  - model: a.step\n  - model: a.step\n").find("two jobs are named 'a'"), std::string::npos);
  EXPECT_NE(jobFileError(dir, "jobs:\n  - model: a.step\n    options: {report: r.json}\n").find("set by the batch"),
            std::string::npos);
  EXPECT_NE(jobFileError(dir, "jobs:\n  - model: \"v/*.step\"\n").find("matches no file"), std::string::npos);
  EXPECT_NE(jobFileError(dir, "job:\n  - model: a.step\n").find("unknown key 'job'"), std::string::npos);
}

TEST(JobFile, AGlobIsOneJobPerFileNamedAfterItWithTheDefaults) {
  const fs::path dir = folder();
  fs::create_directories(dir / "v");
  for (const char* n : {"b.step", "a.step", "c.iges"}) write(dir / "v" / n, "x");
  write(dir / "common.yaml", "size: 1\n");
  write(dir / "jobs.yaml",
        "defaults:\n  attrib: common.yaml\n  size: 2\n  timeout: 30\n  memory: 2G\n"
        "jobs:\n  - model: \"v/*.step\"\n    options: {elements: hybrid, allow-no-layers: true}\n");
  const std::vector<batch::Job> jobs = batch::readJobFile((dir / "jobs.yaml").string(), meshOption);
  ASSERT_EQ(jobs.size(), 2u);
  EXPECT_EQ(jobs[0].name, "a");
  EXPECT_EQ(jobs[1].name, "b");
  EXPECT_EQ(jobs[0].model, (dir / "v" / "a.step").lexically_normal().string());
  EXPECT_EQ(jobs[0].attrib, (dir / "common.yaml").lexically_normal().string());
  EXPECT_EQ(jobs[0].timeoutSeconds, 30);
  EXPECT_EQ(jobs[0].memoryBytes, 2ull << 30);
  EXPECT_EQ(batch::meshArguments(jobs[0]),
            (std::vector<std::string>{"--allow-no-layers", "--elements", "hybrid", "--size", "2"}));
  EXPECT_EQ(*batch::parseMemory("512M"), 512ull << 20);
  EXPECT_EQ(*batch::parseMemory("1000"), 1000u);
  EXPECT_FALSE(batch::parseMemory("-1G"));
  EXPECT_FALSE(batch::parseMemory("4Q"));
}

TEST(Batch, SamplesAndVariantsWithEveryOutcomeThenSkippedThenOneRerun) {
  const fs::path dir = folder();
  writeVariants(dir / "variants");
  fs::copy_file(fs::path(GALM_SAMPLES_DIR) / "bracket.yaml", dir / "bracket.yaml");
  {
    const std::string step = read(fs::path(GALM_SAMPLES_DIR) / "bracket.step");
    write(dir / "corrupt.step", step.substr(0, step.size() / 3));  // truncated
  }
  const std::string samples = fs::path(GALM_SAMPLES_DIR).string();
  write(dir / "jobs.yaml",
        "defaults:\n  size: 1\n  timeout: 300\n"
        "jobs:\n"
        "  - model: \"variants/*.step\"\n"
        "  - name: bracket\n    model: " + samples + "/bracket.step\n    attrib: bracket.yaml\n    options: {size: 8}\n"
        "  - name: washer\n    model: " + samples + "/washer.step\n"
        "  - name: corrupt\n    model: corrupt.step\n"
        // A fine mesh of the bracket: long enough to be killed by the test (crashed) or to
        // pass its time limit of a fraction of a second (timeout).
        "  - name: crash\n    model: " + samples + "/bracket.step\n    options: {size: 0.7}\n"
        "  - name: hang\n    model: " + samples + "/bracket.step\n    options: {size: 0.7}\n    timeout: 0.4\n"
        // Below what TetGen needs for it (and about what galm needs to start).
        "  - name: oom\n    model: " + samples + "/bracket.step\n    options: {size: 0.7}\n    memory: 200M\n");
  const fs::path run = dir / "run";
  // The test plays the crash: SIGSEGV to the job's child once it runs.
  std::thread killer([&] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::minutes(5);
    while (std::chrono::steady_clock::now() < until) {
      const pid_t p = findProcess((run / "crash").string());
      if (p > 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        kill(p, SIGSEGV);
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const galm::testing::CliRun first = galm::testing::runGalm("batch '" + (dir / "jobs.yaml").string() + "' -o '" + run.string() + "' -j 2");
  killer.join();
  EXPECT_EQ(first.code, 1) << first.output;  // some jobs failed
  std::map<std::string, std::string> status = statusByJob(summaryOf(run));
  EXPECT_EQ(status.size(), 18u) << first.output;
  for (int i = 0; i < 12; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "lbracket_%02d", i);
    EXPECT_EQ(status[name], "ok") << name << "\n" << first.output;
    EXPECT_TRUE(fs::exists(run / name / "mesh.msh")) << name;
    EXPECT_TRUE(fs::exists(run / name / "report.json")) << name;
  }
  EXPECT_EQ(status["bracket"], "ok") << first.output;
  EXPECT_EQ(status["washer"], "ok") << first.output;
  EXPECT_EQ(status["corrupt"], "failed") << first.output;
  EXPECT_EQ(status["crash"], "crashed") << first.output;
  EXPECT_EQ(status["hang"], "timeout") << first.output;
  EXPECT_EQ(status["oom"], "out-of-memory") << first.output;
  for (const char* bad : {"corrupt", "crash", "hang", "oom"}) {
    EXPECT_TRUE(fs::exists(run / bad / "log.txt")) << bad;
    EXPECT_FALSE(fs::exists(run / bad / "mesh.msh")) << bad << ": no partial output";
  }
  // The summary's counts are the reports'.
  const nlohmann::json summary = summaryOf(run);
  for (const auto& j : summary["jobs"])
    if (j["status"] == "ok") {
      const nlohmann::json report = nlohmann::json::parse(read(run / j["name"].get<std::string>() / "report.json"));
      EXPECT_EQ(j["tets"], report["counts"]["tet"]) << j["name"];
      EXPECT_GT(j["tets"].get<long>(), 0);
    }
  EXPECT_NE(read(run / "summary.csv").find("corrupt,failed,3,"), std::string::npos);

  // Again: everything is done and unchanged.
  const std::string mesh = read(run / "bracket" / "mesh.msh");
  const galm::testing::CliRun second = galm::testing::runGalm("batch '" + (dir / "jobs.yaml").string() + "' -o '" + run.string() + "' -j 2");
  EXPECT_EQ(second.code, 1) << second.output;  // the failures stand
  for (const auto& [name, s] : statusByJob(summaryOf(run))) EXPECT_EQ(s, "skipped") << name;
  // A touched attribute file reruns exactly its job, to the same mesh.
  fs::last_write_time(dir / "bracket.yaml", fs::file_time_type::clock::now());
  const galm::testing::CliRun third = galm::testing::runGalm("batch '" + (dir / "jobs.yaml").string() + "' -o '" + run.string() + "' -j 2");
  for (const auto& [name, s] : statusByJob(summaryOf(run))) EXPECT_EQ(s, name == "bracket" ? "ok" : "skipped") << name;
  EXPECT_EQ(read(run / "bracket" / "mesh.msh"), mesh);
}

TEST(Batch, ASigtermInTheMiddleLeavesAResumableRun) {
  const fs::path dir = folder();
  writeVariants(dir / "variants");
  write(dir / "jobs.yaml", "defaults:\n  size: 0.5\njobs:\n  - model: \"variants/*.step\"\n");
  const fs::path run = dir / "run";
  const pid_t batch = startBatch({(dir / "jobs.yaml").string(), "-o", run.string(), "-j", "2"}, dir / "first.txt");
  // Once some job has finished (a ledger line) and others run: SIGTERM.
  const auto until = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (std::chrono::steady_clock::now() < until && read(run / "ledger.jsonl").find('\n') == std::string::npos)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(batch, SIGTERM);
  EXPECT_EQ(waitFor(batch), 128 + SIGTERM) << read(dir / "first.txt");
  std::set<std::string> finished;
  std::istringstream ledger(read(run / "ledger.jsonl"));
  for (std::string line; std::getline(ledger, line);) finished.insert(nlohmann::json::parse(line)["name"].get<std::string>());
  EXPECT_GE(finished.size(), 1u);
  EXPECT_LT(finished.size(), 12u) << "the batch was stopped in the middle";
  // Every job folder left is a finished job's, whole.
  for (const auto& e : fs::directory_iterator(run)) {
    if (!e.is_directory()) continue;
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(finished.count(name)) << name << ": an interrupted job left its folder";
    EXPECT_TRUE(fs::exists(e.path() / "mesh.msh")) << name;
  }
  // Run again: the rest, and nothing twice.
  const galm::testing::CliRun again = galm::testing::runGalm("batch '" + (dir / "jobs.yaml").string() + "' -o '" + run.string() + "' -j 2");
  EXPECT_EQ(again.code, 0) << again.output;
  const std::map<std::string, std::string> status = statusByJob(summaryOf(run));
  EXPECT_EQ(status.size(), 12u);
  for (const auto& [name, s] : status) EXPECT_EQ(s, finished.count(name) ? "skipped" : "ok") << name;
}

TEST(Batch, ShardsMergeIntoTheSerialSummaryWithTheSameMeshes) {
  const fs::path dir = folder();
  writeVariants(dir / "variants");
  write(dir / "jobs.yaml", "defaults:\n  size: 1\njobs:\n  - model: \"variants/*.step\"\n");
  const std::string jobs = (dir / "jobs.yaml").string();
  EXPECT_EQ(galm::testing::runGalm("batch '" + jobs + "' -o '" + (dir / "serial").string() + "' -j 2").code, 0);
  EXPECT_EQ(galm::testing::runGalm("batch '" + jobs + "' -o '" + (dir / "sharded").string() + "' --shard 1/2").code, 0);
  // The second shard as a Slurm array task would run it.
  setenv("SLURM_ARRAY_TASK_ID", "2", 1);
  setenv("SLURM_ARRAY_TASK_COUNT", "2", 1);
  const int second = galm::testing::runGalm("batch '" + jobs + "' -o '" + (dir / "sharded").string() + "' -j 1").code;
  unsetenv("SLURM_ARRAY_TASK_ID");
  unsetenv("SLURM_ARRAY_TASK_COUNT");
  EXPECT_EQ(second, 0);
  EXPECT_TRUE(fs::exists(dir / "sharded" / "ledger-1-of-2.jsonl"));
  EXPECT_TRUE(fs::exists(dir / "sharded" / "ledger-2-of-2.jsonl"));
  const galm::testing::CliRun merged = galm::testing::runGalm("batch --merge '" + (dir / "sharded").string() + "'");
  EXPECT_EQ(merged.code, 0) << merged.output;
  std::map<std::string, long> serialTets, shardedTets;
  const nlohmann::json serial = summaryOf(dir / "serial"), sharded = summaryOf(dir / "sharded");
  for (const auto& j : serial["jobs"]) serialTets[j["name"].get<std::string>()] = j["tets"].get<long>();
  for (const auto& j : sharded["jobs"]) {
    shardedTets[j["name"].get<std::string>()] = j["tets"].get<long>();
    EXPECT_EQ(j["status"], "ok");
  }
  EXPECT_EQ(serialTets.size(), 12u);
  EXPECT_EQ(shardedTets, serialTets);
  for (const auto& [name, tets] : serialTets)
    EXPECT_EQ(read(dir / "serial" / name / "mesh.msh"), read(dir / "sharded" / name / "mesh.msh")) << name << ": same bytes";
  // The Slurm script runs each share of the job file and names the merge.
  EXPECT_EQ(galm::testing::runGalm("batch '" + jobs + "' -o '" + (dir / "slurm").string() + "' --slurm 4").code, 0);
  const std::string script = read(dir / "slurm" / "batch.sbatch");
  EXPECT_NE(script.find("#SBATCH --array=1-4"), std::string::npos) << script;
  EXPECT_NE(script.find("--shard \"${SLURM_ARRAY_TASK_ID}/4\""), std::string::npos) << script;
  EXPECT_NE(script.find("batch --merge"), std::string::npos) << script;
}

#ifdef GALM_MPIEXEC
TEST(Batch, AnMpiTaskFarmGivesTheSerialRunsMeshes) {
  const fs::path dir = folder();
  writeVariants(dir / "variants");
  write(dir / "jobs.yaml", "defaults:\n  size: 1\njobs:\n  - model: \"variants/*.step\"\n");
  const std::string jobs = (dir / "jobs.yaml").string();
  EXPECT_EQ(galm::testing::runGalm("batch '" + jobs + "' -o '" + (dir / "serial").string() + "' -j 2").code, 0);
  // Rank 0 hands the jobs out, ranks 1 and 2 run them.
  const std::string cmd = std::string(GALM_MPIEXEC) + " --oversubscribe " + (getuid() == 0 ? "--allow-run-as-root " : "") +
                          "-n 3 " + GALM_EXECUTABLE + " batch '" + jobs + "' -o '" + (dir / "mpi").string() + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string output;
  char buffer[4096];
  for (size_t n; (n = fread(buffer, 1, sizeof buffer, p)) > 0;) output.append(buffer, n);
  const int status = pclose(p);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output;
  const nlohmann::json serial = summaryOf(dir / "serial"), mpi = summaryOf(dir / "mpi");
  EXPECT_EQ(statusByJob(mpi), statusByJob(serial)) << output;
  EXPECT_EQ(statusByJob(mpi).size(), 12u) << output;
  for (const auto& [name, s] : statusByJob(serial)) {
    EXPECT_EQ(s, "ok") << name;
    EXPECT_EQ(read(dir / "serial" / name / "mesh.msh"), read(dir / "mpi" / name / "mesh.msh")) << name << ": same bytes";
  }
}
#endif

#ifdef GALM_CHROMIUM
// The DOM of `page` as a headless browser renders it.
std::string renderedDom(const fs::path& page) {
  const std::string cmd = std::string(GALM_CHROMIUM) + " --headless --no-sandbox --disable-gpu --dump-dom 'file://" +
                          fs::absolute(page).string() + "' 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  std::string dom;
  char buffer[4096];
  for (size_t n; (n = fread(buffer, 1, sizeof buffer, p)) > 0;) dom.append(buffer, n);
  pclose(p);
  return dom;
}

size_t occurrences(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(Batch, TheHtmlReportRendersInABrowserWithItsRowsAndPictures) {
  const fs::path dir = folder();
  const std::string samples = fs::path(GALM_SAMPLES_DIR).string();
  write(dir / "corrupt.step", "ISO-10303-21;\nnot really\n");
  write(dir / "jobs.yaml", "jobs:\n  - name: bracket\n    model: " + samples + "/bracket.step\n    attrib: " + samples +
                               "/bracket.yaml\n    options: {size: 8}\n  - model: " + samples +
                               "/washer.step\n  - model: corrupt.step\n");
  const galm::testing::CliRun run = galm::testing::runGalm("batch '" + (dir / "jobs.yaml").string() + "' -o '" + (dir / "run").string() + "'");
  EXPECT_EQ(run.code, 1) << run.output;
  // The run's page: a row per job, the finished ones linking to their pages.
  const std::string index = renderedDom(dir / "run" / "report.html");
  EXPECT_EQ(occurrences(index, "class=\"job-row\""), 3u) << index.substr(0, 2000);
  EXPECT_NE(index.find("href=\"bracket/report.html\""), std::string::npos);
  EXPECT_NE(index.find(">failed<"), std::string::npos);
  // A job's page: a row per layered face use, the histogram and the two slices, drawn.
  const nlohmann::json report = nlohmann::json::parse(read(dir / "run" / "bracket" / "report.json"));
  const std::string page = renderedDom(dir / "run" / "bracket" / "report.html");
  EXPECT_EQ(occurrences(page, "class=\"face-row\""), report["layers"]["faces"].size()) << page.substr(0, 2000);
  EXPECT_EQ(occurrences(page, "<svg class=\"histogram\""), 1u);
  EXPECT_EQ(occurrences(page, "<svg class=\"slice\""), 2u);
  EXPECT_GT(occurrences(page, "<polygon class=\"layer-0\""), 0u) << "the slices show the first layer";
  EXPECT_GT(occurrences(page, "<polygon class=\"fill\""), 0u) << "and the fill";
}
#endif
