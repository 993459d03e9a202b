#include "batch/JobFile.h"

#include <glob.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "attrib/Diagnostics.h"
#include "common/Error.h"

namespace galm::batch {

namespace fs = std::filesystem;
using attrib::Diagnostics;
using attrib::SourceMark;

namespace {

// `galm mesh` options a job may not set: the batch chooses the outputs.
const std::set<std::string> kReserved = {"output", "o", "report", "attrib", "help", "h"};

bool isGlob(const std::string& s) { return s.find_first_of("*?[") != std::string::npos; }

// What a job inherits from `defaults:` and overrides.
struct Settings {
  std::string attrib;
  std::map<std::string, std::string> options;
  double timeout = 0;
  std::uint64_t memory = 0;
};

class Reader {
 public:
  Reader(std::string file, Diagnostics& diag, const std::function<OptionKind(const std::string&)>& kind)
      : file_(std::move(file)), dir_(fs::absolute(file_).parent_path()), diag_(diag), kind_(kind) {}

  std::vector<Job> top(const YAML::Node& root) {
    std::vector<Job> jobs;
    if (!root.IsMap()) {
      diag_.error(markOf(root), root.IsNull() ? "the job file is empty" : "a job file is a map of defaults and jobs");
      return jobs;
    }
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (key != "defaults" && key != "jobs") diag_.error(markOf(kv.first), "unknown key '" + key + "' (expected defaults, jobs)");
    }
    Settings defaults;
    if (root["defaults"]) settings(root["defaults"], defaults, true);
    const YAML::Node list = root["jobs"];
    if (!list || !list.IsSequence() || list.size() == 0) {
      diag_.error(markOf(list ? list : root), "jobs: a list of at least one job is required");
      return jobs;
    }
    std::map<std::string, SourceMark> names;
    for (const YAML::Node& entry : list) {
      if (!entry.IsMap()) {
        diag_.error(markOf(entry), "a job is a map of name, model, attrib, options, timeout, memory");
        continue;
      }
      for (Job& j : job(entry, defaults)) {
        const auto [it, fresh] = names.emplace(j.name, markOf(entry));
        if (!fresh) diag_.error(markOf(entry), "two jobs are named '" + j.name + "' (the other at " + it->second.str() + ")");
        jobs.push_back(std::move(j));
      }
    }
    return jobs;
  }

 private:
  SourceMark markOf(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    return m.line < 0 ? SourceMark{file_, 0, 0} : SourceMark{file_, m.line + 1, m.column + 1};
  }

  // A path relative to the job file's folder, which must exist.
  std::optional<std::string> existing(const YAML::Node& n, const std::string& what) {
    if (!n.IsScalar()) {
      diag_.error(markOf(n), what + ": a path is expected");
      return std::nullopt;
    }
    const fs::path p = (dir_ / n.as<std::string>()).lexically_normal();
    std::ifstream in(p);
    if (!in) {
      diag_.error(markOf(n), what + " '" + n.as<std::string>() + "' not found or not readable (" + p.string() + ")");
      return std::nullopt;
    }
    return p.string();
  }

  // One `galm mesh` option: its value as a command-line word ("" for a set flag).
  void option(const YAML::Node& key, const YAML::Node& value, std::map<std::string, std::string>& into) {
    const std::string name = key.as<std::string>();
    const OptionKind k = kReserved.count(name) ? OptionKind::Unknown : kind_(name);
    if (k == OptionKind::Unknown) {
      diag_.error(markOf(key), kReserved.count(name)
                                   ? "'" + name + "' is set by the batch (each job's outputs go to its folder)"
                                   : "'" + name + "' is no option of galm mesh (see galm mesh --help)");
      return;
    }
    if (!value.IsScalar()) {
      diag_.error(markOf(value), name + ": a single value is expected");
      return;
    }
    if (k == OptionKind::Flag) {
      bool on = false;
      if (!YAML::convert<bool>::decode(value, on)) {
        diag_.error(markOf(value), name + " is a flag: true or false");
        return;
      }
      if (on) into[name] = "";
      else into.erase(name);
      return;
    }
    if (value.as<std::string>().empty()) {
      diag_.error(markOf(value), name + ": a value is expected");
      return;
    }
    into[name] = value.as<std::string>();
  }

  void settings(const YAML::Node& node, Settings& s, bool isDefaults) {
    if (!node.IsMap()) {
      diag_.error(markOf(node), isDefaults ? "defaults: a map is expected" : "a job is a map");
      return;
    }
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      const YAML::Node& v = kv.second;
      if (key == "attrib") {
        if (auto p = existing(v, "attrib")) s.attrib = *p;
      } else if (key == "timeout") {
        double t = 0;
        if (!v.IsScalar() || !YAML::convert<double>::decode(v, t) || !(t > 0) || !std::isfinite(t))
          diag_.error(markOf(v), "timeout: a positive number of seconds is expected");
        else
          s.timeout = t;
      } else if (key == "memory") {
        const std::optional<std::uint64_t> m = v.IsScalar() ? parseMemory(v.as<std::string>()) : std::nullopt;
        if (!m) diag_.error(markOf(v), "memory: a size like 4G, 512M or a number of bytes is expected");
        else s.memory = *m;
      } else if (key == "options") {
        if (!v.IsMap()) diag_.error(markOf(v), "options: a map of galm mesh options is expected");
        else
          for (const auto& o : v) option(o.first, o.second, s.options);
      } else if (isDefaults) {
        option(kv.first, v, s.options);
      } else if (key != "name" && key != "model") {
        diag_.error(markOf(kv.first), "unknown key '" + key + "' in a job (expected name, model, attrib, options, timeout, memory)");
      }
    }
  }

  std::vector<Job> job(const YAML::Node& entry, const Settings& defaults) {
    Settings s = defaults;
    settings(entry, s, false);
    std::string name;
    if (entry["name"]) {
      name = entry["name"].IsScalar() ? entry["name"].as<std::string>() : "";
      const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
      }) && name != "." && name != "..";
      if (!ok) {
        diag_.error(markOf(entry["name"]), "name: letters, digits, '_', '-' and '.' only (it names the job's folder)");
        return {};
      }
    }
    const YAML::Node model = entry["model"];
    if (!model || !model.IsScalar()) {
      diag_.error(markOf(model ? model : entry), "model: the job's model file is required");
      return {};
    }
    std::vector<std::string> files;
    const std::string text = model.as<std::string>();
    if (isGlob(text)) {
      glob_t g{};
      const std::string pattern = (dir_ / text).string();
      if (::glob(pattern.c_str(), 0, nullptr, &g) == 0)
        for (size_t i = 0; i < g.gl_pathc; ++i) files.push_back(fs::path(g.gl_pathv[i]).lexically_normal().string());
      globfree(&g);
      if (files.empty()) {
        diag_.error(markOf(model), "model: '" + text + "' matches no file");
        return {};
      }
    } else if (auto p = existing(model, "model")) {
      files.push_back(*p);
    } else {
      return {};
    }
    std::vector<Job> out;
    for (const std::string& f : files) {
      Job j;
      const std::string stem = fs::path(f).stem().string();
      j.name = !isGlob(text) ? (name.empty() ? stem : name) : (name.empty() ? stem : name + "-" + stem);
      j.model = f;
      j.attrib = s.attrib;
      j.options = s.options;
      j.timeoutSeconds = s.timeout;
      j.memoryBytes = s.memory;
      out.push_back(std::move(j));
    }
    return out;
  }

  std::string file_;
  fs::path dir_;
  Diagnostics& diag_;
  const std::function<OptionKind(const std::string&)>& kind_;
};

}  // namespace

std::vector<Job> readJobFile(const std::string& path, const std::function<OptionKind(const std::string&)>& optionKind) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throwInput(path + ": job file not found or not readable");
  std::stringstream ss;
  ss << in.rdbuf();
  Diagnostics diag;
  Reader reader(path, diag, optionKind);
  std::vector<Job> jobs;
  try {
    jobs = reader.top(YAML::Load(ss.str()));
  } catch (const YAML::Exception& e) {
    diag.error(SourceMark{path, e.mark.line >= 0 ? e.mark.line + 1 : 0, e.mark.column >= 0 ? e.mark.column + 1 : 0},
               "YAML: " + e.msg);
  }
  diag.throwIfErrors();
  return jobs;
}

std::optional<std::uint64_t> parseMemory(const std::string& text) {
  if (text.empty()) return std::nullopt;
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  std::string unit = text.substr(used);
  for (char& c : unit) c = char(std::toupper(static_cast<unsigned char>(c)));
  if (!unit.empty() && unit.back() == 'B' && unit.size() == 2) unit.pop_back();  // "4GB"
  const double scale = unit.empty() ? 1.0 : unit == "K" ? 1024.0 : unit == "M" ? 1024.0 * 1024 : unit == "G" ? 1024.0 * 1024 * 1024 : unit == "T" ? 1024.0 * 1024 * 1024 * 1024 : -1;
  if (scale < 0 || !(v > 0) || !std::isfinite(v)) return std::nullopt;
  return std::uint64_t(v * scale);
}

std::vector<std::string> meshArguments(const Job& job) {
  std::vector<std::string> args;
  for (const auto& [name, value] : job.options) {
    args.push_back("--" + name);
    if (!value.empty()) args.push_back(value);
  }
  return args;
}

std::string outputName(const Job& job) {
  const auto f = job.options.find("format");
  if (f == job.options.end()) return "mesh.msh";
  return f->second == "foam" ? "mesh" : "mesh." + f->second;
}

}  // namespace galm::batch
