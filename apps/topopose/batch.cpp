#include "batch.h"


#include "topopose/common/error.h"
#include "topopose/evaluation/evaluation.h"
#include "topopose/io/result_io.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace topopose::app {

using evaluation::median;


namespace {

std::atomic<bool> g_interrupted{false};
// The signal that asked the run to stop (0: none): SIGINT from Ctrl-C,
// SIGTERM from a scheduler (Slurm, systemd, kill); the exit status says which.
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "set from a signal handler");

extern "C" void onInterrupt(int sig) {
  int none = 0;
  g_stop_signal.compare_exchange_strong(none, sig);
  g_interrupted = true;
}

// Restores the previous SIGINT/SIGTERM handlers when the batch ends.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted = false;
    g_stop_signal = 0;
    old_int_ = std::signal(SIGINT, onInterrupt);
    old_term_ = std::signal(SIGTERM, onInterrupt);
  }
  ~InterruptGuard() {
    std::signal(SIGINT, old_int_);
    std::signal(SIGTERM, old_term_);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  void (*old_int_)(int);
  void (*old_term_)(int);
};

class Progress {
 public:
  Progress(int total, bool quiet) : total_(total), quiet_(quiet), tty_(::isatty(2) != 0) {
    start_ = std::chrono::steady_clock::now();
  }
  void frameDone(const FrameResult& r, int done, int matched) {
    if (quiet_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double fps = secs > 0 ? done / secs : 0.0;
    if (tty_) {
      const int width = 30;
      const int filled = total_ > 0 ? width * done / total_ : width;
      std::fprintf(stderr, "\r[%s%s] %d/%d frames  %.1f frames/s  %d matched ",
                   std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done,
                   total_, fps, matched);
      if (done == total_) std::fprintf(stderr, "\n");
    } else {
      std::ostringstream line;
      line << "frame " << r.frame << ": " << r.status();
      if (r.partial) {
        line << " (missing";
        for (const std::string& m : r.missing) line << " " << m;
        line << ")";
      } else if (!r.matched) {
        line << " (" << toString(r.reason) << ")";
      }
      if (r.confidence) line << " confidence " << *r.confidence;
      if (r.distance) line << " distance " << *r.distance;
      auto t = r.timings_ms.find("total");
      if (t != r.timings_ms.end()) line << ", " << t->second << " ms";
      line << "  [" << done << "/" << total_ << "]";
      std::fprintf(stderr, "%s\n", line.str().c_str());
    }
    std::fflush(stderr);
  }

 private:
  int total_;
  bool quiet_;
  bool tty_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

std::pair<int, int> parseShard(const std::string& text) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument(text);
    std::size_t u1 = 0, u2 = 0;
    const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
    const int k = std::stoi(a, &u1), n = std::stoi(b, &u2);
    if (u1 != a.size() || u2 != b.size() || n < 1 || k < 1 || k > n)
      throw std::invalid_argument(text);
    return {k - 1, n};
  } catch (const std::logic_error&) {
    throw InputError("--shard: expected K/N with 1 <= K <= N (e.g. 2/8), got \"" + text + "\"");
  }
}

std::vector<int> shardFrames(const std::vector<int>& frames, int shard_index, int shard_count) {
  std::vector<int> out;
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (static_cast<int>(i % static_cast<std::size_t>(shard_count)) == shard_index)
      out.push_back(frames[i]);
  return out;
}

int exitStatus(const BatchReport& report) {
  if (!report.interrupted) return 0;
  return 128 + (report.stop_signal > 0 ? report.stop_signal : SIGINT);
}

std::string stoppedMessage(const BatchReport& report) {
  const int sig = report.stop_signal > 0 ? report.stop_signal : SIGINT;
  const std::string name = sig == SIGINT    ? "SIGINT (Ctrl-C)"
                           : sig == SIGTERM ? "SIGTERM"
                                            : "signal " + std::to_string(sig);
  return "stopped by " + name + " after " + std::to_string(report.done) +
         " frame(s) of this run; every result written is whole: the same command again "
         "resumes the run (frames that have a result are skipped)";
}

std::string resultPath(const std::string& out_dir, int frame) {
  return (fs::path(out_dir) / "frames" / (std::to_string(frame) + ".json")).string();
}

std::string settingsDifference(const ResultSettings& before, const ResultSettings& now) {
  const std::map<std::string, std::string> was(before.begin(), before.end());
  const std::map<std::string, std::string> is(now.begin(), now.end());
  std::string out;
  auto say = [&out](const std::string& name, const std::string& a, const std::string& b) {
    out += (out.empty() ? "" : ", ") + name + " " + a + " (this run: " + b + ")";
  };
  for (const auto& [name, value] : now) {
    const auto it = was.find(name);
    if (it == was.end()) say(name, "unset", value);
    else if (it->second != value) say(name, it->second, value);
  }
  for (const auto& [name, value] : before)
    if (!is.count(name)) say(name, value, "unset");
  return out;
}

BatchReport runBatch(const std::vector<int>& all_frames,
                     const std::function<FrameResult(int)>& process,
                     const BatchOptions& options) {
  BatchReport report;
  std::error_code ec;
  fs::create_directories(fs::path(options.out_dir) / "frames", ec);
  if (ec)
    throw InputError(options.out_dir + ": cannot create the output folder (" + ec.message() + ")");
  std::vector<int> todo;
  int conflicts = 0;
  std::string first_conflict;
  for (int f : shardFrames(all_frames, options.shard_index, options.shard_count)) {
    const std::string path = resultPath(options.out_dir, f);
    if (options.force || !fs::exists(path)) {
      todo.push_back(f);
      continue;
    }
    std::string why;
    try {
      const FrameResult before = io::readResult(path);
      if (before.reason == AbortReason::InputError) {
        ++report.retried;
        todo.push_back(f);
        continue;
      }
      if (options.settings) {
        if (before.settings.empty())
          why = "it does not record the settings that made it (an older topopose wrote it)";
        else if (const std::string d = settingsDifference(before.settings, options.settings(f)); !d.empty())
          why = "it was made with " + d;
      }
    } catch (const InputError& e) {
      why = std::string("it cannot be read (") + e.what() + ")";
    }
    if (!why.empty()) {
      if (conflicts++ == 0) first_conflict = path + ": " + why;
      continue;
    }
    ++report.skipped;
  }
  // Keeping such results would mix two runs in one folder under one summary.
  if (conflicts > 0)
    throw InputError(options.out_dir + " already holds " + std::to_string(conflicts) +
                     " result(s) this run would not have made; " + first_conflict +
                     ". Use --force to compute them again, or another --out");
  if (!options.quiet && report.skipped > 0)
    std::fprintf(stderr, "%d frame(s) already have a result in %s (use --force to redo them)\n",
                 report.skipped, options.out_dir.c_str());
  if (!options.quiet && report.retried > 0)
    std::fprintf(stderr, "%d frame(s) had an input error: tried again\n", report.retried);

  InterruptGuard guard;
  Progress progress(static_cast<int>(todo.size()), options.quiet);
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0}, matched{0}, partial{0};
  std::mutex error_mutex;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      if (g_interrupted) return;
      const std::size_t i = next++;
      if (i >= todo.size()) return;
      try {
        FrameResult r = process(todo[i]);
        r.frame = todo[i];
        io::writeResult(r, resultPath(options.out_dir, todo[i]));
        const int m = r.matched ? ++matched : matched.load();
        if (r.partial) ++partial;
        progress.frameDone(r, ++done, m);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        g_interrupted = true;
        return;
      }
    }
  };
  int threads = options.threads > 0 ? options.threads
                                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min(threads, static_cast<int>(todo.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  report.done = done;
  report.matched = matched;
  report.partial = partial;
  report.interrupted = g_interrupted && !error;
  if (report.interrupted) report.stop_signal = g_stop_signal;
  writeSummary(options.out_dir);
  if (error) std::rethrow_exception(error);
  return report;
}

std::vector<FrameResult> readResults(const std::string& out_dir) {
  const fs::path dir = fs::path(out_dir) / "frames";
  if (!fs::is_directory(dir))
    throw InputError(out_dir + ": no frames/ folder of results (expected the --out of topopose run)");
  std::vector<std::pair<int, FrameResult>> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!e.is_regular_file() || e.path().extension() != ".json" || name[0] == '.') continue;
    FrameResult r = io::readResult(e.path().string());
    found.emplace_back(r.frame, std::move(r));
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<FrameResult> results;
  for (auto& [f, r] : found) results.push_back(std::move(r));
  if (results.empty()) throw InputError(dir.string() + ": no result files");
  return results;
}

std::optional<Eigen::Vector3d> settingVector(const std::vector<FrameResult>& results,
                                             const std::string& name) {
  for (const FrameResult& r : results)
    for (const auto& [key, text] : r.settings) {
      if (key != name) continue;
      const auto j = nlohmann::json::parse(text, nullptr, false);
      if (j.is_array() && j.size() == 3 && j[0].is_number() && j[1].is_number() && j[2].is_number())
        return Eigen::Vector3d(j[0].get<double>(), j[1].get<double>(), j[2].get<double>());
      return std::nullopt;
    }
  return std::nullopt;
}

void writeSummary(const std::string& out_dir) {
  using json = nlohmann::ordered_json;
  std::map<std::string, int> by_status, by_reason;
  std::map<std::string, std::vector<double>> timings;
  int frames = 0;
  // The settings every result shares, and the names of those that vary
  // (a cloud run's input is per frame; a forced re-run may mix settings).
  std::optional<std::map<std::string, std::string>> common;
  ResultSettings order;
  std::set<std::string> vary;
  const fs::path dir = fs::path(out_dir) / "frames";
  std::vector<fs::path> files;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ".json" &&
          e.path().filename().string()[0] != '.')
        files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& p : files) {
    FrameResult r;
    try {
      r = io::readResult(p.string());
    } catch (const InputError&) {
      continue;  // not a result of ours
    }
    ++frames;
    if (!common) {
      common.emplace(r.settings.begin(), r.settings.end());
      order = r.settings;
    } else {
      const std::map<std::string, std::string> these(r.settings.begin(), r.settings.end());
      for (const auto& [name, value] : *common) {
        const auto it = these.find(name);
        if (it == these.end() || it->second != value) vary.insert(name);
      }
      for (const auto& [name, value] : these)
        if (!common->count(name)) vary.insert(name);
    }
    by_status[r.status()]++;
    if (!r.matched && !r.partial) by_reason[toString(r.reason)]++;
    for (const auto& [k, v] : r.timings_ms) timings[k].push_back(v);
  }
  json j;
  j["frames"] = frames;
  j["by_status"] = {{"matched", by_status["matched"]},
                    {"partial", by_status["partial"]},
                    {"aborted", by_status["aborted"]}};
  json reasons = json::object();
  for (const auto& [k, v] : by_reason) reasons[k] = v;
  j["by_reason"] = reasons;
  j["matching_rate"] = frames ? static_cast<double>(by_status["matched"]) / frames : 0.0;
  json t = json::object();
  for (const auto& [k, v] : timings)
    t[k] = {{"median", median(v)}, {"max", *std::max_element(v.begin(), v.end())}};
  j["timings_ms"] = t;
  json settings = json::object();
  for (const auto& [name, value] : order)
    if (!vary.count(name)) settings[name] = json::parse(value);
  j["settings"] = settings;
  j["settings_vary"] = vary;
  io::writeJsonFile(j, (fs::path(out_dir) / "summary.json").string());
}

}  // namespace topopose::app
